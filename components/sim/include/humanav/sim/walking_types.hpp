#pragma once
// Plain C++ mirrors of the motion messages of idl/control.idl and idl/plan.idl, so that the
// walking engine stays a library without DDS. A node converts field by field.

#include <humanav/geometry/se3.hpp>
#include <humanav/robot/odometry.hpp>
#include <humanav/robot/step_action.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace humanav::sim {

using robot::Foot;
using robot::foot_name;
using robot::other_foot;

/// plan.idl FootstepAction (thesis 5.4), shared with the planner and the navigator.
using FootstepAction = robot::StepAction;
using robot::step_action_name;

/// control.idl RelativeFootstep: where the swing sole lands relative to the stance sole.
struct RelativeFootstep {
  Foot swing_foot = Foot::left;
  geometry::Pose2 displacement;   // swing sole in the stance sole's frame (x forward, y left, theta)
  FootstepAction action = FootstepAction::planar;
  double height = 0.0;            // onto / down: landing height minus stance height (m)
};

/// control.idl FootstepCommand.
struct FootstepCommand {
  uint32_t id = 0;
  bool replace = true;            // drop queued steps first
  std::vector<RelativeFootstep> steps;
};

/// control.idl WalkCommand: omnidirectional velocity (m/s, rad/s in the robot frame); all zero stops.
struct WalkCommand {
  uint32_t id = 0;
  double vx = 0, vy = 0, vtheta = 0;
};

/// control.idl JointTrajectoryPoint / JointTrajectory (positions are servo commands, i.e. what
/// the encoders will read, not the true angles).
struct JointTrajectoryPoint {
  std::vector<double> positions;  // one per joint name (rad; LHand/RHand 0..1)
  int64_t time_from_start_ns = 0;
};
struct JointTrajectory {
  uint32_t id = 0;
  std::vector<std::string> joint_names;
  std::vector<JointTrajectoryPoint> points;
};

/// control.idl WalkState / WalkStatus.
enum class WalkState { idle, walking, done, rejected, fallen, moving_joints };
const char* walk_state_name(WalkState s);

struct WalkStatus {
  uint32_t command_id = 0;
  WalkState state = WalkState::idle;
  uint32_t steps_done = 0;        // steps of the current footstep or walk command completed
  uint32_t steps_queued = 0;      // steps still to do, including the one in progress
  Foot stance_foot = Foot::right;
  std::string reason;             // why a command was rejected or the robot fell
};

/// Whether a command was taken; a rejected command changes nothing.
struct CommandResult {
  bool accepted = true;
  std::string reason;
  static CommandResult ok() { return {}; }
  static CommandResult rejected(std::string why) { return {false, std::move(why)}; }
};

/// A robot link touching a world object (ground truth).
struct Contact {
  std::string link;
  std::string object;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   // world frame
  double depth = 0;                                  // penetration (m)
};

/// Two links of the robot touching that may not.
struct SelfContact {
  std::string link_a, link_b;
};

/// Collisions counted on the rising edge of each (link, object) or (link, link) pair.
struct CollisionCounters {
  uint32_t world_collisions = 0;
  uint32_t self_collisions = 0;
  uint32_t falls = 0;
};

/// Something that happened (for the ground-truth topic and logs), stamped with sim time.
struct MotionEvent {
  enum class Kind { step_done, step_clipped, collision, self_collision, fall, rejected, trajectory_done };
  int64_t stamp_ns = 0;
  Kind kind = Kind::step_done;
  std::string text;
};
const char* event_kind_name(MotionEvent::Kind k);

}  // namespace humanav::sim
