# humanav_bench_localization: update time against octomap castRay and accuracy on the simulated
# Nao in two_level (thesis 4.2, Scenario 1), run by ./humanav bench localization.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
humanav_executable(humanav_bench_localization SOURCES bench_localization.cpp
  DEPS humanav_localization humanav_sim CLI11::CLI11 opencv_imgproc opencv_imgcodecs)
