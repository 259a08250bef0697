#pragma once
// The odometry-drift experiment of thesis 5.5.2 on the simulated Nao: seeded straight walks of
// a few metres, comparing FK odometry from the encoders (nominal model, IMU-corrected, Appendix
// B.1) with the ground truth. Shared by test/sim/test_walking_drift.cpp and the walking_drift
// benchmark.

#include <humanav/geometry/se3.hpp>
#include <humanav/sim/true_robot.hpp>
#include <humanav/sim/walking_engine.hpp>

#include <cstdint>
#include <vector>

namespace humanav::bench {

/// Thesis 5.5.2: FK odometry drifted 0.53 m and 6.10 deg over 3.47 m.
constexpr double kThesisDriftCmPerM = 15.3;
constexpr double kThesisDriftDegPerM = 1.76;

struct DriftOptions {
  double distance = 3.0;                  // walk until the odometry has covered this (m)
  double vx = 0.1;                        // forward velocity command (m/s)
  double vtheta = 0.0;                    // turn rate (rad/s): straight-ish by default
  int64_t tick_ns = 10'000'000;           // sim step (100 Hz, the encoder/IMU rate)
  bool use_imu = true;                    // IMU roll/pitch correction of the odometry (B.1)
  sim::WalkingParams walking = fast_walking();
  sim::RobotErrorModel robot_errors;      // TrueRobot::draw defaults (seed replaced per run)

  /// Walking parameters for drift runs: no world to collide with, so no FCL checks.
  static sim::WalkingParams fast_walking() {
    sim::WalkingParams p;
    p.check_collisions = false;
    return p;
  }
};

struct DriftRun {
  uint64_t seed = 0;
  double distance = 0;                    // true path walked by the midpoint of the soles (m)
  double xy_error = 0;                    // final |true - odometry| torso position (m)
  double yaw_error = 0;                   // final |true - odometry| torso yaw (rad)
  double cm_per_m() const { return 100 * xy_error / distance; }
  double deg_per_m() const { return yaw_error * 180 / M_PI / distance; }
  std::vector<geometry::Pose2> truth, odometry;   // torso, one sample per step
};

struct DriftSummary {
  std::vector<DriftRun> runs;
  double mean_cm_per_m = 0, mean_deg_per_m = 0;
  double ratio_cm() const { return mean_cm_per_m / kThesisDriftCmPerM; }
  double ratio_deg() const { return mean_deg_per_m / kThesisDriftDegPerM; }
};

/// One walk of the flat floor world with seed `seed` (true robot, slip, encoders and IMU).
DriftRun run_drift_walk(uint64_t seed, const DriftOptions& options);
/// `runs` walks with seeds first_seed, first_seed + 1, ...
DriftSummary run_drift_statistics(int runs, uint64_t first_seed, const DriftOptions& options);

}  // namespace humanav::bench
