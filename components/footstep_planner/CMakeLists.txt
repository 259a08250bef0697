# 3D footstep planning among clutter (thesis 5.3-5.4): the planner library (pure C++, no DDS)
# on precomputed inverse heightmaps, the IHM generator (animates the walking engine's motions),
# and the footstep_planner node.
humanav_library(humanav_footstep_planner
  SOURCES lib/actions.cpp lib/terrain.cpp lib/ihm.cpp lib/heuristic.cpp lib/planner.cpp
          lib/start_pose.cpp lib/problem_dump.cpp
  DEPS humanav_geometry humanav_robot humanav_grid humanav_process)
# The IHM generator animates the simulator's walking engine (the controller that executes plans).
humanav_library(humanav_footstep_ihm SOURCES lib/ihm_generator.cpp DEPS humanav_footstep_planner humanav_sim)
add_subdirectory(tools)
humanav_executable(humanav_footstep_planner_node SOURCES node.cpp
  DEPS humanav_footstep_ihm humanav_runtime humanav_msg_heightmap humanav_msg_conv humanav_msg_robot)
set_target_properties(humanav_footstep_planner_node PROPERTIES OUTPUT_NAME footstep_planner)
