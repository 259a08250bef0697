#pragma once
// Slipping feet: the part of the robot's motion that its joint encoders never see.
//
// While the weight moves onto the foot that just landed, the robot slides a little on the floor
// as a rigid body: its joints stay as commanded, so FK odometry (thesis Appendix B.1) misses it.
// A Nao typically loses part of each stride (it walks shorter than commanded) and turns a bit
// more or less than asked; on top comes random slip. The defaults are calibrated so that FK
// odometry from the encoders drifts like the real Nao of thesis 5.5.2 (15.3 cm and 1.76 deg per
// metre), see docs/walking.md and test/bench/bench_walking_drift.sh.

#include <humanav/sim/walking_types.hpp>

#include <cstdint>
#include <random>

namespace humanav::sim {

struct SlipModel {
  double stride_loss_mean = 0.115;             // share of each step's progress lost by sliding back
  double stride_loss_sigma = 0.03;             // spread of that share between runs (floor, wear; per seed)
  double position_sigma = 0.004;               // random slip per step, along x and y (m)
  double yaw_sigma = 0.45 * M_PI / 180;        // random slip per step (rad)
  double yaw_bias_sigma = 0.06 * M_PI / 180;   // systematic turn per step, drawn once per seed (rad)
  // Special actions (T, step-over, onto, down) are slow, quasi-static motions: they slide this
  // much of what a dynamic walking step does.
  double special_action_factor = 0.2;
  bool enabled = true;
};

/// A planar slip: the landed sole moves by (x, y) in the old stance sole's frame and turns by theta.
struct SlipDeviation {
  double x = 0, y = 0, theta = 0;
};

class FootSlip {
 public:
  FootSlip(SlipModel model, uint64_t seed);
  /// The slip of one step: `step` as executed, `foot_separation` the sideways distance of the
  /// soles standing (only progress beyond standing side by side slides back).
  SlipDeviation draw(const RelativeFootstep& step, double foot_separation);

  double stride_loss() const { return stride_loss_; }
  double yaw_bias() const { return yaw_bias_; }

 private:
  SlipModel model_;
  std::mt19937_64 rng_;
  double stride_loss_ = 0, yaw_bias_ = 0;
};

}  // namespace humanav::sim
