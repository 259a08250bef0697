humanav_library(humanav_dds
  SOURCES src/error.cpp src/qos.cpp src/participant.cpp src/endpoint.cpp src/raw.cpp src/wait_loop.cpp
  DEPS humanav_msgs CycloneDDS::ddsc Threads::Threads)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
