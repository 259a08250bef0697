#pragma once
// "From then on the nominal model plus this calibration is what every component uses for
// kinematics and projection" (issue 4, thesis ch. 2): a component keeps one of these, and its
// robot() is the nominal model until robot/calibration arrives (latched, so a component started
// later gets the last one), then the nominal model with the calibrated offsets, camera and
// marker mounts and intrinsics. A calibration that does not fit the component's robot model is
// rejected with one log line naming the field, joint or link, and the previous one stays.
//
//   auto& calibration = c.emplace<runtime::CalibrationListener>(c, robot::RobotModel::nao());
//   ... calibration.robot().joint_angles(q_hat), calibration.robot().model().link_poses(...),
//       calibration.camera(nominal_intrinsics).project(...)
//
// No Ceres or calibration library needed: only common/robot and common/msg.

#include <humanav/camera/camera_model.hpp>
#include <humanav/dds/reader.hpp>
#include <humanav/msg/calibration.hpp>
#include <humanav/robot/calibration.hpp>
#include <humanav/runtime/component.hpp>

#include <functional>
#include <optional>
#include <string>

namespace humanav::runtime {

/// What a robot/calibration sample means for a robot model, without DDS: the calibrated robot
/// or why the sample does not fit (empty calibration for state NOMINAL: back to the nominal model).
struct CalibrationUpdate {
  std::optional<robot::CalibratedRobot> robot;
  msg::CalibrationSummary summary;
  std::string error;
};
CalibrationUpdate calibration_update(const humanav_msg_Calibration& m, const robot::RobotModel& nominal);

class CalibrationListener {
 public:
  using Callback = std::function<void(const robot::CalibratedRobot&, const msg::CalibrationSummary&)>;

  /// Subscribes robot/calibration on the component's loop; `on_update` runs after each accepted one.
  CalibrationListener(Component& component, robot::RobotModel nominal, Callback on_update = {});

  /// The robot to use now (the nominal model before any calibration).
  const robot::CalibratedRobot& robot() const { return robot_; }
  bool calibrated() const { return calibrated_; }
  const msg::CalibrationSummary& summary() const { return summary_; }
  /// The calibrated camera intrinsics, or `nominal` before a calibration gave them.
  camera::Intrinsics intrinsics(const camera::Intrinsics& nominal) const;
  camera::CameraModel camera(const camera::Intrinsics& nominal) const { return camera::CameraModel(intrinsics(nominal)); }

 private:
  void on_sample(const humanav_msg_Calibration& m);

  Component& component_;
  robot::RobotModel nominal_;
  robot::CalibratedRobot robot_;
  bool calibrated_ = false;
  msg::CalibrationSummary summary_;
  Callback on_update_;
  dds::Reader<humanav_msg_Calibration> reader_;
};

}  // namespace humanav::runtime
