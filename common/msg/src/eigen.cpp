#include <humanav/msg/eigen.hpp>

#include <cmath>

namespace humanav::msg {

Eigen::Vector3d to_eigen(const humanav_msg_Vector3& v) { return {v.x, v.y, v.z}; }
Eigen::Quaterniond to_eigen(const humanav_msg_Quaternion& q) { return Eigen::Quaterniond(q.w, q.x, q.y, q.z); }

geometry::Pose3 to_pose3(const humanav_msg_Pose& p) {
  geometry::Pose3 t = geometry::Pose3::Identity();
  t.linear() = to_eigen(p.orientation).normalized().toRotationMatrix();
  t.translation() = to_eigen(p.position);
  return t;
}

geometry::Pose3 to_pose3(const humanav_msg_Transform& tf) {
  geometry::Pose3 t = geometry::Pose3::Identity();
  t.linear() = to_eigen(tf.rotation).normalized().toRotationMatrix();
  t.translation() = to_eigen(tf.translation);
  return t;
}

geometry::Pose2 to_pose2(const humanav_msg_Pose2D& p) { return {p.x, p.y, p.theta}; }

humanav_msg_Vector3 to_msg(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
humanav_msg_Quaternion to_msg(const Eigen::Quaterniond& q) { return {q.x(), q.y(), q.z(), q.w()}; }

humanav_msg_Pose to_pose_msg(const geometry::Pose3& p) {
  return {to_msg(Eigen::Vector3d(p.translation())), to_msg(Eigen::Quaterniond(p.linear()).normalized())};
}

humanav_msg_Transform to_transform_msg(const geometry::Pose3& p) {
  return {to_msg(Eigen::Vector3d(p.translation())), to_msg(Eigen::Quaterniond(p.linear()).normalized())};
}

humanav_msg_Pose2D to_msg(const geometry::Pose2& p) { return {p.x, p.y, p.theta}; }

bool is_valid(const humanav_msg_Pose& p, double tol) {
  const double v[] = {p.position.x, p.position.y, p.position.z, p.orientation.x,
                      p.orientation.y, p.orientation.z, p.orientation.w};
  for (double x : v)
    if (!std::isfinite(x)) return false;
  double n = std::sqrt(p.orientation.x * p.orientation.x + p.orientation.y * p.orientation.y +
                       p.orientation.z * p.orientation.z + p.orientation.w * p.orientation.w);
  return std::abs(n - 1.0) < tol;
}

}  // namespace humanav::msg
