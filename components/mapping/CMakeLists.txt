# mapping (thesis 4.1, 4.3, 4.4): the local OctoMap from depth clouds at the estimated pose and
# its 2D projection over the floor level. lib/ is pure C++ (no DDS); node.cpp is the wiring.
find_package(octomap REQUIRED)
humanav_library(humanav_mapping SOURCES lib/local_map.cpp lib/projection.cpp lib/mapper.cpp
  DEPS humanav_pointcloud humanav_grid humanav_robot humanav_process ${OCTOMAP_LIBRARIES})
target_include_directories(humanav_mapping SYSTEM PUBLIC ${OCTOMAP_INCLUDE_DIRS})

humanav_executable(humanav_mapping_node SOURCES node.cpp
  DEPS humanav_mapping humanav_runtime humanav_calibration_listener humanav_msg_pcl humanav_msg_octomap humanav_msg_grid
       humanav_msg_robot)
set_target_properties(humanav_mapping_node PROPERTIES OUTPUT_NAME mapping)
