# humanav_launch: the deployment launcher. The logic (manifest, plan, supervisor, output, report)
# is the library humanav_launch_lib, tested in test/launch; main.cpp only parses the command line.
humanav_library(humanav_launch_lib
  SOURCES src/manifest.cpp src/plan.cpp src/supervisor.cpp src/output.cpp src/report.cpp
  DEPS humanav_process yaml-cpp)
humanav_executable(humanav_launch SOURCES main.cpp DEPS humanav_launch_lib CLI11::CLI11)
# Relative paths of a manifest (dds.config, ...) start at the repository unless
# $HUMANAV_SOURCE_DIR says otherwise (./humanav sets it).
target_compile_definitions(humanav_launch PRIVATE HUMANAV_SOURCE_DIR_DEFAULT="${CMAKE_SOURCE_DIR}")
