#pragma once
// Goals and 2D paths: validation and conversions to geometry::Pose2.

#include <humanav/geometry/se3.hpp>
#include <humanav/msg/message.hpp>
#include <humanav/msg/types.hpp>

#include <string>
#include <string_view>
#include <vector>

namespace humanav::msg {

/// Why a goal cannot be used (empty when fine): frame other than "map", non-finite or
/// non-unit pose, negative or non-finite tolerances.
/// Why a goal is unusable (empty when fine): frame, pose, tolerances.
std::string validate_goal(const humanav_msg_Goal& goal, std::string_view frame = "map");
/// The goal's planar pose (x, y and the yaw of its orientation).
geometry::Pose2 goal_pose2(const humanav_msg_Goal& goal);

std::vector<geometry::Pose2> path_poses(const humanav_msg_Path2D& path);
void assign_path(humanav_msg_Path2D& out, const std::vector<geometry::Pose2>& poses);

}  // namespace humanav::msg
