# The projected 2D map of thesis 4.4 and its distance transform (OpenCV) for constant-time
# disc collision checks: shared by mapping, planner2d, navigator and the scenario plots.
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
humanav_library(humanav_grid SOURCES src/grid2d.cpp src/distance_field.cpp src/height_grid.cpp
  DEPS humanav_geometry opencv_core PRIVATE_DEPS opencv_imgproc)
target_include_directories(humanav_grid SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
