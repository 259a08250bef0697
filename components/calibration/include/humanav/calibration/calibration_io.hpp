#pragma once
// Calibration files (YAML). A whole-body calibration file:
//
//   robot_model: nao_h25_v4          # must be the robot model's name
//   camera: CameraTop                # camera link
//   reference_link: Head             # the link camera_in_head refers to
//   intrinsics: {width: 640, height: 480, fx: .., fy: .., cx: .., cy: .., kappa: ..}
//   camera_in_head: {translation: [x, y, z], rotation_xyzw: [x, y, z, w]}
//   joint_offsets: {HeadYaw: 0.0012, ...}             # rad, every calibrated joint
//   markers: {l_hand: {link: l_wrist, position: [x, y, z]}, ...}
//   rmse_px: 0.41                    # optional
//   num_observations: 60             # optional
//   covariance: {parameter_names: [...], values: [...]}   # optional, row-major
//
// Reading validates against the robot model and throws CalibrationFileError naming the
// offending field, joint, link or end effector. A camera-only intrinsics file holds
// `camera_intrinsics: {...}` (same keys as `intrinsics`) with rmse_px, images_used and the
// standard deviations.

#include <humanav/calibration/calibration_model.hpp>
#include <humanav/calibration/camera_calibration.hpp>
#include <humanav/calibration/optimizer.hpp>

#include <Eigen/Core>

#include <stdexcept>
#include <string>
#include <vector>

namespace humanav::calibration {

class CalibrationFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What a calibration file holds.
struct CalibrationRecord {
  CalibrationParameters parameters;
  double rmse_px = -1;   // < 0: unknown
  int num_observations = 0;
  std::vector<std::string> covariance_names;
  Eigen::MatrixXd covariance;   // empty: none
};

/// The record of a solve (covariance only if it is valid).
CalibrationRecord record_of(const CalibrationResult& result);

std::string calibration_to_yaml(const CalibrationModel& model, const CalibrationRecord& record);
CalibrationRecord calibration_from_yaml(const std::string& text, const CalibrationModel& model);
void write_calibration_yaml(const std::string& path, const CalibrationModel& model, const CalibrationRecord& record);
CalibrationRecord read_calibration_yaml(const std::string& path, const CalibrationModel& model);

std::string intrinsics_to_yaml(const CameraCalibrationResult& result);
void write_intrinsics_yaml(const std::string& path, const CameraCalibrationResult& result);
/// Reads `camera_intrinsics` (camera-only file) or `intrinsics` (whole-body file).
camera::Intrinsics intrinsics_from_yaml(const std::string& text);
camera::Intrinsics read_intrinsics_yaml(const std::string& path);

}  // namespace humanav::calibration
