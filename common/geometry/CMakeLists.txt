find_package(Eigen3 3.3 REQUIRED NO_MODULE)
humanav_library(humanav_geometry SOURCES src/se3.cpp DEPS Eigen3::Eigen)
