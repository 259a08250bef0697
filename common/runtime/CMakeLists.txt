humanav_library(humanav_runtime
  SOURCES src/params.cpp src/component.cpp src/stop_signal.cpp src/allocator.cpp src/environment.cpp
  DEPS humanav_dds yaml-cpp spdlog::spdlog
  PRIVATE_DEPS CLI11::CLI11)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# robot/calibration applied to a component's robot model (calibration_listener.hpp): the
# nominal model plus the published calibration, for every component (no Ceres).
humanav_library(humanav_calibration_listener SOURCES src/calibration_listener.cpp
  DEPS humanav_runtime humanav_msg_robot)
