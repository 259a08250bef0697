#include <humanav/calibration/pool.hpp>

#include <spdlog/spdlog.h>

#include <algorithm>
#include <limits>
#include <random>

namespace humanav::calibration {
namespace {

using robot::JointVector;

fcl::Transform3d to_fcl(const Pose3& p) {
  fcl::Transform3d t = fcl::Transform3d::Identity();
  t.linear() = p.linear();
  t.translation() = p.translation();
  return t;
}

/// Draws one chain's joints uniformly from a box, neutral elsewhere (see PoolConfig's box).
class ChainSampler {
 public:
  ChainSampler(const robot::RobotModel& robot, const EndEffector& eef, JointVector<double> neutral, const PoolConfig& config)
      : robot_(robot), variables_(eef.chain_variables), neutral_(std::move(neutral)), config_(config) {
    for (int v : variables_) {
      const auto& joint = robot.joints()[robot.variable_joints()[v]];
      lower_.push_back(joint.lower);
      upper_.push_back(joint.upper);
    }
    box_lower_ = lower_;
    box_upper_ = upper_;
  }

  JointVector<double> draw(std::mt19937_64& rng) const {
    const bool explore = std::uniform_real_distribution<double>(0.0, 1.0)(rng) < config_.box_exploration;
    const auto& lower = explore ? lower_ : box_lower_;
    const auto& upper = explore ? upper_ : box_upper_;
    JointVector<double> q = neutral_;
    for (size_t k = 0; k < variables_.size(); ++k)
      q[variables_[k]] = std::uniform_real_distribution<double>(lower[k], upper[k])(rng);
    robot_.apply_mimic(q);
    return q;
  }

  void accepted(const JointVector<double>& q) {
    ++accepted_;
    if (config_.box_pilot_postures <= 0) return;
    for (size_t k = 0; k < variables_.size(); ++k) {
      if (hull_lower_.size() < variables_.size()) {
        hull_lower_.assign(variables_.size(), std::numeric_limits<double>::infinity());
        hull_upper_.assign(variables_.size(), -std::numeric_limits<double>::infinity());
      }
      hull_lower_[k] = std::min(hull_lower_[k], q[variables_[k]]);
      hull_upper_[k] = std::max(hull_upper_[k], q[variables_[k]]);
    }
    if (accepted_ < config_.box_pilot_postures) return;
    for (size_t k = 0; k < variables_.size(); ++k) {
      const double margin = config_.box_margin * (upper_[k] - lower_[k]);
      box_lower_[k] = std::max(lower_[k], hull_lower_[k] - margin);
      box_upper_[k] = std::min(upper_[k], hull_upper_[k] + margin);
    }
  }

 private:
  const robot::RobotModel& robot_;
  std::vector<int> variables_;
  JointVector<double> neutral_;
  const PoolConfig& config_;
  std::vector<double> lower_, upper_, box_lower_, box_upper_, hull_lower_, hull_upper_;
  int accepted_ = 0;
};

}  // namespace

const char* to_string(PostureCheck check) {
  switch (check) {
    case PostureCheck::ok: return "ok";
    case PostureCheck::behind_camera: return "marker behind the camera";
    case PostureCheck::outside_image: return "marker outside the image margin";
    case PostureCheck::facing_away: return "marker plate facing away from the camera";
    case PostureCheck::self_collision: return "self-collision";
    case PostureCheck::occluded: return "marker occluded by the body";
  }
  return "?";
}

PostureValidator::PostureValidator(const CalibrationModel& model, const CalibrationParameters& initial,
                                   const PoolConfig& config)
    : model_(model),
      initial_(initial),
      config_(config),
      camera_(initial.intrinsics),
      optical_from_reference_(model.optical_from_camera() * initial.camera_in_reference.inverse()),
      collision_(model.robot(), config.collision_padding_m) {}

PostureCheck PostureValidator::check(int eef, const JointVector<double>& q, Eigen::Vector2d* predicted) {
  // Cheap geometric tests first: most uniform draws fail them and never reach FCL.
  if (PostureCheck view = check_view(eef, q, predicted); view != PostureCheck::ok) return view;
  const auto poses = model_.robot().link_poses<double>(q);
  collision_.update(poses);
  if (collision_.in_self_collision()) return PostureCheck::self_collision;
  if (sight_blocked(eef, poses)) return PostureCheck::occluded;
  return PostureCheck::ok;
}

PostureCheck PostureValidator::check_view(int eef, const JointVector<double>& q, Eigen::Vector2d* predicted) const {
  const EndEffector& e = model_.end_effectors()[eef];
  const Pose3 optical_from_eef = optical_from_reference_ * e.chain.transform<double>(model_.robot(), q);
  const Eigen::Vector3d marker = optical_from_eef * initial_.markers[eef];   // predict of (2.8)
  auto pixel = camera_.project(marker, config_.min_depth_m);
  if (!pixel) return PostureCheck::behind_camera;
  if (!camera_.in_image(*pixel, config_.image_margin_px)) return PostureCheck::outside_image;
  const Eigen::Vector3d normal = optical_from_eef.linear() * e.plate_normal;
  const Eigen::Vector3d to_camera = -marker.normalized();
  if (normal.dot(to_camera) < std::cos(config_.max_view_angle_rad)) return PostureCheck::facing_away;
  if (predicted) *predicted = *pixel;
  return PostureCheck::ok;
}

bool PostureValidator::sight_blocked(int eef, const std::vector<Pose3>& poses) const {
  const EndEffector& e = model_.end_effectors()[eef];
  const Eigen::Vector3d camera = poses[model_.reference_link()] * initial_.camera_in_reference.translation();
  const Eigen::Vector3d marker = poses[e.eef_link] * initial_.markers[eef];
  const Eigen::Vector3d axis = marker - camera;
  const double length = axis.norm();
  // The cylinder (FCL: axis z, centred) spans camera -> marker. The link carrying the marker
  // supports it and the camera sits on the front of the reference link: neither can occlude.
  auto cylinder = std::make_shared<fcl::Cylinderd>(config_.sight_radius_m, length);
  Pose3 placement = Pose3::Identity();
  placement.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis / length).toRotationMatrix();
  placement.translation() = 0.5 * (camera + marker);
  fcl::CollisionObjectd sight(cylinder, to_fcl(placement));
  sight.computeAABB();
  for (const auto& body : collision_.bodies()) {
    if (body.link == e.eef_link || body.link == model_.reference_link()) continue;
    if (!sight.getAABB().overlap(body.object->getAABB())) continue;
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    if (fcl::collide(&sight, body.object.get(), request, result) > 0) return true;
  }
  return false;
}

Pool generate_pool(const CalibrationModel& model, const CalibrationParameters& initial, const PoolConfig& config) {
  Pool pool;
  PostureValidator validator(model, initial, config);
  std::mt19937_64 rng(config.seed);
  const JointVector<double> neutral = model.neutral_configuration();
  ParameterSelection chains = ParameterSelection::only(config.end_effectors);
  for (int eef = 0; eef < static_cast<int>(model.end_effectors().size()); ++eef) {
    if (!chains.uses(model, eef)) continue;
    PoolStatistics stats;
    stats.end_effector = model.end_effectors()[eef].name;
    ChainSampler sampler(model.robot(), model.end_effectors()[eef], neutral, config);
    while (stats.accepted < config.postures_per_end_effector && stats.draws < config.max_draws_per_end_effector) {
      ++stats.draws;
      Posture p{eef, sampler.draw(rng), {}};
      PostureCheck result = validator.check(eef, p.joints, &p.predicted);
      ++stats.outcomes[static_cast<int>(result)];
      if (result != PostureCheck::ok) continue;
      ++stats.accepted;
      sampler.accepted(p.joints);
      pool.postures.push_back(std::move(p));
    }
    if (stats.accepted < config.postures_per_end_effector)
      spdlog::warn("calibration pool: only {} of {} postures for {} after {} draws", stats.accepted,
                   config.postures_per_end_effector, stats.end_effector, stats.draws);
    pool.statistics.push_back(stats);
  }
  return pool;
}

}  // namespace humanav::calibration
