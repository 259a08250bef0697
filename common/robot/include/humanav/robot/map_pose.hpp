#pragma once
// The torso's pose in the map at any stamp between localization estimates. Localization
// (thesis 4.2) corrects the pose at the depth camera's rate; FK odometry (B.1) runs faster. As
// a map -> odom transform: each estimate fixes map_from_odom = estimate(t_e) * odom(t_e)^-1, and
// a pose at t is map_from_odom(t) * odom(t), map_from_odom interpolated between estimates and
// held after the newest one.

#include <humanav/robot/state_buffer.hpp>

#include <cstdint>
#include <optional>

namespace humanav::robot {

class MapPoseTracker {
 public:
  /// Buffers of `span_ns`; `tolerance_ns` as in StampedBuffer.
  explicit MapPoseTracker(int64_t span_ns = 10'000'000'000, int64_t tolerance_ns = 60'000'000);

  /// Torso in the odom frame; false (ignored) when not newer than the newest one.
  bool add_odometry(int64_t stamp_ns, const geometry::Pose3& torso_in_odom);
  /// Torso in the map frame from localization; false (ignored) when out of order.
  bool add_estimate(int64_t stamp_ns, const geometry::Pose3& torso_in_map);

  /// Torso in the map at `stamp_ns`: through odometry when it covers the stamp, else the
  /// estimates themselves; nullopt without an estimate or outside the buffered spans.
  std::optional<geometry::Pose3> at(int64_t stamp_ns) const;
  /// The newest pose known: at the newest odometry stamp (or the newest estimate without odometry).
  std::optional<std::pair<int64_t, geometry::Pose3>> newest() const;

  std::optional<int64_t> newest_estimate_stamp() const { return estimates_.newest_stamp(); }
  std::optional<int64_t> newest_odometry_stamp() const { return odometry_.newest_stamp(); }
  void clear();

 private:
  std::optional<geometry::Pose3> correction_at(int64_t stamp_ns) const;

  PoseBuffer odometry_;
  PoseBuffer estimates_;
  PoseBuffer corrections_;   // map_from_odom at the estimates' stamps
};

}  // namespace humanav::robot
