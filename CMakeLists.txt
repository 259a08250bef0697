cmake_minimum_required(VERSION 3.25)
project(humanav VERSION 0.1.0 LANGUAGES C CXX
  DESCRIPTION "Camera-based navigation for humanoid robots")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  # Paths below the source tree hashed relative to it (and not the working directory): a fresh
  # clone elsewhere (CI) hits the cache a previous build filled.
  set(HUMANAV_CCACHE ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${CMAKE_SOURCE_DIR} CCACHE_NOHASHDIR=1 ${CCACHE_PROGRAM})
  set(CMAKE_C_COMPILER_LAUNCHER ${HUMANAV_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${HUMANAV_CCACHE})
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(HumanavHelpers)

# Dependencies every part uses; heavier ones are found where they are needed.
find_package(CycloneDDS 0.10 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

set(HUMANAV_GENERATED_DIR ${CMAKE_BINARY_DIR}/generated)
set(HUMANAV_BIN_DIR ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${HUMANAV_BIN_DIR})

enable_testing()
option(HUMANAV_BUILD_TESTS "Build tests and benchmarks" ON)
if(HUMANAV_BUILD_TESTS)
  find_package(GTest REQUIRED)
  find_package(benchmark REQUIRED)
endif()

add_subdirectory(tools/codegen)
add_subdirectory(common)
add_subdirectory(components)
add_subdirectory(tools)
if(HUMANAV_BUILD_TESTS)
  add_subdirectory(test)
endif()

include(HumanavPackage)
