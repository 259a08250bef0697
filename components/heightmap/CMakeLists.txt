# heightmap (thesis 5.2): a Kalman heightmap (height and variance per cell) from the combined
# depth clouds of depth_odometry's view collector, placed with depth_odometry/pose; published
# latched on map/heightmap. lib/ is pure C++ (no DDS); node.cpp is the wiring.
humanav_library(humanav_heightmap SOURCES lib/height_filter.cpp lib/heightmap_builder.cpp
  DEPS humanav_depth_views humanav_grid humanav_process)

humanav_executable(humanav_heightmap_node SOURCES node.cpp
  DEPS humanav_heightmap humanav_calibration_listener humanav_msg_conv humanav_msg_pcl humanav_msg_heightmap)
set_target_properties(humanav_heightmap_node PROPERTIES OUTPUT_NAME heightmap)
