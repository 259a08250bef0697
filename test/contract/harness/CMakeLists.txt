humanav_library(humanav_contract SOURCES src/harness.cpp DEPS humanav_dds humanav_process)
target_compile_definitions(humanav_contract PRIVATE HUMANAV_SOURCE_DIR_DEFAULT="${CMAKE_SOURCE_DIR}"
  HUMANAV_BIN_DIR_DEFAULT="${HUMANAV_BIN_DIR}")
