#pragma once
// Feet and footstep actions: common.idl Foot and plan.idl FootstepAction <-> robot::Foot and
// robot::StepAction (the walking controller, the footstep planner and the navigator share them).

#include <humanav/msg/types.hpp>
#include <humanav/robot/odometry.hpp>
#include <humanav/robot/step_action.hpp>

#include <optional>

namespace humanav::msg {

robot::Foot to_foot(humanav_msg_Foot foot);
humanav_msg_Foot to_msg(robot::Foot foot);
/// nullopt for a value outside the IDL enum (a sender with another IDL).
std::optional<robot::StepAction> to_step_action(humanav_msg_FootstepAction action);
humanav_msg_FootstepAction to_msg(robot::StepAction action);

}  // namespace humanav::msg
