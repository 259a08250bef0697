#pragma once
// What the walking controller accepts (thesis 5.4, shared/reference/nao.md): limits of each
// footstep action, the order of special actions, velocity limits, and the foot-collision
// clipping the Nao's controller applies to steps whose footprints would touch.
//
// Limits are stated for a LEFT swing foot relative to the right stance foot (y to the left,
// "outward"); a right swing foot is checked mirrored: (x, -y, -theta).

#include <humanav/robot/step_limits.hpp>
#include <humanav/sim/walking_types.hpp>

#include <optional>
#include <string>

namespace humanav::sim {

// Step ranges and the footprint are the robot's (common/robot step_limits), shared with the
// footstep planner.
using robot::Footprint;
using robot::StepRange;

struct ControllerLimits {
  // The Nao controller's ranges (one definition: common/robot step_limits.hpp).
  StepRange planar = robot::NaoStepLimits{}.planar;
  StepRange t_step = robot::NaoStepLimits{}.t_step;
  StepRange over = robot::NaoStepLimits{}.over;
  StepRange onto = robot::NaoStepLimits{}.onto;
  StepRange down = robot::NaoStepLimits{}.down;
  double height_tolerance = 0.005;   // heights this small on level actions are treated as 0 (map noise)
  // Velocity walking (Appendix B: up to 10 cm/s).
  double max_speed = 0.10, max_backward_speed = 0.06, max_lateral_speed = 0.05, max_turn_rate = 0.4;
  Footprint footprint;
  // The clipping keeps the footprints this far apart (m): a margin for the joint offsets of a real
  // robot, which the controller does not know. With 1 mm, turning steps of 6 of 20 drawn robots
  // (1.2 deg per joint) touched feet in the air; with 8 mm none did
  // (Collisions.TurningWalksOfDrawnRobotsKeepTheirFeetApart).
  double foot_clearance = 0.008;

  const StepRange& range(FootstepAction a) const;
};

/// The step in the outward convention (mirrored for a right swing foot).
geometry::Pose2 outward(const RelativeFootstep& step);

/// Why `step` is outside the controller's limits, or nullopt if it is within them.
/// `previous` is the action of the step before it (special actions need a T-step first).
std::optional<std::string> step_limit_violation(const RelativeFootstep& step, std::optional<FootstepAction> previous,
                                                const ControllerLimits& limits);

/// Whether the swing footprint at `step` overlaps the stance footprint (grown by clearance).
bool footprints_overlap(const RelativeFootstep& step, const ControllerLimits& limits);

/// Foot-collision clipping: moves the swing foot outward until the footprints are apart.
/// nullopt if that would leave the action's lateral range.
std::optional<RelativeFootstep> clip_foot_collision(const RelativeFootstep& step, const ControllerLimits& limits);

/// Clamps a velocity command to the controller's limits.
WalkCommand clamp_velocity(const WalkCommand& command, const ControllerLimits& limits);

/// The next planar step of a velocity walk with step period `step_duration`: the leading foot
/// opens sideways / turns, the trailing one closes (like NAOqi's omnidirectional walk).
RelativeFootstep velocity_step(const WalkCommand& velocity, Foot swing, double step_duration,
                               double foot_separation, const ControllerLimits& limits);

}  // namespace humanav::sim
