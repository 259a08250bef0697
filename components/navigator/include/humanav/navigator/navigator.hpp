#pragma once
// The navigator as a state machine without DDS: it takes a goal, waits for the planner's path,
// has its MotionController follow it, follows each new path the planner publishes for the goal
// (a replan: the old one became invalid), stops while the planner finds no path and gives up
// after a while, stops at the goal and reports NavigationStatus. Its clock is the stamps of the
// poses it is given (sim time).

#include <humanav/navigator/motion_controller.hpp>

#include <memory>
#include <optional>
#include <string>

namespace humanav::navigator {

enum class NavState { idle, planning, executing, replanning, succeeded, failed };
const char* nav_state_name(NavState s);

enum class PlanOutcome { found, no_path, goal_rejected };

struct NavigatorOptions {
  int64_t control_period_ns = 200'000'000;     // 5 Hz commands (the walk takes 0.55 s per step)
  int64_t pose_timeout_ns = 1'500'000'000;     // no localization estimate this long: stop and wait
  int64_t plan_timeout_ns = 15'000'000'000;    // no answer from the planner this long: fail
  int64_t blocked_timeout_ns = 60'000'000'000; // no path this long: fail
  int64_t status_period_ns = 1'000'000'000;    // status also while nothing changes
};

std::string validate(const NavigatorOptions& options);

struct Status {
  uint32_t goal_id = 0;
  NavState state = NavState::idle;
  uint32_t replans = 0;
  double distance_to_goal = 0;
  std::string reason;
};

/// What the node sends after an event.
struct Output {
  std::optional<Status> status;
  ControlOutput control;
};

class Navigator {
 public:
  Navigator(const NavigatorOptions& options, std::unique_ptr<MotionController> controller);

  /// A new goal (replaces the current one); `invalid` non-empty: refused with that reason.
  Output on_goal(const GoalSpec& goal, const std::string& invalid = "");
  /// The planner's answer for goal `goal_id`.
  Output on_plan(uint32_t goal_id, PlanOutcome outcome, const std::vector<geometry::Pose2>& poses,
                 const std::string& reason);
  /// The robot's pose at `stamp_ns` and the stamp of the newest localization estimate it rests on.
  Output on_pose(int64_t stamp_ns, const geometry::Pose2& robot, int64_t estimate_stamp_ns);
  /// The walking controller stopped for good (fallen, command rejected).
  Output on_walk_failure(const std::string& reason);

  const Status& status() const { return status_; }
  MotionController& controller() { return *controller_; }

 private:
  Output set_state(NavState state, std::string reason, Output out = {});
  bool active() const;

  /// A plan for a goal the navigator has not received yet (planner and navigator both subscribe
  /// nav/goal; the planner's answer may arrive first). Applied when that goal comes.
  struct EarlyPlan {
    uint32_t goal_id;
    PlanOutcome outcome;
    std::vector<geometry::Pose2> poses;
    std::string reason;
  };

  NavigatorOptions options_;
  std::unique_ptr<MotionController> controller_;
  std::optional<EarlyPlan> early_plan_;
  Status status_;
  GoalSpec goal_;
  std::vector<geometry::Pose2> plan_;
  int64_t now_ns_ = 0, state_since_ns_ = -1, last_control_ns_ = -1, last_status_ns_ = -1;
  bool plans_received_ = false, pose_stale_ = false;
};

}  // namespace humanav::navigator
