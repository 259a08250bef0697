#include <humanav/navigator/navigator.hpp>

#include <cmath>

namespace humanav::navigator {

const char* nav_state_name(NavState s) {
  switch (s) {
    case NavState::idle: return "idle";
    case NavState::planning: return "planning";
    case NavState::executing: return "executing";
    case NavState::replanning: return "replanning";
    case NavState::succeeded: return "succeeded";
    case NavState::failed: return "failed";
  }
  return "?";
}

std::string validate(const NavigatorOptions& o) {
  if (o.control_period_ns <= 0 || o.pose_timeout_ns <= 0 || o.plan_timeout_ns <= 0 || o.blocked_timeout_ns <= 0 ||
      o.status_period_ns <= 0)
    return "periods and timeouts must be positive";
  return "";
}

Navigator::Navigator(const NavigatorOptions& options, std::unique_ptr<MotionController> controller)
    : options_(options), controller_(std::move(controller)) {}

bool Navigator::active() const {
  return status_.state == NavState::planning || status_.state == NavState::executing ||
         status_.state == NavState::replanning;
}

Output Navigator::set_state(NavState state, std::string reason, Output out) {
  status_.state = state;
  status_.reason = std::move(reason);
  state_since_ns_ = now_ns_;
  last_status_ns_ = now_ns_;
  out.status = status_;
  return out;
}

Output Navigator::on_goal(const GoalSpec& goal, const std::string& invalid) {
  Output out;
  if (active()) out.control = controller_->halt();
  goal_ = goal;
  status_ = Status{};
  status_.goal_id = goal.id;
  plans_received_ = false;
  if (!invalid.empty()) return set_state(NavState::failed, "goal refused: " + invalid, out);
  out = set_state(NavState::planning, "", out);
  if (early_plan_ && early_plan_->goal_id == goal.id) {
    const EarlyPlan p = std::move(*early_plan_);
    early_plan_.reset();
    Output answer = on_plan(p.goal_id, p.outcome, p.poses, p.reason);
    if (!answer.control.velocity) answer.control = out.control;
    return answer;
  }
  return out;
}

Output Navigator::on_plan(uint32_t goal_id, PlanOutcome outcome, const std::vector<geometry::Pose2>& poses,
                          const std::string& reason) {
  if (goal_id != goal_.id && (goal_id > goal_.id || status_.state == NavState::idle)) {
    early_plan_ = EarlyPlan{goal_id, outcome, poses, reason};   // its goal is still on the way
    return {};
  }
  if (goal_id != goal_.id || !active()) return {};
  switch (outcome) {
    case PlanOutcome::goal_rejected:
      return set_state(NavState::failed, "planner rejected the goal: " + reason, {std::nullopt, controller_->halt()});
    case PlanOutcome::no_path:
      // Stop and wait: the planner tries again at each map update.
      return set_state(NavState::replanning, "no path: " + reason, {std::nullopt, controller_->halt()});
    case PlanOutcome::found: {
      if (plans_received_) ++status_.replans;
      plans_received_ = true;
      plan_ = poses;
      controller_->follow(plan_, goal_);
      return set_state(NavState::executing, "");
    }
  }
  return {};
}

Output Navigator::on_pose(int64_t stamp_ns, const geometry::Pose2& robot, int64_t estimate_stamp_ns) {
  Output out;
  now_ns_ = stamp_ns;
  if (state_since_ns_ < 0) state_since_ns_ = stamp_ns;
  status_.distance_to_goal = std::hypot(goal_.pose.x - robot.x, goal_.pose.y - robot.y);
  if (!active()) return out;
  const int64_t in_state = stamp_ns - state_since_ns_;
  if (status_.state == NavState::planning && in_state > options_.plan_timeout_ns)
    return set_state(NavState::failed, "no answer from the planner", {std::nullopt, controller_->halt()});
  if (status_.state == NavState::replanning && in_state > options_.blocked_timeout_ns)
    return set_state(NavState::failed, "no path for " + std::to_string(options_.blocked_timeout_ns / 1'000'000'000) +
                                           " s: " + status_.reason,
                     {std::nullopt, controller_->halt()});

  if (status_.state == NavState::executing &&
      (last_control_ns_ < 0 || stamp_ns - last_control_ns_ >= options_.control_period_ns)) {
    last_control_ns_ = stamp_ns;
    const bool stale = stamp_ns - estimate_stamp_ns > options_.pose_timeout_ns;
    if (stale) {
      // Without localization the pose drifts with odometry: stand still until estimates return.
      if (!pose_stale_) out.control = controller_->halt();
      pose_stale_ = true;
    } else {
      if (pose_stale_) controller_->follow(plan_, goal_);   // resume on the current path
      pose_stale_ = false;
      out.control = controller_->step(stamp_ns, robot);
      status_.distance_to_goal = out.control.distance_to_goal;
      if (out.control.arrived) return set_state(NavState::succeeded, "", out);
    }
  }
  if (last_status_ns_ < 0 || stamp_ns - last_status_ns_ >= options_.status_period_ns) {
    last_status_ns_ = stamp_ns;
    out.status = status_;
    if (pose_stale_) out.status->reason = "waiting for localization";
  }
  return out;
}

Output Navigator::on_walk_failure(const std::string& reason) {
  if (!active()) return {};
  return set_state(NavState::failed, "walking stopped: " + reason, {std::nullopt, controller_->halt()});
}

}  // namespace humanav::navigator
