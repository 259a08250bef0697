#include <humanav/localization/localizer.hpp>

#include <Eigen/Eigenvalues>

#include <chrono>
#include <cmath>
#include <sstream>

namespace humanav::localization {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

std::string seconds(int64_t ns) {
  std::ostringstream s;
  s.precision(3);
  s << std::fixed << 1e-9 * static_cast<double>(ns) << " s";
  return s.str();
}

}  // namespace

std::string validate(const LocalizerOptions& o) {
  if (o.particles < 1) return "particles must be at least 1";
  if (!(o.initial_pose.empty() || o.initial_pose.size() == 3 || o.initial_pose.size() == 6))
    return "initial_pose takes [x, y, yaw] or [x, y, z, roll, pitch, yaw]";
  for (double v : o.initial_pose)
    if (!std::isfinite(v)) return "initial_pose must be finite";
  if (!o.initial_sigma.allFinite() || (o.initial_sigma.array() < 0).any()) return "initial_sigma must be finite and >= 0";
  if (!(o.global.region.empty() || o.global.region.size() == 4)) return "global_init.region takes [x_min, y_min, x_max, y_max]";
  if (o.global.region.size() == 4 && !(o.global.region[0] < o.global.region[2] && o.global.region[1] < o.global.region[3]))
    return "global_init.region must have x_min < x_max and y_min < y_max";
  const auto& ob = o.observation;
  if (!(ob.hit_weight > 0 && ob.hit_weight < 1)) return "observation.hit_weight must lie in (0, 1)";
  if (!(ob.z_max > 0 && ob.sigma_r_min > 0 && ob.sigma_z > 0 && ob.sigma_roll > 0 && ob.sigma_pitch > 0))
    return "observation ranges and sigmas must be positive";
  if (!(o.sampling.min_range >= 0 && o.sampling.max_range > o.sampling.min_range)) return "sampling ranges must satisfy 0 <= min < max";
  return "";
}

Localizer::Localizer(const robot::RobotModel& nominal, LocalizerOptions options)
    : nominal_(nominal),
      options_(std::move(options)),
      robot_(nominal_),
      filter_(options_.seed),
      odometry_(options_.buffer_span_ns, options_.buffer_tolerance_ns),
      soles_(options_.buffer_span_ns, options_.buffer_tolerance_ns),
      joints_(options_.buffer_span_ns, options_.buffer_tolerance_ns),
      imu_(options_.buffer_span_ns, options_.buffer_tolerance_ns),
      torso_link_(nominal_.link_index(options_.torso_link)) {
  if (auto reason = validate(options_); !reason.empty()) throw std::invalid_argument(reason);
  if (options_.global_init) {
    request_global_initialization();
  } else if (!options_.initial_pose.empty()) {
    const auto& v = options_.initial_pose;
    Pending p;
    p.stamp_ns = 0;   // at the first cloud
    if (v.size() == 3) {
      p.pose = geometry::pose_from_xyz_rpy(v[0], v[1], 0, 0, 0, v[2]);
      p.height_given = false;
    } else {
      p.pose = geometry::pose_from_xyz_rpy(v[0], v[1], v[2], v[3], v[4], v[5]);
    }
    p.covariance = options_.initial_sigma.cwiseAbs2().asDiagonal();
    pending_ = p;
  }
}

std::string Localizer::set_map(const octomap::OcTree& tree) {
  try {
    map_ = std::make_shared<const RayCastMap>(tree);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

void Localizer::set_map(std::shared_ptr<const RayCastMap> map) { map_ = std::move(map); }

std::string Localizer::set_calibration(const robot::RobotCalibration& calibration) {
  try {
    robot_ = robot::CalibratedRobot(nominal_, calibration);
  } catch (const std::exception& e) {
    return e.what();
  }
  chains_.clear();
  return "";
}

std::string Localizer::add_odometry(int64_t stamp, const Pose3& torso, const Pose3& sole) {
  if (stamp <= 0) return "unstamped (stamp_ns <= 0)";
  if (!torso.matrix().allFinite() || !sole.matrix().allFinite()) return "pose is not finite";
  const auto newest = odometry_.newest_stamp();
  if (newest && stamp <= *newest) return "stamp " + seconds(stamp) + " not after the previous odometry's " + seconds(*newest);
  odometry_.add(stamp, torso);
  soles_.add(stamp, sole);
  return "";
}

std::string Localizer::add_imu(int64_t stamp, double roll, double pitch) {
  if (stamp <= 0) return "unstamped (stamp_ns <= 0)";
  if (!std::isfinite(roll) || !std::isfinite(pitch)) return "roll or pitch is not finite";
  if (std::abs(roll) > M_PI || std::abs(pitch) > M_PI_2) return "roll or pitch out of range";
  const auto newest = imu_.newest_stamp();
  if (newest && stamp <= *newest) return "stamp " + seconds(stamp) + " not after the previous IMU sample's " + seconds(*newest);
  imu_.add(stamp, Eigen::Vector2d(roll, pitch));
  return "";
}

std::string Localizer::add_joints(int64_t stamp, const Eigen::VectorXd& q) {
  if (stamp <= 0) return "unstamped (stamp_ns <= 0)";
  if (q.size() != static_cast<Eigen::Index>(nominal_.num_variables()))
    return "expected " + std::to_string(nominal_.num_variables()) + " joint positions, got " + std::to_string(q.size());
  if (!q.allFinite()) return "joint positions are not finite";
  const auto newest = joints_.newest_stamp();
  if (newest && stamp <= *newest) return "stamp " + seconds(stamp) + " not after the previous joint state's " + seconds(*newest);
  joints_.add(stamp, q);
  return "";
}

std::string Localizer::set_initial_pose(int64_t stamp, const Pose3& pose, const Matrix6d& covariance) {
  if (stamp < 0) return "negative stamp";
  if (!pose.matrix().allFinite()) return "pose is not finite";
  if (!covariance.allFinite()) return "covariance is not finite";
  if ((covariance - covariance.transpose()).cwiseAbs().maxCoeff() > 1e-9 * std::max(1.0, covariance.cwiseAbs().maxCoeff()))
    return "covariance is not symmetric";
  Eigen::SelfAdjointEigenSolver<Matrix6d> es(covariance);
  if (es.eigenvalues().minCoeff() < -1e-12) return "covariance is not positive semi-definite";
  if (covariance.diagonal().head<3>().maxCoeff() > 100.0) return "position variance above 100 m^2 (use global initialisation)";
  Pending p;
  p.stamp_ns = stamp;
  p.pose = pose;
  p.covariance = covariance;
  pending_ = p;
  return "";
}

void Localizer::request_global_initialization() {
  Pending p;
  p.kind = Pending::Kind::global;
  pending_ = p;
}

const robot::Chain& Localizer::chain_to(int link) {
  auto it = chains_.find(link);
  if (it == chains_.end()) it = chains_.emplace(link, robot::Chain(robot_.model(), torso_link_, link)).first;
  return it->second;
}

std::string Localizer::measure(int64_t stamp, Measurements& m) const {
  const auto torso = odometry_.at(stamp), sole = soles_.at(stamp);
  if (!torso || !sole) {
    if (odometry_.empty()) return "no odometry received yet";
    return "no odometry at the cloud's stamp " + seconds(stamp) + " (newest " + seconds(*odometry_.newest_stamp()) + ")";
  }
  const auto q = joints_.at(stamp);
  if (!q) {
    if (joints_.empty()) return "no joint state received yet";
    return "no joint state at the cloud's stamp " + seconds(stamp) + " (newest " + seconds(*joints_.newest_stamp()) + ")";
  }
  m.odometry = *torso;
  m.joints = robot_.joint_angles(*q);   // q = q_hat + q_off (2.3)
  // z_hat: the torso over the stance sole by FK (4.8); odom is levelled by the IMU (B.1).
  m.pose.torso_height = torso->translation().z() - sole->translation().z();
  m.pose.has_height = true;
  if (const auto a = imu_.at(stamp)) {
    m.pose.roll = (*a)[0];
    m.pose.pitch = (*a)[1];
    m.pose.has_attitude = true;
  } else {
    m.pose.has_attitude = false;
  }
  return "";
}

std::vector<Particle> Localizer::global_particles(const Measurements& m) {
  std::vector<Particle> out;
  const auto& g = options_.global;
  Eigen::Vector2d lo = map_->min_corner().head<2>(), hi = map_->max_corner().head<2>();
  if (g.region.size() == 4) {
    lo = lo.cwiseMax(Eigen::Vector2d(g.region[0], g.region[1]));
    hi = hi.cwiseMin(Eigen::Vector2d(g.region[2], g.region[3]));
  }
  auto& rng = filter_.rng();
  std::uniform_real_distribution<double> ux(lo.x(), hi.x()), uy(lo.y(), hi.y()), uyaw(-M_PI, M_PI);
  const Eigen::Vector3d rpy = m.pose.has_attitude ? Eigen::Vector3d(m.pose.roll, m.pose.pitch, 0)
                                                  : geometry::rpy_from_rotation(m.odometry.linear());
  const size_t want = static_cast<size_t>(g.particles);
  for (size_t attempt = 0; out.size() < want && attempt < 200 * want; ++attempt) {
    const double x = ux(rng), y = uy(rng);
    const auto levels = map_->floor_levels(x, y, g.headroom);
    if (levels.empty()) continue;
    std::uniform_int_distribution<size_t> pick(0, levels.size() - 1);
    const Eigen::Vector3d torso(x, y, levels[pick(rng)] + m.pose.torso_height);
    const auto clear = map_->clearance(torso);
    if (!clear || *clear < g.clearance) continue;   // free space only
    out.push_back({geometry::pose_from_xyz_rpy(x, y, torso.z(), rpy[0], rpy[1], uyaw(rng)), 1.0});
  }
  return out;
}

void Localizer::initialize(int64_t stamp, const Measurements& m) {
  const Pending p = *pending_;
  pending_.reset();
  if (p.kind == Pending::Kind::global) {
    filter_.set_particles(global_particles(m));
  } else {
    Vector6d v = geometry::xyz_rpy(p.pose);
    if (options_.measured_height_and_attitude || !p.height_given) {
      // z from the floor level below plus the FK height (4.8), roll and pitch from the IMU (4.9, 4.10)
      // the standable level nearest to the given height, the lowest one when no height is given
      const auto levels = map_->floor_levels(v[0], v[1], options_.global.headroom);
      std::optional<double> floor;
      for (double level : levels)
        if (!floor || (p.height_given && std::abs(level + m.pose.torso_height - v[2]) < std::abs(*floor + m.pose.torso_height - v[2])))
          floor = level;
      if (floor) v[2] = *floor + m.pose.torso_height;
      else if (!p.height_given) v[2] = m.pose.torso_height;
      const Eigen::Vector3d rpy = geometry::rpy_from_rotation(m.odometry.linear());
      v[3] = m.pose.has_attitude ? m.pose.roll : rpy[0];
      v[4] = m.pose.has_attitude ? m.pose.pitch : rpy[1];
    }
    filter_.init_gaussian(geometry::pose_from_xyz_rpy(v), p.covariance, options_.particles);
  }
  // the odometry reference: at the initial pose's stamp when known, else now
  const auto at_pose = p.stamp_ns > 0 ? odometry_.at(p.stamp_ns) : std::nullopt;
  last_odometry_ = at_pose ? *at_pose : m.odometry;
  initialized_ = !filter_.empty();
  last_stamp_ns_ = stamp;
}

Localizer::Result Localizer::process_cloud(int64_t stamp, std::string_view frame_id, std::span<const float> xyz,
                                           uint32_t width, uint32_t height) {
  const auto t0 = Clock::now();
  Result r;
  // ---- validation: the filter is untouched until all of it passed ----
  if (stamp <= 0) return {"unstamped cloud (stamp_ns <= 0)", "", std::nullopt};
  if (initialized_ && stamp <= last_stamp_ns_)
    return {"stamp " + seconds(stamp) + " out of order: not after the last update's " + seconds(last_stamp_ns_), "", std::nullopt};
  const auto link = nominal_.find_link(std::string(frame_id));
  if (!link) return {"unknown frame_id '" + std::string(frame_id) + "' (not a link of " + nominal_.name() + ")", "", std::nullopt};
  if (static_cast<size_t>(width) * height == 0) return {"empty cloud (0 points)", "", std::nullopt};
  if (xyz.size() != static_cast<size_t>(width) * height * 3)
    return {"xyz holds " + std::to_string(xyz.size()) + " floats for " + std::to_string(width) + " x " + std::to_string(height) + " points",
            "", std::nullopt};
  if (!map_) return {"", "no static map yet (map/static_octomap)", std::nullopt};
  if (!initialized_ && !pending_) return {"", "no initial pose yet (localization/initial_pose or the initial_pose parameter)", std::nullopt};
  if (initialized_ && !pending_ && options_.min_update_interval_s > 0 &&
      stamp - last_stamp_ns_ < static_cast<int64_t>(options_.min_update_interval_s * 1e9))
    return {"", "throttled (min_update_interval_s)", std::nullopt};
  const std::vector<Eigen::Vector3f> candidates = candidate_endpoints(xyz, width, height, options_.sampling);
  if (candidates.empty())
    return {"no valid points (all NaN or outside [" + std::to_string(options_.sampling.min_range).substr(0, 4) + ", " +
                std::to_string(options_.sampling.max_range).substr(0, 4) + "] m)",
            "", std::nullopt};
  Measurements m;
  if (auto reason = measure(stamp, m); !reason.empty()) return {reason, "", std::nullopt};

  Update u;
  u.stamp_ns = stamp;
  u.candidates = candidates.size();
  // ---- initialisation or prediction (4.3-4.5) ----
  if (pending_) {
    initialize(stamp, m);
    if (!initialized_) return {"global initialisation found no free floor in the region", "", std::nullopt};
    u.initialized = true;
  }
  const Pose3 motion = geometry::relative(last_odometry_, m.odometry);   // u_t = x_hat_t (-) x_hat_{t-1} (4.3)
  filter_.predict(motion, options_.motion);                             // (4.4), (4.5)
  last_odometry_ = m.odometry;
  last_stamp_ns_ = stamp;

  // ---- rays (4.2): camera pose through FK, ground / vertical split seen from the mean ----
  const auto t1 = Clock::now();
  const Pose3 torso_to_camera = chain_to(*link).transform<double>(robot_.model(), m.joints);
  const Estimate prior = filter_.estimate();
  const auto floor = map_->floor_below(prior.mean.translation(), options_.observation.floor_min_depth);
  const double floor_height = floor ? *floor : prior.mean.translation().z() - m.pose.torso_height;
  const RaySample sample = sample_rays(candidates, prior.mean * torso_to_camera, floor_height, options_.sampling, filter_.rng());
  rays_ = make_ray_batch(sample.endpoints, options_.observation);
  u.rays = rays_.size();
  u.ground_rays = sample.ground;
  u.vertical_rays = sample.vertical;
  u.plane_found = sample.plane_found;
  u.sampling_ms = ms_since(t1);

  // ---- correction (4.6-4.12) ----
  const auto t2 = Clock::now();
  const auto& particles = filter_.particles();
  cameras_.resize(particles.size());
  for (size_t i = 0; i < particles.size(); ++i) cameras_[i] = particles[i].pose * torso_to_camera;
  log_likelihoods_.assign(particles.size(), 0.0);
  if (reference_tree_) add_ray_log_likelihoods_naive(*reference_tree_, cameras_, rays_, options_.observation, log_likelihoods_);
  else add_ray_log_likelihoods(*map_, cameras_, rays_, options_.observation, log_likelihoods_);
  add_pose_log_likelihoods(*map_, particles, m.pose, options_.observation, log_likelihoods_);
  filter_.weight(log_likelihoods_);
  u.effective_sample_size = filter_.effective_sample_size();
  u.estimate = filter_.estimate();   // weighted average of all particles (4.2)
  u.resampled = filter_.maybe_resample(options_.resampling, options_.ess_ratio, options_.particles);
  u.weighting_ms = ms_since(t2);
  u.total_ms = ms_since(t0);
  r.update = u;
  return r;
}

}  // namespace humanav::localization
