# Point-cloud processing shared by the depth-camera components (thesis chapters 4-5), on PCL.
find_package(PCL 1.12 REQUIRED COMPONENTS common sample_consensus segmentation)
humanav_library(humanav_pointcloud SOURCES src/ground_plane.cpp DEPS ${PCL_LIBRARIES})
target_include_directories(humanav_pointcloud PUBLIC ${PCL_INCLUDE_DIRS})
