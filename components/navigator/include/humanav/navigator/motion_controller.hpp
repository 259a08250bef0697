#pragma once
// The navigator's control layer: it turns "follow this plan to this goal" into commands for the
// robot's walking controller. Pluggable: PurePursuitController drives control/walk with velocity
// commands (thesis chapter 4). Footstep plans (chapter 5) need stops, head views and replanning
// from where the feet are, which a path follower does not have: FootstepExecutor
// (footstep_executor.hpp) is the navigator's second mode, not a MotionController.

#include <humanav/geometry/se3.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace humanav::navigator {

struct GoalSpec {
  uint32_t id = 0;
  geometry::Pose2 pose;
  double position_tolerance = 0.1;   // m
  double yaw_tolerance = M_PI;       // rad; >= pi: the heading at the goal does not matter
};

/// Omnidirectional walking velocity (m/s, rad/s); all zero stops (control/walk).
struct Velocity {
  double vx = 0, vy = 0, vtheta = 0;
  bool is_stop() const { return vx == 0 && vy == 0 && vtheta == 0; }
};

struct ControlOutput {
  std::optional<Velocity> velocity;                   // send on control/walk
  bool arrived = false;                               // at the goal within its tolerances, stopped
  double distance_to_goal = 0;
};

class MotionController {
 public:
  virtual ~MotionController() = default;
  virtual std::string name() const = 0;
  /// A new plan for `goal` (map frame poses from the robot to the goal); replaces the previous one.
  virtual void follow(const std::vector<geometry::Pose2>& plan, const GoalSpec& goal) = 0;
  /// One control step with the robot's pose at `stamp_ns` (sim time).
  virtual ControlOutput step(int64_t stamp_ns, const geometry::Pose2& robot) = 0;
  /// Stop now (the output carries the stop command).
  virtual ControlOutput halt() = 0;
};

}  // namespace humanav::navigator
