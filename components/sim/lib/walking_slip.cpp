#include <humanav/sim/walking_slip.hpp>

#include <algorithm>

namespace humanav::sim {

FootSlip::FootSlip(SlipModel model, uint64_t seed) : model_(model), rng_(seed ^ 0x51f7a11ceULL) {
  std::normal_distribution<double> unit(0.0, 1.0);
  // Drawn once: how slippery this run's floor is, and which way this robot tends to turn.
  stride_loss_ = std::clamp(model_.stride_loss_mean + model_.stride_loss_sigma * unit(rng_), 0.0, 0.5);
  yaw_bias_ = model_.yaw_bias_sigma * unit(rng_);
}

SlipDeviation FootSlip::draw(const RelativeFootstep& step, double foot_separation) {
  if (!model_.enabled) return {};
  std::normal_distribution<double> unit(0.0, 1.0);
  const auto& d = step.displacement;
  const double side = step.swing_foot == Foot::left ? 1.0 : -1.0;
  // Progress of the step beyond standing side by side: this is what slides back.
  const double progress_x = d.x, progress_y = d.y - side * foot_separation;
  const double scale = step.action == FootstepAction::planar ? 1.0 : model_.special_action_factor;
  SlipDeviation s;
  s.x = scale * (-stride_loss_ * progress_x + model_.position_sigma * unit(rng_));
  s.y = scale * (-stride_loss_ * progress_y + model_.position_sigma * unit(rng_));
  s.theta = scale * (-stride_loss_ * d.theta + yaw_bias_ + model_.yaw_sigma * unit(rng_));
  return s;
}

}  // namespace humanav::sim
