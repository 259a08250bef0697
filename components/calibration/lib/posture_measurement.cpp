#include <humanav/calibration/posture_measurement.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace humanav::calibration {
namespace {

constexpr double kSmoothstepPeakSpeed = 1.5;   // max of d/du (3u^2 - 2u^3)

int64_t seconds_to_ns(double s) { return static_cast<int64_t>(std::llround(s * 1e9)); }

}  // namespace

TrajectoryPlan plan_posture_trajectory(const robot::RobotModel& robot, const robot::JointVector<double>& from,
                                       const robot::JointVector<double>& to,
                                       const std::optional<robot::JointVector<double>>& via, const MotionConfig& config) {
  TrajectoryPlan plan;
  std::vector<int> variables;
  for (int v = 0; v < static_cast<int>(robot.num_variables()); ++v) {
    const auto& joint = robot.joints()[robot.variable_joints()[v]];
    if (joint.mimic_master >= 0) continue;   // one servo: commanded through its master
    variables.push_back(v);
    plan.joint_names.push_back(joint.name);
  }
  auto clamped = [&](const robot::JointVector<double>& q) {
    std::vector<double> out;
    for (int v : variables) {
      const auto& joint = robot.joints()[robot.variable_joints()[v]];
      const double margin = std::min(config.limit_margin_rad, 0.5 * (joint.upper - joint.lower));
      out.push_back(std::clamp(q[v], joint.lower + margin, joint.upper - margin));
    }
    return out;
  };
  std::vector<double> current;
  for (int v : variables) current.push_back(from.size() > v ? from[v] : std::nan(""));
  int64_t time = 0;
  auto add = [&](const robot::JointVector<double>& q) {
    std::vector<double> target = clamped(q);
    double largest = 0;
    for (size_t k = 0; k < target.size(); ++k)
      if (std::isfinite(current[k])) largest = std::max(largest, std::abs(target[k] - current[k]));
    const double seconds = std::max(config.min_duration_s, kSmoothstepPeakSpeed * largest / config.max_speed_rad_s);
    time += seconds_to_ns(seconds);
    plan.points.push_back({target, time});
    current = std::move(target);
  };
  if (via) add(*via);
  add(to);
  return plan;
}

// ------------------------------------------------------------------------------ PostureSession

PostureSession::PostureSession(uint32_t command_id, int64_t planned_duration_ns, int64_t now_ns, SettleConfig config)
    : command_id_(command_id),
      planned_ns_(planned_duration_ns),
      config_(config),
      phase_start_ns_(now_ns),
      now_ns_(now_ns) {}

const char* PostureSession::phase_name(Phase phase) {
  switch (phase) {
    case Phase::waiting_ack: return "waiting for the trajectory to be acknowledged";
    case Phase::moving: return "moving";
    case Phase::settling: return "settling";
    case Phase::waiting_image: return "waiting for an image";
    case Phase::captured: return "captured";
    case Phase::failed: return "failed";
  }
  return "?";
}

void PostureSession::fail(std::string reason) {
  if (finished()) return;
  phase_ = Phase::failed;
  failure_ = std::move(reason);
}

void PostureSession::on_status(const MotionStatus& status, int64_t stamp_ns) {
  advance(stamp_ns);
  if (finished()) return;
  if (status.command_id != command_id_) {
    // Someone else commanded the robot after us: our posture is gone.
    if (phase_ != Phase::waiting_ack && status.state == MotionState::moving)
      fail(fmt::format("another command (id {}) moved the robot", status.command_id));
    return;
  }
  switch (status.state) {
    case MotionState::rejected:
      return fail("the robot rejected the trajectory: " + (status.reason.empty() ? std::string("no reason given") : status.reason));
    case MotionState::fallen:
      return fail("the robot has fallen: " + status.reason);
    case MotionState::moving:
      if (phase_ == Phase::waiting_ack) phase_ = Phase::moving, phase_start_ns_ = now_ns_;
      return;
    case MotionState::done:
      if (phase_ == Phase::waiting_ack || phase_ == Phase::moving) {
        phase_ = Phase::settling;
        phase_start_ns_ = now_ns_;
        rest_.clear();
      }
      return;
    case MotionState::other: return;
  }
}

bool PostureSession::still() const {
  if (rest_.empty()) return false;
  const auto& first = rest_.front().second;
  for (Eigen::Index v = 0; v < first.size(); ++v) {
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& [stamp, q] : rest_)
      if (std::isfinite(q[v])) lo = std::min(lo, q[v]), hi = std::max(hi, q[v]);
    if (hi - lo > config_.tolerance_rad) return false;
  }
  return true;
}

robot::JointVector<double> PostureSession::mean_reading() const {
  robot::JointVector<double> sum = robot::JointVector<double>::Zero(rest_.front().second.size());
  for (const auto& [stamp, q] : rest_) sum += q;   // a NaN (missing) joint stays NaN
  return sum / static_cast<double>(rest_.size());
}

void PostureSession::on_joints(int64_t stamp_ns, const robot::JointVector<double>& readings) {
  advance(stamp_ns);
  if (finished()) return;
  recent_.emplace_back(stamp_ns, readings);
  while (recent_.size() > 2 && recent_.front().first < stamp_ns - seconds_to_ns(1.0)) recent_.pop_front();
  if (phase_ != Phase::settling && phase_ != Phase::waiting_image) return;
  if (!rest_.empty() && rest_.front().second.size() != readings.size()) rest_.clear();
  rest_.emplace_back(stamp_ns, readings);
  // Keep the longest run of recent readings that stays within the tolerance.
  while (rest_.size() > 1 && !still()) rest_.pop_front();
  if (!still()) rest_.clear();
  const bool settled = !rest_.empty() && rest_.back().first - rest_.front().first >= seconds_to_ns(config_.window_s);
  if (phase_ == Phase::settling && settled) {
    phase_ = Phase::waiting_image;
    phase_start_ns_ = now_ns_;
    settled_ns_ = stamp_ns;
  } else if (phase_ == Phase::waiting_image && !settled) {
    phase_ = Phase::settling;   // it moved again
    phase_start_ns_ = now_ns_;
  }
}

bool PostureSession::wants_image(int64_t stamp_ns) const { return phase_ == Phase::waiting_image && stamp_ns >= settled_ns_; }

void PostureSession::on_image(int64_t stamp_ns, const cv::Mat& image) {
  advance(stamp_ns);
  if (!wants_image(stamp_ns)) return;
  Capture c;
  c.settled_ns = settled_ns_;
  c.image_stamp_ns = stamp_ns;
  if (config_.average_joint_readings) {
    c.joints = mean_reading();
    c.joint_samples = static_cast<int>(rest_.size());
  } else {
    // The reading nearest to the image's stamp.
    auto nearest = std::min_element(recent_.begin(), recent_.end(), [&](const auto& a, const auto& b) {
      return std::llabs(a.first - stamp_ns) < std::llabs(b.first - stamp_ns);
    });
    c.joints = nearest->second;
    c.joint_samples = 1;
  }
  c.image = image.clone();
  capture_ = std::move(c);
  phase_ = Phase::captured;
}

void PostureSession::advance(int64_t now_ns) {
  now_ns_ = std::max(now_ns_, now_ns);
  if (finished()) return;
  const double waited = 1e-9 * static_cast<double>(now_ns_ - phase_start_ns_);
  switch (phase_) {
    case Phase::waiting_ack:
      if (waited > config_.ack_timeout_s)
        fail(fmt::format("trajectory {} was not acknowledged on the walk status within {:.1f} s", command_id_,
                         config_.ack_timeout_s));
      break;
    case Phase::moving:
      if (waited > 1e-9 * static_cast<double>(planned_ns_) + config_.motion_margin_s)
        fail(fmt::format("posture not reached: trajectory {} still running {:.1f} s after its planned {:.1f} s",
                         command_id_, config_.motion_margin_s, 1e-9 * static_cast<double>(planned_ns_)));
      break;
    case Phase::settling:
      if (waited > config_.settle_timeout_s)
        fail(fmt::format("the joints did not settle within {:.1f} s (still {:.2f} deg for {:.1f} s)",
                         config_.settle_timeout_s, config_.tolerance_rad * 180 / M_PI, config_.window_s));
      break;
    case Phase::waiting_image:
      if (waited > config_.image_timeout_s) fail(fmt::format("no camera image within {:.1f} s of settling", config_.image_timeout_s));
      break;
    default: break;
  }
}

// ------------------------------------------------------------------------------ observation

MeasureOutcome observation_from_capture(const Posture& posture, const Capture& capture, const ObservationCheck& check) {
  const DetectionResult detection = detect_marker(capture.image, check.detector);
  if (!detection) return MeasureOutcome::failed("no marker: " + detection.rejection);
  const Eigen::Vector2d centre = detection.board->centre;
  const double off = (centre - posture.predicted).norm();
  if (off > check.max_prediction_error_px)
    return MeasureOutcome::failed(fmt::format("board found {:.0f} px from where the initial model expects this marker "
                                              "(at most {:.0f}): another end effector's?",
                                              off, check.max_prediction_error_px));
  Observation o;
  o.end_effector = posture.end_effector;
  o.joints = capture.joints;
  o.pixel = centre;
  return MeasureOutcome::ok(std::move(o));
}

}  // namespace humanav::calibration
