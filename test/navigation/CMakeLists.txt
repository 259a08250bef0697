# Unit tests of mapping (beam model 4.15, projection 4.4), planner2d (distance transform, A*,
# replanning) and navigator (state machine, pure pursuit) on small synthetic data (label navigation).
humanav_test(test_navigation_mapping SOURCES test_mapping.cpp DEPS humanav_mapping LABELS "unit;navigation")
humanav_test(test_navigation_planning SOURCES test_planning.cpp DEPS humanav_planner2d LABELS "unit;navigation")
humanav_test(test_navigation_navigator SOURCES test_navigator.cpp DEPS humanav_navigator LABELS "unit;navigation")
humanav_test(test_footstep_executor SOURCES test_footstep_executor.cpp DEPS humanav_navigator LABELS "unit;navigation")
# planner2d, navigator and mapping as black boxes over DDS (answers, bad-input rules).
humanav_test(contract_navigation SOURCES navigation_contract.cpp
  DEPS humanav_contract humanav_msg_conv humanav_msg_grid humanav_msg_pcl humanav_grid LABELS "contract;navigation" TIMEOUT 120)
add_dependencies(contract_navigation humanav_planner2d_node humanav_navigator_node humanav_mapping_node)
