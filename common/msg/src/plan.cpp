#include <humanav/msg/eigen.hpp>
#include <humanav/msg/plan.hpp>

#include <cmath>

namespace humanav::msg {

std::string validate_goal(const humanav_msg_Goal& goal, std::string_view frame) {
  if (view(goal.header.frame_id) != frame)
    return "goal frame '" + std::string(view(goal.header.frame_id)) + "' is not '" + std::string(frame) + "'";
  if (!is_valid(goal.pose)) return "goal pose is not finite or its orientation is not a unit quaternion";
  if (!std::isfinite(goal.position_tolerance) || goal.position_tolerance <= 0)
    return "goal position tolerance must be positive and finite";
  if (std::isnan(goal.yaw_tolerance) || goal.yaw_tolerance < 0) return "goal yaw tolerance must be >= 0";
  return "";
}

geometry::Pose2 goal_pose2(const humanav_msg_Goal& goal) { return geometry::to_pose2(to_pose3(goal.pose)); }

std::vector<geometry::Pose2> path_poses(const humanav_msg_Path2D& path) {
  std::vector<geometry::Pose2> out;
  out.reserve(path.poses._length);
  for (const auto& p : view(path.poses)) out.push_back(to_pose2(p));
  return out;
}

void assign_path(humanav_msg_Path2D& out, const std::vector<geometry::Pose2>& poses) {
  auto dst = resize(out.poses, poses.size());
  for (size_t i = 0; i < poses.size(); ++i) dst[i] = to_msg(poses[i]);
}

}  // namespace humanav::msg
