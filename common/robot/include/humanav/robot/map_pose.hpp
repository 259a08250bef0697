#pragma once
// The torso's pose in the map at any stamp between localization estimates. Localization
// (thesis 4.2) corrects the pose at the depth camera's rate; FK odometry (B.1) runs faster. As
// a map -> odom transform: each estimate fixes map_from_odom = estimate(t_e) * odom(t_e)^-1, and
// a pose at t is map_from_odom(t) * odom(t), map_from_odom interpolated between estimates and
// held after the newest one.

#include <humanav/robot/odometry.hpp>
#include <humanav/robot/state_buffer.hpp>

#include <array>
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
  /// map_from_odom at `stamp_ns` (held after the newest estimate); nullopt before the first.
  std::optional<geometry::Pose3> correction_at(int64_t stamp_ns) const;
  void clear();

 private:

  PoseBuffer odometry_;
  PoseBuffer estimates_;
  PoseBuffer corrections_;   // map_from_odom at the estimates' stamps
};

/// Both soles in the map frame while the robot walks. FK odometry reports only the stance sole;
/// the other foot stands where it was when it last was the stance foot (it has not moved since,
/// unless it is swinging now). Corrections come from a MapPoseTracker (localization or
/// depth_odometry, thesis 5.1). Footstep planning and execution start from these soles.
class FeetTracker {
 public:
  /// An odometry sample: the stance foot and its sole in the odom frame.
  void add_odometry(Foot stance, const geometry::Pose3& stance_sole_in_odom);
  /// Whether both soles have been seen (the robot has taken at least one step or was told both).
  bool complete() const { return soles_[0].has_value() && soles_[1].has_value(); }
  Foot stance() const { return stance_; }
  /// A sole in the odom frame (nullopt: not seen yet).
  const std::optional<geometry::Pose3>& sole_in_odom(Foot f) const { return soles_[f == Foot::left ? 0 : 1]; }
  /// A sole in the map frame: corrected as `poses` corrects the torso at its newest odometry
  /// stamp; nullopt before the sole was seen or before the first correction.
  std::optional<geometry::Pose3> sole_in_map(Foot f, const MapPoseTracker& poses) const;
  /// Both soles standing side by side (standing still at start): the other one mirrored beside
  /// the stance sole at `separation` (m between the sole frames).
  void assume_together(double separation);
  void clear() { soles_ = {}; }

 private:
  std::array<std::optional<geometry::Pose3>, 2> soles_;   // left, right
  Foot stance_ = Foot::right;
};

}  // namespace humanav::robot
