#include <humanav/robot/odometry.hpp>

namespace humanav::robot {

FkOdometry::FkOdometry(const RobotModel& model, OdometryOptions options)
    : model_(model),
      torso_link_(model.link_index(options.torso_link)),
      left_sole_(model.link_index(options.left_sole_link)),
      right_sole_(model.link_index(options.right_sole_link)),
      imu_link_(model.link_index(options.imu_link)),
      left_to_torso_(model, left_sole_, torso_link_),
      right_to_torso_(model, right_sole_, torso_link_),
      left_to_right_(model, left_sole_, right_sole_),
      right_to_left_(model, right_sole_, left_sole_),
      torso_to_imu_(model, torso_link_, imu_link_) {}

void FkOdometry::reset(const JointVector<double>& q, Foot stance, const std::optional<Pose3>& torso_in_odom) {
  q_ = q;
  stance_ = stance;
  const Pose3 stance_to_torso = sole_to_torso(stance).transform<double>(model_, q);
  stance_in_odom_ = torso_in_odom ? Pose3(*torso_in_odom * stance_to_torso.inverse()) : Pose3::Identity();
  torso_ = stance_in_odom_ * stance_to_torso;
  switches_ = 0;
  initialized_ = true;
}

void FkOdometry::update(const JointVector<double>& q, Foot stance, const std::optional<ImuAttitude>& imu) {
  if (!initialized_) reset(q, stance);
  if (stance != stance_) {
    // B.1: concatenate previous stance -> new stance, measured now (both feet on the ground).
    const Chain& between = stance_ == Foot::left ? left_to_right_ : right_to_left_;
    stance_in_odom_ = stance_in_odom_ * between.transform<double>(model_, q);
    stance_ = stance;
    ++switches_;
  }
  q_ = q;
  if (imu) correct_with_imu(*imu);
  torso_ = stance_in_odom_ * sole_to_torso(stance_).transform<double>(model_, q_);
}

void FkOdometry::correct_with_imu(const ImuAttitude& imu) {
  const Pose3 stance_to_imu =
      sole_to_torso(stance_).transform<double>(model_, q_) * torso_to_imu_.transform<double>(model_, q_);
  const Eigen::Matrix3d imu_rotation = stance_in_odom_.linear() * stance_to_imu.linear();
  const double yaw = geometry::rpy_from_rotation(imu_rotation)[2];
  const Eigen::Matrix3d measured = geometry::rotation_from_rpy(imu.roll, imu.pitch, yaw);
  // Rotating about the stance sole keeps its position: only its orientation changes, to the one
  // that puts the IMU frame at the measured attitude. (Written as measured * FK^T rather than as a
  // correction applied to the old orientation, which would amplify rounding errors every tick.)
  stance_in_odom_.linear() = measured * stance_to_imu.linear().transpose();
}

Pose3 FkOdometry::link(int link_index) const {
  return stance_in_odom_ * Chain(model_, sole_link(stance_), link_index).transform<double>(model_, q_);
}

}  // namespace humanav::robot
