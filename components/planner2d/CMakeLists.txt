# planner2d (thesis 4.4): A* on the projected 2D map with a disc robot; the path is checked at
# each map update and replanned only when it became invalid. lib/ is pure C++; node.cpp the wiring.
humanav_library(humanav_planner2d SOURCES lib/astar.cpp lib/planner.cpp DEPS humanav_grid humanav_geometry humanav_process)

humanav_executable(humanav_planner2d_node SOURCES node.cpp
  DEPS humanav_planner2d humanav_runtime humanav_msg_grid humanav_msg_conv)
set_target_properties(humanav_planner2d_node PROPERTIES OUTPUT_NAME planner2d)
