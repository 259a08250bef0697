# humanav_bench_sim: run by test/bench/bench_sim.sh (./humanav bench sim).
humanav_executable(humanav_bench_sim SOURCES bench_sim.cpp DEPS humanav_sim CLI11::CLI11)
