# Benchmark executables run by ./humanav bench <name> (test/bench/bench_<name>.sh).

# humanav_bench_dds: latency and throughput of common/dds next to ddsperf (bench_dds.sh).
humanav_executable(humanav_bench_dds
  SOURCES dds/main.cpp dds/roles.cpp dds/comparison.cpp dds/measurements.cpp dds/payloads.cpp
  DEPS humanav_dds humanav_runtime humanav_process CLI11::CLI11)
# GCC 12 reports "literal" + std::string as overlapping memcpy (false positive, GCC bug 105329).
target_compile_options(humanav_bench_dds PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)

# The parsing and summarising of both sides' output, on recorded lines.
humanav_test(test_bench_dds_measurements SOURCES dds/test_measurements.cpp dds/measurements.cpp LABELS unit)

add_subdirectory(sim)       # humanav_bench_sim: rendering rate of the simulator (bench_sim.sh)
add_subdirectory(walking)   # humanav_bench_walking_drift: odometry drift vs thesis 5.5.2
add_subdirectory(nav)       # humanav_bench_nav_timing and the navigation scenarios (bench_nav.sh)
add_subdirectory(calibration)   # humanav_bench_calibration: thesis 2.3 on a simulator database (bench_calibration.sh)
add_subdirectory(clutter_drift)   # humanav_bench_clutter_drift: depth odometry vs odometry on clutter_course (bench_clutter_drift.sh)
add_subdirectory(localization)  # humanav_bench_localization: update time vs castRay, accuracy (bench_localization.sh)
add_subdirectory(footsteps) # humanav_bench_footsteps: thesis Table 5.1 (bench_footsteps.sh)
