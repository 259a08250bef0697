# The simulated Nao and its worlds (Appendix B): the robot stand-in that speaks the real topics.
# lib/ is pure C++ (no DDS); node.cpp is the thin wiring.
set(SIM_SOURCES lib/true_robot.cpp lib/joint_sensors.cpp)
humanav_library(humanav_sim SOURCES ${SIM_SOURCES} DEPS humanav_robot humanav_camera)

# ---- Scenes, rendering (Embree), camera and RGB-D sensor models, OctoMap export ----
find_package(embree 3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(octomap REQUIRED)
target_sources(humanav_sim PRIVATE lib/scene.cpp lib/mesh.cpp lib/materials.cpp lib/renderer.cpp
  lib/camera_sensor.cpp lib/depth_sensor.cpp lib/octomap_export.cpp)
target_include_directories(humanav_sim PUBLIC ${OpenCV_INCLUDE_DIRS} ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(humanav_sim PUBLIC opencv_core ${OCTOMAP_LIBRARIES} PRIVATE embree yaml-cpp opencv_imgproc opencv_imgcodecs)
target_compile_definitions(humanav_sim PRIVATE HUMANAV_SIM_WORLDS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/worlds")
add_subdirectory(tools)

# ---- Walking engine and body physics: gait, foot support, slip, FCL collisions (docs/walking.md) ----
target_sources(humanav_sim PRIVATE lib/scene_geometry.cpp lib/world_collision.cpp lib/walking_gait.cpp
  lib/walking_limits.cpp lib/walking_slip.cpp lib/walking_engine.cpp)

# ---- The simulator (sensors on the sim clock) and its node ----
target_sources(humanav_sim PRIVATE lib/simulator.cpp)
humanav_library(humanav_sim_messages SOURCES lib/sim_messages.cpp DEPS humanav_sim humanav_msg_conv humanav_msg_robot)
humanav_executable(humanav_sim_node SOURCES node.cpp DEPS humanav_sim_messages humanav_runtime)
set_target_properties(humanav_sim_node PROPERTIES OUTPUT_NAME sim)
