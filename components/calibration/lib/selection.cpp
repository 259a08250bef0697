#include <humanav/calibration/selection.hpp>

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <numeric>

namespace humanav::calibration {
namespace {

int argmax(const std::vector<double>& values) {
  return values.empty() ? -1 : static_cast<int>(std::max_element(values.begin(), values.end()) - values.begin());
}

std::vector<int> candidates_outside(const SetInformation& info, const Availability& available) {
  std::vector<bool> in_set(available.size(), false);
  for (int q : info.set()) in_set[q] = true;
  std::vector<int> candidates;
  for (size_t q = 0; q < available.size(); ++q)
    if (available[q] && !in_set[q]) candidates.push_back(static_cast<int>(q));
  return candidates;
}

/// The k candidates that raise O_D most: the cheap pre-filter for the spectral indices.
std::vector<int> shortlist_by_od(const SetInformation& info, std::vector<int> candidates, int k) {
  const std::vector<double> od = info.with_each(ObservabilityIndex::D, candidates);
  std::vector<int> order(candidates.size());
  std::iota(order.begin(), order.end(), 0);
  std::partial_sort(order.begin(), order.begin() + k, order.end(), [&](int a, int b) { return od[a] > od[b]; });
  std::vector<int> out;
  for (int i = 0; i < k; ++i) out.push_back(candidates[order[i]]);
  return out;
}

/// argmax_{q in Q \ S} index(S u {q}) (line 2 of Algorithm 2, line 9 of Algorithm 1); -1 if none.
int best_addition(ObservabilityIndex index, const SetInformation& info, const Availability& available,
                  const SearchOptions& options) {
  std::vector<int> candidates = candidates_outside(info, available);
  if (index != ObservabilityIndex::D && options.shortlist > 0 && static_cast<int>(candidates.size()) > options.shortlist)
    candidates = shortlist_by_od(info, std::move(candidates), options.shortlist);
  std::vector<double> scores = info.with_each(index, candidates);
  // A spectral index is 0 for every candidate while the set stays singular: rank by O_D's
  // regularised determinant instead, which rewards filling the unconstrained directions.
  if (index != ObservabilityIndex::D && !scores.empty() && *std::max_element(scores.begin(), scores.end()) <= 0)
    scores = info.with_each(ObservabilityIndex::D, candidates);
  const int best = argmax(scores);
  return best < 0 ? -1 : candidates[best];
}

std::vector<std::vector<int>> available_per_end_effector(const CalibrationModel& model, const std::vector<Posture>& pool,
                                                         const Availability& available) {
  std::vector<std::vector<int>> per(model.end_effectors().size());
  for (size_t q = 0; q < pool.size(); ++q)
    if (available[q]) per[pool[q].end_effector].push_back(static_cast<int>(q));
  return per;
}

/// Largest-remainder apportionment of `count` by `weights`, capped by `capacity`; what a
/// full chain cannot take goes to the others, heaviest first.
std::vector<int> apportion(int count, const std::vector<double>& weights, const std::vector<int>& capacity) {
  const double total = std::accumulate(weights.begin(), weights.end(), 0.0);
  std::vector<int> share(weights.size(), 0);
  if (total <= 0) return share;
  std::vector<std::pair<double, int>> by_remainder, by_weight;
  int given = 0;
  for (size_t e = 0; e < weights.size(); ++e) {
    const double exact = count * weights[e] / total;
    share[e] = std::min(capacity[e], static_cast<int>(exact));
    given += share[e];
    by_remainder.emplace_back(exact - std::floor(exact), static_cast<int>(e));
    by_weight.emplace_back(weights[e], static_cast<int>(e));
  }
  std::sort(by_remainder.rbegin(), by_remainder.rend());
  std::sort(by_weight.rbegin(), by_weight.rend());
  for (const auto& [remainder, e] : by_remainder)
    if (given < count && share[e] < capacity[e]) ++share[e], ++given;
  for (const auto& [weight, e] : by_weight)
    while (given < count && weight > 0 && share[e] < capacity[e]) ++share[e], ++given;
  return share;
}

}  // namespace

std::vector<int> exchange(ObservabilityIndex index, const PoolJacobian& jacobian, std::vector<int> set,
                          const Availability& available, const SearchOptions& options) {
  SetInformation info(jacobian, std::move(set), options.scaling);
  double current = info.index(index);
  for (int swap = 0; swap < options.max_swaps; ++swap) {
    const int added = best_addition(index, info, available, options);   // line 2
    if (added < 0) break;
    info.add(added);                                                      // line 3
    const std::vector<double> without = info.without_each(index);         // line 4 (q in S*)
    const int k = argmax(without);
    const int removed = info.set()[k];
    // Line 6: stop when the best removal is the posture just added. Ties count as no gain so
    // that the index strictly increases and the loop ends.
    if (removed == added || !(without[k] > current * (1.0 + 1e-12))) {
      info.remove(added);
      break;
    }
    info.remove(removed);                                                 // line 5
    current = without[k];
  }
  return info.set();
}

std::vector<int> grow(ObservabilityIndex index, const PoolJacobian& jacobian, std::vector<int> set, int size,
                      const Availability& available, const SearchOptions& options) {
  SetInformation info(jacobian, std::move(set), options.scaling);
  while (static_cast<int>(info.set().size()) < size) {
    const int q = best_addition(index, info, available, options);
    if (q < 0) break;
    info.add(q);
  }
  return info.set();
}

std::vector<int> sample_proportional_to_dof(const CalibrationModel& model, const std::vector<Posture>& pool, int count,
                                            const Availability& available, std::mt19937_64& rng) {
  auto per = available_per_end_effector(model, pool, available);
  std::vector<double> weights;
  std::vector<int> capacity;
  for (size_t e = 0; e < per.size(); ++e) {
    weights.push_back(per[e].empty() ? 0.0 : static_cast<double>(model.end_effectors()[e].chain_variables.size()));
    capacity.push_back(static_cast<int>(per[e].size()));
  }
  const std::vector<int> share = apportion(count, weights, capacity);
  std::vector<int> sample;
  for (size_t e = 0; e < per.size(); ++e) {
    std::shuffle(per[e].begin(), per[e].end(), rng);
    sample.insert(sample.end(), per[e].begin(), per[e].begin() + share[e]);
  }
  return sample;
}

std::vector<int> select_random(int pool_size, int count, uint64_t seed) {
  std::vector<int> all(pool_size);
  std::iota(all.begin(), all.end(), 0);
  std::mt19937_64 rng(seed);
  std::shuffle(all.begin(), all.end(), rng);
  all.resize(std::min(count, pool_size));
  return all;
}

std::vector<int> select_at_fixed_theta(const CalibrationModel& model, const std::vector<Posture>& pool,
                                       const PoolJacobian& jacobian, ObservabilityIndex index, int initial_size,
                                       int size, int restarts, uint64_t seed, const Availability& available,
                                       const SearchOptions& options) {
  std::mt19937_64 rng(seed);
  std::vector<int> best;
  double best_value = -1.0;
  for (int t = 0; t < restarts; ++t) {   // lines 2-6
    std::vector<int> set = sample_proportional_to_dof(model, pool, initial_size, available, rng);
    set = exchange(index, jacobian, std::move(set), available, options);
    const double value = SetInformation(jacobian, set, options.scaling).index(index);
    if (value > best_value) {
      best_value = value;
      best = std::move(set);
    }
  }
  return grow(index, jacobian, std::move(best), size, available, options);
}

namespace {

/// Asks for each posture's measurement once; failures leave the pool (Bad input: skipped
/// with a logged reason, the selection continues).
class Measurements {
 public:
  Measurements(const CalibrationModel& model, const MeasureFn& measure, Availability& available,
               std::vector<SkippedPosture>& skipped)
      : model_(model), measure_(measure), available_(available), skipped_(skipped) {}

  bool measure(int q) {
    if (auto it = taken_.find(q); it != taken_.end()) return true;
    MeasureOutcome outcome = measure_(q);
    std::string failure = outcome.observation ? observation_problem(model_, *outcome.observation) : outcome.failure;
    if (!outcome.observation || !failure.empty()) {
      if (failure.empty()) failure = "measurement failed";
      spdlog::warn("calibration selection: skipping posture {}: {}", q, failure);
      skipped_.push_back({q, failure});
      available_[q] = false;
      return false;
    }
    taken_.emplace(q, std::move(*outcome.observation));
    return true;
  }

  std::vector<Observation> of(const std::vector<int>& set) const {
    std::vector<Observation> out;
    for (int q : set) out.push_back(taken_.at(q));
    return out;
  }

 private:
  const CalibrationModel& model_;
  const MeasureFn& measure_;
  Availability& available_;
  std::vector<SkippedPosture>& skipped_;
  std::map<int, Observation> taken_;
};

}  // namespace

SelectionResult select_postures(const CalibrationModel& model, const std::vector<Posture>& pool,
                                const CalibrationParameters& initial, const SelectionConfig& config,
                                const MeasureFn& measure) {
  const auto start = std::chrono::steady_clock::now();
  SelectionResult result;
  const ParameterSelection& parameters = config.solve.parameters;
  const int initial_size = required_observations(static_cast<int>(active_parameters(model, parameters).size()));
  Availability available(pool.size(), true);
  for (size_t q = 0; q < pool.size(); ++q) available[q] = parameters.uses(model, pool[q].end_effector);
  Measurements measurements(model, measure, available, result.skipped);

  // Lines 1-6: best exchanged start set at the initial theta.
  auto jacobian = std::make_unique<PoolJacobian>(model, initial, pool, parameters, config.solve.noise);
  std::vector<int> set = select_at_fixed_theta(model, pool, *jacobian, config.index, initial_size, initial_size,
                                               config.restarts, config.seed, available, config.search);
  result.initial_index = SetInformation(*jacobian, set, config.search.scaling).index(config.index);
  // Measure it; replace failed postures by the next best ones until ceil(L/2) are measured.
  while (true) {
    std::vector<int> measured;
    for (int q : set)
      if (measurements.measure(q)) measured.push_back(q);
    if (measured.size() == set.size()) break;
    set = grow(config.index, *jacobian, measured, initial_size, available, config.search);
    if (set.size() == measured.size()) break;   // pool exhausted
  }

  // Line 7, then lines 8-11.
  CalibrationResult theta = calibrate(model, measurements.of(set), initial, config.solve);
  ++result.solves;
  while (static_cast<int>(set.size()) < config.target_postures) {
    if (config.reoptimize)
      jacobian = std::make_unique<PoolJacobian>(model, theta.parameters, pool, parameters, config.solve.noise);
    const int q = best_addition(config.index, SetInformation(*jacobian, set, config.search.scaling), available, config.search);
    if (q < 0) {
      spdlog::warn("calibration selection: pool exhausted at {} postures", set.size());
      break;
    }
    if (!measurements.measure(q)) continue;
    set.push_back(q);
    if (config.reoptimize) {
      theta = calibrate(model, measurements.of(set), theta.parameters, config.solve);
      ++result.solves;
    }
  }
  if (!config.reoptimize) {
    theta = calibrate(model, measurements.of(set), theta.parameters, config.solve);
    ++result.solves;
  }
  result.index = SetInformation(*jacobian, set, config.search.scaling).index(config.index);
  result.selected = set;
  result.observations = measurements.of(set);
  result.calibration = std::move(theta);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace humanav::calibration
