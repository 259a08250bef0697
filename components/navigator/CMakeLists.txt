# navigator (thesis 4.4/4.5 and 5.5): goals in, the planner's paths followed by velocity commands
# (Navigator + PurePursuitController) or footstep plans executed with stops and head views
# (FootstepExecutor), status out.
# lib/ is pure C++; node.cpp the wiring.
humanav_library(humanav_navigator SOURCES lib/navigator.cpp lib/pure_pursuit.cpp lib/footstep_executor.cpp
  DEPS humanav_geometry humanav_robot humanav_grid)

humanav_executable(humanav_navigator_node SOURCES node.cpp
  DEPS humanav_navigator humanav_runtime humanav_msg_conv humanav_msg_heightmap humanav_msg_robot humanav_robot)
set_target_properties(humanav_navigator_node PROPERTIES OUTPUT_NAME navigator)
