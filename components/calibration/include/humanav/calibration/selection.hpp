#pragma once
// Selection of a locally optimal subset of postures (thesis 2.2.2): Algorithm 2 (exchange)
// and Algorithm 1 (O_D-select, for any observability index): T restarts from ceil(L/2)
// postures drawn in proportion to each chain's degrees of freedom, exchange, keep the best,
// solve for theta, then grow greedily, re-solving theta after every added posture. A
// random-selection baseline for comparison (2.3.1).

#include <humanav/calibration/observability.hpp>
#include <humanav/calibration/optimizer.hpp>

#include <cstdint>
#include <functional>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace humanav::calibration {

struct SearchOptions {
  ColumnScaling scaling = ColumnScaling::pool;
  int max_swaps = 1000;
  /// For the spectral indices (A, NAI, E): evaluate the exact index only on the `shortlist`
  /// candidates that raise O_D most (one eigen-decomposition each instead of one per pool
  /// posture). 0: every candidate. O_D itself is always exact.
  int shortlist = 0;
};

/// Indices of pool postures that may still be chosen (a posture whose measurement failed is
/// taken out of the pool).
using Availability = std::vector<bool>;

/// Algorithm 2: repeatedly add the best posture of the pool and remove the member whose
/// removal leaves the best set, until the two coincide. Never decreases the index.
std::vector<int> exchange(ObservabilityIndex index, const PoolJacobian& jacobian, std::vector<int> set,
                          const Availability& available, const SearchOptions& options = {});

/// Lines 8-10 of Algorithm 1 without re-solving: adds the best posture until |S| = size.
std::vector<int> grow(ObservabilityIndex index, const PoolJacobian& jacobian, std::vector<int> set, int size,
                      const Availability& available, const SearchOptions& options = {});

/// `count` pool postures drawn without replacement, shared among the end effectors in
/// proportion to their chains' degrees of freedom (largest remainder), uniformly within each.
std::vector<int> sample_proportional_to_dof(const CalibrationModel& model, const std::vector<Posture>& pool, int count,
                                            const Availability& available, std::mt19937_64& rng);

/// The baseline: `count` postures uniformly at random from the pool.
std::vector<int> select_random(int pool_size, int count, uint64_t seed);

/// Algorithm 1 at a fixed linearisation point (no measurements): restarts + exchange, then
/// greedy growth to `size`. Used to compare indices and as the first stage of select_postures.
std::vector<int> select_at_fixed_theta(const CalibrationModel& model, const std::vector<Posture>& pool,
                                       const PoolJacobian& jacobian, ObservabilityIndex index, int initial_size,
                                       int size, int restarts, uint64_t seed, const Availability& available,
                                       const SearchOptions& options = {});

/// Result of moving to a posture and detecting its marker.
struct MeasureOutcome {
  std::optional<Observation> observation;
  std::string failure;   // why not (no marker found, not reachable, joint reading missing)

  static MeasureOutcome ok(Observation o) { return {std::move(o), {}}; }
  static MeasureOutcome failed(std::string reason) { return {std::nullopt, std::move(reason)}; }
};
using MeasureFn = std::function<MeasureOutcome(int pool_index)>;

struct SelectionConfig {
  ObservabilityIndex index = ObservabilityIndex::D;
  int target_postures = 25;   // N*
  int restarts = 10;          // T
  uint64_t seed = 1;
  SearchOptions search;
  /// Lines 9-11: re-linearise the pool and re-solve theta after every added posture. Off: the
  /// whole selection uses the initial theta and theta is solved once at the end.
  bool reoptimize = true;
  SolveOptions solve;
};

struct SkippedPosture {
  int pool_index;
  std::string reason;
};

struct SelectionResult {
  std::vector<int> selected;                 // pool indices, in the order they were measured
  std::vector<Observation> observations;     // one per selected posture
  double initial_index = 0;                  // index of the best exchanged start set
  double index = 0;                          // index of the final set at the final theta
  CalibrationResult calibration;             // theta* from the final set
  std::vector<SkippedPosture> skipped;       // measurements that failed
  int solves = 0;
  double seconds = 0;
};

/// Algorithm 1 with measurements: `measure` is asked once per chosen posture; a failed one is
/// logged, dropped from the pool, and the selection continues with the next best posture.
SelectionResult select_postures(const CalibrationModel& model, const std::vector<Posture>& pool,
                                const CalibrationParameters& initial, const SelectionConfig& config,
                                const MeasureFn& measure);

}  // namespace humanav::calibration
