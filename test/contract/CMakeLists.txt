humanav_test(contract_test_pattern SOURCES test_pattern_contract.cpp DEPS humanav_contract humanav_test_pattern LABELS contract)
humanav_test(contract_stream_monitor SOURCES stream_monitor_contract.cpp DEPS humanav_contract humanav_runtime LABELS contract)
humanav_test(contract_runtime SOURCES runtime_contract.cpp DEPS humanav_contract humanav_runtime LABELS contract)
# the contract tests start the component executables
add_dependencies(contract_test_pattern humanav_test_pattern_node)
add_dependencies(contract_stream_monitor humanav_stream_monitor_node humanav_test_pattern_node)
add_dependencies(contract_runtime humanav_test_pattern_node)
humanav_test(contract_sim SOURCES sim_contract.cpp DEPS humanav_contract humanav_msg_conv LABELS "contract;sim" TIMEOUT 240)
add_dependencies(contract_sim humanav_sim_node)

# No component subscribes to ground truth: only the simulator (its producer), evaluation tools
# and tests may use sim/* topics.
add_test(NAME no_component_reads_ground_truth
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/no_ground_truth_readers.sh ${CMAKE_SOURCE_DIR})
set_tests_properties(no_component_reads_ground_truth PROPERTIES LABELS contract)

# The calibration node moving the simulated Nao (issue 4); reads sim/true_calibration to grade it.
humanav_test(contract_calibration SOURCES calibration_contract.cpp
  DEPS humanav_contract humanav_calibration humanav_msg_robot LABELS "contract;calibration" TIMEOUT 400)
add_dependencies(contract_calibration humanav_calibration_node humanav_sim_node)

# map_server (latched static map from a .bt export) and localization on the walking simulated
# Nao (issue 5); reads sim/ground_truth to grade the estimate.
humanav_test(contract_localization SOURCES localization_contract.cpp
  DEPS humanav_contract humanav_msg_conv humanav_msg_octomap LABELS "contract;localization" TIMEOUT 300)
add_dependencies(contract_localization humanav_localization_node humanav_map_server_node humanav_sim_node humanav_scene_to_octomap)

# The footstep planner node (issue 6): plans on a heightmap, drops bad goals and heightmaps.
humanav_test(contract_footstep_planner SOURCES footstep_planner_contract.cpp
  DEPS humanav_contract humanav_msg_heightmap LABELS contract TIMEOUT 240)
add_dependencies(contract_footstep_planner humanav_footstep_planner_node)
