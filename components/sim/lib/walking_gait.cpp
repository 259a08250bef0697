#include <humanav/sim/walking_gait.hpp>

#include <humanav/sim/walking_limits.hpp>

#include <algorithm>
#include <cmath>

namespace humanav::sim {
namespace {

double clamp01(double u) { return std::clamp(u, 0.0, 1.0); }

/// Progress of the torso over a step: constant speed while walking on, easing in from rest
/// and out to rest (cubic Hermite curves with matching end slopes).
double torso_progress(double u, bool ease_in, bool ease_out) {
  if (ease_in && ease_out) return smoothstep(u);
  if (ease_in) return u * u * (2 - u);
  if (ease_out) return u * (1 + u - u * u);
  return u;
}

/// Height of the swing sole at swing progress u: up to the apex, (hold,) down to the landing.
double swing_height(const GaitPhase& p, double u) {
  const double rise = p.lift_then_move ? 0.3 : 0.5;
  const double z0 = p.swing_start.translation().z(), z1 = p.swing_end.translation().z();
  if (u < rise) return z0 + (p.apex_z - z0) * smoothstep(u / rise);
  if (u > 1 - rise) return z1 + (p.apex_z - z1) * smoothstep((1 - u) / rise);
  return p.apex_z;
}

/// Progress through the single-support part of a step, in [0, 1].
double swing_fraction(const GaitPhase& p, double t) {
  return clamp01((t - p.double_support) / (p.duration - p.double_support));
}

/// Horizontal progress of the swing sole: special actions move it only while the foot is up.
double swing_progress(const GaitPhase& p, double u) {
  return smoothstep((u - p.horizontal_hold) / (1 - 2 * p.horizontal_hold));
}

/// The swing sole at horizontal progress h: its pivot point moves straight while it turns.
Pose3 swing_pose(const GaitPhase& p, double h) {
  Pose3 pose = geometry::interpolate(p.swing_start, p.swing_end, h);
  if (p.turn_within < 1.0) pose.linear() = geometry::interpolate(p.swing_start, p.swing_end, std::min(1.0, h / p.turn_within)).linear();
  const Eigen::Vector3d pivot =
      (1 - h) * (p.swing_start * p.swing_pivot) + h * (p.swing_end * p.swing_pivot);
  pose.translation() = pivot - pose.linear() * p.swing_pivot;
  return pose;
}

double sway_at(const GaitPhase& p, double t) {
  if (p.kind == GaitPhase::Kind::settle) return p.sway_start * (1 - smoothstep(t / p.duration));
  // Back to the middle during double support (from wherever a previous motion left it) ...
  if (t <= p.double_support) return p.sway_start * (1 - smoothstep(t / p.double_support));
  // ... and over towards the stance foot while it carries alone, at rest at the extreme in mid
  // swing (thesis 3.3.1), centred again at touchdown.
  const double s = std::sin(M_PI * swing_fraction(p, t));
  return p.sway_peak * s * s;
}

/// Lean of the torso (rad, positive = towards its left), with the same timing: the hip gives
/// under the load of single support and recovers when both feet are down.
double lean_at(const GaitPhase& p, double t, const GaitParams& g) {
  if (p.kind == GaitPhase::Kind::settle || t <= p.double_support) return 0.0;
  const double s = std::sin(M_PI * swing_fraction(p, t));
  return p.sway_peak * g.sway_roll * s * s;
}

Pose3 swayed(const Pose3& base, double sway, double lean, const GaitParams& g) {
  Pose3 offset = Pose3::Identity();
  offset.translation().y() = sway * g.sway_lateral;
  // A negative roll lowers the torso's left (+y) side: leaning left is a negative roll.
  offset.linear() = Eigen::AngleAxisd(-lean, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return base * offset;
}

}  // namespace

double smoothstep(double u) {
  u = clamp01(u);
  return u * u * (3 - 2 * u);
}

const ActionTiming& GaitParams::timing(FootstepAction a) const {
  switch (a) {
    case FootstepAction::planar: return planar;
    case FootstepAction::t_step: return t_step;
    case FootstepAction::over: return over;
    case FootstepAction::onto: return onto;
    case FootstepAction::down: return down;
  }
  return planar;
}

Pose3 double_support_torso(const Pose3& other, double torso_height) {
  const double yaw = 0.5 * geometry::yaw_of(other);
  return geometry::pose_from_xyz_rpy(0.5 * other.translation().x(), 0.5 * other.translation().y(),
                                     std::min(0.0, other.translation().z()) + torso_height, 0, 0, yaw);
}

Pose3 landing_pose(const RelativeFootstep& step) {
  const bool has_height = step.action == FootstepAction::onto || step.action == FootstepAction::down;
  return geometry::to_pose3(step.displacement, has_height ? step.height : 0.0);
}

GaitState standing_state(Foot stance, const GaitParams& params) {
  GaitState s;
  s.stance = stance;
  const double side = stance == Foot::right ? 1.0 : -1.0;   // the other foot lies to this side
  s.other_sole = geometry::pose_from_xyz_rpy(0, side * params.stand_foot_separation, 0, 0, 0, 0);
  s.torso_base = double_support_torso(s.other_sole, params.torso_height);
  return s;
}

GaitPhase plan_step(const GaitState& state, const RelativeFootstep& step, bool starts_from_rest, bool comes_to_rest,
                    const GaitParams& params) {
  const ActionTiming& timing = params.timing(step.action);
  GaitPhase p;
  p.kind = GaitPhase::Kind::step;
  p.step = step;
  p.stance = state.stance;
  p.swing_start = state.other_sole;
  p.swing_end = landing_pose(step);
  p.base_start = state.torso_base;
  p.base_end = double_support_torso(p.swing_end, params.torso_height + timing.torso_height_offset);
  // Sway towards the side of the torso on which the stance foot is at the end of the step.
  const double stance_side = (p.base_end.inverse() * Eigen::Vector3d::Zero()).y();
  p.sway_start = state.sway;
  p.sway_peak = stance_side >= 0 ? 1.0 : -1.0;
  p.arm_start = state.arm;
  p.arm_end = step.swing_foot == Foot::right ? 1.0 : -1.0;   // the arm opposite the swing leg goes forward
  p.spread_start = state.arm_spread;
  p.spread_end = timing.arm_spread;
  if (timing.pivot_on_inner_edge) {
    const Footprint foot;   // the inner side of the swing foot faces the stance foot
    const double inner = step.swing_foot == Foot::left ? -1.0 : 1.0;
    p.swing_pivot = Eigen::Vector3d(0, foot.centre(step.swing_foot).y() + inner * 0.5 * foot.width, 0);
  }
  p.duration = timing.duration;
  p.double_support = timing.double_support_fraction * timing.duration;
  p.apex_z = std::max(p.swing_start.translation().z(), p.swing_end.translation().z()) + timing.clearance;
  p.torso_lift = timing.torso_lift;
  p.horizontal_hold = timing.horizontal_hold;
  p.turn_within = timing.turn_within;
  p.lift_then_move = timing.lift_then_move;
  p.air_orientation_weight = timing.air_orientation_weight;
  p.torso_tilt = timing.torso_tilt;
  p.ease_in = starts_from_rest;
  p.ease_out = comes_to_rest;
  return p;
}

GaitPhase plan_settle(const GaitState& state, const GaitParams& params) {
  GaitPhase p;
  p.kind = GaitPhase::Kind::settle;
  p.stance = state.stance;
  p.swing_start = p.swing_end = state.other_sole;
  p.base_start = state.torso_base;
  // Centred over the feet, at most as low as the T-step crouches: its crouch stays, because the
  // special action that follows starts from it (standing up in the T posture stretched the stance
  // hip to its limit, and the step-over's first instant was out of reach for the exact robot).
  // Legs posed higher by a joint trajectory come down to the walking height.
  const double now = state.torso_base.translation().z() - std::min(0.0, state.other_sole.translation().z());
  const double height = std::clamp(now, params.torso_height + params.t_step.torso_height_offset, params.torso_height);
  p.base_end = double_support_torso(state.other_sole, height);
  p.sway_start = state.sway;
  p.arm_start = state.arm;
  p.spread_start = state.arm_spread;
  p.duration = params.settle_duration;
  p.ease_in = p.ease_out = true;
  return p;
}

GaitSample sample_phase(const GaitPhase& p, double t, const GaitParams& params) {
  t = std::clamp(t, 0.0, p.duration);
  const double u = p.duration > 0 ? t / p.duration : 1.0;
  GaitSample s;
  // Special actions keep the torso in place until the foot is up, then carry it along with the
  // foot (the reach to the foot behind is the limit); walking steps move it at a steady pace.
  const double progress = p.lift_then_move ? (t <= p.double_support ? 0.0 : swing_progress(p, swing_fraction(p, t)))
                                           : torso_progress(u, p.ease_in, p.ease_out);
  Pose3 base = geometry::interpolate(p.base_start, p.base_end, progress);
  const double z0 = p.base_start.translation().z(), z1 = p.base_end.translation().z();
  // Special actions raise the torso as fast as the foot rises: a leg folds no shorter than 10 cm.
  const double rise = p.lift_then_move ? (t <= p.double_support ? 0.0 : smoothstep(swing_fraction(p, t) / 0.3))
                                       : smoothstep(u);
  base.translation().z() = z0 + (z1 - z0) * rise;
  s.swing = p.swing_start;
  if (p.kind == GaitPhase::Kind::step && t > p.double_support) {
    const double v = clamp01((t - p.double_support) / (p.duration - p.double_support));
    const double lift = std::sin(M_PI * v);
    base.translation().z() += p.torso_lift * lift * lift;
    s.swing = swing_pose(p, swing_progress(p, v));
    s.swing.translation().z() = swing_height(p, v);
    s.swing_in_air = v > 0 && v < 1;
    s.swing_orientation_weight = 1 - (1 - p.air_orientation_weight) * std::sin(M_PI * v);
  }
  s.sway = sway_at(p, t);
  s.lean = lean_at(p, t, params);
  s.torso = swayed(base, s.sway, s.lean, params);
  s.arm = p.arm_start + (p.arm_end - p.arm_start) * smoothstep(u);
  s.arm_spread = p.spread_start + (p.spread_end - p.spread_start) * smoothstep(u);
  s.torso_tilt = p.torso_tilt;
  return s;
}

GaitState with_stance_switched(const GaitState& state) {
  const Pose3 to_new = state.other_sole.inverse();
  GaitState s = state;
  s.stance = other_foot(state.stance);
  s.other_sole = to_new;
  s.torso_base = to_new * state.torso_base;
  return s;
}

GaitState state_after(const GaitPhase& p, const Pose3& landed_swing) {
  GaitState s;
  if (p.kind == GaitPhase::Kind::settle) {
    s.stance = p.stance;
    s.other_sole = p.swing_start;
    s.torso_base = p.base_end;
    return s;
  }
  // The landed foot carries the robot now: re-express everything in its frame.
  const Pose3 to_new = landed_swing.inverse();
  s.stance = other_foot(p.stance);
  s.other_sole = to_new;
  s.torso_base = to_new * p.base_end;
  s.sway = sway_at(p, p.duration);   // lateral sway lives in the torso frame: unchanged
  s.arm = p.arm_end;
  s.arm_spread = p.spread_end;
  return s;
}

}  // namespace humanav::sim
