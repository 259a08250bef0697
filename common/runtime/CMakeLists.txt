humanav_library(humanav_runtime
  SOURCES src/params.cpp src/component.cpp src/stop_signal.cpp src/allocator.cpp src/environment.cpp
  DEPS humanav_dds yaml-cpp spdlog::spdlog
  PRIVATE_DEPS CLI11::CLI11)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
