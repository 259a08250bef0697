#include <humanav/navigator/footstep_executor.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace humanav::navigator {

using geometry::Pose2;

namespace {

constexpr double kDeg = 180 / M_PI;
constexpr size_t kStepsPerSpecialAction = 2;   // lead and trail (thesis 5.4)


using robot::format_cm;

/// The step in the controller's outward convention (a right swing foot mirrored).
Pose2 outward(Foot swing, const Pose2& d) { return swing == Foot::left ? d : Pose2{d.x, -d.y, -d.theta}; }

/// `outward` moved into `range` (planar part), the nearest admissible step.
Pose2 clamped(const robot::StepRange& r, const Pose2& outward) {
  Pose2 p = outward;
  p.x = std::clamp(p.x, r.x_min, r.x_max);
  p.y = std::clamp(p.y, r.y_min, r.y_max);
  if (r.mirror_theta && p.theta < 0) p.theta = -std::clamp(-p.theta, r.theta_min, r.theta_max);
  else p.theta = std::clamp(p.theta, r.theta_min, r.theta_max);
  return p;
}

bool is_special(StepAction a) { return a == StepAction::over || a == StepAction::onto || a == StepAction::down; }

}  // namespace

Pose2 Feet::centre() const {
  const double heading = std::atan2(std::sin(left.theta) + std::sin(right.theta), std::cos(left.theta) + std::cos(right.theta));
  return {0.5 * (left.x + right.x), 0.5 * (left.y + right.y), heading};
}

std::string validate(const FootstepExecutorOptions& o) {
  if (o.steps_per_stop < 1) return "steps_per_stop must be >= 1";
  if (!(o.max_turn_per_stop > 0)) return "max_turn_per_stop must be positive";
  if (!(o.view_yaw > 0 && o.view_yaw < M_PI / 2)) return "view_yaw must be in (0, 90) deg";
  if (!(o.max_look_yaw >= 0 && o.max_look_yaw + o.view_yaw < 2.0)) return "max_look_yaw + view_yaw must stay within the head's yaw range (2.0 rad)";
  for (double t : {o.settle_s, o.turn_s, o.hold_s, o.sweep_s, o.return_s, o.update_timeout_s, o.plan_timeout_s, o.plan_retry_s, o.walk_timeout_s})
    if (!(t > 0)) return "times must be positive";
  if (!(o.max_deviation > 0 && o.max_special_deviation > 0)) return "tolerances must be positive";
  if (!(o.separation > 0.08 && o.separation < 0.2)) return "separation must be in (0.08, 0.2) m";
  if (!(o.waypoint_distance >= 0)) return "waypoint_distance must be >= 0";
  if (o.max_plan_failures < 1) return "max_plan_failures must be >= 1";
  if (!(o.near_head_pitch >= -38.5 * M_PI / 180 && o.near_head_pitch <= 29.5 * M_PI / 180))
    return "near_head_pitch must be within the head's range [-38.5, 29.5] deg";
  if (!(o.raised_head_pitch >= -38.5 * M_PI / 180 && o.raised_head_pitch <= o.head_pitch))
    return "raised_head_pitch must be within the head's range (>= -38.5 deg) and not below head_pitch";
  if (!(o.raise_above > 0) || !(o.raise_reach >= 0)) return "raise_above must be positive and raise_reach >= 0";
  if (o.max_rejections < 1) return "max_rejections must be at least 1";
  if (!(o.max_travel_look_yaw >= 0 && o.max_travel_look_yaw + o.view_yaw < 2.0))
    return "max_travel_look_yaw + view_yaw must stay within the head's yaw range (2.0 rad)";
  if (!(o.travel_look_distance > 0) || !(o.sideways_bearing > 0)) return "travel_look_distance and sideways_bearing must be positive";
  if (!(o.max_view_turn_per_stop > 0) || !(o.alternate_max_turn >= 0))
    return "max_view_turn_per_stop must be positive and alternate_max_turn >= 0";
  return "";
}

FootstepExecutor::FootstepExecutor(const FootstepExecutorOptions& options) : options_(options), schedule_(options) {
  views_.pitch = options.head_pitch;
}

bool FootstepExecutor::active() const {
  return status_.state == NavState::planning || status_.state == NavState::executing || status_.state == NavState::replanning;
}

ExecutorOutput FootstepExecutor::set_state(NavState s, std::string reason, ExecutorOutput out) {
  status_.state = s;
  status_.reason = std::move(reason);
  if (feet_) {
    const Pose2 c = feet_->centre();
    status_.distance_to_goal = std::hypot(goal_.pose.x - c.x, goal_.pose.y - c.y);
  }
  out.status = status_;
  return out;
}

ExecutorOutput FootstepExecutor::fail(const std::string& why, ExecutorOutput out) {
  phase_ = Phase::done;
  have_plan_ = false;
  return set_state(NavState::failed, why, std::move(out));
}

HeadCommand FootstepExecutor::head(double yaw, double seconds) { return {++command_id_, yaw, views_.pitch, seconds}; }

StopViews ViewSchedule::next(bool tall_obstacle, double heading) {
  const auto& o = options_;
  StopViews v;
  v.turned = looked_before_ ? geometry::normalize_angle(heading - last_heading_) : 0;
  last_heading_ = heading;
  const bool keep = o.alternate_raised_views && looked_before_ && std::abs(v.turned) > o.alternate_max_turn;
  v.kept_for_turn = keep && !tall_obstacle;
  v.alternating = o.alternate_raised_views && (keep ? raised_last_ : !raised_last_);
  v.raised = raised_last_ = tall_obstacle || v.alternating;
  v.pitch = v.raised ? o.raised_head_pitch : o.head_pitch;
  v.both_pitches = v.alternating && !looked_before_ && !o.near_views;
  looked_before_ = true;
  if (o.near_views) v.second_pitch = o.near_head_pitch;
  else if (v.both_pitches) v.second_pitch = o.head_pitch;
  return v;
}

// Stand (settle), look left, hold, sweep right, hold; with a second pitch tilt there, hold,
// sweep left, hold; look back at the centre.
std::vector<LookMotion> look_motions(const FootstepExecutorOptions& o, double centre_yaw, const StopViews& v) {
  const double left = centre_yaw + o.view_yaw, right = centre_yaw - o.view_yaw;
  std::vector<LookMotion> m{{o.settle_s, left, v.pitch, o.turn_s}};
  m.push_back({m.back().at + o.turn_s + o.hold_s, right, v.pitch, o.sweep_s});
  if (v.second_pitch) {
    m.push_back({m.back().at + o.sweep_s + o.hold_s, right, *v.second_pitch, o.turn_s});
    m.push_back({m.back().at + o.turn_s + o.hold_s, left, *v.second_pitch, o.sweep_s});
  }
  m.push_back({m.back().at + m.back().seconds + o.hold_s, centre_yaw, v.pitch, o.return_s});
  return m;
}

ExecutorOutput FootstepExecutor::on_goal(const GoalSpec& goal, const std::string& invalid) {
  goal_ = goal;
  status_ = Status{};
  status_.goal_id = goal.id;
  have_plan_ = false;
  plan_.clear();
  next_ = 0;
  plan_failures_ = unusable_plans_ = rejections_ = 0;
  waypoint_.reset();
  unanswered_since_ns_ = -1;
  invalidated_.clear();
  if (!invalid.empty()) return fail("goal refused: " + invalid);
  if (phase_ == Phase::walking)   // the running chunk finishes first; then the new goal is planned
    return set_state(NavState::planning, "finishing the current steps");
  return start_looking(set_state(NavState::planning, "looking at the terrain"));
}

ExecutorOutput FootstepExecutor::start_looking(ExecutorOutput out) {
  phase_ = Phase::looking;
  phase_since_ns_ = now_ns_;
  look_stage_ = 0;
  look_yaw_ = limited_view_turn(look_centre());
  // Raised views while a tall obstacle is beside the path, at every stop or alternating with low
  // ones that keep the floor near the feet in view (thesis 5.5).
  const auto tall = schedule_.tall_obstacle_counts() ? tall_obstacle_ahead() : std::nullopt;
  // Elsewhere every other stop raised too (alternate_raised_views): the far walls and objects in
  // those views fix the heading that treads and open floor leave to odometry.
  views_ = schedule_.next(tall.has_value(), feet_ ? feet_->centre().theta : 0);
  if (views_.both_pitches)
    out.notes.push_back("raised and low views at this first stop (every other stop raised from here on)");
  else if (views_.kept_for_turn)
    out.notes.push_back("the last stop's head pitch again: the body turned " + std::to_string(static_cast<int>(std::lround(views_.turned * 180 / M_PI))) +
                        " deg since it");
  else if (views_.alternating && !tall) out.notes.push_back("raised views at this stop (every other stop)");
  if (tall) {
    char text[200];
    std::snprintf(text, sizeof text,
                  "an obstacle beside the path is higher than the robot steps (%.3f m at (%.2f, %.2f), the landings near it at "
                  "most %.3f m): raised views at this stop",
                  tall->height, tall->x, tall->y, tall->landing);
    out.notes.push_back(text);
  }
  return out;
}

/// `look_yaw` (relative to the body), turned back so that the views' centre in the plan frame
/// moves at most max_view_turn_per_stop from the last stop's; remembers the centre.
double FootstepExecutor::limited_view_turn(double look_yaw) {
  const double heading = feet_ ? feet_->centre().theta : 0, limit = options_.max_view_turn_per_stop;
  if (last_view_heading_) {
    const double turn = geometry::normalize_angle(heading + look_yaw - *last_view_heading_);
    if (std::abs(turn) > limit)
      look_yaw = std::clamp(geometry::normalize_angle(*last_view_heading_ + std::copysign(limit, turn) - heading),
                            -options_.max_travel_look_yaw, options_.max_travel_look_yaw);
  }
  last_view_heading_ = heading + look_yaw;
  return look_yaw;
}

/// One past the last of the plan's next landings within look_ahead of the feet's centre.
size_t FootstepExecutor::look_ahead_end() const {
  const Pose2 c = feet_->centre();
  size_t i = next_;
  while (i < plan_.size() && std::hypot(plan_[i].pose.x - c.x, plan_[i].pose.y - c.y) <= options_.look_ahead) ++i;
  return i;
}

/// A known cell within raise_reach of planned landings (within look_ahead) that is raise_above
/// higher than the highest of those landings: something the body passes beside, not on. (Steps
/// the plan climbs are near landings on the tread below them, so they raise nothing.) Landings
/// on cells not seen yet take the stance height (unknown is free, 5.5): a tread seen beyond
/// such a landing is no obstacle beside the path (clutter_steps: two raised, refused stops per
/// run before the first step), so they are not compared with.
std::optional<TallCell> FootstepExecutor::tall_obstacle_ahead() const {
  if (!feet_ || !map_ || !have_plan_ || next_ >= plan_.size()) return std::nullopt;
  std::vector<const PlanStep*> near;
  for (size_t i = next_, end = look_ahead_end(); i < end; ++i)
    if (map_->height_at(plan_[i].pose.x, plan_[i].pose.y)) near.push_back(&plan_[i]);
  const double step = 2 * map_->resolution, r = options_.raise_reach;
  const auto highest_landing_near = [&](double x, double y) {
    double top = -INFINITY;
    for (const PlanStep* s : near)
      if (std::abs(s->pose.x - x) <= r && std::abs(s->pose.y - y) <= r) top = std::max(top, s->z);
    return top;
  };
  for (const PlanStep* s : near)
    for (double y = s->pose.y - r; y <= s->pose.y + r; y += step)
      for (double x = s->pose.x - r; x <= s->pose.x + r; x += step)
        if (const auto h = map_->height_at(x, y); h && *h > s->z + options_.raise_above && *h > highest_landing_near(x, y) + options_.raise_above)
          return TallCell{x, y, *h, highest_landing_near(x, y)};
  return std::nullopt;
}

void FootstepExecutor::on_heightmap(int64_t stamp_ns, std::shared_ptr<const grid::HeightGrid> map) {
  map_ = std::move(map);
  map_ns_ = std::max(map_ns_, stamp_ns);
}

/// Thesis 5.5: "the robot actively looks in direction of the next unknown area along the path".
/// The bearing (from the feet's centre, relative to their heading) of the first planned landing
/// within look_ahead whose footprint centre is an unknown heightmap cell. When all are known and
/// the plan goes sideways (a passage, its wall right ahead and inside the camera's minimum range),
/// the views look along the way instead; else straight ahead.
double FootstepExecutor::look_centre() const {
  if (!feet_ || !have_plan_) return 0;
  const Pose2 c = feet_->centre();
  const auto bearing_of = [&](const Pose2& p) { return geometry::normalize_angle(std::atan2(p.y - c.y, p.x - c.x) - c.theta); };
  std::optional<double> travel;
  for (size_t i = next_, end = look_ahead_end(); i < end; ++i) {
    const Pose2& p = plan_[i].pose;
    if (!travel && std::hypot(p.x - c.x, p.y - c.y) >= options_.travel_look_distance) travel = bearing_of(p);
    if (map_ && map_->height_at(p.x, p.y)) continue;   // known (cells off the map count as unknown)
    if (map_) return std::clamp(bearing_of(p), -options_.max_look_yaw, options_.max_look_yaw);
  }
  if (travel && std::abs(*travel) >= options_.sideways_bearing)
    return std::clamp(*travel, -options_.max_travel_look_yaw, options_.max_travel_look_yaw);
  return 0;
}

ExecutorOutput FootstepExecutor::tick(int64_t now_ns) {
  now_ns_ = now_ns;
  ExecutorOutput out;
  if (!active()) return out;
  const double in_phase = 1e-9 * static_cast<double>(now_ns - phase_since_ns_);
  const auto& o = options_;
  switch (phase_) {
    case Phase::looking: {
      const auto motions = look_motions();
      const size_t stage = static_cast<size_t>(look_stage_);
      if (stage < motions.size() && in_phase >= motions[stage].at) {
        const LookMotion& m = motions[stage];
        out.head = HeadCommand{++command_id_, m.yaw, m.pitch, m.seconds};
        ++look_stage_;
      } else if (stage == motions.size() && in_phase >= motions.back().at + motions.back().seconds) {
        phase_ = Phase::awaiting_update;
      }
      return out;
    }
    case Phase::awaiting_update: {
      // The stop's last combined cloud is stamped at its last view, after that view's motion
      // began; the heightmap integrates it after depth_odometry's pose for it.
      const auto motions = look_motions();
      const int64_t last_view = phase_since_ns_ + static_cast<int64_t>(1e9 * motions[motions.size() - 2].at);
      const bool measured = measurement_ns_ >= last_view && map_ns_ >= measurement_ns_;
      const double waited = in_phase - (motions.back().at + motions.back().seconds);
      if (!measured && waited < o.update_timeout_s) return out;
      if (!measured)
        out.notes.push_back("no depth_odometry pose and heightmap from the views of this stop within " +
                            std::to_string(o.update_timeout_s).substr(0, 3) + " s: going on with odometry and the last map");
      return decide(std::move(out));
    }
    case Phase::requesting:
      if (1e-9 * static_cast<double>(now_ns_ - unanswered_since_ns_) > o.plan_timeout_s)
        return fail("no footstep plan within " + std::to_string(static_cast<int>(o.plan_timeout_s)) + " s");
      if (1e-9 * static_cast<double>(now_ns_ - request_sent_ns_) >= o.plan_retry_s) {
        // A planner that started after this stop missed the request (plan/footstep_goal is
        // volatile) and the stop's depth_odometry pose it plans from: a new stop gives it both.
        out.notes.push_back("no answer to plan request " + std::to_string(pending_request_) + " within " +
                            std::to_string(static_cast<int>(o.plan_retry_s)) +
                            " s: looking again, then asking again (is footstep_planner running?)");
        return start_looking(set_state(status_.state, "no answer from the footstep planner: looking again", std::move(out)));
      }
      return out;
    case Phase::walking:
      if (in_phase > o.walk_timeout_s) return fail("the walking controller did not finish the steps within " +
                                                   std::to_string(static_cast<int>(o.walk_timeout_s)) + " s");
      return out;
    case Phase::idle:
    case Phase::done:
      return out;
  }
  return out;
}

bool FootstepExecutor::at_goal() const {
  if (!feet_) return false;
  const Pose2 c = feet_->centre();
  return std::hypot(goal_.pose.x - c.x, goal_.pose.y - c.y) <= goal_.position_tolerance &&
         (goal_.yaw_tolerance >= M_PI || std::abs(geometry::normalize_angle(c.theta - goal_.pose.theta)) <= goal_.yaw_tolerance);
}

/// Why the rest of the plan cannot be executed from where the feet are (nullopt: it can).
std::optional<std::string> FootstepExecutor::why_replan() const {
  if (!have_plan_) return std::string("no plan yet");
  // From the T posture only the special action can follow (5.4), and a new plan starts from feet
  // side by side: the special action goes on (send_chunk re-aims its lead), and an invalidation
  // of the plan is acted on after it.
  if (in_t_posture()) return std::nullopt;
  if (!invalidated_.empty()) return invalidated_;
  if (next_ == 0) return std::nullopt;   // the plan starts from the feet as they stood when it was asked for
  const PlanStep& next = plan_[next_];
  const PlanStep& last = plan_[next_ - 1];
  if (feet_->stance != last.foot) return std::string("the ") + robot::foot_name(feet_->stance) + " foot stands, the plan expected the " +
                                         robot::foot_name(last.foot);
  if (next.foot == last.foot) return std::string("the plan swings the stance foot");
  const Pose2 actual = feet_->sole(last.foot);
  const double off = std::hypot(actual.x - last.pose.x, actual.y - last.pose.y);
  const double yaw = std::abs(geometry::normalize_angle(actual.theta - last.pose.theta));
  // Before a T-step, or a special action straight from a planar stance, the stance must be where
  // the plan put it: the special motion's swept volume was checked from there (5.3.3).
  const bool special = next.action == StepAction::t_step || is_special(next.action);
  const double max_off = special ? options_.max_special_deviation : options_.max_deviation;
  const double max_yaw = special ? options_.max_special_deviation_yaw : options_.max_deviation_yaw;
  if (off > max_off || yaw > max_yaw)
    return "the " + std::string(robot::foot_name(last.foot)) + " sole is " + format_cm(off) + " and " +
           std::to_string(static_cast<int>(std::lround(yaw * kDeg))) + " deg from its planned pose (before a " +
           step_action_name(next.action) + " at most " + format_cm(max_off) + ")";
  return std::nullopt;
}

ExecutorOutput FootstepExecutor::decide(ExecutorOutput out) {
  if (!feet_) return fail("the feet's poses are unknown (no odometry)", std::move(out));
  if (at_goal()) {
    phase_ = Phase::done;
    out.head = head(0, options_.return_s);
    return set_state(NavState::succeeded, "", std::move(out));
  }
  if (have_plan_ && next_ >= plan_.size()) {
    const Pose2 c = feet_->centre();
    const std::string away = format_cm(std::hypot(goal_.pose.x - c.x, goal_.pose.y - c.y));
    invalidated_ = (waypoint_ ? "the waypoint is reached, the goal is " : "the plan is done but the goal is ") + away + " away";
    waypoint_.reset();
  }
  const auto why = why_replan();
  if (!why) return send_chunk(std::move(out));
  if (have_plan_) {
    out.notes.push_back("planning again: " + *why);
    ++status_.replans;
  }
  have_plan_ = false;
  invalidated_.clear();
  // Feet apart are no reason for a squaring step: the planner plans from them as they stand
  // (a squaring step was checked by nobody; in the passage its arm swing touched the wall).
  return request_plan(std::move(out));
}

std::optional<GoalSpec> FootstepExecutor::waypoint_toward_goal() const {
  if (!feet_ || !(options_.waypoint_distance > 0)) return std::nullopt;
  const Pose2 c = feet_->centre();
  const double dx = goal_.pose.x - c.x, dy = goal_.pose.y - c.y, d = std::hypot(dx, dy);
  if (d <= options_.waypoint_distance + goal_.position_tolerance) return std::nullopt;
  GoalSpec w = goal_;
  const double share = options_.waypoint_distance / d;
  w.pose = {c.x + share * dx, c.y + share * dy, std::atan2(dy, dx)};
  w.yaw_tolerance = M_PI;   // any heading: the plan to the goal turns as it needs
  return w;
}

ExecutorOutput FootstepExecutor::request_plan(ExecutorOutput out) {
  phase_ = Phase::requesting;
  phase_since_ns_ = now_ns_;
  pending_request_ = ++request_id_;
  request_sent_ns_ = now_ns_;
  if (unanswered_since_ns_ < 0) unanswered_since_ns_ = now_ns_;
  const GoalSpec& target = waypoint_ ? *waypoint_ : goal_;
  out.request = PlanRequest{pending_request_, target.pose, target.position_tolerance, target.yaw_tolerance};
  return set_state(status_.replans > 0 ? NavState::replanning : NavState::planning, "waiting for the footstep plan", std::move(out));
}

ExecutorOutput FootstepExecutor::send_chunk(ExecutorOutput out, bool as_planned) {
  // A chunk: up to steps_per_stop planar steps (fewer while turning: max_turn_per_stop), a
  // T-step alone, or one special action (lead + trail). A special action always starts a chunk,
  // i.e. follows a stop with views: its lead is aimed from the stance sole as depth_odometry has
  // just measured it against the map, because the bar or step leaves about a centimetre either
  // side and a T-step lands a centimetre and a few degrees off its plan (slip, which FK odometry
  // cannot see).
  size_t end = next_ + 1;
  if (is_special(plan_[next_].action)) {
    while (end < plan_.size() && end - next_ < kStepsPerSpecialAction && is_special(plan_[end].action)) ++end;
  } else if (plan_[next_].action == StepAction::planar) {
    // The views turn with the body: its heading, the soles' mean, after step i against now.
    const double heading = feet_->centre().theta;
    const auto turn_after = [&](size_t i) {
      Feet after = *feet_;
      (plan_[i].foot == Foot::left ? after.left : after.right) = plan_[i].pose;
      (plan_[i - 1].foot == Foot::left ? after.left : after.right) = plan_[i - 1].pose;
      return std::abs(geometry::normalize_angle(after.centre().theta - heading));
    };
    while (end < plan_.size() && end - next_ < static_cast<size_t>(options_.steps_per_stop) &&
           plan_[end].action == StepAction::planar && turn_after(end) <= options_.max_turn_per_stop)
      ++end;
  }
  FootstepCommandOut cmd;
  bool reaimed = is_special(plan_[next_].action) && !as_planned;
  for (size_t i = next_; i < end; ++i) {
    const PlanStep& s = plan_[i];
    // The first step is aimed from the measured stance sole at the planned landing (slip does
    // not accumulate); the others follow the plan's relative geometry.
    const Pose2 from = i == next_ && !as_planned ? feet_->sole(robot::other_foot(s.foot)) : plan_[i - 1].pose;
    FootstepOut f{s.foot, geometry::relative(from, s.pose), s.action, s.height};
    if (i == next_ && !as_planned) {
      const robot::StepRange& range = s.action == StepAction::planar ? options_.limits.planar
                                      : s.action == StepAction::t_step ? options_.limits.t_step
                                      : s.action == StepAction::over   ? options_.limits.over
                                      : s.action == StepAction::onto   ? options_.limits.onto
                                                                       : options_.limits.down;
      if (auto bad = robot::step_range_violation(range, outward(s.foot, f.displacement))) {
        // Aim as close as the controller allows. A planar step mid-plan always can; a special
        // action (or the plan's first step) needing more than max_limit_clamp beyond the limits
        // no longer fits the feet.
        const Pose2 wanted = outward(s.foot, f.displacement), inside = clamped(range, wanted);
        const bool small = std::hypot(wanted.x - inside.x, wanted.y - inside.y) <= options_.max_limit_clamp &&
                           std::abs(wanted.theta - inside.theta) <= 2 * options_.max_limit_clamp;
        if (!small && in_t_posture()) {
          // The measured T stance is too far off to re-aim from (more likely a jump of the
          // measurement than of the foot): the special action as planned relative to the T.
          f.displacement = geometry::relative(plan_[next_ - 1].pose, s.pose);
          reaimed = false;
          out.notes.push_back("the measured T stance is off its plan beyond the " + std::string(step_action_name(s.action)) +
                              "'s limits (" + *bad + "): the planned relative step instead");
        } else if (!small && (s.action != StepAction::planar || next_ == 0)) {
          invalidated_ = "the corrected " + std::string(step_action_name(s.action)) + " is outside the controller's limits: " + *bad;
          // The same feet get the same plan again (a start the planner had to shift): no loop.
          if (next_ == 0 && ++unusable_plans_ >= options_.max_plan_failures)
            return fail("no usable footstep plan: " + invalidated_ + " (" + std::to_string(unusable_plans_) + " plans)", std::move(out));
          return decide(std::move(out));
        } else {
          f.displacement = outward(s.foot, inside);   // the mirror is its own inverse
        }
      }
    }
    cmd.steps.push_back(f);
  }
  unusable_plans_ = 0;
  chunk_id_ = cmd.id = ++command_id_;
  chunk_steps_ = cmd.steps.size();
  chunk_begin_ = next_;
  chunk_reaimed_ = reaimed;
  next_ = end;
  out.footsteps = std::move(cmd);
  phase_ = Phase::walking;
  phase_since_ns_ = now_ns_;
  return set_state(NavState::executing, "", std::move(out));
}

ExecutorOutput FootstepExecutor::on_plan(uint32_t request_id, std::vector<PlanStep> steps, const std::string& reason, bool found) {
  if (!active() || request_id == 0 || request_id > request_id_) return {};
  if (request_id != pending_request_ || phase_ != Phase::requesting) {
    // An answer nobody waits for: the planner replanned on its own because a heightmap update
    // invalidated the plan of this request (5.5). Its start is where the robot stood then; the
    // executor replans from the feet at the next stop.
    if (request_id == request_id_ && have_plan_)
      invalidated_ = !found ? "the heightmap update invalidates the plan" : "the planner replaced the plan after a heightmap update";
    return {};
  }
  ExecutorOutput out;
  unanswered_since_ns_ = -1;
  if (found && steps.empty() && waypoint_) {   // at the waypoint already: on to the goal
    waypoint_.reset();
    return request_plan(std::move(out));
  }
  if (found && steps.empty()) {   // the planner finds the robot within the goal's tolerance
    phase_ = Phase::done;
    out.head = head(0, options_.return_s);
    return set_state(NavState::succeeded, "", std::move(out));
  }
  if (steps.empty()) {
    const std::string why = "no footstep plan" + (reason.empty() ? std::string() : ": " + reason);
    // Far terrain is mapped coarsely (depth noise grows with d^2): a slot 1.2 m away, its floor
    // mapped with 6-8 mm bumps, refused every step (clutter_course, 25 Dec). Closer, the views map it finely.
    if (!waypoint_ && (waypoint_ = waypoint_toward_goal())) {
      out.notes.push_back(why + "; planning to a waypoint " + format_cm(options_.waypoint_distance) + " toward the goal first");
      return request_plan(std::move(out));
    }
    ++plan_failures_;
    if (plan_failures_ >= options_.max_plan_failures) return fail(why + " (" + std::to_string(plan_failures_) + " attempts)");
    out.notes.push_back(why + "; looking again");
    return start_looking(set_state(NavState::replanning, why, std::move(out)));
  }
  if (!feet_) return fail("the feet's poses are unknown (no odometry)");
  plan_failures_ = 0;
  plan_ = std::move(steps);
  next_ = 0;
  have_plan_ = true;
  invalidated_.clear();
  return send_chunk(std::move(out));
}

ExecutorOutput FootstepExecutor::on_walk_status(uint32_t command_id, Walk state, uint32_t steps_done, const std::string& reason) {
  if (!active()) return {};
  if (state == Walk::fallen) return fail("the robot fell");
  if (phase_ != Phase::walking || command_id != chunk_id_) return {};
  if (state == Walk::rejected && chunk_reaimed_ && chunk_begin_ > 0) {
    // The re-aimed lead left the legs' reach at some instant of the motion although its landing
    // is within the step limits (the controller checks the whole swing over the obstacle). The
    // step as planned relative to the T is the action the planner's inverse heightmaps animated
    // with the same controller: it goes instead, once.
    next_ = chunk_begin_;
    ExecutorOutput out;
    out.notes.push_back("the walking controller rejected the re-aimed " + std::string(step_action_name(plan_[next_].action)) +
                        " (" + reason + "): the planned relative step instead");
    return send_chunk(std::move(out), true);
  }
  const bool from_t = chunk_begin_ > 0 && plan_[chunk_begin_ - 1].action == StepAction::t_step;
  if (state == Walk::rejected && !from_t && ++rejections_ < options_.max_rejections) {
    // The controller found the chunk beyond the legs' reach from the state it is in (clutter_bar
    // seed 1 in CI: the planar step right after a step-over, "not reachable by the legs at 0% of
    // the motion, sole off by 7.2 cm"). Nothing moved: look again and plan from the feet.
    next_ = chunk_begin_;
    invalidated_ = "the walking controller rejected the steps (" + reason + ")";
    return start_looking(ExecutorOutput{});
  }
  if (state == Walk::rejected) return fail("footsteps rejected by the walking controller: " + reason);
  if (state != Walk::done || steps_done < chunk_steps_) return {};
  rejections_ = 0;
  return start_looking(ExecutorOutput{});
}

}  // namespace humanav::navigator
