#include <humanav/sim/walking_limits.hpp>

#include <algorithm>
#include <cmath>

namespace humanav::sim {
namespace {

bool is_special(FootstepAction a) { return a != FootstepAction::planar; }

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
  const std::string action = step_action_name(step.action);
  if ((step.action == FootstepAction::over || step.action == FootstepAction::onto ||
       step.action == FootstepAction::down) &&
      !(previous && is_special(*previous)))
    return action + " must follow a T-step (thesis 5.4: special actions start from the T posture)";
  const StepRange& r = limits.range(step.action);
  const geometry::Pose2 d = outward(step);
  const std::string side = step.swing_foot == Foot::left ? "" : " (mirrored for the right foot)";
  if (auto v = robot::step_range_violation(r, d)) return action + " step: " + *v + side;
  const bool level = r.height_min == 0.0 && r.height_max == 0.0;
  if (level && std::abs(step.height) > limits.height_tolerance)
    return action + " step: height " + robot::format_cm(step.height) + " given, but only onto/down steps change height";
  if (!level)
    if (auto v = robot::height_range_violation(r, step.height)) return action + " step: " + *v;
  return std::nullopt;
}

bool footprints_overlap(const RelativeFootstep& step, const ControllerLimits& limits) {
  return robot::footprints_overlap(outward(step), limits.footprint, limits.foot_clearance);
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
