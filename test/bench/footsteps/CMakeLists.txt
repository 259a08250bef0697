# ./humanav bench footsteps (test/bench/bench_footsteps.sh): thesis Table 5.1 on random heightmaps.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
humanav_executable(humanav_bench_footsteps SOURCES bench_footsteps.cpp
  DEPS humanav_footstep_ihm CLI11::CLI11 opencv_imgproc opencv_imgcodecs)
