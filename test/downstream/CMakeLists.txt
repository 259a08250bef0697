# A project outside humanav that uses its installed messages and DDS wrapper through
# find_package(humanav) — built by the downstream_find_package test against a fresh install.
cmake_minimum_required(VERSION 3.25)
project(humanav_downstream C CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(humanav REQUIRED)
add_executable(downstream main.cpp)
target_link_libraries(downstream PRIVATE humanav::runtime humanav::dds humanav::msgs)
