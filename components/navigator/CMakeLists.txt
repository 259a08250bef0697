# navigator (thesis 4.4/4.5; chapter 5 later): goals in, the planner's paths followed by a
# pluggable motion controller (velocity commands now, footstep plans later), status out.
# lib/ is pure C++; node.cpp the wiring.
humanav_library(humanav_navigator SOURCES lib/navigator.cpp lib/pure_pursuit.cpp DEPS humanav_geometry)

humanav_executable(humanav_navigator_node SOURCES node.cpp DEPS humanav_navigator humanav_runtime humanav_msg_conv humanav_robot)
set_target_properties(humanav_navigator_node PROPERTIES OUTPUT_NAME navigator)
