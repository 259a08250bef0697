#include <humanav/depth_odometry/depth_odometry.hpp>
#include <humanav/process/cpu_time.hpp>

#include <pcl/common/transforms.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace humanav::depth_odometry {

std::string validate(const DepthOdometryOptions& o) {
  if (auto why = validate(o.views); !why.empty()) return why;
  if (auto why = validate(o.aligner); !why.empty()) return why;
  if (auto why = validate(o.height_edges); !why.empty()) return why;
  if (o.model_clouds < 1 || o.model_clouds > 20) return "model_clouds must be in [1, 20]";
  if (o.reanchor_stops < 0) return "reanchor_stops must be non-negative";
  if (!(o.max_jump_translation > 0) || !(o.max_jump_rotation > 0)) return "max_jump_translation and max_jump_rotation must be positive";
  if (!(o.max_jump_share_of_motion >= 0 && o.max_jump_share_of_motion <= 1)) return "max_jump_share_of_motion must be in [0, 1]";
  if (!(o.max_level_angle > 0)) return "max_level_angle must be positive";
  if (!(o.max_floor_change >= 0) || !(o.max_floor_below_sole > 0))
    return "max_floor_change must be non-negative and max_floor_below_sole positive";
  return "";
}

DepthOdometry::DepthOdometry(const robot::RobotModel& nominal, const DepthOdometryOptions& options)
    : options_(options), views_(nominal, options.views), aligner_(options.aligner) {}

DepthCloudOutcome DepthOdometry::add_cloud(int64_t stamp_ns, const std::string& frame, const pcl::PointCloud<pcl::PointXYZ>& cloud) {
  DepthCloudOutcome out;
  auto r = views_.add_cloud(stamp_ns, frame, cloud);
  out.error = std::move(r.error);
  out.not_used = std::move(r.not_used);
  if (r.combined) out.step = process(*r.combined);
  return out;
}

namespace {

/// The correction from `guess` to `result` in the guess's torso frame: how a refused alignment
/// would have moved the pose (compared with the truth in evaluations).
std::string signed_jump(const geometry::Pose3& guess, const geometry::Pose3& result) {
  const geometry::Pose3 jump = geometry::relative(guess, result);
  char text[96];
  std::snprintf(text, sizeof text, "x %+.1f cm, y %+.1f cm, yaw %+.2f deg", 100 * jump.translation().x(), 100 * jump.translation().y(),
                geometry::yaw_of(jump) * 180 / M_PI);
  return text;
}

}  // namespace

std::string DepthOdometry::jump_too_large(const geometry::Pose3& guess, const geometry::Pose3& result,
                                          const geometry::Pose3& odometry_motion) const {
  const geometry::Pose3 jump = geometry::relative(guess, result);
  const double t = jump.translation().norm(), r = geometry::rotation_angle(guess.linear(), result.linear());
  const double share = options_.max_jump_share_of_motion;
  const double max_t = options_.max_jump_translation + share * odometry_motion.translation().norm();
  const double max_r = options_.max_jump_rotation + share * geometry::rotation_angle(Eigen::Matrix3d::Identity(), odometry_motion.linear());
  if (t <= max_t && r <= max_r) return "";
  char text[160];
  std::snprintf(text, sizeof text, "GICP moved the pose by %.1f cm and %.2f deg from odometry (bound %.1f cm, %.2f deg)",
                100 * t, r * 180 / M_PI, 100 * max_t, max_r * 180 / M_PI);
  return text;
}

/// Rotates the correction about the stance sole so that the floor's normal points up.
geometry::Pose3 DepthOdometry::levelled(const geometry::Pose3& k, const Eigen::Vector3d& floor_normal_in_odom,
                                        const CombinedCloud& cloud, double& tilt) const {
  // Whether the plane is the floor is judged in odometry's frame, which the IMU keeps level to a
  // few tenths of a degree; the rotation then removes whatever tilt the correction added (GICP's
  // 6-DoF step on a few hundred points tilts by up to the jump bound, 4 deg, beyond this limit).
  tilt = 0;
  if (std::acos(std::clamp(floor_normal_in_odom.z(), -1.0, 1.0)) > options_.max_level_angle) return k;
  const Eigen::Vector3d n = k.linear() * floor_normal_in_odom;
  tilt = std::acos(std::clamp(n.z(), -1.0, 1.0));
  const Eigen::Vector3d pivot = k * cloud.stance_sole_in_odom.translation();
  geometry::Pose3 level = geometry::Pose3::Identity();
  level.linear() = Eigen::Quaterniond::FromTwoVectors(n, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  level.translation() = pivot - level.linear() * pivot;
  return level * k;
}

std::optional<double> DepthOdometry::floor_below_sole(const PreparedCloud& prepared, const CombinedCloud& cloud) const {
  const Eigen::Vector3d sole = cloud.stance_sole_in_odom.translation();
  const Eigen::Vector4d& plane = prepared.ground_plane;
  if (!prepared.ground_found || prepared.ground_points < options_.min_floor_points || std::abs(plane.z()) < 0.5) return std::nullopt;
  const double below = sole.z() + (plane.x() * sole.x() + plane.y() * sole.y() + plane.w()) / plane.z();
  if (std::abs(below) > options_.max_floor_below_sole) return std::nullopt;
  return below;
}

void DepthOdometry::hold_floor(double below_sole, const CombinedCloud& cloud, const geometry::Pose3& guess, OdometryStep& s) {
  const Eigen::Vector3d sole = cloud.stance_sole_in_odom.translation();
  // Corrections are rigid: the floor lies as far below the corrected sole as below odometry's.
  const double height = (correction_ * sole).z() - below_sole;
  // Whether this is the same surface is odometry's call (the guess): GICP's z is the uncertain one.
  const double moved = (guess * sole).z() - below_sole - (floor_height_ ? *floor_height_ : 0.0);
  // The same surface keeps its height; a new one (a step onto or down) takes the height the
  // previous cloud saw it at where the robot now stands, or, unseen, the estimate's.
  const std::optional<double> held = floor_height_ && std::abs(moved) <= options_.max_floor_change
                                         ? floor_height_
                                         : surface_seen_at((correction_ * sole).head<2>(), height);
  floor_height_ = held.value_or(height);
  if (!held) return;
  s.floor_held = *held - height;
  correction_.translation().z() += s.floor_held;
}

std::optional<double> DepthOdometry::surface_seen_at(const Eigen::Vector2d& xy, double near_z) const {
  if (model_.empty()) return std::nullopt;
  std::vector<double> z;
  const double r2 = options_.surface_radius * options_.surface_radius;
  for (const auto& p : *model_.front().points)
    if ((Eigen::Vector2d(p.x, p.y) - xy).squaredNorm() <= r2 && std::abs(p.z - near_z) <= options_.max_surface_offset) z.push_back(p.z);
  if (z.size() < options_.min_surface_points) return std::nullopt;
  std::nth_element(z.begin(), z.begin() + static_cast<std::ptrdiff_t>(z.size() / 2), z.end());
  return z[z.size() / 2];
}

void DepthOdometry::refine_with_height_edges(const CombinedCloud& cloud, OdometryStep& s) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr placed(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::transformPointCloud(*cloud.points, *placed, Eigen::Affine3f(correction_.matrix().cast<float>()));
  const auto previous = std::move(previous_raw_);
  previous_raw_ = placed;
  if (!previous || s.first) return;
  // GICP's planar information says what it fixed; a fallback fixed nothing. Without the
  // information (degeneracy_ratio 0) GICP's answer stands.
  if (s.aligned && options_.aligner.degeneracy_ratio <= 0) return;
  const Eigen::Matrix3d fixed = s.aligned ? s.alignment.planar_information : Eigen::Matrix3d::Zero();
  const auto& o = options_.height_edges;
  if (!fixed_nothing(fixed, o)) return;
  const Eigen::Vector2d centre = (correction_ * cloud.torso_in_odom.translation()).head<2>();
  s.edges = fit_height_edges(*previous, *placed, centre, o);
  s.edge_refinement = free_part(s.edges, fixed, o);
  if (s.edge_refinement.head<2>().norm() > o.max_translation || std::abs(s.edge_refinement.z()) > o.max_rotation) {
    s.edges.failure = "height edges would move the pose by " + std::to_string(100 * s.edge_refinement.head<2>().norm()) +
                      " cm and " + std::to_string(s.edge_refinement.z() * 180 / M_PI) + " deg (bound " +
                      std::to_string(100 * o.max_translation) + " cm, " + std::to_string(o.max_rotation * 180 / M_PI) + " deg)";
    s.edges.ok = false;
    s.edge_refinement.setZero();
    return;
  }
  if (s.edge_refinement.isZero()) return;
  const geometry::Pose3 step = planar_increment(s.edge_refinement, centre);
  correction_ = step * correction_;
  pcl::transformPointCloud(*placed, *previous_raw_, Eigen::Affine3f(step.matrix().cast<float>()));
}

bool DepthOdometry::add_to_model(PreparedCloud&& cloud, double head_pitch) {
  aligner_.ensure_covariances(cloud);
  target_.reset();
  if (!cloud.covariances) return false;   // too few points to be a target
  model_.push_front(Aligner::transformed(cloud, correction_));
  model_pitch_.push_front(head_pitch);
  while (model_.size() > static_cast<size_t>(std::max(1, options_.model_clouds))) {
    // Keep the newest dropped cloud of a pitch no other kept cloud has (a raised one among low ones).
    const double pitch = model_pitch_.back();
    const bool kept = std::any_of(model_pitch_.begin(), model_pitch_.end() - 1, [&](double p) { return options_.views.same_angle(p, pitch); });
    if (!kept) other_pitch_ = std::move(model_.back()), other_pitch_value_ = pitch;
    model_.pop_back();
    model_pitch_.pop_back();
  }
  return true;
}

void DepthOdometry::same_place_cloud(const CombinedCloud& cloud, OdometryStep& s) {
  const auto same = [&](double p) { return options_.views.same_angle(p, cloud.head_pitch); };
  const bool new_pitch = options_.match_view_pitch && std::none_of(model_pitch_.begin(), model_pitch_.end(), same) &&
                         !(other_pitch_ && same(other_pitch_value_));
  const bool pair = options_.align_stop_pairs && stop_first_ && !same(stop_first_pitch_);
  if (!new_pitch && !pair) return;
  PreparedCloud prepared = aligner_.prepare(*cloud.points, cloud.stance_sole_in_odom.translation().z());
  aligner_.ensure_covariances(prepared);
  if (new_pitch && prepared.covariances) {   // (without them: too few points to be a target)
    other_pitch_ = Aligner::transformed(prepared, correction_);
    other_pitch_value_ = cloud.head_pitch;
    target_.reset();
    s.pitch_target = true;
  }
  if (pair) align_stop_pair(std::move(prepared), cloud, s);
}

void DepthOdometry::align_stop_pair(PreparedCloud&& second, const CombinedCloud& cloud, OdometryStep& s) {
  aligner_.ensure_covariances(*stop_first_);
  PreparedCloud both = Aligner::merged({&*stop_first_, &second});
  const PreparedCloud first = std::move(*stop_first_);
  stop_first_.reset();
  if (previous_pair_) {
    aligner_.set_estimate_tilt(false);   // the first pair's levelled tilt stays
    Alignment a = aligner_.align(both, *previous_pair_, correction_, correction_ * cloud.torso_in_odom.translation(), false);
    aligner_.set_estimate_tilt(options_.aligner.estimate_tilt);
    const geometry::Pose3 from = correction_ * cloud.torso_in_odom, to = a.transform * cloud.torso_in_odom;
    s.pair_failure = a.failure.empty() ? jump_too_large(from, to, geometry::Pose3::Identity()) : a.failure;
    if (s.pair_failure.empty()) {
      a.transform.translation().z() = correction_.translation().z();   // the floor's height (hold_floor) stays
      correction_ = a.transform;
      s.pair_aligned = true;
      s.correction = correction_;
      s.estimate = correction_ * cloud.torso_in_odom;
      s.stance_sole = correction_ * cloud.stance_sole_in_odom;
      model_.front() = Aligner::transformed(first, correction_);
      target_.reset();
    }
    s.alignment = std::move(a);
  }
  previous_pair_ = Aligner::transformed(both, correction_);
}

PreparedCloud& DepthOdometry::target_for(double head_pitch, size_t& clouds) {
  const auto same = [&](double p) { return options_.views.same_angle(p, head_pitch); };
  const bool with_other = options_.match_view_pitch && other_pitch_ && same(other_pitch_value_) &&
                          std::none_of(model_pitch_.begin(), model_pitch_.end(), same);
  if (!target_ || with_other != target_with_other_) {
    std::vector<const PreparedCloud*> parts;
    for (const auto& c : model_) parts.push_back(&c);
    if (with_other) parts.push_back(&*other_pitch_);
    target_ = Aligner::merged(parts);
    target_with_other_ = with_other;
  }
  clouds = model_.size() + (with_other ? 1 : 0);
  return *target_;
}

void DepthOdometry::try_reanchor(PreparedCloud& prepared, const CombinedCloud& cloud, const geometry::Pose3& guess, OdometryStep& s) {
  if (stops_since_fallback_ < 0) return;
  const auto anchor = std::find_if(anchors_.begin(), anchors_.end(),
                                   [&](const Anchor& a) { return options_.views.same_angle(a.head_pitch, cloud.head_pitch); });
  if (anchor == anchors_.end()) return;
  const geometry::Pose3 chained = s.aligned ? s.alignment.transform : guess;
  // Cheap first: GICP from the chain's pose moves points by a few centimetres at most, so an
  // anchor that few points come near cannot fit (most anchors after a turn or a new scene).
  const auto& a_o = options_.aligner;
  const double t0 = process::thread_cpu_seconds();
  const double near = Aligner::overlap_at(prepared, anchor->cloud, chained, a_o.max_correspondence_distance);
  s.other_alignment_seconds = process::thread_cpu_seconds() - t0;
  if (near < a_o.min_overlap) {
    s.reanchor_failure = "only " + std::to_string(static_cast<int>(100 * near)) + " % of the points lie within " +
                         std::to_string(static_cast<int>(100 * a_o.max_correspondence_distance)) + " cm of the anchor";
    return;
  }
  // No wide-basin retry: the chain's result is a good guess, and a retry that fails costs two
  // more GICP runs (0.3-0.9 s per stop on the drift bench).
  Alignment a = aligner_.align(prepared, anchor->cloud, chained, chained * cloud.torso_in_odom.translation(), false);
  const geometry::Pose3 from_chain = chained * cloud.torso_in_odom, found = a.transform * cloud.torso_in_odom;
  s.reanchor_failure = a.failure.empty() ? jump_too_large(from_chain, found, geometry::relative(anchor->odometry, cloud.torso_in_odom))
                                         : a.failure;
  if (!s.reanchor_failure.empty()) {
    s.other_alignment_seconds += a.seconds;
    return;
  }
  s.other_alignment_seconds += s.alignment.seconds;
  s.reanchor_yaw = geometry::yaw_of(geometry::relative(from_chain, found));
  s.alignment = std::move(a);
  s.aligned = s.reanchored = true;
  s.fallback.clear();
}

void DepthOdometry::update_anchors(const OdometryStep& s, double head_pitch, bool added) {
  if (options_.reanchor_stops <= 0) return;
  const bool fallback = !s.aligned && !s.first && added;   // an odometry-placed cloud is in the model now
  if (s.reanchored) stops_since_fallback_ = -1;
  else if (stops_since_fallback_ >= 0 && ++stops_since_fallback_ >= options_.reanchor_stops) stops_since_fallback_ = -1;   // the chain stands
  else if (stops_since_fallback_ < 0 && fallback) stops_since_fallback_ = 0;
  if (stops_since_fallback_ >= 0 || !added || fallback) return;   // a fallback's cloud is no anchor
  const auto same = [&](const Anchor& a) { return options_.views.same_angle(a.head_pitch, head_pitch); };
  anchors_.erase(std::remove_if(anchors_.begin(), anchors_.end(), same), anchors_.end());
  anchors_.push_back({model_.front(), head_pitch, s.odometry});
}

OdometryStep DepthOdometry::process(const CombinedCloud& cloud) {
  OdometryStep s;
  s.stamp_ns = cloud.stamp_ns;
  s.odometry = cloud.torso_in_odom;
  s.points = cloud.points->size();
  if (cloud.same_place && previous_seen_) {
    // Nothing moved that an alignment could measure; the pose is published again for this stop
    // (a planner that started late plans from it).
    s.same_place = true;
    s.correction = correction_;
    s.estimate = correction_ * cloud.torso_in_odom;
    s.stance_sole = correction_ * cloud.stance_sole_in_odom;
    same_place_cloud(cloud, s);
    return s;
  }
  const double t0 = process::thread_cpu_seconds();
  PreparedCloud prepared = aligner_.prepare(*cloud.points, cloud.stance_sole_in_odom.translation().z());
  s.prepare_seconds = process::thread_cpu_seconds() - t0;
  s.ground_points = prepared.ground_points;
  s.aligned_points = prepared.points->size();
  // The plane ground removal found is the floor only where the robot stands on it (on a narrow
  // tread it can be a stray plane a few centimetres off, whose tilt means nothing).
  const auto below_sole = floor_below_sole(prepared, cloud);
  const bool level = options_.level_with_floor && below_sole;
  // (5.1) x_t = x_{t-1} (+) odometry delta, i.e. K_{t-1}; levelled first when GICP keeps the tilt.
  const bool level_first = level && (options_.tilt_from_floor || !options_.aligner.estimate_tilt);
  aligner_.set_estimate_tilt(options_.aligner.estimate_tilt && !level_first);
  const geometry::Pose3 guess = level_first ? levelled(correction_, prepared.ground_normal(), cloud, s.levelled) : correction_;
  if (model_.empty()) {
    s.first = !previous_seen_;   // the first cloud anchors the corrected frame at the odom frame: x_0 = x_hat_0
    if (previous_seen_)
      s.fallback = "too few points to align: no earlier cloud kept " + std::to_string(options_.aligner.k_correspondences) +
                   " points after ground removal and thinning";
  } else {
    PreparedCloud& target = target_for(cloud.head_pitch, s.model_clouds);
    s.model_points = target.points->size();
    s.alignment = aligner_.align(prepared, target, guess, guess * cloud.torso_in_odom.translation());
    const geometry::Pose3 guessed = guess * cloud.torso_in_odom, found = s.alignment.transform * cloud.torso_in_odom;
    s.fallback = s.alignment.failure;
    if (!s.fallback.empty() && s.alignment.converged && s.alignment.transform.matrix().allFinite())
      s.fallback += " (its result: " + signed_jump(guessed, found) + ")";
    if (s.fallback.empty()) s.fallback = jump_too_large(guessed, found, geometry::relative(previous_odometry_, cloud.torso_in_odom));
    s.aligned = s.fallback.empty();
    try_reanchor(prepared, cloud, guess, s);
  }
  previous_seen_ = true;
  previous_odometry_ = cloud.torso_in_odom;
  correction_ = s.aligned ? s.alignment.transform : guess;
  if (level && !level_first) correction_ = levelled(correction_, prepared.ground_normal(), cloud, s.levelled);
  if (below_sole) last_below_sole_ = *below_sole;
  if (options_.hold_floor_height) hold_floor(below_sole.value_or(last_below_sole_), cloud, guess, s);
  if (options_.height_edges.enabled) refine_with_height_edges(cloud, s);
  s.correction = correction_;
  s.estimate = correction_ * cloud.torso_in_odom;
  s.stance_sole = correction_ * cloud.stance_sole_in_odom;
  if (options_.align_stop_pairs) stop_first_ = prepared, stop_first_pitch_ = cloud.head_pitch;
  const bool added = add_to_model(std::move(prepared), cloud.head_pitch);
  if (!added) stop_first_.reset();
  update_anchors(s, cloud.head_pitch, added);
  return s;
}

}  // namespace humanav::depth_odometry
