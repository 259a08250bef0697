#pragma once
// The calibration database of thesis 2.3, recorded in the simulator through the real path: the
// posture pool of 2.2.1 under the nominal model, each posture commanded as a joint trajectory,
// the robot left to settle (PostureSession: walk status, encoders at rest), the next rendered
// top-camera image taken and its checkerboard detected (observation_from_capture). Nothing is
// projected from the simulator's ground truth; the true robot is only read to grade the result.

#include <humanav/calibration/calibration_model.hpp>
#include <humanav/calibration/optimizer.hpp>
#include <humanav/calibration/pool.hpp>
#include <humanav/calibration/posture_measurement.hpp>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace humanav::sim {
class Simulator;
}

namespace humanav::calibration::bench {

/// One measured posture: the pool posture (its joints replaced by the encoder readings at rest,
/// the only joint values known after the fact) and the observation.
struct Entry {
  Posture posture;
  Observation observation;
};

struct Database {
  uint64_t seed = 0;
  std::vector<Entry> entries;
  std::map<std::string, int> skipped;   // failure reason (first words) -> postures
  int attempted = 0;
  double sim_seconds = 0, wall_seconds = 0;

  std::vector<Observation> observations() const;
  int count(int end_effector) const;
};

struct RecordOptions {
  int postures = 1200;                  // measured postures, shared equally by the end effectors
                                        // (thesis: 3000; 1200 gives Algorithm 1 a pool of 960)
  double pool_reserve = 2.0;            // pool per end effector = reserve x wanted (detections fail)
  MotionConfig motion{2.0, 0.3, 1e-3, true};   // brisk, like the contract test
  SettleConfig settle;
  ObservationCheck check;
  bool progress = true;
  /// Camera-only mode end to end: the images of the first `images` measured hand postures go
  /// to this folder as PNG (empty: none), ordinary photos of a 4 x 3 checkerboard.
  std::string image_folder;
  int images = 40;
};

/// Records the database with the in-process simulator (its seed draws the true robot).
Database record_database(sim::Simulator& simulator, const CalibrationModel& model, const CalibrationParameters& initial,
                         const RecordOptions& options);

/// The first `postures` / (number of end effectors) entries of each end effector, in recording
/// order: a smaller database drawn from the same true robot (a recording of that size would
/// differ only in which pool postures it drew).
Database subsample(const Database& db, int postures, int end_effectors);

/// Plain-text save and load (to re-run the evaluation without recording again).
void save_database(const Database& db, const std::string& path);
Database load_database(const std::string& path, const CalibrationModel& model);

}  // namespace humanav::calibration::bench
