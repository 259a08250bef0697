# Unit tests of the calibration library (label: calibration). Synthetic data only: a perturbed
# Nao model generates the observations, OpenCV draws the checkerboards; the benchmark on
# rendered simulator images comes with the simulator.
humanav_test(test_calibration_model SOURCES test_calibration_model.cpp DEPS humanav_calibration LABELS calibration)
humanav_test(test_calibration_optimizer SOURCES test_optimizer.cpp DEPS humanav_calibration LABELS calibration)
humanav_test(test_calibration_noise_model SOURCES test_noise_model.cpp DEPS humanav_calibration LABELS calibration)
humanav_test(test_calibration_selection SOURCES test_selection.cpp DEPS humanav_calibration LABELS calibration)
humanav_test(test_calibration_detector SOURCES test_marker_detector.cpp DEPS humanav_calibration LABELS calibration)
humanav_test(test_calibration_camera SOURCES test_camera_calibration.cpp DEPS humanav_calibration LABELS calibration)
add_dependencies(test_calibration_camera humanav_calibrate_camera)   # runs the tool
humanav_test(test_calibration_io SOURCES test_calibration_io.cpp DEPS humanav_calibration yaml-cpp LABELS calibration)

# Timing and selection-quality measurements at the thesis' scale (3000 postures); not a test.
add_executable(calibration_measure_selection measure_selection.cpp)
target_link_libraries(calibration_measure_selection PRIVATE humanav_calibration CLI11::CLI11)
set_target_properties(calibration_measure_selection PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/test-bin)
humanav_test(test_calibration_posture SOURCES test_posture_measurement.cpp DEPS humanav_calibration LABELS calibration)
