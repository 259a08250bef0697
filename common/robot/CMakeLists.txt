find_package(PkgConfig REQUIRED)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
find_package(fcl REQUIRED)
humanav_library(humanav_robot
  SOURCES src/robot_model.cpp src/collision.cpp src/odometry.cpp src/leg_ik.cpp src/calibration.cpp src/map_pose.cpp src/step_limits.cpp
  DEPS humanav_geometry humanav_camera fcl
  PRIVATE_DEPS PkgConfig::URDFDOM)
target_compile_definitions(humanav_robot PRIVATE HUMANAV_ROBOT_MODELS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/models")
