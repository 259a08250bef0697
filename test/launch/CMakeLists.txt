# Tests of the launcher (label launch): manifest, plan, backoff, output and report as units;
# the supervisor with /bin/sh children; humanav_launch end to end; the Cyclone profiles;
# shared memory with RouDi. And the two-host test (label twohost): two network namespaces.
humanav_test(test_launch_units
  SOURCES test_manifest.cpp test_plan.cpp test_backoff.cpp test_output_report.cpp
  DEPS humanav_launch_lib LABELS launch)
humanav_test(test_launch_supervisor SOURCES test_supervisor.cpp DEPS humanav_launch_lib LABELS launch)
humanav_test(test_launch_cli SOURCES test_launch_cli.cpp DEPS humanav_contract yaml-cpp LABELS launch TIMEOUT 180)
humanav_test(test_launch_profiles SOURCES test_profiles.cpp DEPS humanav_contract LABELS launch)
humanav_test(test_launch_shared_memory SOURCES test_shared_memory.cpp DEPS humanav_contract LABELS launch)
# One RouDi per machine: never two of these at once.
set_tests_properties(test_launch_shared_memory PROPERTIES RESOURCE_LOCK iceoryx_roudi)
# launch_test_support.hpp: this build's directories when run without ctest
foreach(test test_launch_units test_launch_supervisor test_launch_cli test_launch_profiles test_launch_shared_memory)
  target_compile_definitions(${test} PRIVATE HUMANAV_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    HUMANAV_TEST_BIN_DIR="${HUMANAV_BIN_DIR}")
endforeach()
# the end-to-end tests start these executables
foreach(test test_launch_cli test_launch_profiles test_launch_shared_memory)
  add_dependencies(${test} humanav_launch humanav_test_pattern_node humanav_stream_monitor_node)
endforeach()

# Needs root and `ip netns` (iproute2); fails, never skips, without them.
add_test(NAME launch_two_hosts
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/two_host_test.sh ${HUMANAV_BIN_DIR})
set_tests_properties(launch_two_hosts PROPERTIES LABELS twohost TIMEOUT 120
  ENVIRONMENT "HUMANAV_SOURCE_DIR=${CMAKE_SOURCE_DIR};HUMANAV_BIN_DIR=${HUMANAV_BIN_DIR}")
