#include <humanav/geometry/se3.hpp>

#include <algorithm>

namespace humanav::geometry {

Eigen::Vector3d rpy_from_rotation(const Eigen::Matrix3d& R) {
  double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  double roll, yaw;
  if (std::abs(R(2, 0)) < 1.0 - 1e-12) {
    roll = std::atan2(R(2, 1), R(2, 2));
    yaw = std::atan2(R(1, 0), R(0, 0));
  } else {  // gimbal lock: put everything into yaw
    roll = 0.0;
    yaw = std::atan2(-R(0, 1), R(1, 1));
  }
  return {roll, pitch, yaw};
}

Pose3 pose_from_xyz_rpy(double x, double y, double z, double roll, double pitch, double yaw) {
  Pose3 p = Pose3::Identity();
  p.linear() = rotation_from_rpy(roll, pitch, yaw);
  p.translation() = Vector3(x, y, z);
  return p;
}

Pose3 pose_from_xyz_rpy(const Eigen::Matrix<double, 6, 1>& v) { return pose_from_xyz_rpy(v[0], v[1], v[2], v[3], v[4], v[5]); }

Eigen::Matrix<double, 6, 1> xyz_rpy(const Pose3& pose) {
  Eigen::Matrix<double, 6, 1> v;
  v.head<3>() = pose.translation();
  v.tail<3>() = rpy_from_rotation(pose.linear());
  return v;
}

Pose3 relative(const Pose3& from, const Pose3& to) { return from.inverse() * to; }

Pose3 interpolate(const Pose3& a, const Pose3& b, double t) {
  Eigen::Quaterniond qa(a.linear()), qb(b.linear());
  Pose3 p = Pose3::Identity();
  p.linear() = qa.slerp(t, qb).toRotationMatrix();
  p.translation() = (1.0 - t) * a.translation() + t * b.translation();
  return p;
}

double normalize_angle(double angle) {
  angle = std::fmod(angle + M_PI, 2.0 * M_PI);
  if (angle <= 0) angle += 2.0 * M_PI;
  return angle - M_PI;
}

double yaw_of(const Pose3& pose) { return std::atan2(pose.linear()(1, 0), pose.linear()(0, 0)); }

Pose3 to_pose3(const Pose2& p, double z) { return pose_from_xyz_rpy(p.x, p.y, z, 0, 0, p.theta); }

Pose2 to_pose2(const Pose3& p) { return {p.translation().x(), p.translation().y(), yaw_of(p)}; }

Pose2 compose(const Pose2& a, const Pose2& b) {
  double c = std::cos(a.theta), s = std::sin(a.theta);
  return {a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y, normalize_angle(a.theta + b.theta)};
}

Pose2 relative(const Pose2& a, const Pose2& b) {
  double c = std::cos(a.theta), s = std::sin(a.theta);
  double dx = b.x - a.x, dy = b.y - a.y;
  return {c * dx + s * dy, -s * dx + c * dy, normalize_angle(b.theta - a.theta)};
}

double rotation_angle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

}  // namespace humanav::geometry
