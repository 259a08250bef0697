# depth_odometry (thesis 5.1): view collection, GICP alignment and fallback on synthetic clouds.
humanav_test(test_depth_odometry SOURCES test_depth_odometry.cpp DEPS humanav_depth_odometry LABELS unit)

# The two nodes over DDS on synthetic stops: poses, heightmap, bad input, GICP fallback.
humanav_test(contract_depth_odometry SOURCES depth_odometry_contract.cpp
  DEPS humanav_contract humanav_depth_views humanav_msg_conv humanav_msg_pcl humanav_msg_heightmap LABELS contract TIMEOUT 120)
add_dependencies(contract_depth_odometry humanav_depth_odometry_node humanav_heightmap_node)
