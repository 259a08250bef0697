#pragma once
// The Nao's footstep actions (thesis 5.4): one enum for the walking controller (sim), the footstep
// planner and the navigator, converted to plan.idl's FootstepAction in common/msg (footstep.hpp).

#include <cstdint>

namespace humanav::robot {

enum class StepAction : uint8_t {
  planar,   // one of the walking controller's steps (the 12 reference steps and everything within its limits)
  t_step,   // swing foot turned by 90 degrees: the preparation of step-over / step-onto / step-down
  over,     // step over an obstacle up to 6 cm high and 6 cm wide (after a T-step)
  onto,     // onto an object: height = landing height relative to the stance sole
  down,     // down from an object: height as for onto
};

/// "planar", "T-step", "step-over", "step-onto", "step-down".
constexpr const char* step_action_name(StepAction a) {
  switch (a) {
    case StepAction::planar: return "planar";
    case StepAction::t_step: return "T-step";
    case StepAction::over: return "step-over";
    case StepAction::onto: return "step-onto";
    case StepAction::down: return "step-down";
  }
  return "?";
}

}  // namespace humanav::robot
