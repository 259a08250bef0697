#include <humanav/sim/walking_limits.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

namespace humanav::sim {
namespace {

using Eigen::Vector2d;

std::string cm(double metres) {
  std::ostringstream s;
  s.precision(3);
  s << metres * 100 << " cm";
  return s.str();
}

std::string rad(double r) {
  std::ostringstream s;
  s.precision(3);
  s << r << " rad";
  return s.str();
}

bool is_special(FootstepAction a) { return a != FootstepAction::planar; }

/// Corners of a footprint placed at (x, y, theta), grown by `grow` on each side.
std::array<Vector2d, 4> corners(const Footprint& f, const geometry::Pose2& at, double grow) {
  const double hx = 0.5 * f.length + grow, hy = 0.5 * f.width + grow;
  const double c = std::cos(at.theta), s = std::sin(at.theta);
  std::array<Vector2d, 4> out;
  const double local[4][2] = {{f.center_x - hx, -hy}, {f.center_x + hx, -hy}, {f.center_x + hx, hy}, {f.center_x - hx, hy}};
  for (int i = 0; i < 4; ++i)
    out[i] = Vector2d(at.x + c * local[i][0] - s * local[i][1], at.y + s * local[i][0] + c * local[i][1]);
  return out;
}

/// Separating axis test of two convex quadrilaterals.
bool quads_overlap(const std::array<Vector2d, 4>& a, const std::array<Vector2d, 4>& b) {
  for (const auto* quad : {&a, &b})
    for (int i = 0; i < 4; ++i) {
      const Vector2d edge = (*quad)[(i + 1) % 4] - (*quad)[i];
      const Vector2d axis(-edge.y(), edge.x());
      double a_min = 1e9, a_max = -1e9, b_min = 1e9, b_max = -1e9;
      for (const auto& p : a) a_min = std::min(a_min, axis.dot(p)), a_max = std::max(a_max, axis.dot(p));
      for (const auto& p : b) b_min = std::min(b_min, axis.dot(p)), b_max = std::max(b_max, axis.dot(p));
      if (a_max < b_min || b_max < a_min) return false;
    }
  return true;
}

std::optional<std::string> outside(const char* what, double value, double lo, double hi, std::string (*unit)(double)) {
  if (value >= lo - 1e-9 && value <= hi + 1e-9) return std::nullopt;
  return std::string(what) + " " + unit(value) + " outside [" + unit(lo) + ", " + unit(hi) + "]";
}

}  // namespace

const StepRange& ControllerLimits::range(FootstepAction a) const {
  switch (a) {
    case FootstepAction::planar: return planar;
    case FootstepAction::t_step: return t_step;
    case FootstepAction::over: return over;
    case FootstepAction::onto: return onto;
    case FootstepAction::down: return down;
  }
  return planar;
}

geometry::Pose2 outward(const RelativeFootstep& step) {
  const auto& d = step.displacement;
  return step.swing_foot == Foot::left ? d : geometry::Pose2{d.x, -d.y, -d.theta};
}

std::optional<std::string> step_limit_violation(const RelativeFootstep& step, std::optional<FootstepAction> previous,
                                                const ControllerLimits& limits) {
  const std::string action = action_name(step.action);
  if ((step.action == FootstepAction::over || step.action == FootstepAction::onto ||
       step.action == FootstepAction::down) &&
      !(previous && is_special(*previous)))
    return action + " must follow a T-step (thesis 5.4: special actions start from the T posture)";
  const StepRange& r = limits.range(step.action);
  const geometry::Pose2 d = outward(step);
  const std::string side = step.swing_foot == Foot::left ? "" : " (mirrored for the right foot)";
  if (auto v = outside("forward displacement", d.x, r.x_min, r.x_max, cm)) return action + " step: " + *v;
  if (auto v = outside("lateral separation", d.y, r.y_min, r.y_max, cm)) return action + " step: " + *v + side;
  const double theta = r.mirror_theta ? std::abs(d.theta) : d.theta;
  if (auto v = outside(r.mirror_theta ? "|rotation|" : "rotation", theta, r.theta_min, r.theta_max, rad))
    return action + " step: " + *v + side;
  const bool level = r.height_min == 0.0 && r.height_max == 0.0;
  if (level && std::abs(step.height) > limits.height_tolerance)
    return action + " step: height " + cm(step.height) + " given, but only onto/down steps change height";
  if (!level)
    if (auto v = outside("height", step.height, r.height_min, r.height_max, cm)) return action + " step: " + *v;
  return std::nullopt;
}

bool footprints_overlap(const RelativeFootstep& step, const ControllerLimits& limits) {
  const double half = 0.5 * limits.foot_clearance;
  return quads_overlap(corners(limits.footprint, {}, half), corners(limits.footprint, outward(step), half));
}

std::optional<RelativeFootstep> clip_foot_collision(const RelativeFootstep& step, const ControllerLimits& limits) {
  RelativeFootstep clipped = step;
  const double direction = step.swing_foot == Foot::left ? 1.0 : -1.0;
  const double y_max = limits.range(step.action).y_max;
  while (footprints_overlap(clipped, limits)) {
    clipped.displacement.y += direction * 0.001;
    if (std::abs(clipped.displacement.y) > y_max + 1e-9) return std::nullopt;
  }
  return clipped;
}

WalkCommand clamp_velocity(const WalkCommand& c, const ControllerLimits& limits) {
  WalkCommand v = c;
  v.vx = std::clamp(c.vx, -limits.max_backward_speed, limits.max_speed);
  v.vy = std::clamp(c.vy, -limits.max_lateral_speed, limits.max_lateral_speed);
  v.vtheta = std::clamp(c.vtheta, -limits.max_turn_rate, limits.max_turn_rate);
  const double speed = std::hypot(v.vx, v.vy);
  if (speed > limits.max_speed) v.vx *= limits.max_speed / speed, v.vy *= limits.max_speed / speed;
  return v;
}

RelativeFootstep velocity_step(const WalkCommand& v, Foot swing, double step_duration, double foot_separation,
                               const ControllerLimits& limits) {
  const double side = swing == Foot::left ? 1.0 : -1.0;   // the swing foot's outward direction is +side y
  // A foot whose side the robot moves or turns towards leads (opens); the other one closes up.
  const bool leads_sideways = v.vy * side > 0;
  const bool leads_turn = v.vtheta * side > 0;
  const StepRange& r = limits.planar;
  geometry::Pose2 outward_step;
  outward_step.x = std::clamp(v.vx * step_duration, r.x_min, r.x_max);
  const double opening = leads_sideways ? 2 * std::abs(v.vy) * step_duration : 0.0;
  outward_step.y = std::clamp(foot_separation + opening, r.y_min, r.y_max);
  outward_step.theta = std::clamp(leads_turn ? 2 * std::abs(v.vtheta) * step_duration : 0.0, r.theta_min, r.theta_max);
  RelativeFootstep step;
  step.swing_foot = swing;
  step.action = FootstepAction::planar;
  step.displacement = {outward_step.x, side * outward_step.y, side * outward_step.theta};
  return step;
}

}  // namespace humanav::sim
