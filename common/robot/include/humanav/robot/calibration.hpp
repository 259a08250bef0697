#pragma once
// A robot calibration as every component applies it (thesis chapter 2): joint offsets
// (q = q_hat + q_off, 2.3), the camera's mount in its parent link, the camera intrinsics and the
// markers' positions. "The nominal model plus this calibration" is the robot for kinematics and
// projection once robot/calibration has been published.

#include <humanav/camera/camera_model.hpp>
#include <humanav/robot/robot_model.hpp>

#include <map>
#include <optional>
#include <string>

namespace humanav::robot {

struct RobotCalibration {
  std::string camera_link = "CameraTop";                 // the calibrated camera (its fixed mount joint's child)
  std::optional<camera::Intrinsics> intrinsics;
  std::optional<Pose3> camera_in_parent;                  // camera link in its parent link (Head)
  std::map<std::string, double> joint_offsets;            // rad, by joint name; absent joints: 0
  std::map<std::string, Eigen::Vector3d> markers;         // marker link -> position in its parent link
};

/// Why the calibration does not fit the model (names the joint, link or field), or empty.
std::string validate(const RobotModel& model, const RobotCalibration& calibration);

/// The nominal model with the calibrated camera and marker mounts (throws std::invalid_argument
/// with validate()'s reason when the calibration does not fit).
RobotModel apply_mounts(const RobotModel& nominal, const RobotCalibration& calibration);

/// Offsets per configuration variable: 0 where none is given, mimic joints copy their master.
JointVector<double> offsets_per_variable(const RobotModel& model, const RobotCalibration& calibration);

/// A model and the offsets that turn encoder readings into joint angles, ready to use.
class CalibratedRobot {
 public:
  explicit CalibratedRobot(const RobotModel& nominal, const RobotCalibration& calibration = {});
  const RobotModel& model() const { return model_; }
  const RobotCalibration& calibration() const { return calibration_; }
  /// q = q_hat + q_off (2.3).
  JointVector<double> joint_angles(const JointVector<double>& encoder_readings) const { return encoder_readings + offsets_; }

 private:
  RobotModel model_;
  RobotCalibration calibration_;
  JointVector<double> offsets_;
};

}  // namespace humanav::robot
