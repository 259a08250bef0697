# Navigation scenarios on the simulator (issue 5, thesis chapter 4): humanav_nav_scenario starts
# deploy/manifests/nav_sim.yaml with a scenario's world, sends goals and grades the run against
# ground truth. The full scenarios run in ./humanav bench nav and ./humanav bench clutter; ctest runs
# a short one, and the bar, the steps and the sideways passage of thesis chapter 5 (label scenario).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
humanav_executable(humanav_nav_scenario SOURCES nav_scenario.cpp
  DEPS humanav_dds humanav_msg_conv humanav_msg_grid humanav_msg_heightmap humanav_process humanav_grid humanav_msg_robot yaml-cpp CLI11::CLI11
       opencv_imgproc opencv_imgcodecs)

# One scenario run as a test: the stack on the simulator, graded by humanav_nav_scenario (it fails
# unless every goal is reached with no world or self collision and no fall). The test's own
# timeout leaves the runner's wall timeout 30-50 s to stop the stack and write its report.
function(humanav_scenario_test name scenario seed wall_timeout timeout output)
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} -E env HUMANAV_SOURCE_DIR=${CMAKE_SOURCE_DIR} HUMANAV_BIN_DIR=${CMAKE_BINARY_DIR}/bin
            $<TARGET_FILE:humanav_nav_scenario> --scenario ${scenario} --seed ${seed} --wall-timeout ${wall_timeout}
            --output-dir ${CMAKE_BINARY_DIR}/test-output/${output})
  set_tests_properties(${name} PROPERTIES LABELS scenario TIMEOUT ${timeout} RUN_SERIAL TRUE)
endfunction()

humanav_scenario_test(scenario_nav_short short 1 170 200 scenario_nav)
add_dependencies(humanav_nav_scenario humanav_launch humanav_sim_node humanav_map_server_node
  humanav_localization_node humanav_mapping_node humanav_planner2d_node humanav_navigator_node
  humanav_depth_odometry_node humanav_heightmap_node humanav_footstep_planner_node)
humanav_executable(humanav_nav_summary SOURCES nav_summary.cpp DEPS yaml-cpp CLI11::CLI11)
# Bad goals (inside a wall, off the map) on the running stack: answered with NAV_FAILED and the reason.
humanav_scenario_test(scenario_nav_bad_goal bad_goal 1 100 130 scenario_nav)
# Thesis chapter 5 on the running stack: step over the 6 cm bar (depth_odometry, heightmap,
# footstep_planner, navigator): the goal beyond it, no collision, no self-collision, no fall.
humanav_scenario_test(scenario_clutter_bar clutter_bar 1 400 450 scenario_clutter)
# Two 5 cm steps up, the landing and two steps down (step-onto and step-down actions, 5.4): the
# goal beyond them, no collision, no self-collision, no fall.
humanav_scenario_test(scenario_clutter_steps clutter_steps 2 600 650 scenario_clutter)
# The narrow passage: the arms do not fit, so the plan turns the robot sideways (5.5); raised
# views map the arm-height boxes. The goal beyond it, no collision, no self-collision, no fall.
humanav_scenario_test(scenario_clutter_passage clutter_passage 2 450 500 scenario_clutter)
