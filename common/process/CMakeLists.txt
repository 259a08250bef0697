humanav_library(humanav_process SOURCES src/subprocess.cpp)
