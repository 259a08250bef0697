humanav_library(humanav_camera SOURCES src/camera_model.cpp DEPS humanav_geometry)
