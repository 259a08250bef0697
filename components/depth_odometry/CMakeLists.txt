# depth_odometry (thesis 5.1): GICP between consecutive combined depth clouds (two head views per
# stop, 5.5), ground removed first, initialised from FK odometry; publishes depth_odometry/pose.
# humanav_depth_views (the combined cloud) is shared with the heightmap component; the GICP
# templates are confined to lib/aligner.cpp.
find_package(PCL 1.12 REQUIRED COMPONENTS common filters kdtree search registration)
humanav_library(humanav_depth_views SOURCES lib/view_collector.cpp DEPS humanav_robot ${PCL_LIBRARIES})
target_include_directories(humanav_depth_views SYSTEM PUBLIC ${PCL_INCLUDE_DIRS})
find_package(OpenCV REQUIRED COMPONENTS core imgproc video)
humanav_library(humanav_depth_odometry SOURCES lib/aligner.cpp lib/depth_odometry.cpp lib/height_edges.cpp
  DEPS humanav_depth_views humanav_pointcloud humanav_process ${PCL_LIBRARIES} PRIVATE_DEPS opencv_imgproc opencv_video)

humanav_executable(humanav_depth_odometry_node SOURCES node.cpp
  DEPS humanav_depth_odometry humanav_calibration_listener humanav_msg_conv humanav_msg_pcl)
set_target_properties(humanav_depth_odometry_node PROPERTIES OUTPUT_NAME depth_odometry)
