# The odometry-drift experiment (thesis 5.5.2) and the walking_drift benchmark executable run by
# ./humanav bench walking_drift (test/bench/bench_walking_drift.sh).
add_library(humanav_walking_drift STATIC drift_experiment.cpp)
target_include_directories(humanav_walking_drift PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(humanav_walking_drift PUBLIC humanav_sim)
target_compile_options(humanav_walking_drift PRIVATE -Wall -Wextra)

find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
humanav_executable(humanav_bench_walking_drift SOURCES bench_walking_drift.cpp
  DEPS humanav_walking_drift CLI11::CLI11 opencv_imgproc opencv_imgcodecs)
