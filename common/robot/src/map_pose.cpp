#include <humanav/robot/map_pose.hpp>

namespace humanav::robot {

MapPoseTracker::MapPoseTracker(int64_t span_ns, int64_t tolerance_ns)
    : odometry_(span_ns, tolerance_ns), estimates_(span_ns, tolerance_ns), corrections_(span_ns, tolerance_ns) {}

bool MapPoseTracker::add_odometry(int64_t stamp_ns, const geometry::Pose3& torso_in_odom) {
  return odometry_.add(stamp_ns, torso_in_odom);
}

bool MapPoseTracker::add_estimate(int64_t stamp_ns, const geometry::Pose3& torso_in_map) {
  if (!estimates_.add(stamp_ns, torso_in_map)) return false;
  if (auto odom = odometry_.at(stamp_ns)) corrections_.add(stamp_ns, torso_in_map * odom->inverse());
  return true;
}

std::optional<geometry::Pose3> MapPoseTracker::correction_at(int64_t stamp_ns) const {
  if (corrections_.empty()) return std::nullopt;
  if (stamp_ns >= *corrections_.newest_stamp()) return *corrections_.newest();   // held after the newest estimate
  return corrections_.at(stamp_ns);
}

std::optional<geometry::Pose3> MapPoseTracker::at(int64_t stamp_ns) const {
  if (auto odom = odometry_.at(stamp_ns))
    if (auto correction = correction_at(stamp_ns)) return *correction * *odom;
  return estimates_.at(stamp_ns);
}

std::optional<std::pair<int64_t, geometry::Pose3>> MapPoseTracker::newest() const {
  for (auto stamp : {odometry_.newest_stamp(), estimates_.newest_stamp()})
    if (stamp)
      if (auto pose = at(*stamp)) return std::make_pair(*stamp, *pose);
  return std::nullopt;
}

void MapPoseTracker::clear() {
  odometry_.clear();
  estimates_.clear();
  corrections_.clear();
}

void FeetTracker::add_odometry(Foot stance, const geometry::Pose3& stance_sole_in_odom) {
  stance_ = stance;
  soles_[stance == Foot::left ? 0 : 1] = stance_sole_in_odom;
}

std::optional<geometry::Pose3> FeetTracker::sole_in_map(Foot f, const MapPoseTracker& poses) const {
  const auto& sole = sole_in_odom(f);
  const auto newest = poses.newest_odometry_stamp();
  if (!sole || !newest) return std::nullopt;
  const auto correction = poses.correction_at(*newest);
  if (!correction) return std::nullopt;
  return *correction * *sole;
}

void FeetTracker::assume_together(double separation) {
  const auto& stance = soles_[stance_ == Foot::left ? 0 : 1];
  if (!stance) return;
  geometry::Pose3 beside = geometry::Pose3::Identity();
  beside.translation().y() = stance_ == Foot::left ? -separation : separation;
  soles_[stance_ == Foot::left ? 1 : 0] = *stance * beside;
}

}  // namespace humanav::robot
