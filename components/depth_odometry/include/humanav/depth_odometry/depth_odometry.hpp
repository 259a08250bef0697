#pragma once
// Depth-camera odometry of thesis 5.1 without DDS: every combined cloud (two views of a stop,
// view_collector.hpp) is aligned with GICP to the previous one, initialised from odometry:
//   x_t = x_{t-1} (+) (x_hat_t (-) x_hat_{t-1})   (5.1, initial guess)
// As a correction K = x x_hat^-1 (corrected odom frame <- odom frame): both clouds are in the
// odom frame of the odometry, GICP finds R with  R C_t ~ C_{t-1}  starting at R = I (which is
// exactly the odometry-propagated guess), and K_t = K_{t-1} R, x_t = K_t x_hat_t. An alignment
// that fails (too few points, no convergence, a poor fit) or moves the pose by more than
// max_jump_translation / max_jump_rotation away from the odometry-propagated guess is not
// used: K_t = K_{t-1} (odometry for that step) and the step says why.
// With the ground removed (5.1) little fixes roll and pitch, and the IMU's noise tilts each
// stop's cloud by a few tenths of a degree - a floor 1 m away then lies millimetres high or low
// in the heightmap, enough to make a footprint "not flat". level_with_floor rotates K_t about the
// stance sole so that the floor the ground removal found (the one the robot stands on) is level.
//
// Generalisation (docs/depth_odometry.md "Local model"): the alignment runs in the corrected
// frame. The target is the last model_clouds clouds there (frame-to-model; 1, the default, is
// the thesis' previous cloud), the guess is G = K_{t-1} (the thesis' initialisation), GICP
// finds K_t with K_t C_t ~ model_{t-1} and the cloud joins the model as K_t C_t. With
// AlignerOptions::estimate_tilt = false the levelling comes first (G = L K_{t-1}) and GICP
// solves x, y, z and yaw only.

#include <humanav/depth_odometry/aligner.hpp>
#include <humanav/depth_odometry/height_edges.hpp>
#include <humanav/depth_odometry/view_collector.hpp>

#include <deque>
#include <optional>
#include <string>

namespace humanav::depth_odometry {

struct DepthOdometryOptions {
  ViewOptions views;
  AlignerOptions aligner;
  double max_jump_translation = 0.06;          // m: a correction beyond this is a GICP failure
  double max_jump_rotation = 4.0 * M_PI / 180; // rad
  // The bound grows by this share of odometry's motion since the previous cloud: a walking Nao
  // loses a share of every stride and turn to slip (thesis 5.5.2; the simulator's ~11 % ± 3 %),
  // so a 35 deg turn in place can be 6 deg off, which a fixed 4 deg bound refused as a failure.
  double max_jump_share_of_motion = 0.2;
  bool level_with_floor = true;
  // true: with the robot's floor found, roll and pitch are the floor's - the guess is levelled
  // first and GICP solves x, y, z and yaw (AlignerOptions::estimate_tilt off there); on a narrow
  // tread without it GICP estimates the tilt too. Few points remain after ground removal, and the
  // 6-DoF step tilts them by up to 4.8 deg on the course's first metre. Measured on the clutter
  // course (docs/depth_odometry.md): better on the flat first metre, worse over the course (the
  // 6-DoF step's early yaw errors happen to offset the steps'): off.
  bool tilt_from_floor = false;
  double max_level_angle = 3.0 * M_PI / 180;  // a floor tilted more than this is not levelled (not the floor)
  // Clouds in the target model (the newest first). 1: the previous cloud alone (thesis 5.1).
  // More: each cloud is aligned to the views of the last stops in the corrected frame, so
  // structure hidden for one stop still anchors the next, and while the same structure stays
  // in view consecutive errors do not add up. On the clutter course 3 was not better than 1
  // (docs/depth_odometry.md): the thesis' frame-to-frame stays the default.
  int model_clouds = 1;
  // Beside tall obstacles the navigator raises the views (every stop or every other); a raised cloud meets
  // only 5-9 % of a low one within 2 cm and GICP is refused. true: when none of the model's
  // clouds was taken at this cloud's head pitch, the newest earlier one that was joins the target.
  // A cloud at the same place as the last stop but at a pitch the model lacks (the navigator's
  // first stop takes both pitches) is kept as that pitch's target, placed by the current correction.
  bool match_view_pitch = true;
  // A stop with a second pair at another pitch (the navigator's near_views): true aligns both
  // pairs as one cloud to the last such stop's two (x, y, z and yaw from the first pair's result;
  // z is kept), so that what one pitch leaves free the other fixes (raised views: the walls' yaw;
  // 50 deg: the bar's distance). The cloud at the first pair's place in the model follows.
  bool align_stop_pairs = false;
  // FK odometry's height drifts by up to 1 cm per stop on flat floor (3.3 cm over 0.6 m on the
  // clutter course), and with the ground removed GICP sees the height only on the tops of
  // obstacles. true: when odometry moved the floor under the robot by at most max_floor_change
  // since the previous stop, the robot is on the same surface and the correction's z puts it
  // exactly there; a larger change (a step onto or down) is a new surface, left to GICP and
  // odometry, and held at the height the previous cloud saw it at where the robot now stands
  // (points within surface_radius of the stance sole and max_surface_offset of its height). A
  // level change below max_floor_change is taken for drift. No floor seen, the stance sole is
  // taken as standing on its surface as far above it as at the last stop that saw one.
  bool hold_floor_height = true;
  double max_floor_change = 0.015;             // m per stop
  double surface_radius = 0.06;                // m
  double max_surface_offset = 0.03;            // m: GICP's and odometry's height error at a step
  size_t min_surface_points = 8;
  double max_floor_below_sole = 0.01;          // m: a plane farther from the stance sole is not its floor (no levelling either)
  // Before a riser ground removal finds a floor fragment of a few hundred to ~2000 points; one
  // of 1587 levelled the estimate by 2.5 deg and moved it 18 mm up (clutter_steps seed 1, the
  // map's treads then 2-4 cm rough). Fewer inliers: no floor seen (no levelling).
  size_t min_floor_points = 4000;
  // x, y and yaw that GICP (or a fallback to odometry) left free, taken from the edges of the two
  // clouds' height images where those fix them (height_edges.hpp): on the steps the treads'
  // edges fix the yaw that ground-removed GICP cannot see.
  HeightEdgeOptions height_edges;
  // Re-anchoring after a fallback. Aligned to the previous cloud, every cloud after a stop that
  // fell back to odometry keeps that stop's odometry error: clutter_passage seed 2 turned in
  // place, one refused stop kept 3.2 deg of the turn's slip, and the 30 stops after it all
  // aligned and all stayed 3.5 deg off (two arm contacts in the slot). For up to reanchor_stops
  // clouds after the fallback each one is also aligned to the anchor - the newest cloud at its
  // head pitch placed before the fallback - and when that fits (the same tests, the jump bound
  // grown by the motion since the anchor) its result replaces the chain's. 0: off.
  int reanchor_stops = 4;
};

/// Why the options are unusable (empty when fine).
std::string validate(const DepthOdometryOptions& options);

/// The outcome of one combined cloud.
struct OdometryStep {
  int64_t stamp_ns = 0;                          // the combined cloud's reference stamp
  geometry::Pose3 odometry;                      // x_hat_t: torso in the odom frame per FK odometry
  geometry::Pose3 estimate;                      // x_t: the corrected torso pose
  geometry::Pose3 stance_sole;                   // the corrected stance sole
  geometry::Pose3 correction;                    // K_t = x_t x_hat_t^-1
  bool first = false;                            // the first cloud: x_0 = x_hat_0, nothing to align
  bool same_place = false;                       // the robot has not moved since the last stop: its correction holds
  bool pitch_target = false;                     // same place, a head pitch the model lacks: kept as that pitch's target
  bool pair_aligned = false;                     // same place: both pairs aligned as one (align_stop_pairs)
  std::string pair_failure;                      // why that alignment was not used
  bool aligned = false;                          // GICP was used
  bool reanchored = false;                       // aligned to the anchor before a fallback (reanchor_stops)
  double reanchor_yaw = 0;                       // rad the anchor's result turned the chain's
  std::string reanchor_failure;                  // why the anchor's alignment was not used (tried and refused)
  double other_alignment_seconds = 0;            // the anchor's overlap check and the alignment not kept in `alignment`
  std::string fallback;                          // why odometry was used instead (empty: aligned or first)
  Alignment alignment;
  size_t points = 0, ground_points = 0, aligned_points = 0;
  size_t model_clouds = 0, model_points = 0;     // the target: clouds of the local model, their points
  double prepare_seconds = 0;                    // ground removal and thinning
  double levelled = 0;                           // rad the floor was tilted in the corrected frame
  double floor_held = 0;                         // m the correction's z moved to keep the robot on the previous floor
  HeightEdgeFit edges;                           // the height images' fit (height_edges.enabled)
  Eigen::Vector3d edge_refinement = Eigen::Vector3d::Zero();   // x, y, yaw taken from it (left increment about the torso)
};

struct DepthCloudOutcome {
  std::string error;                             // bad input: dropped
  std::string not_used;                          // fine, but not (yet) a combined cloud
  std::optional<OdometryStep> step;
};

class DepthOdometry {
 public:
  DepthOdometry(const robot::RobotModel& nominal, const DepthOdometryOptions& options = {});

  void set_robot(const robot::CalibratedRobot& robot) { views_.set_robot(robot); }
  std::string add_joints(int64_t stamp_ns, const Eigen::VectorXd& positions) { return views_.add_joints(stamp_ns, positions); }
  std::string add_odometry(int64_t stamp_ns, const geometry::Pose3& torso, const geometry::Pose3& stance_sole) {
    return views_.add_odometry(stamp_ns, torso, stance_sole);
  }
  void add_walk_status(int64_t stamp_ns, bool walking) { views_.add_walk_status(stamp_ns, walking); }
  /// A depth cloud in camera frame `frame`; aligns when it completes a combined cloud.
  DepthCloudOutcome add_cloud(int64_t stamp_ns, const std::string& frame, const pcl::PointCloud<pcl::PointXYZ>& cloud);
  /// Aligns a combined cloud to the previous one (the thesis' step).
  OdometryStep process(const CombinedCloud& cloud);

  const geometry::Pose3& correction() const { return correction_; }
  const DepthOdometryOptions& options() const { return options_; }

 private:
  /// Why the result is no alignment but a GICP failure, or "": the bound grows with odometry's motion.
  std::string jump_too_large(const geometry::Pose3& guess, const geometry::Pose3& result, const geometry::Pose3& odometry_motion) const;
  /// The correction `k` rotated about the stance sole so that the floor is level; `tilt` gets the angle removed.
  geometry::Pose3 levelled(const geometry::Pose3& k, const Eigen::Vector3d& floor_normal_in_odom, const CombinedCloud& cloud,
                           double& tilt) const;
  /// Shifts the correction's z so that the floor under the stance sole keeps the previous stop's
  /// height when odometry (`guess`) says the robot is still on that surface.
  void hold_floor(double below_sole, const CombinedCloud& cloud, const geometry::Pose3& guess, OdometryStep& s);
  /// How far the removed ground plane lies below the stance sole; nullopt when it is not the floor
  /// the robot stands on (none found, or farther than max_floor_below_sole).
  std::optional<double> floor_below_sole(const PreparedCloud& prepared, const CombinedCloud& cloud) const;
  /// The median height of the previous cloud's points around `xy` within max_surface_offset of `near_z`.
  std::optional<double> surface_seen_at(const Eigen::Vector2d& xy, double near_z) const;
  /// false: too few points to be a target (not added).
  bool add_to_model(PreparedCloud&& cloud, double head_pitch);
  /// Takes from the height edges of `cloud` against the previous one what the alignment left free.
  void refine_with_height_edges(const CombinedCloud& cloud, OdometryStep& s);
  /// A same-place cloud, prepared once for both uses: at a head pitch neither the model nor the
  /// kept other-pitch cloud has it becomes that pitch's target (match_view_pitch); at another
  /// pitch than the stop's first pair, both are aligned as one (align_stop_pairs).
  void same_place_cloud(const CombinedCloud& cloud, OdometryStep& s);
  /// align_stop_pairs: this stop's first pair and `second` as one cloud against the last stop's two.
  void align_stop_pair(PreparedCloud&& second, const CombinedCloud& cloud, OdometryStep& s);
  /// The target for a cloud at `head_pitch`: the model, and the newest earlier cloud at that pitch.
  PreparedCloud& target_for(double head_pitch, size_t& clouds);
  /// After a fallback: aligns `prepared` to the anchor at its pitch and, when that fits, takes it.
  void try_reanchor(PreparedCloud& prepared, const CombinedCloud& cloud, const geometry::Pose3& guess, OdometryStep& s);
  /// Keeps the cloud just added to the model as its pitch's anchor, or counts a stop after a fallback.
  void update_anchors(const OdometryStep& s, double head_pitch, bool added);

  struct Anchor {
    PreparedCloud cloud;                          // corrected frame
    double head_pitch = 0;
    geometry::Pose3 odometry;                     // torso_in_odom at it
  };

  DepthOdometryOptions options_;
  ViewCollector views_;
  Aligner aligner_;
  std::deque<PreparedCloud> model_;               // corrected frame, newest first
  std::deque<double> model_pitch_;                // their head pitch
  std::optional<PreparedCloud> other_pitch_;      // the newest cloud dropped from the model whose pitch none kept has
  double other_pitch_value_ = 0;
  std::optional<PreparedCloud> target_;           // the last target (rebuilt when the model changes)
  bool target_with_other_ = false;
  bool previous_seen_ = false;
  geometry::Pose3 previous_odometry_ = geometry::Pose3::Identity();   // torso_in_odom of the last cloud
  geometry::Pose3 correction_ = geometry::Pose3::Identity();
  std::optional<double> floor_height_;            // of the floor under the last stop's stance sole, corrected frame
  double last_below_sole_ = 0;                    // how far the last floor seen lay below odometry's stance sole
  pcl::PointCloud<pcl::PointXYZ>::Ptr previous_raw_;   // the last combined cloud, corrected frame (height edges)
  std::optional<PreparedCloud> stop_first_;       // this stop's first pair, odom frame (align_stop_pairs), in the model's front
  double stop_first_pitch_ = 0;
  std::optional<PreparedCloud> previous_pair_;    // the last stop's two pairs, corrected frame
  std::vector<Anchor> anchors_;                   // per head pitch, the newest cloud placed without a fallback since
  int stops_since_fallback_ = -1;                 // -1: none pending, else clouds since the fallback
};

}  // namespace humanav::depth_odometry
