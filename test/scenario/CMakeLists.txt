# Navigation scenarios on the simulator (issue 5, thesis chapter 4): humanav_nav_scenario starts
# deploy/manifests/nav_sim.yaml with a scenario's world, sends goals and grades the run against
# ground truth. The full scenarios run in ./humanav bench nav and ./humanav bench clutter; ctest runs
# a short one (label scenario). The chapter-5 scenarios run in ./humanav bench clutter: on 25 Dec
# the bar's CI runs stopped after the step-over (the walking controller rejects every step from
# that state), the steps' CI run fell and a passage CI run touched the arm box in a squaring-up step.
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
