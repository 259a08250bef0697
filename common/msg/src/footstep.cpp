#include <humanav/msg/footstep.hpp>

namespace humanav::msg {

robot::Foot to_foot(humanav_msg_Foot foot) { return foot == humanav_msg_FOOT_LEFT ? robot::Foot::left : robot::Foot::right; }

humanav_msg_Foot to_msg(robot::Foot foot) { return foot == robot::Foot::left ? humanav_msg_FOOT_LEFT : humanav_msg_FOOT_RIGHT; }

std::optional<robot::StepAction> to_step_action(humanav_msg_FootstepAction action) {
  switch (action) {
    case humanav_msg_STEP_PLANAR: return robot::StepAction::planar;
    case humanav_msg_STEP_T: return robot::StepAction::t_step;
    case humanav_msg_STEP_OVER: return robot::StepAction::over;
    case humanav_msg_STEP_ONTO: return robot::StepAction::onto;
    case humanav_msg_STEP_DOWN: return robot::StepAction::down;
  }
  return std::nullopt;
}

humanav_msg_FootstepAction to_msg(robot::StepAction action) {
  switch (action) {
    case robot::StepAction::planar: return humanav_msg_STEP_PLANAR;
    case robot::StepAction::t_step: return humanav_msg_STEP_T;
    case robot::StepAction::over: return humanav_msg_STEP_OVER;
    case robot::StepAction::onto: return humanav_msg_STEP_ONTO;
    case robot::StepAction::down: return humanav_msg_STEP_DOWN;
  }
  return humanav_msg_STEP_PLANAR;
}

}  // namespace humanav::msg
