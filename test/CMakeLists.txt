# unit/: libraries on small data; contract/: one component as a black box over DDS;
# scenario/: the stack on the simulator; bench/: evaluations run by ./humanav bench.
add_subdirectory(contract/harness)
add_subdirectory(unit)
add_subdirectory(contract)
add_subdirectory(mcap)      # MCAP: @mcap/core validation, record/play round trip, zero loss
add_subdirectory(launch)    # launcher and the two-namespace test
add_subdirectory(topic)     # topic tool and CDR decoding
add_subdirectory(bench)     # benchmark executables (run by ./humanav bench)
add_subdirectory(calibration)  # whole-body self-calibration (thesis chapter 2)
add_subdirectory(sim)       # simulator: scenes, rendering, sensors, OctoMap export (label sim)
add_subdirectory(localization)  # Monte Carlo localization and map_server (thesis 4.2; label localization)
# find_package(humanav) from a fresh install, in a project of its own.
add_test(NAME downstream_find_package
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/downstream/downstream_test.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties(downstream_find_package PROPERTIES LABELS unit TIMEOUT 300)
add_subdirectory(navigation)  # mapping, planner2d, navigator libraries (thesis 4.1, 4.3, 4.4; label navigation)
add_subdirectory(scenario)    # navigation scenarios on the simulator (label scenario; full runs: ./humanav bench nav)
add_subdirectory(footstep_planner)  # footstep planner: IHMs, checks, ARA*, heuristics (thesis 5.3-5.4; label unit)
add_subdirectory(depth_odometry)  # depth odometry: combined views, GICP, fallback (thesis 5.1; label unit)
add_subdirectory(heightmap)       # Kalman heightmap and its message (thesis 5.2; label unit)
