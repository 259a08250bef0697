# Whole-body self-calibration (thesis chapter 2): parameter set from the URDF, Ceres least
# squares, posture pool and observability-based selection, checkerboard marker detection,
# camera-only calibration and calibration YAML, posture measurement. lib/ is pure C++ (no DDS);
# node.cpp wires it to the robot.
find_package(Ceres REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc calib3d imgcodecs)

humanav_library(humanav_calibration
  SOURCES
    lib/calibration_model.cpp
    lib/optimizer.cpp
    lib/pool.cpp
    lib/observability.cpp
    lib/selection.cpp
    lib/marker_detector.cpp
    lib/camera_calibration.cpp
    lib/calibration_io.cpp
    lib/robot_calibration.cpp
    lib/posture_measurement.cpp
    lib/evaluation.cpp
    lib/noise_model.cpp
  DEPS humanav_robot humanav_camera Ceres::ceres ${OpenCV_LIBS}
  PRIVATE_DEPS yaml-cpp spdlog::spdlog)
target_include_directories(humanav_calibration SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

# Camera-only mode; `./humanav calibrate-camera` runs it.
humanav_executable(humanav_calibrate_camera SOURCES tools/calibrate_camera.cpp
  DEPS humanav_calibration CLI11::CLI11 spdlog::spdlog)

# The one-click calibration node (thesis ch. 2; parameters: calibration.yaml beside this file).
humanav_executable(humanav_calibration_node SOURCES node.cpp
  DEPS humanav_calibration humanav_msg_robot humanav_runtime)
set_target_properties(humanav_calibration_node PROPERTIES OUTPUT_NAME calibration)
