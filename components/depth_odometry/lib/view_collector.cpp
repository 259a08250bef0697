#include <humanav/depth_odometry/view_collector.hpp>

#include <cmath>

namespace humanav::depth_odometry {
namespace {

bool finite(const geometry::Pose3& p) { return p.matrix().allFinite(); }
constexpr int64_t kNs = 1'000'000'000;
int64_t to_ns(double s) { return static_cast<int64_t>(std::llround(s * 1e9)); }

}  // namespace

std::string validate(const ViewOptions& o) {
  if (!(o.view_yaw > 0) || !(o.view_yaw < M_PI / 2)) return "view_yaw must be in (0, 90) deg";
  if (!(o.yaw_tolerance > 0) || !(o.yaw_tolerance < o.view_yaw)) return "yaw_tolerance must be in (0, view_yaw)";
  if (!(o.settle_s >= 0) || !(o.head_still_s >= 0) || o.settle_s > 4 || o.head_still_s > 4)
    return "settle_s and head_still_s must be in [0, 4] s";
  if (!(o.still_translation > 0) || !(o.still_rotation > 0) || !(o.head_still_angle > 0))
    return "still_translation, still_rotation and head_still_angle must be positive";
  if (!(o.max_centre_yaw >= 0) || !(o.max_centre_yaw + o.view_yaw < 2.0)) return "max_centre_yaw + view_yaw must be in [0, 2] rad (the head's yaw range)";
  if (!(o.min_range >= 0) || !(o.max_range > o.min_range)) return "need 0 <= min_range < max_range";
  if (!(o.repeat_after_s >= 0) || o.repeat_after_s > 60) return "repeat_after_s must be in [0, 60] s";
  return "";
}

ViewCollector::ViewCollector(const robot::RobotModel& nominal, const ViewOptions& options)
    : nominal_(nominal),
      options_(options),
      robot_(nominal),
      head_yaw_var_(nominal.variable_index(options.head_yaw_joint)),
      head_pitch_var_(nominal.variable_index(options.head_pitch_joint)),
      joints_(5 * kNs),
      torso_(5 * kNs),
      stance_(5 * kNs) {}

void ViewCollector::set_robot(const robot::CalibratedRobot& robot) {
  robot_ = robot;
  chains_.clear();
}

std::string ViewCollector::add_joints(int64_t stamp_ns, const Eigen::VectorXd& positions) {
  if (positions.size() != static_cast<Eigen::Index>(nominal_.num_variables())) return "wrong number of joints";
  if (!positions.allFinite()) return "joint positions are not finite";
  if (!joints_.add(stamp_ns, positions)) return "joint stamp not newer than the previous one";
  return "";
}

std::string ViewCollector::add_odometry(int64_t stamp_ns, const geometry::Pose3& torso, const geometry::Pose3& stance) {
  if (!finite(torso) || !finite(stance)) return "odometry pose is not finite";
  if (!torso_.add(stamp_ns, torso)) return "odometry stamp not newer than the previous one";
  stance_.add(stamp_ns, stance);
  return "";
}

void ViewCollector::add_walk_status(int64_t stamp_ns, bool walking) {
  if (!walking_.empty() && walking_.back().second == walking) return;
  if (!walking_.empty() && stamp_ns < walking_.back().first) return;
  walking_.emplace_back(stamp_ns, walking);
  while (walking_.size() > 16) walking_.pop_front();
}

bool ViewCollector::same_place(const geometry::Pose3& a, const geometry::Pose3& b) const {
  return (a.translation() - b.translation()).norm() <= options_.still_translation &&
         geometry::rotation_angle(a.linear(), b.linear()) <= options_.still_rotation;
}

std::string ViewCollector::standing_still(int64_t stamp_ns) const {
  // Walking at any time within the settle window vetoes (the status may lag the odometry).
  const int64_t from = stamp_ns - to_ns(options_.settle_s);
  for (size_t i = 0; i < walking_.size(); ++i) {
    const int64_t until = i + 1 < walking_.size() ? walking_[i + 1].first : INT64_MAX;
    if (walking_[i].second && until > from && walking_[i].first <= stamp_ns) return "the walk controller is walking";
  }
  auto now = torso_.at(stamp_ns), before = torso_.at(from);
  if (!now) return "no odometry at the cloud's stamp";
  if (!before) return "no odometry from " + std::to_string(options_.settle_s) + " s before the cloud";
  if (!same_place(*before, *now)) return "the robot is moving";
  return "";
}

std::string ViewCollector::head_still(int64_t stamp_ns) const {
  auto now = joints_.at(stamp_ns), before = joints_.at(stamp_ns - to_ns(options_.head_still_s));
  if (!now) return "no joint readings at the cloud's stamp";
  if (!before) return "no joint readings from before the cloud";
  for (int v : {head_yaw_var_, head_pitch_var_})
    if (std::abs((*now)[v] - (*before)[v]) > options_.head_still_angle) return "the head is moving";
  return "";
}

const robot::Chain* ViewCollector::chain_to(const std::string& frame) {
  auto it = chains_.find(frame);
  if (it == chains_.end()) {
    std::optional<robot::Chain> chain;
    if (robot_.model().find_link(frame)) chain = robot_.model().chain("torso", frame);
    it = chains_.emplace(frame, std::move(chain)).first;
  }
  return it->second ? &*it->second : nullptr;
}

std::optional<View> ViewCollector::make_view(int64_t stamp_ns, const std::string& frame,
                                             const pcl::PointCloud<pcl::PointXYZ>& cloud, std::string& error) {
  const robot::Chain* chain = chain_to(frame);
  if (!chain) {
    error = "unknown camera frame '" + frame + "' (not a link of the robot model)";
    return std::nullopt;
  }
  auto q_hat = joints_.at(stamp_ns);
  auto torso = torso_.at(stamp_ns);
  auto stance = stance_.at(stamp_ns);
  if (!q_hat || !torso || !stance) return std::nullopt;   // checked before: cannot happen
  // (5.1): p_odom = T(x_hat_t) F_C^T(theta, q_t) p, with q = q_hat + q_off (2.3).
  const robot::JointVector<double> q = robot_.joint_angles(*q_hat);
  const geometry::Pose3 camera = *torso * chain->transform<double>(robot_.model(), q);
  View v;
  v.stamp_ns = stamp_ns;
  v.torso_in_odom = *torso;
  v.stance_sole_in_odom = *stance;
  v.camera_in_odom = camera.translation();
  v.head_yaw = (*q_hat)[head_yaw_var_];
  v.head_pitch = (*q_hat)[head_pitch_var_];
  v.points.reset(new pcl::PointCloud<pcl::PointXYZ>);
  v.points->reserve(cloud.size());
  v.ranges.reserve(cloud.size());
  const Eigen::Affine3f t = Eigen::Affine3f(camera.matrix().cast<float>());
  const float min_range = static_cast<float>(options_.min_range), max_range = static_cast<float>(options_.max_range);
  for (const auto& p : cloud) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    const float range = p.getVector3fMap().norm();
    if (range < min_range || range > max_range) continue;
    pcl::PointXYZ out;
    out.getVector3fMap() = t * p.getVector3fMap();
    v.points->push_back(out);
    v.ranges.push_back(range);
  }
  return v;
}

CloudResult ViewCollector::add_cloud(int64_t stamp_ns, const std::string& frame, const pcl::PointCloud<pcl::PointXYZ>& cloud) {
  CloudResult r;
  if (!robot_.model().find_link(frame)) {
    r.error = "unknown camera frame '" + frame + "' (not a link of the robot model)";
    return r;
  }
  if (r.not_used = standing_still(stamp_ns); !r.not_used.empty()) return r;
  if (r.not_used = head_still(stamp_ns); !r.not_used.empty()) return r;
  const Eigen::VectorXd q = *joints_.at(stamp_ns);
  const double yaw = q[head_yaw_var_];
  if (std::abs(yaw) > options_.max_centre_yaw + options_.view_yaw + options_.yaw_tolerance) {
    r.not_used = "the head looks too far aside for a view (yaw " + std::to_string(yaw * 180 / M_PI) + " deg)";
    return r;
  }
  const geometry::Pose3 torso = *torso_.at(stamp_ns);
  const bool repeat = last_combined_torso_ && same_place(*last_combined_torso_, torso);
  // A pair at another pitch right after (the navigator's near views, 50 deg down after 35) is new
  // terrain for the heightmap: it forms a same-place cloud at once.
  const bool same_look = options_.same_angle(q[head_pitch_var_], last_combined_pitch_);
  if (repeat && same_look && stamp_ns < last_combined_ns_ + static_cast<int64_t>(options_.repeat_after_s * 1e9)) {
    r.not_used = "this stop already gave its combined cloud";
    return r;
  }
  auto view = make_view(stamp_ns, frame, cloud, r.error);
  if (!view) return r;
  if (view->points->empty()) {
    r.error = "no finite point within [" + std::to_string(options_.min_range) + ", " + std::to_string(options_.max_range) + "] m";
    return r;
  }
  // Views of an earlier stop are stale.
  std::erase_if(candidates_, [&](const View& v) { return !same_place(v.torso_in_odom, torso); });
  // Thesis 5.5: one view turned left, one right of a centre (the navigator turns the centre
  // toward unknown terrain): two views view_yaw either side of it, i.e. 2 view_yaw apart.
  for (auto it = candidates_.begin(); it != candidates_.end(); ++it) {
    const double apart = std::abs(it->head_yaw - view->head_yaw), centre = 0.5 * (it->head_yaw + view->head_yaw);
    if (!options_.same_angle(it->head_pitch, view->head_pitch)) continue;   // a low and a raised view
    if (std::abs(apart - 2 * options_.view_yaw) > 2 * options_.yaw_tolerance || std::abs(centre) > options_.max_centre_yaw) continue;
    r.combined = combine(*it, *view);
    r.combined->same_place = repeat;
    last_combined_torso_ = torso;
    last_combined_ns_ = stamp_ns;
    last_combined_pitch_ = view->head_pitch;
    candidates_.clear();
    ++combined_count_;
    return r;
  }
  // Keep the newest view per head direction.
  std::erase_if(candidates_, [&](const View& v) {
    return options_.same_angle(v.head_yaw, view->head_yaw) && options_.same_angle(v.head_pitch, view->head_pitch);
  });
  if (candidates_.size() >= kMaxCandidates) candidates_.erase(candidates_.begin());
  r.not_used = "kept as a view (head yaw " + std::to_string(static_cast<int>(std::lround(yaw * 180 / M_PI))) +
               " deg), waiting for one " + std::to_string(static_cast<int>(std::lround(2 * options_.view_yaw * 180 / M_PI))) +
               " deg beside it";
  candidates_.push_back(std::move(*view));
  return r;
}

CombinedCloud ViewCollector::combine(const View& older, const View& newer) const {
  CombinedCloud c;
  c.stamp_ns = newer.stamp_ns;
  c.torso_in_odom = newer.torso_in_odom;
  c.stance_sole_in_odom = newer.stance_sole_in_odom;
  c.points.reset(new pcl::PointCloud<pcl::PointXYZ>);
  c.points->reserve(older.points->size() + newer.points->size());
  *c.points += *older.points;
  *c.points += *newer.points;
  c.ranges = older.ranges;
  c.ranges.insert(c.ranges.end(), newer.ranges.begin(), newer.ranges.end());
  c.cameras_in_odom = {older.camera_in_odom, newer.camera_in_odom};
  c.newer_first = older.points->size();
  c.view_stamps = {older.stamp_ns, newer.stamp_ns};
  c.head_pitch = newer.head_pitch;
  return c;
}

}  // namespace humanav::depth_odometry
