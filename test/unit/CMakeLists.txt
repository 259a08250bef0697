humanav_test(test_dds SOURCES test_dds.cpp test_message.cpp DEPS humanav_dds humanav_contract LABELS unit)
humanav_test(test_params SOURCES test_params.cpp DEPS humanav_runtime LABELS unit)
humanav_test(test_process SOURCES test_process.cpp DEPS humanav_process LABELS unit)
humanav_test(test_stream_statistics SOURCES test_stream_statistics.cpp DEPS humanav_stream_monitor humanav_test_pattern LABELS unit)
# KDL is the reference implementation for our forward kinematics. kdl_parser's CMake config
# pulls in ROS 2's ament machinery, so its library is located directly.
find_package(orocos_kdl REQUIRED)
find_library(KDL_PARSER_LIBRARY kdl_parser REQUIRED)
humanav_test(test_robot_model SOURCES test_robot_model.cpp DEPS humanav_robot LABELS unit)
target_include_directories(test_robot_model PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(test_robot_model PRIVATE ${orocos_kdl_LIBRARIES} ${KDL_PARSER_LIBRARY})
humanav_test(test_camera_model SOURCES test_camera_model.cpp DEPS humanav_camera LABELS unit)
humanav_test(test_geometry SOURCES test_geometry.cpp DEPS humanav_geometry LABELS unit)
humanav_test(test_msg_conversions SOURCES test_msg_conversions.cpp DEPS humanav_msg_conv LABELS unit)
humanav_test(test_shared_perception SOURCES test_shared_perception.cpp
  DEPS humanav_pointcloud humanav_msg_pcl humanav_msg_octomap humanav_msg_robot LABELS unit)
