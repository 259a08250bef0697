# humanav_bench_nav_timing: per-update costs of mapping and planning (bench_nav.sh).
humanav_executable(humanav_bench_nav_timing SOURCES timing.cpp
  DEPS humanav_mapping humanav_planner2d humanav_sim CLI11::CLI11)
