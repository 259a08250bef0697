#include <humanav/navigator/pure_pursuit.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace humanav::navigator {

std::string validate(const PurePursuitOptions& o) {
  if (!(o.max_speed > 0) || !(o.min_speed > 0) || o.min_speed > o.max_speed) return "need 0 < min_speed <= max_speed";
  if (!(o.max_turn_rate > 0) || !(o.min_turn_rate > 0) || o.min_turn_rate > o.max_turn_rate)
    return "need 0 < min_turn_rate <= max_turn_rate";
  if (!(o.lookahead > 0)) return "lookahead must be positive";
  if (!(o.turn_in_place_above > o.walk_again_below) || !(o.walk_again_below > 0))
    return "need turn_in_place_above > walk_again_below > 0";
  if (!(o.turn_gain > 0) || !(o.slowdown_distance >= 0)) return "turn_gain must be positive, slowdown_distance >= 0";
  return "";
}

PurePursuitController::PurePursuitController(const PurePursuitOptions& options) : options_(options) {}

void PurePursuitController::follow(const std::vector<geometry::Pose2>& plan, const GoalSpec& goal) {
  const bool same_goal = have_path_ && goal.id == goal_.id;
  goal_ = goal;
  path_.clear();
  for (const auto& p : plan) path_.emplace_back(p.x, p.y);
  if (path_.empty()) path_.emplace_back(goal.pose.x, goal.pose.y);
  progress_ = 0;
  have_path_ = true;
  if (!same_goal) at_position_ = false, turning_ = false;
}

Eigen::Vector2d PurePursuitController::lookahead_point(const Eigen::Vector2d& robot) {
  // Progress: the robot's projection onto the path, searched over the segments within the next
  // metre (monotone along the path, so a path that comes back near itself is not cut short).
  size_t best_segment = progress_;
  double best_t = 0, best_d = std::numeric_limits<double>::infinity(), along = 0;
  for (size_t i = progress_; i + 1 < path_.size() && along < 1.0; ++i) {
    const Eigen::Vector2d a = path_[i], ab = path_[i + 1] - path_[i];
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0 ? std::clamp((robot - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const double d = (a + t * ab - robot).norm();
    if (d < best_d) best_d = d, best_segment = i, best_t = t;
    along += std::sqrt(len2);
  }
  progress_ = best_segment;
  if (path_.size() < 2) return path_.back();
  // The target: `lookahead` further along the path from the projection (Coulter's goal point).
  Eigen::Vector2d p = path_[best_segment] + best_t * (path_[best_segment + 1] - path_[best_segment]);
  double remaining = options_.lookahead;
  for (size_t i = best_segment; i + 1 < path_.size(); ++i) {
    const Eigen::Vector2d next = path_[i + 1];
    const double d = (next - p).norm();
    if (d >= remaining) return p + (next - p) * (remaining / d);
    remaining -= d;
    p = next;
  }
  return path_.back();
}

ControlOutput PurePursuitController::step(int64_t, const geometry::Pose2& robot) {
  ControlOutput out;
  if (!have_path_) return halt();
  const Eigen::Vector2d p(robot.x, robot.y), goal(goal_.pose.x, goal_.pose.y);
  out.distance_to_goal = (goal - p).norm();
  const auto& o = options_;
  auto turn_towards = [&](double error) {
    const double rate = std::clamp(o.turn_gain * std::abs(error), o.min_turn_rate, o.max_turn_rate);
    return std::copysign(rate, error);
  };

  // At the goal's position (with hysteresis): only its heading may remain.
  if (out.distance_to_goal <= goal_.position_tolerance) at_position_ = true;
  else if (out.distance_to_goal > 2 * goal_.position_tolerance) at_position_ = false;
  if (at_position_) {
    const double yaw_error = geometry::normalize_angle(goal_.pose.theta - robot.theta);
    if (goal_.yaw_tolerance >= M_PI || std::abs(yaw_error) <= goal_.yaw_tolerance) {
      out = halt();
      out.arrived = true;
      out.distance_to_goal = (goal - p).norm();
      return out;
    }
    out.velocity = Velocity{0, 0, turn_towards(yaw_error)};
    return out;
  }

  target_ = lookahead_point(p);
  const Eigen::Vector2d d = target_ - p;
  const double alpha = geometry::normalize_angle(std::atan2(d.y(), d.x()) - robot.theta);
  if (std::abs(alpha) > o.turn_in_place_above) turning_ = true;
  else if (std::abs(alpha) < o.walk_again_below) turning_ = false;
  if (turning_) {
    out.velocity = Velocity{0, 0, turn_towards(alpha)};
    return out;
  }
  // Speed: full on the way, ramping down over the last slowdown_distance, less when the heading is off.
  double v = o.max_speed;
  if (o.slowdown_distance > 0) v *= std::clamp(out.distance_to_goal / o.slowdown_distance, 0.0, 1.0);
  v *= std::max(0.0, std::cos(alpha));
  v = std::clamp(v, o.min_speed, o.max_speed);
  // Pure pursuit: the arc through the target point, curvature 2 sin(alpha) / L.
  const double L = std::max(d.norm(), 1e-3);
  double w = v * 2.0 * std::sin(alpha) / L;
  if (std::abs(w) > o.max_turn_rate) {
    v *= o.max_turn_rate / std::abs(w);   // keep the arc, slow down
    w = std::copysign(o.max_turn_rate, w);
  }
  out.velocity = Velocity{v, 0, w};
  return out;
}

ControlOutput PurePursuitController::halt() {
  ControlOutput out;
  out.velocity = Velocity{};
  have_path_ = false;
  turning_ = false;
  return out;
}

}  // namespace humanav::navigator
