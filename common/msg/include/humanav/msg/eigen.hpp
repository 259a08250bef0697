#pragma once
// Conversions between IDL geometry messages and Eigen (common/geometry).

#include <humanav/geometry/se3.hpp>
#include <humanav/msg/types.hpp>

namespace humanav::msg {

Eigen::Vector3d to_eigen(const humanav_msg_Vector3& v);
Eigen::Quaterniond to_eigen(const humanav_msg_Quaternion& q);
geometry::Pose3 to_pose3(const humanav_msg_Pose& p);
geometry::Pose3 to_pose3(const humanav_msg_Transform& t);
geometry::Pose2 to_pose2(const humanav_msg_Pose2D& p);

humanav_msg_Vector3 to_msg(const Eigen::Vector3d& v);
humanav_msg_Quaternion to_msg(const Eigen::Quaterniond& q);
humanav_msg_Pose to_pose_msg(const geometry::Pose3& p);
humanav_msg_Transform to_transform_msg(const geometry::Pose3& p);
humanav_msg_Pose2D to_msg(const geometry::Pose2& p);

/// True when every component is finite and the quaternion has unit norm (within tolerance).
bool is_valid(const humanav_msg_Pose& p, double quaternion_tolerance = 1e-3);

}  // namespace humanav::msg
