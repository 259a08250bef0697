#include <humanav/sim/walking_engine.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

namespace humanav::sim {
namespace {

using geometry::pose_from_xyz_rpy;
using geometry::yaw_of;

constexpr size_t kMaxPendingEvents = 1000;

int64_t to_ns(double seconds) { return static_cast<int64_t>(std::llround(seconds * 1e9)); }
double to_s(int64_t ns) { return 1e-9 * static_cast<double>(ns); }

/// The pose with its roll and pitch removed (a sole resting flat) at height z.
Pose3 flat_at(const Pose3& p, double z) {
  return pose_from_xyz_rpy(p.translation().x(), p.translation().y(), z, 0, 0, yaw_of(p));
}

std::string fixed(double value, int digits) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << value;
  return s.str();
}

std::string cm(double metres) { return fixed(100 * metres, 1) + " cm"; }

bool is_level(FootstepAction a) { return a != FootstepAction::onto && a != FootstepAction::down; }

constexpr double kTiltDecayPerSolve = 0.9;
constexpr double kFadingTiltWeight = 0.05;

Eigen::Matrix3d yaw_part(const Eigen::Matrix3d& rotation) {
  const Eigen::Vector3d x = rotation.col(0);
  return Eigen::AngleAxisd(std::atan2(x.y(), x.x()), Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

double tilt_angle(const Eigen::Matrix3d& rotation) {
  return Eigen::AngleAxisd(yaw_part(rotation).transpose() * rotation).angle();
}

/// The IK's torso turn with its lean (roll, pitch) decayed a little: the torso straightens up
/// again once it no longer needs to lean, instead of keeping any lean that still solves.
Eigen::Matrix3d relaxed_tilt(const Eigen::Matrix3d& correction) {
  const Eigen::Matrix3d yaw = yaw_part(correction);
  const Eigen::AngleAxisd tilt(yaw.transpose() * correction);
  return yaw * Eigen::AngleAxisd(kTiltDecayPerSolve * tilt.angle(), tilt.axis()).toRotationMatrix();
}

}  // namespace

const std::vector<std::pair<std::string, double>>& walk_arm_posture() {
  // Arms hanging slightly away from the body, elbows bent: NAOqi's walking posture.
  static const std::vector<std::pair<std::string, double>> posture{
      {"HeadYaw", 0.0},         {"HeadPitch", 0.0},       {"LShoulderPitch", 1.45}, {"LShoulderRoll", 0.25},
      {"LElbowYaw", -1.2},      {"LElbowRoll", -0.5},     {"LWristYaw", 0.0},       {"LHand", 0.0},
      {"RShoulderPitch", 1.45}, {"RShoulderRoll", -0.25}, {"RElbowYaw", 1.2},       {"RElbowRoll", 0.5},
      {"RWristYaw", 0.0},       {"RHand", 0.0}};
  return posture;
}

// ============================================================================ construction

WalkingEngine::WalkingEngine(const TrueRobot& robot, const Scene& scene, WalkingParams params, uint64_t seed)
    : robot_(robot),
      scene_(scene),
      params_(std::move(params)),
      world_(scene),
      collision_(robot_.model, world_),
      ik_(robot_.model),
      slip_(params_.slip, seed),
      torso_link_(robot_.model.link_index("torso")),
      left_sole_(robot_.model.link_index("l_sole")),
      right_sole_(robot_.model.link_index("r_sole")),
      left_to_torso_(robot_.model, left_sole_, torso_link_),
      right_to_torso_(robot_.model, right_sole_, torso_link_),
      left_to_right_(robot_.model, left_sole_, right_sole_),
      right_to_left_(robot_.model, right_sole_, left_sole_) {
  const auto& model = robot_.model;
  // Leg variables include the mimic RHipYawPitch, which follows the shared servo.
  std::set<int> legs;
  for (int sole : {left_sole_, right_sole_}) {
    const robot::Chain leg(model, torso_link_, sole);
    for (const auto& step : leg.steps())
      if (model.joints()[step.joint].movable()) legs.insert(model.joints()[step.joint].variable);
  }
  leg_variables_.assign(legs.begin(), legs.end());
  arm_variables_ = {model.variable_index("LShoulderPitch"), model.variable_index("RShoulderPitch"),
                    model.variable_index("LShoulderRoll"), model.variable_index("RShoulderRoll")};
  in_trajectory_.assign(model.num_variables(), false);

  q_hold_ = model.zero_configuration();
  for (const auto& [name, value] : walk_arm_posture()) q_hold_[model.variable_index(name)] = value;
  q_cmd_ = q_hold_;
  fixed_base_ = scene.robot.fixed_base;
  reset();
}

void WalkingEngine::reset() {
  const auto& start = scene_.robot.pose;
  const geometry::Pose2 where = now_ns_ > 0 ? standing_centre() : start;   // later: stand up where the robot is
  phase_.reset();
  queue_.clear();
  velocity_.reset();
  trajectory_.reset();
  in_trajectory_.assign(in_trajectory_.size(), false);
  fallen_ = false;
  settled_ = true;
  gait_from_joints_ = false;
  torso_correction_ = Eigen::Matrix3d::Identity();
  arm_phase_ = arm_spread_ = 0;

  // Standing posture: knees bent (a good IK start away from the stretched singularity).
  stance_ = Foot::right;
  gait_ = standing_state(stance_, params_.gait);
  for (const char* knee : {"LKneePitch", "RKneePitch"}) q_cmd_[robot_.model.variable_index(knee)] = 0.9;
  for (const char* pitch : {"LHipPitch", "RHipPitch", "LAnklePitch", "RAnklePitch"})
    q_cmd_[robot_.model.variable_index(pitch)] = -0.45;
  track(sample_phase(plan_settle(gait_, params_.gait), 0.0, params_.gait));
  apply_holds();

  const double ground = world_.surface_height(where.x, where.y, 0.5).value_or(0.0);
  const Pose3 centre = geometry::to_pose3(where, ground);
  stance_world_ = centre * pose_from_xyz_rpy(0, -0.5 * params_.gait.stand_foot_separation, 0, 0, 0, 0);
  fixed_torso_ = pose_from_xyz_rpy(start.x, start.y, scene_.robot.fixed_base_height, 0, 0, start.theta);
  blend_ = Pose3::Identity();
  blend_remaining_ns_ = 0;
  refresh_true_joints();
  torso_world_ = torso_world_now();
  world_edges_.clear_active();
  self_edges_.clear_active();
  rejected_sticky_ = false;
  ever_commanded_ = false;
  status_ = WalkStatus{};
  check_collisions();
  update_status();
}

// ============================================================================ commands

CommandResult WalkingEngine::reject(uint32_t id, const std::string& reason) {
  rejected_sticky_ = true;
  status_.command_id = id;
  status_.reason = reason;
  emit(MotionEvent::Kind::rejected, "command " + std::to_string(id) + " rejected: " + reason);
  update_status();
  return CommandResult::rejected(reason);
}

void WalkingEngine::accept(uint32_t id, bool walk_command) {
  rejected_sticky_ = false;
  ever_commanded_ = true;
  status_.command_id = id;
  status_.reason.clear();
  if (walk_command) status_.steps_done = 0;
  update_status();
}

std::optional<std::string> WalkingEngine::walking_blocked() const {
  if (fallen_) return std::string("the robot has fallen; reset it first");
  if (fixed_base_) return std::string("fixed-base mode: the torso is held, walking is disabled");
  if (trajectory_ && trajectory_->moves_legs)
    return "the legs are executing joint trajectory " + std::to_string(trajectory_->id);
  return std::nullopt;
}

WalkingEngine::PlanContext WalkingEngine::plan_context(bool replace_queue) const {
  PlanContext c;
  c.q = q_cmd_;
  c.torso_correction = torso_correction_;
  c.state = gait_;
  c.previous = last_action_;
  if (gait_from_joints_) c.state = joints_gait_state();
  if (phase_) {
    // The leg IK starts from the joints at the end of the motion in progress: from a knee raised
    // over the bar, the solver alone stopped 2-7 cm short of the step after a step-over
    // (Walking.AStepSentDuringTheStepOverIsCheckedFromTheJointsWhereTheStepOverEnds).
    const double from = to_s(phase_elapsed_ns_);
    check_reachable(c, *phase_, from, ticks_until(phase_->duration - from));
  }
  if (phase_ && phase_->kind == GaitPhase::Kind::step) {
    c.state = state_after(*phase_, phase_->swing_end);
    c.previous = phase_->step.action;
    c.next_swing = phase_->stance;   // feet alternate while walking on
  } else if (phase_) {
    c.state = state_after(*phase_, Pose3::Identity());
  }
  if (!replace_queue)
    for (const auto& step : queue_) {
      GaitState s = step.swing_foot == c.state.stance ? with_stance_switched(c.state) : c.state;
      const GaitPhase queued = plan_step(s, step, false, false, params_.gait);
      check_reachable(c, queued, 0, ticks_until(queued.duration));   // validated when queued: carries the joints
      c.state = state_after(queued, landing_pose(step));
      c.previous = step.action;
      c.next_swing = other_foot(step.swing_foot);
    }
  return c;
}

int WalkingEngine::ticks_until(double seconds) const {
  return static_cast<int>(std::ceil(seconds / to_s(tick_ns_)));
}

std::optional<std::string> WalkingEngine::check_reachable(PlanContext& context, const GaitPhase& phase,
                                                         double from, int samples) const {
  const int n = std::max(2, samples);
  for (int i = 0; i <= n; ++i) {
    const GaitSample s = sample_phase(phase, from + (phase.duration - from) * i / n, params_.gait);
    auto r = solve_legs(phase.stance, s, context.q, context.torso_correction);
    if (r.position_error > params_.reach_position_tolerance || r.rotation_error > params_.reach_rotation_tolerance)
      return "not reachable by the legs at " + std::to_string(100 * i / n) + "% of the motion (sole off by " +
             cm(r.position_error) + ", " + fixed(r.rotation_error * 180 / M_PI, 1) + " deg)";
  }
  return std::nullopt;
}

std::optional<std::string> WalkingEngine::check_and_clip(PlanContext& context, RelativeFootstep& step) const {
  if (context.next_swing && step.swing_foot != *context.next_swing)
    return std::string("feet must alternate: the ") + foot_name(*context.next_swing) + " foot swings next";
  if (auto violation = step_limit_violation(step, context.previous, params_.limits)) return violation;
  auto clipped = clip_foot_collision(step, params_.limits);
  if (!clipped) return std::string("the swing foot would collide with the stance foot within the lateral limit");
  step = *clipped;
  const GaitState start = step.swing_foot == context.state.stance ? with_stance_switched(context.state) : context.state;
  const GaitPhase phase = plan_step(start, step, false, false, params_.gait);
  if (auto unreachable = check_reachable(context, phase, 0, params_.reach_samples_per_step))
    return std::string(step_action_name(step.action)) + " step " + *unreachable;
  context.state = state_after(phase, phase.swing_end);
  context.previous = step.action;
  context.next_swing = other_foot(step.swing_foot);
  return std::nullopt;
}

CommandResult WalkingEngine::command(const FootstepCommand& c) {
  if (auto blocked = walking_blocked()) return reject(c.id, *blocked);
  PlanContext context = plan_context(c.replace || velocity_.has_value());
  std::vector<RelativeFootstep> accepted;
  for (size_t k = 0; k < c.steps.size(); ++k) {
    RelativeFootstep step = c.steps[k];
    if (auto why = check_and_clip(context, step)) return reject(c.id, "step " + std::to_string(k) + ": " + *why);
    if (step.displacement.y != c.steps[k].displacement.y)
      emit(MotionEvent::Kind::step_clipped, "step " + std::to_string(k) + " moved outward by " +
                                                cm(std::abs(step.displacement.y - c.steps[k].displacement.y)) +
                                                " to keep the feet apart");
    accepted.push_back(step);
  }
  if (c.replace || velocity_) queue_.clear();
  velocity_.reset();
  queue_.insert(queue_.end(), accepted.begin(), accepted.end());
  accept(c.id, true);
  return CommandResult::ok();
}

CommandResult WalkingEngine::command(const WalkCommand& c) {
  if (auto blocked = walking_blocked()) return reject(c.id, *blocked);
  const WalkCommand v = clamp_velocity(c, params_.limits);
  const bool stop = v.vx == 0 && v.vy == 0 && v.vtheta == 0;
  queue_.clear();
  if (stop) {
    // Finish the step in progress, close the feet (velocity walk) and settle.
    if (velocity_) velocity_ = v;
  } else {
    velocity_ = v;
  }
  accept(c.id, true);
  return CommandResult::ok();
}

CommandResult WalkingEngine::command(const JointTrajectory& t) {
  const auto& model = robot_.model;
  if (fallen_) return reject(t.id, "the robot has fallen; reset it first");
  if (t.points.empty()) return reject(t.id, "joint trajectory has no points");
  ActiveTrajectory active;
  active.id = t.id;
  std::set<int> seen;
  for (const auto& name : t.joint_names) {
    auto joint = model.find_joint(name);
    if (!joint || !model.joints()[*joint].movable()) return reject(t.id, "unknown joint '" + name + "'");
    const auto& j = model.joints()[*joint];
    if (j.mimic_master >= 0)
      return reject(t.id, name + " follows " + model.joints()[j.mimic_master].name + " (one servo); command that one");
    if (!seen.insert(j.variable).second) return reject(t.id, "joint '" + name + "' appears twice");
    active.variables.push_back(j.variable);
    active.moves_legs |= std::binary_search(leg_variables_.begin(), leg_variables_.end(), j.variable);
  }
  int64_t previous_time = -1;
  for (size_t p = 0; p < t.points.size(); ++p) {
    const auto& point = t.points[p];
    const std::string where = " at point " + std::to_string(p);
    if (point.positions.size() != t.joint_names.size())
      return reject(t.id, "point " + std::to_string(p) + " has " + std::to_string(point.positions.size()) +
                              " positions for " + std::to_string(t.joint_names.size()) + " joints");
    if (point.time_from_start_ns <= previous_time || point.time_from_start_ns < 0)
      return reject(t.id, "times must increase from 0" + where);
    previous_time = point.time_from_start_ns;
    for (size_t k = 0; k < point.positions.size(); ++k) {
      const auto& j = model.joints()[model.variable_joints()[active.variables[k]]];
      const double value = point.positions[k];
      if (!std::isfinite(value) || value < j.lower - 1e-9 || value > j.upper + 1e-9)
        return reject(t.id, j.name + " target " + fixed(value, 4) + " rad" + where + " is outside its limits [" +
                                fixed(j.lower, 4) + ", " + fixed(j.upper, 4) + "]");
    }
    active.targets.push_back(point.positions);
    active.times_ns.push_back(point.time_from_start_ns);
  }
  if (active.moves_legs && !fixed_base_ && walking())
    return reject(t.id, "leg joints move only while standing or with a fixed base; the robot is walking");
  // A new trajectory takes over from where the joints are commanded now.
  if (trajectory_)
    for (int v : trajectory_->variables) in_trajectory_[v] = false;
  for (int v : active.variables) {
    active.start.push_back(q_hold_[v]);
    in_trajectory_[v] = true;
  }
  active.started_ns = now_ns_;
  trajectory_ = std::move(active);
  accept(t.id, false);
  return CommandResult::ok();
}

// ============================================================================ simulation tick

void WalkingEngine::step(int64_t dt_ns) {
  now_ns_ += dt_ns;
  if (dt_ns > 0) tick_ns_ = dt_ns;
  world_.update(time());
  if (!fallen_) {
    advance_trajectory();
    advance_walk(dt_ns);
    apply_holds();
  }
  update_body(dt_ns);
  check_collisions();
  update_status();
}

void WalkingEngine::advance_trajectory() {
  if (!trajectory_) return;
  const ActiveTrajectory& t = *trajectory_;
  const int64_t elapsed = now_ns_ - t.started_ns;
  size_t segment = 0;
  while (segment < t.times_ns.size() && elapsed >= t.times_ns[segment]) ++segment;
  const bool done = segment == t.times_ns.size();
  for (size_t k = 0; k < t.variables.size(); ++k) {
    double value;
    if (done) {
      value = t.targets.back()[k];
    } else {
      const double from = segment == 0 ? t.start[k] : t.targets[segment - 1][k];
      const int64_t t0 = segment == 0 ? 0 : t.times_ns[segment - 1];
      const double u = static_cast<double>(elapsed - t0) / static_cast<double>(t.times_ns[segment] - t0);
      value = from + (t.targets[segment][k] - from) * smoothstep(u);   // at rest at every point
    }
    q_hold_[t.variables[k]] = value;
  }
  if (!done) return;
  for (int v : t.variables) in_trajectory_[v] = false;
  if (t.moves_legs) gait_from_joints_ = true;
  emit(MotionEvent::Kind::trajectory_done, "joint trajectory " + std::to_string(t.id) + " done");
  trajectory_.reset();
}

void WalkingEngine::apply_holds() {
  const auto& model = robot_.model;
  for (size_t v = 0; v < model.num_variables(); ++v) {
    const bool leg = std::binary_search(leg_variables_.begin(), leg_variables_.end(), static_cast<int>(v));
    if (!leg || !phase_) q_cmd_[v] = q_hold_[v];
  }
  if (phase_) {
    // Arms swing against the legs and spread for whole-body actions, unless a trajectory holds them.
    const GaitParams& g = params_.gait;
    auto add = [&](int variable, double offset) {
      if (!in_trajectory_[variable]) q_cmd_[variable] += offset;
    };
    add(arm_variables_.left_pitch, -g.arm_swing * arm_phase_ + g.arm_spread_pitch * arm_spread_);
    add(arm_variables_.right_pitch, g.arm_swing * arm_phase_ + g.arm_spread_pitch * arm_spread_);
    add(arm_variables_.left_roll, g.arm_spread_roll * arm_spread_);
    add(arm_variables_.right_roll, -g.arm_spread_roll * arm_spread_);
  }
  q_cmd_ = model.clamp_to_limits(q_cmd_);
  model.apply_mimic(q_cmd_);
}

// ============================================================================ walking

void WalkingEngine::advance_walk(int64_t dt_ns) {
  if (fixed_base_) return;
  if (!phase_ && !start_next_phase()) return;
  int64_t remaining = dt_ns;
  while (phase_) {
    const int64_t left = to_ns(phase_->duration) - phase_elapsed_ns_;
    if (remaining < left) {
      phase_elapsed_ns_ += remaining;
      track(sample_phase(*phase_, to_s(phase_elapsed_ns_), params_.gait));
      return;
    }
    remaining -= left;
    phase_elapsed_ns_ += left;
    track(sample_phase(*phase_, phase_->duration, params_.gait));
    finish_phase();
    if (fallen_ || !start_next_phase()) return;
  }
}

bool WalkingEngine::start_next_phase() {
  phase_elapsed_ns_ = 0;
  if (gait_from_joints_) {
    // The legs were posed by a trajectory: first settle the torso over the feet where they are.
    gait_ = joints_gait_state();
    gait_from_joints_ = false;
    settled_ = false;
  }
  if (auto step = next_step()) {
    begin_step(*step);
    return true;
  }
  if (!settled_) {
    phase_ = plan_settle(gait_, params_.gait);
    return true;
  }
  return false;
}

std::optional<RelativeFootstep> WalkingEngine::next_step() {
  if (!queue_.empty()) {
    RelativeFootstep step = queue_.front();
    queue_.pop_front();
    return step;
  }
  if (!velocity_) return std::nullopt;
  const WalkCommand v = *velocity_;
  const double separation = params_.gait.stand_foot_separation;
  const double period = params_.gait.planar.duration;
  Foot swing = other_foot(gait_.stance);
  const bool stopping = v.vx == 0 && v.vy == 0 && v.vtheta == 0;
  if (stopping) {
    velocity_.reset();
    // Close the feet unless they already stand side by side.
    const RelativeFootstep close = velocity_step(v, swing, period, separation, params_.limits);
    const Pose3 apart = landing_pose(close).inverse() * gait_.other_sole;
    if (apart.translation().head<2>().norm() < 0.005 && std::abs(yaw_of(apart)) < 0.02) return std::nullopt;
    return close;
  }
  if (settled_) {
    // From standing, the foot on the side the robot moves or turns to leads.
    if (v.vy > 0 || (v.vy == 0 && v.vtheta > 0)) swing = Foot::left;
    if (v.vy < 0 || (v.vy == 0 && v.vtheta < 0)) swing = Foot::right;
  }
  auto step = clip_foot_collision(velocity_step(v, swing, period, separation, params_.limits), params_.limits);
  if (!step) {
    velocity_.reset();
    emit(MotionEvent::Kind::rejected, "velocity walk stopped: no collision-free step");
    return std::nullopt;
  }
  return step;
}

void WalkingEngine::begin_step(RelativeFootstep step) {
  if (step.swing_foot == gait_.stance) switch_controller_stance();   // standing: the other foot carries
  const bool comes_to_rest = queue_.empty() && !velocity_;
  phase_ = plan_step(gait_, step, settled_, comes_to_rest, params_.gait);
  settled_ = false;
}

void WalkingEngine::finish_phase() {
  if (phase_->kind == GaitPhase::Kind::settle) {
    gait_ = state_after(*phase_, Pose3::Identity());
    settled_ = true;
    phase_.reset();
    arm_phase_ = arm_spread_ = 0;
    return;
  }
  finish_step();
}

void WalkingEngine::finish_step() {
  const GaitPhase phase = *phase_;
  phase_.reset();
  refresh_true_joints();
  const Foot swing = phase.step.swing_foot;
  const Landing landing = land(sole_world_now(swing), phase.step);
  if (!landing.sole) {
    fall(landing.failure);
    return;
  }
  const Pose3 landed_nominal = controller_chain(phase.stance).transform<double>(robot_.model, q_cmd_);
  set_stance(swing, slipped(*landing.sole, phase.step));
  gait_ = state_after(phase, landed_nominal);
  last_action_ = phase.step.action;
  ++status_.steps_done;
  // The true landing pose (world frame) goes with the event: evaluations compare it with plans.
  char where[96];
  std::snprintf(where, sizeof where, " foot done at (%.3f, %.3f, %.1f deg)", stance_world_.translation().x(),
                stance_world_.translation().y(), yaw_of(stance_world_) * 180.0 / M_PI);
  emit(MotionEvent::Kind::step_done, std::string(step_action_name(phase.step.action)) + " step of the " + foot_name(swing) + where);
}

void WalkingEngine::track(const GaitSample& sample) {
  // Validated commands are reachable; a residual would show up as a small landing error.
  const auto r = solve_legs(gait_.stance, sample, q_cmd_, torso_correction_);
  max_ik_error_ = std::max(max_ik_error_, r.position_error);
  for (int v : leg_variables_) q_hold_[v] = q_cmd_[v];
  arm_phase_ = sample.arm;
  arm_spread_ = sample.arm_spread;
}

robot::LegIkResult WalkingEngine::solve_legs(Foot stance, const GaitSample& sample, robot::JointVector<double>& q,
                                             Eigen::Matrix3d& torso_correction) const {
  const Pose3 torso_from_stance = sample.torso.inverse();
  const Pose3 swing = torso_from_stance * sample.swing;
  const bool left_stance = stance == Foot::left;
  robot::LegIkWeights weights;
  (left_stance ? weights.right_rotation : weights.left_rotation) = sample.swing_orientation_weight;
  const Eigen::Matrix3d start = relaxed_tilt(torso_correction);
  // A lean left over from a whole-body motion must stay adjustable while it fades out.
  weights.torso_tilt = std::max(sample.torso_tilt, tilt_angle(start) > 1e-6 ? kFadingTiltWeight : 0.0);
  auto r = ik_.solve(left_stance ? torso_from_stance : swing, left_stance ? swing : torso_from_stance, q, start, weights);
  torso_correction = r.torso_correction;
  return r;
}

void WalkingEngine::switch_controller_stance() {
  gait_ = with_stance_switched(gait_);
  refresh_true_joints();
  const Pose3 sole = sole_world_now(gait_.stance);
  set_stance(gait_.stance, flat_at(sole, sole.translation().z()));
}

GaitState WalkingEngine::joints_gait_state() const {
  GaitState s;
  s.stance = stance_;
  s.other_sole = controller_chain(stance_).transform<double>(robot_.model, q_cmd_);
  s.torso_base = (stance_ == Foot::left ? left_to_torso_ : right_to_torso_).transform<double>(robot_.model, q_cmd_);
  return s;
}

const robot::Chain& WalkingEngine::controller_chain(Foot stance) const {
  return stance == Foot::left ? left_to_right_ : right_to_left_;
}

// ============================================================================ body

WalkingEngine::Landing WalkingEngine::land(const Pose3& swing_world, const RelativeFootstep& step) const {
  const FallRules& rules = params_.falls;
  const Footprint& foot = params_.limits.footprint;
  const double stance_z = stance_world_.translation().z();
  const double planned_z = stance_z + (is_level(step.action) ? 0.0 : step.height);
  const Pose3 sole = flat_at(swing_world, planned_z);
  const std::string which = std::string("the ") + foot_name(step.swing_foot) + " foot";
  // Support under the footprint, sampled inside its border (thesis 5.3.2: flat, supported ground).
  std::vector<double> heights;
  const int total = rules.samples_x * rules.samples_y;
  const double inset = 0.005;
  const Eigen::Vector2d centre = foot.centre(step.swing_foot);
  for (int i = 0; i < rules.samples_x; ++i)
    for (int j = 0; j < rules.samples_y; ++j) {
      const double x = centre.x() - 0.5 * foot.length + inset + (foot.length - 2 * inset) * i / (rules.samples_x - 1);
      const double y = centre.y() - 0.5 * foot.width + inset + (foot.width - 2 * inset) * j / (rules.samples_y - 1);
      const Eigen::Vector3d p = sole * Eigen::Vector3d(x, y, 0);
      if (auto h = world_.surface_height(p.x(), p.y(), planned_z + rules.search_above)) heights.push_back(*h);
    }
  Landing landing;
  if (heights.empty()) {
    landing.failure = which + " found no ground to land on";
    return landing;
  }
  const double top = *std::max_element(heights.begin(), heights.end());
  const auto supported =
      std::count_if(heights.begin(), heights.end(), [&](double h) { return h >= top - rules.support_band; });
  const double fraction = static_cast<double>(supported) / total;
  if (fraction < rules.min_support_fraction) {
    landing.failure = which + " is supported under only " + std::to_string(static_cast<int>(std::round(100 * fraction))) +
                      "% of its sole (edge or uneven ground)";
    return landing;
  }
  const double rise = top - stance_z;
  if (is_level(step.action) && std::abs(rise) > rules.level_tolerance) {
    landing.failure = which + " landed " + cm(rise) + " from the stance foot's height; a " + step_action_name(step.action) +
                      " step allows +-" + cm(rules.level_tolerance) + " (use step-onto/down)";
    return landing;
  }
  if (!is_level(step.action) && std::abs(rise - step.height) > rules.height_tolerance) {
    landing.failure = which + " landed " + cm(rise) + " from the stance foot's height, commanded " + cm(step.height) +
                      " +- " + cm(rules.height_tolerance);
    return landing;
  }
  landing.sole = flat_at(swing_world, top);
  return landing;
}

Pose3 WalkingEngine::slipped(const Pose3& landed, const RelativeFootstep& step) {
  const SlipDeviation s = slip_.draw(step, params_.gait.stand_foot_separation);
  // The slip is a rigid slide in the old stance sole's frame, plus a turn about the new sole.
  Pose3 in_stance = stance_world_.inverse() * landed;
  in_stance.translation() += Eigen::Vector3d(s.x, s.y, 0);
  in_stance = in_stance * pose_from_xyz_rpy(0, 0, 0, 0, 0, s.theta);
  return flat_at(stance_world_ * in_stance, landed.translation().z());
}

void WalkingEngine::set_stance(Foot foot, const Pose3& sole_world) {
  const Pose3 before = torso_world_now();
  stance_ = foot;
  stance_world_ = sole_world;
  blend_ = Pose3::Identity();
  const Pose3 after = torso_world_now();
  // The body settles onto the new stance foot over a moment instead of jumping (compliance).
  blend_ = before * after.inverse();
  blend_remaining_ns_ = to_ns(params_.stance_blend_duration);
}

void WalkingEngine::fall(const std::string& reason) {
  fallen_ = true;
  ++counters_.falls;
  phase_.reset();
  queue_.clear();
  velocity_.reset();
  trajectory_.reset();
  in_trajectory_.assign(in_trajectory_.size(), false);
  status_.reason = reason;
  // The robot lies on its back between its feet, legs stretched.
  const Pose3 stance = stance_world_;
  const Pose3 other = sole_world_now(other_foot(stance_));
  const Eigen::Vector3d middle = 0.5 * (stance.translation() + other.translation());
  fallen_torso_ = pose_from_xyz_rpy(middle.x(), middle.y(), stance.translation().z() + 0.07, 0, -M_PI / 2, yaw_of(stance));
  for (int v : leg_variables_) q_hold_[v] = q_cmd_[v] = 0.0;
  emit(MotionEvent::Kind::fall, "fell: " + reason);
}

void WalkingEngine::refresh_true_joints() {
  q_true_ = q_cmd_ + robot_.joint_offsets;   // servo semantics: true = commanded + offset
  robot_.model.apply_mimic(q_true_);
}

Pose3 WalkingEngine::torso_world_now() const {
  if (fallen_) return fallen_torso_;
  if (fixed_base_) return fixed_torso_;
  const auto& chain = stance_ == Foot::left ? left_to_torso_ : right_to_torso_;
  const Pose3 body = stance_world_ * chain.transform<double>(robot_.model, q_true_);
  if (blend_remaining_ns_ <= 0) return body;
  const double w = smoothstep(to_s(blend_remaining_ns_) / params_.stance_blend_duration);
  return geometry::interpolate(Pose3::Identity(), blend_, w) * body;
}

geometry::Pose2 WalkingEngine::standing_centre() const {
  const double side = stance_ == Foot::right ? 1.0 : -1.0;   // the other foot stands to this side
  const double half = 0.5 * params_.gait.stand_foot_separation;
  return geometry::to_pose2(stance_world_ * pose_from_xyz_rpy(0, side * half, 0, 0, 0, 0));
}

Pose3 WalkingEngine::sole_world_now(Foot foot) const {
  return torso_world_now() * robot_.model.link_pose(foot == Foot::left ? left_sole_ : right_sole_, q_true_);
}

void WalkingEngine::update_body(int64_t dt_ns) {
  refresh_true_joints();
  const Eigen::Matrix3d before = torso_world_.linear();
  blend_remaining_ns_ = std::max<int64_t>(0, blend_remaining_ns_ - dt_ns);
  torso_world_ = torso_world_now();
  if (dt_ns > 0) {
    const Eigen::AngleAxisd turn(torso_world_.linear() * before.transpose());
    angular_velocity_ = turn.axis() * turn.angle() / to_s(dt_ns);
  }
}

Pose3 WalkingEngine::sole_pose(Foot foot) const {
  return torso_world_ * robot_.model.link_pose(foot == Foot::left ? left_sole_ : right_sole_, q_true_);
}

std::vector<Pose3> WalkingEngine::link_poses() const {
  auto poses = robot_.model.link_poses<double>(q_true_);
  for (auto& p : poses) p = torso_world_ * p;
  return poses;
}

void WalkingEngine::check_collisions() {
  std::set<RisingEdgeCounter::Pair> world_pairs, self_pairs;
  if (params_.check_collisions && !fallen_) {
    collision_.place_robot(link_poses());
    contacts_ = collision_.world_contacts();
    self_contacts_ = collision_.self_contacts();
    for (const auto& c : contacts_) world_pairs.insert({c.link, c.object});
    for (const auto& c : self_contacts_) self_pairs.insert({c.link_a, c.link_b});
  } else {
    contacts_.clear();
    self_contacts_.clear();
  }
  for (const auto& [link, object] : world_edges_.update(world_pairs))
    emit(MotionEvent::Kind::collision, link + " collided with " + object);
  for (const auto& [a, b] : self_edges_.update(self_pairs))
    emit(MotionEvent::Kind::self_collision, a + " collided with " + b);
  counters_.world_collisions = world_edges_.count();
  counters_.self_collisions = self_edges_.count();
}

// ============================================================================ reporting

void WalkingEngine::emit(MotionEvent::Kind kind, const std::string& text) {
  MotionEvent e{now_ns_, kind, text};
  last_event_ = e;
  if (events_.size() < kMaxPendingEvents) events_.push_back(std::move(e));
}

std::vector<MotionEvent> WalkingEngine::take_events() {
  std::vector<MotionEvent> out;
  out.swap(events_);
  return out;
}

void WalkingEngine::update_status() {
  status_.stance_foot = stance_;
  status_.steps_queued =
      static_cast<uint32_t>(queue_.size()) + (phase_ && phase_->kind == GaitPhase::Kind::step ? 1u : 0u);
  if (fallen_) status_.state = WalkState::fallen;
  else if (rejected_sticky_) status_.state = WalkState::rejected;
  else if (walking()) status_.state = WalkState::walking;
  else if (trajectory_) status_.state = WalkState::moving_joints;
  else status_.state = ever_commanded_ ? WalkState::done : WalkState::idle;
}

// ============================================================================ names

const char* walk_state_name(WalkState s) {
  switch (s) {
    case WalkState::idle: return "idle";
    case WalkState::walking: return "walking";
    case WalkState::done: return "done";
    case WalkState::rejected: return "rejected";
    case WalkState::fallen: return "fallen";
    case WalkState::moving_joints: return "moving_joints";
  }
  return "?";
}

const char* event_kind_name(MotionEvent::Kind k) {
  switch (k) {
    case MotionEvent::Kind::step_done: return "step_done";
    case MotionEvent::Kind::step_clipped: return "step_clipped";
    case MotionEvent::Kind::collision: return "collision";
    case MotionEvent::Kind::self_collision: return "self_collision";
    case MotionEvent::Kind::fall: return "fall";
    case MotionEvent::Kind::rejected: return "rejected";
    case MotionEvent::Kind::trajectory_done: return "trajectory_done";
  }
  return "?";
}

}  // namespace humanav::sim
