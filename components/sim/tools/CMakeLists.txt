# Tools of the simulator: scene -> OctoMap, snapshots of a scene, texture generation.
humanav_library(humanav_sim_snapshot SOURCES snapshot.cpp DEPS humanav_sim PRIVATE_DEPS opencv_imgproc opencv_imgcodecs)
target_include_directories(humanav_sim_snapshot PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
humanav_executable(humanav_sim_snapshot_tool SOURCES snapshot_main.cpp DEPS humanav_sim_snapshot CLI11::CLI11)
set_target_properties(humanav_sim_snapshot_tool PROPERTIES OUTPUT_NAME humanav_sim_snapshot)
humanav_executable(humanav_scene_to_octomap SOURCES scene_to_octomap.cpp DEPS humanav_sim CLI11::CLI11)
humanav_executable(humanav_sim_make_textures SOURCES make_textures.cpp DEPS opencv_core opencv_imgproc opencv_imgcodecs)
