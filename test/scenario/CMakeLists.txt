# Navigation scenarios on the simulator (issue 5, thesis chapter 4): humanav_nav_scenario starts
# deploy/manifests/nav_sim.yaml with a scenario's world, sends goals and grades the run against
# ground truth. The full scenarios run in ./humanav bench nav and ./humanav bench clutter; ctest runs
# a short one, and the bar, the steps and the sideways passage of thesis chapter 5 (label scenario).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
humanav_executable(humanav_nav_scenario SOURCES nav_scenario.cpp
  DEPS humanav_dds humanav_msg_conv humanav_msg_grid humanav_msg_heightmap humanav_process humanav_grid humanav_msg_robot yaml-cpp CLI11::CLI11
       opencv_imgproc opencv_imgcodecs)

add_test(NAME scenario_nav_short
  COMMAND ${CMAKE_COMMAND} -E env HUMANAV_SOURCE_DIR=${CMAKE_SOURCE_DIR} HUMANAV_BIN_DIR=${CMAKE_BINARY_DIR}/bin
          $<TARGET_FILE:humanav_nav_scenario> --scenario short --seed 1 --wall-timeout 170
          --output-dir ${CMAKE_BINARY_DIR}/test-output/scenario_nav)
set_tests_properties(scenario_nav_short PROPERTIES LABELS scenario TIMEOUT 200 RUN_SERIAL TRUE)
add_dependencies(humanav_nav_scenario humanav_launch humanav_sim_node humanav_map_server_node
  humanav_localization_node humanav_mapping_node humanav_planner2d_node humanav_navigator_node
  humanav_depth_odometry_node humanav_heightmap_node humanav_footstep_planner_node)
humanav_executable(humanav_nav_summary SOURCES nav_summary.cpp DEPS yaml-cpp CLI11::CLI11)
# Bad goals (inside a wall, off the map) on the running stack: answered with NAV_FAILED and the reason.
add_test(NAME scenario_nav_bad_goal
  COMMAND ${CMAKE_COMMAND} -E env HUMANAV_SOURCE_DIR=${CMAKE_SOURCE_DIR} HUMANAV_BIN_DIR=${CMAKE_BINARY_DIR}/bin
          $<TARGET_FILE:humanav_nav_scenario> --scenario bad_goal --seed 1 --wall-timeout 100
          --output-dir ${CMAKE_BINARY_DIR}/test-output/scenario_nav)
set_tests_properties(scenario_nav_bad_goal PROPERTIES LABELS scenario TIMEOUT 130 RUN_SERIAL TRUE)
# Thesis chapter 5 on the running stack: step over the 6 cm bar (depth_odometry, heightmap,
# footstep_planner, navigator): the goal beyond it, no collision, no self-collision, no fall.
add_test(NAME scenario_clutter_bar
  COMMAND ${CMAKE_COMMAND} -E env HUMANAV_SOURCE_DIR=${CMAKE_SOURCE_DIR} HUMANAV_BIN_DIR=${CMAKE_BINARY_DIR}/bin
          $<TARGET_FILE:humanav_nav_scenario> --scenario clutter_bar --seed 1 --wall-timeout 400
          --output-dir ${CMAKE_BINARY_DIR}/test-output/scenario_clutter)
set_tests_properties(scenario_clutter_bar PROPERTIES LABELS scenario TIMEOUT 450 RUN_SERIAL TRUE)
# Two 5 cm steps up, the landing and two steps down (step-onto and step-down actions, 5.4): the
# goal beyond them, no collision, no self-collision, no fall.
add_test(NAME scenario_clutter_steps
  COMMAND ${CMAKE_COMMAND} -E env HUMANAV_SOURCE_DIR=${CMAKE_SOURCE_DIR} HUMANAV_BIN_DIR=${CMAKE_BINARY_DIR}/bin
          $<TARGET_FILE:humanav_nav_scenario> --scenario clutter_steps --seed 2 --wall-timeout 600
          --output-dir ${CMAKE_BINARY_DIR}/test-output/scenario_clutter)
set_tests_properties(scenario_clutter_steps PROPERTIES LABELS scenario TIMEOUT 650 RUN_SERIAL TRUE)
# The narrow passage: the arms do not fit, so the plan turns the robot sideways (5.5); raised
# views map the arm-height boxes. The goal beyond it, no collision, no self-collision, no fall.
add_test(NAME scenario_clutter_passage
  COMMAND ${CMAKE_COMMAND} -E env HUMANAV_SOURCE_DIR=${CMAKE_SOURCE_DIR} HUMANAV_BIN_DIR=${CMAKE_BINARY_DIR}/bin
          $<TARGET_FILE:humanav_nav_scenario> --scenario clutter_passage --seed 2 --wall-timeout 450
          --output-dir ${CMAKE_BINARY_DIR}/test-output/scenario_clutter)
set_tests_properties(scenario_clutter_passage PROPERTIES LABELS scenario TIMEOUT 500 RUN_SERIAL TRUE)
