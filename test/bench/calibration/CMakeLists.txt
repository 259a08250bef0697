# humanav_bench_calibration: run by test/bench/bench_calibration.sh (./humanav bench calibration).
# Records a posture database in the in-process simulator (render + detect) and evaluates the
# whole-body calibration on it as in thesis 2.3 (5-fold cross-validation).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
humanav_executable(humanav_bench_calibration
  SOURCES bench_calibration.cpp database.cpp cross_validation.cpp plots.cpp
  DEPS humanav_calibration humanav_sim CLI11::CLI11 opencv_imgproc opencv_imgcodecs)
