# ./humanav bench clutter_drift (test/bench/bench_clutter_drift.sh): depth odometry vs FK odometry
# on the simulated clutter course (thesis 5.5.2), alignment and heightmap update times.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
humanav_executable(humanav_bench_clutter_drift SOURCES bench_clutter_drift.cpp clutter_course.cpp
  DEPS humanav_depth_odometry humanav_heightmap humanav_navigator humanav_sim humanav_msg_conv humanav_msg_pcl CLI11::CLI11
       opencv_imgproc opencv_imgcodecs)
