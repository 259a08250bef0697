#pragma once
// Odometry of a walking biped from forward kinematics through the stance foot (thesis
// Appendix B.1). Reusable by the simulator and by a real robot driver: it only needs measured
// joint angles, which foot carries the robot, and optionally the IMU's roll and pitch.
//
//  * The accumulated transform odom -> stance sole is kept fixed while the swing foot moves.
//  * When the swing foot becomes the stance foot, the relative transform previous -> new stance
//    sole, computed by FK from the measured joints, is concatenated onto it.
//  * torso = stance sole * FK(stance sole -> torso).
//  * IMU correction: the estimate is rotated about the stance sole so that the IMU frame, as
//    computed by FK, has the measured roll and pitch (yaw is not observable by the Nao's IMU).
// Errors of slipping feet and of joint offsets accumulate: this is the drift of thesis 5.5.2.

#include <humanav/robot/robot_model.hpp>

#include <optional>
#include <string>

namespace humanav::robot {

enum class Foot { left, right };
inline Foot other_foot(Foot f) { return f == Foot::left ? Foot::right : Foot::left; }
inline const char* foot_name(Foot f) { return f == Foot::left ? "left" : "right"; }

struct OdometryOptions {
  std::string torso_link = "torso";
  std::string left_sole_link = "l_sole";
  std::string right_sole_link = "r_sole";
  std::string imu_link = "ImuTorsoAccelerometer";
};

/// Roll and pitch of the IMU frame relative to gravity (rad), as R = Rz Ry(pitch) Rx(roll).
struct ImuAttitude {
  double roll = 0, pitch = 0;
};

class FkOdometry {
 public:
  explicit FkOdometry(const RobotModel& model, OdometryOptions options = {});

  /// Restarts the estimate. Without `torso_in_odom` the stance sole is the odom origin (B.1
  /// starts from the identity); with it, the estimate starts at that torso pose.
  void reset(const JointVector<double>& q, Foot stance, const std::optional<Pose3>& torso_in_odom = std::nullopt);
  /// One measurement: joint readings (encoder values, nominal model), the current stance foot and
  /// the IMU attitude. The first call without reset() starts at the stance sole.
  void update(const JointVector<double>& q, Foot stance, const std::optional<ImuAttitude>& imu = std::nullopt);

  bool initialized() const { return initialized_; }
  Foot stance() const { return stance_; }
  /// Estimated poses in the odom frame.
  const Pose3& torso() const { return torso_; }
  const Pose3& stance_sole() const { return stance_in_odom_; }
  /// Any link of the model (e.g. a camera) in the odom frame, through the stance sole.
  Pose3 link(int link_index) const;
  /// Number of stance switches concatenated so far.
  int stance_switches() const { return switches_; }

 private:
  int sole_link(Foot f) const { return f == Foot::left ? left_sole_ : right_sole_; }
  const Chain& sole_to_torso(Foot f) const { return f == Foot::left ? left_to_torso_ : right_to_torso_; }
  void correct_with_imu(const ImuAttitude& imu);

  const RobotModel& model_;
  int torso_link_, left_sole_, right_sole_, imu_link_;
  Chain left_to_torso_, right_to_torso_, left_to_right_, right_to_left_, torso_to_imu_;
  bool initialized_ = false;
  Foot stance_ = Foot::right;
  JointVector<double> q_;
  Pose3 stance_in_odom_ = Pose3::Identity();
  Pose3 torso_ = Pose3::Identity();
  int switches_ = 0;
};

}  // namespace humanav::robot
