#include "cross_validation.hpp"

#include <humanav/calibration/selection.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <numeric>
#include <random>
#include <tuple>

namespace humanav::calibration::bench {
namespace {

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

Curve make_curve(std::string name, const std::vector<int>& sizes) {
  Curve c{std::move(name), sizes, {}};
  c.samples.resize(sizes.size());
  return c;
}

/// One fold's data: training postures (the pool of the selection) and validation observations.
struct Split {
  std::vector<Posture> pool;
  std::vector<Observation> training, validation;
};

Split split_of(const Database& db, const std::vector<int>& fold_of, int fold, const ParameterSelection& part,
               const CalibrationModel& model) {
  Split s;
  for (size_t i = 0; i < db.entries.size(); ++i) {
    const auto& e = db.entries[i];
    if (!part.uses(model, e.observation.end_effector)) continue;
    if (fold_of[i] == fold) {
      s.validation.push_back(e.observation);
    } else {
      s.pool.push_back(e.posture);
      s.training.push_back(e.observation);
    }
  }
  return s;
}

std::vector<Observation> pick(const std::vector<Observation>& all, const std::vector<int>& indices, size_t count) {
  std::vector<Observation> out;
  for (size_t k = 0; k < std::min(count, indices.size()); ++k) out.push_back(all[indices[k]]);
  return out;
}

SolveOptions solve_options(const NoiseModel& noise, const ParameterSelection& part, Loss loss = Loss::huber) {
  SolveOptions o;
  o.noise = noise;
  o.parameters = part;
  o.loss = loss;
  o.compute_covariance = false;
  return o;
}

/// Validation RMSE of a calibration on `observations`; NaN when it cannot be solved.
double validated(const CalibrationModel& model, const CalibrationParameters& initial,
                 const std::vector<Observation>& observations, const std::vector<Observation>& validation,
                 const SolveOptions& options, CalibrationParameters* estimate = nullptr) {
  try {
    const CalibrationResult fit = calibrate(model, observations, initial, options);
    if (estimate) *estimate = fit.parameters;
    return rmse_px(model, fit.parameters, validation);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "[bench calibration] solve failed: %s\n", e.what());
    return std::nan("");
  }
}

/// Algorithm 1 on the fold's training pool up to the largest size; the measurements are the
/// recorded ones. Returns the pool indices in the order they were added, so that its prefix of
/// length N is the set Algorithm 1 holds at N (the growth is greedy and deterministic).
std::vector<int> select(const CalibrationModel& model, const Split& split, const CalibrationParameters& initial,
                        ObservabilityIndex index, int size, const NoiseModel& noise, const ParameterSelection& part,
                        int restarts, uint64_t seed, double* cpu_seconds = nullptr) {
  SelectionConfig config;
  config.index = index;
  config.target_postures = size;
  config.restarts = restarts;
  config.seed = seed;
  config.solve = solve_options(noise, part);
  const double start = thread_cpu_seconds();
  const SelectionResult r = select_postures(model, split.pool, initial, config,
                                            [&](int q) { return MeasureOutcome::ok(split.training[q]); });
  if (cpu_seconds) *cpu_seconds = thread_cpu_seconds() - start;
  return r.selected;
}

/// The prefixes of an ordered selection, calibrated and validated: one sample per size.
void add_prefix_curve(const CalibrationModel& model, const CalibrationParameters& initial, const Split& split,
                      const std::vector<int>& order, const NoiseModel& noise, const ParameterSelection& part,
                      Curve& curve, Loss curve_loss = Loss::huber) {
  for (size_t s = 0; s < curve.sizes.size(); ++s) {
    if (curve.sizes[s] > static_cast<int>(order.size())) continue;
    curve.add(static_cast<int>(s), validated(model, initial, pick(split.training, order, curve.sizes[s]),
                                             split.validation, solve_options(noise, part, curve_loss)));
  }
}

void add_random_curve(const CalibrationModel& model, const CalibrationParameters& initial, const Split& split,
                      const NoiseModel& noise, const ParameterSelection& part, int repetitions, uint64_t seed,
                      Curve& curve) {
  for (int r = 0; r < repetitions; ++r)
    for (size_t s = 0; s < curve.sizes.size(); ++s) {
      const auto chosen = select_random(static_cast<int>(split.pool.size()), curve.sizes[s], seed + 7919 * r + s);
      curve.add(static_cast<int>(s), validated(model, initial, pick(split.training, chosen, chosen.size()),
                                               split.validation, solve_options(noise, part)));
    }
}

/// 2.3.2: `k` of the observations replaced by uniformly random image points.
std::vector<Observation> corrupted(std::vector<Observation> observations, int k, const camera::Intrinsics& image,
                                   uint64_t seed, std::vector<int>* replaced = nullptr) {
  std::mt19937_64 rng(seed);
  std::vector<int> order(observations.size());
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  std::uniform_real_distribution<double> u(0.0, image.width), v(0.0, image.height);
  for (int i = 0; i < k && i < static_cast<int>(order.size()); ++i) {
    observations[order[i]].pixel = {u(rng), v(rng)};
    if (replaced) replaced->push_back(order[i]);
  }
  return observations;
}

/// RMS distance of the observations from the true robot's projection (grading only).
double truth_rms_px(const CalibrationModel& model, const CalibrationParameters& truth,
                    const std::vector<Observation>& observations) {
  double squared = 0;
  for (const auto& o : observations) squared += (o.pixel - predict(model, truth, o.end_effector, o.joints)).squaredNorm();
  return std::sqrt(squared / std::max<size_t>(observations.size(), 1));
}

/// --diagnose-outliers: what a robust solve of a corrupted set did. Rejections against the
/// replaced observations, the Huber cost (final b, whitened as the solve) at the estimate and at
/// the truth, and a solve from the truth: a lower cost at the truth means a local minimum.
void diagnose_robust_solve(const CalibrationModel& model, const CalibrationParameters& initial,
                           const CalibrationParameters& truth, const std::vector<Observation>& noisy,
                           const std::vector<int>& replaced, const std::vector<Observation>& validation,
                           const SolveOptions& options, int fold, int k) {
  const CalibrationResult fit = calibrate(model, noisy, initial, options);
  const CalibrationResult from_truth = calibrate(model, noisy, truth, options);
  int true_rejections = 0, false_rejections = 0;
  for (const auto& s : fit.skipped)
    (std::find(replaced.begin(), replaced.end(), s.index) != replaced.end() ? true_rejections : false_rejections)++;
  std::vector<int> all(noisy.size());
  std::iota(all.begin(), all.end(), 0);
  std::vector<Eigen::Matrix2d> covariances;
  for (const auto& ob : noisy)
    covariances.push_back(measurement_covariance(model, initial, ob.end_effector, ob.joints, options.noise).total());
  const double reference = reference_variance(covariances);
  auto huber_cost = [&](const CalibrationParameters& p, double b) {
    double cost = 0;
    for (size_t i = 0; i < noisy.size(); ++i) {
      const Eigen::Vector2d e = (options.noise.enabled ? whitener(covariances[i], reference) : Eigen::Matrix2d::Identity()) *
                                (noisy[i].pixel - predict(model, p, noisy[i].end_effector, noisy[i].joints));
      cost += e.norm() <= b ? e.squaredNorm() : 2 * b * e.norm() - b * b;
    }
    return cost;
  };
  for (int stage = 0; stage < 3; ++stage) {
    SolveOptions staged = options;
    staged.reject_outliers_sigmas = 0;
    staged.adapt_huber_scale = stage == 2;
    const CalibrationParameters& start = stage == 1 ? truth : initial;
    const CalibrationResult f = calibrate(model, noisy, start, staged);
    std::vector<double> replaced_residuals, worst_inliers;
    const auto e = residuals(model, f.parameters, noisy);
    for (size_t i = 0; i < noisy.size(); ++i)
      (std::find(replaced.begin(), replaced.end(), static_cast<int>(i)) != replaced.end() ? replaced_residuals
                                                                                          : worst_inliers)
          .push_back(e[i].norm());
    std::sort(replaced_residuals.begin(), replaced_residuals.end());
    std::sort(worst_inliers.rbegin(), worst_inliers.rend());
    std::fprintf(stderr, "[diagnose]   %s: validation %.3f px, b %.2f, Huber cost (b = 1) %.1f; smallest replaced residuals",
                 stage == 0 ? "b = 1 fixed, no rejection" : stage == 1 ? "same from the truth" : "adaptive b, no rejection",
                 rmse_px(model, f.parameters, validation), f.huber_scale_px, huber_cost(f.parameters, 1.0));
    for (size_t i = 0; i < std::min<size_t>(3, replaced_residuals.size()); ++i) std::fprintf(stderr, " %.1f", replaced_residuals[i]);
    std::fprintf(stderr, "; largest inlier residuals");
    for (size_t i = 0; i < std::min<size_t>(3, worst_inliers.size()); ++i) std::fprintf(stderr, " %.2f", worst_inliers[i]);
    std::fprintf(stderr, "\n");
  }
  std::fprintf(stderr,
               "[diagnose] fold %d, %d of %zu replaced: validation %.3f px (from the truth %.3f px), rejected %d "
               "replaced + %d others, b %.3f px, %d iterations, %s\n"
               "[diagnose]   Huber cost with b = 1 px: estimate %.1f, truth %.1f, from the truth %.1f; with b = %.3f: "
               "%.1f / %.1f / %.1f\n",
               fold + 1, k, noisy.size(), rmse_px(model, fit.parameters, validation),
               rmse_px(model, from_truth.parameters, validation), true_rejections, false_rejections, fit.huber_scale_px,
               fit.iterations, fit.termination.c_str(), huber_cost(fit.parameters, 1.0), huber_cost(truth, 1.0),
               huber_cost(from_truth.parameters, 1.0), fit.huber_scale_px, huber_cost(fit.parameters, fit.huber_scale_px),
               huber_cost(truth, fit.huber_scale_px), huber_cost(from_truth.parameters, fit.huber_scale_px));
}

/// sqrt(mean tr Sigma_i) of the noise model over the observations (what it expects of them).
double predicted_rms_px(const CalibrationModel& model, const CalibrationParameters& theta,
                        const std::vector<Observation>& observations, const NoiseModel& noise) {
  if (!noise.enabled) return std::nan("");
  double sum = 0;
  for (const auto& o : observations) sum += measurement_covariance(model, theta, o.end_effector, o.joints, noise).total().trace();
  return std::sqrt(sum / std::max<size_t>(observations.size(), 1));
}

void log(const CrossValidationOptions& o, const char* what, int fold, double seconds) {
  if (o.progress) std::fprintf(stderr, "[bench calibration] fold %d: %s (%.0f s)\n", fold + 1, what, seconds);
}

}  // namespace

DetectionErrors detection_errors(const CalibrationModel& model, const CalibrationParameters& truth, const Database& db) {
  DetectionErrors d;
  const camera::Intrinsics& k = truth.intrinsics;
  double squared = 0, numerator = 0, denominator = 0;
  for (const auto& entry : db.entries) {
    const Observation& o = entry.observation;
    const Eigen::Vector2d e = o.pixel - predict(model, truth, o.end_effector, o.joints);
    squared += e.squaredNorm();
    d.mean_x_px += e.x(), d.mean_y_px += e.y();
    const Eigen::Vector2d offset((o.pixel.x() - k.cx) / k.fx, (o.pixel.y() - k.cy) / k.fy);
    const double r = offset.norm();
    if (r < 1e-6) continue;
    const double radial = e.dot(offset / r);
    const double basis = k.fx * r * r * r;   // d pixel / d kappa along the radius
    numerator += radial * basis;
    denominator += basis * basis;
    ++d.count;
  }
  const double n = std::max<size_t>(db.entries.size(), 1);
  d.rms_px = std::sqrt(squared / n);
  d.mean_x_px /= n, d.mean_y_px /= n;
  d.kappa_equivalent = denominator > 0 ? numerator / denominator : 0;
  return d;
}

double Curve::mean(size_t i) const {
  double sum = 0;
  int n = 0;
  for (double v : samples[i])
    if (std::isfinite(v)) sum += v, ++n;
  return n ? sum / n : std::nan("");
}

double Curve::stddev(size_t i) const {
  const double m = mean(i);
  double sum = 0;
  int n = 0;
  for (double v : samples[i])
    if (std::isfinite(v)) sum += (v - m) * (v - m), ++n;
  return n > 1 ? std::sqrt(sum / (n - 1)) : 0.0;
}

double Curve::median(size_t i) const {
  std::vector<double> v;
  for (double x : samples[i])
    if (std::isfinite(x)) v.push_back(x);
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

int Curve::index_of(int size) const {
  const auto it = std::find(sizes.begin(), sizes.end(), size);
  return it == sizes.end() ? -1 : static_cast<int>(it - sizes.begin());
}

CrossValidationResult cross_validate(const CalibrationModel& model, const CalibrationParameters& initial,
                                     const CalibrationParameters& truth, const Database& db,
                                     const CrossValidationOptions& o) {
  CrossValidationResult r;
  r.folds = o.folds;
  r.od = make_curve("O_D-select", o.sizes);
  r.random = make_curve("random", o.sizes);
  for (auto index : {ObservabilityIndex::D, ObservabilityIndex::A, ObservabilityIndex::NAI, ObservabilityIndex::E})
    r.indices.push_back(make_curve("O_" + to_string(index) + "-select", o.sizes));
  r.arms_od = make_curve("arms O_D-select", o.part_sizes);
  r.arms_random = make_curve("arms random", o.part_sizes);
  r.legs_od = make_curve("legs O_D-select", o.part_sizes);
  r.legs_random = make_curve("legs random", o.part_sizes);
  r.huber = make_curve("Huber", o.corrupted);
  r.quadratic = make_curve("quadratic", o.corrupted);
  for (const auto& e : model.end_effectors()) r.residuals.push_back({e.name, {}, {}});

  // Folds: a seeded shuffle of the database, dealt round-robin.
  std::vector<int> order(db.entries.size()), fold_of(db.entries.size());
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), std::mt19937_64(o.seed));
  for (size_t k = 0; k < order.size(); ++k) fold_of[order[k]] = static_cast<int>(k % o.folds);

  const ParameterSelection whole;
  const ParameterSelection arms = ParameterSelection::only({"l_hand", "r_hand"});
  const ParameterSelection legs = ParameterSelection::only({"l_foot", "r_foot"});
  double squared_before = 0, squared_after = 0;
  size_t validated_count = 0;
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };

  for (int f = 0; f < o.folds; ++f) {
    const uint64_t seed = o.seed * 1000 + f;
    const Split split = split_of(db, fold_of, f, whole, model);
    r.training_sizes.push_back(static_cast<int>(split.training.size()));
    FoldErrors errors;

    // The noise model of this fold: the prior's variance components re-estimated by maximum
    // likelihood from a calibration on all training postures (the recorded database).
    NoiseModel noise = o.noise;
    if (o.estimate_noise && noise.enabled) {
      const CalibrationResult fit = calibrate(model, split.training, initial, solve_options(noise, whole));
      std::vector<int> eefs;
      std::vector<robot::JointVector<double>> joints;
      for (int i : fit.used) eefs.push_back(split.training[i].end_effector), joints.push_back(split.training[i].joints);
      noise = estimate_noise_model(model, fit.parameters, eefs, joints, fit.residuals, fit.num_parameters(), noise);
      r.detector_sigma_px.push_back(noise.detector_sigma_px);
      r.encoder_sigma_deg.push_back(noise.encoder_sigma_rad * 180.0 / M_PI);
      if (o.progress)
        std::fprintf(stderr, "[bench calibration] fold %d: noise model detector %.3f px, encoder %.4f deg\n", f + 1,
                     noise.detector_sigma_px, noise.encoder_sigma_rad * 180.0 / M_PI);
    }

    // Fig. 2.6: k of the 60 O_D-selected measurements corrupted, solved with the Huber loss and
    // (unless `with_quadratic` is false: NaN) with the quadratic one.
    const auto outlier_experiment = [&](const auto& od_60, bool with_quadratic) {
      for (size_t k = 0; k < o.corrupted.size(); ++k) {
        std::vector<int> replaced;
        const auto noisy = corrupted(od_60, o.corrupted[k], initial.intrinsics, seed + 31 * k, &replaced);
        if (o.diagnose_outliers && o.corrupted[k] > 0)
          diagnose_robust_solve(model, initial, truth, noisy, replaced, split.validation,
                                solve_options(noise, whole, Loss::huber), f, o.corrupted[k]);
        r.huber.add(static_cast<int>(k), validated(model, initial, noisy, split.validation, solve_options(noise, whole, Loss::huber)));
        r.quadratic.add(static_cast<int>(k),
                        with_quadratic ? validated(model, initial, noisy, split.validation, solve_options(noise, whole, Loss::quadratic))
                                       : std::nan(""));
      }
    };

    // Everything: the reference of the 1.5x target.
    CalibrationParameters estimate;
    if (o.outliers_only) {   // diagnostic: only the O_D 60 set and the outlier experiment
      outlier_experiment(pick(split.training, select(model, split, initial, ObservabilityIndex::D, 60, noise, whole,
                                                     o.restarts, seed), 60), false);
      log(o, "outliers only", f, elapsed());
      continue;
    }
    r.all_rmse.push_back(
        validated(model, initial, split.training, split.validation, solve_options(noise, whole, o.curve_loss), &estimate));
    errors.all = parameter_errors(model, estimate, truth);
    log(o, "all training postures", f, elapsed());

    // O_D-select and the other indices (Fig. 2.4).
    const int largest = *std::max_element(o.sizes.begin(), o.sizes.end());
    std::vector<int> od_order;
    for (size_t i = 0; i < r.indices.size(); ++i) {
      if (i > 0 && !o.compare_indices) break;
      const auto index = *parse_observability_index(r.indices[i].name.substr(2, r.indices[i].name.find('-') - 2));
      const auto chosen = select(model, split, initial, index, largest, noise, whole, o.restarts, seed);
      add_prefix_curve(model, initial, split, chosen, noise, whole, r.indices[i], o.curve_loss);
      if (i == 0) od_order = chosen;
      log(o, r.indices[i].name.c_str(), f, elapsed());
    }
    add_random_curve(model, initial, split, noise, whole, o.random_repetitions, seed, r.random);
    log(o, "random", f, elapsed());

    // Parameter errors and the timing targets with the O_D sets.
    double cpu = 0;
    select(model, split, initial, ObservabilityIndex::D, 25, noise, whole, o.restarts, seed, &cpu);
    r.select_25_cpu_s.push_back(cpu);
    validated(model, initial, pick(split.training, od_order, 25), split.validation, solve_options(noise, whole), &estimate);
    errors.od_25 = parameter_errors(model, estimate, truth);
    r.od_25_truth_rms_px.push_back(truth_rms_px(model, truth, pick(split.training, od_order, 25)));
    r.training_truth_rms_px.push_back(truth_rms_px(model, truth, split.training));
    r.od_25_predicted_rms_px.push_back(predicted_rms_px(model, estimate, pick(split.training, od_order, 25), noise));
    r.training_predicted_rms_px.push_back(predicted_rms_px(model, estimate, split.training, noise));
    const auto od_60 = pick(split.training, od_order, 60);
    cpu = thread_cpu_seconds();
    const CalibrationResult fit_60 = calibrate(model, od_60, initial, solve_options(noise, whole));
    r.solve_60_cpu_s.push_back(thread_cpu_seconds() - cpu);
    SolveOptions with_covariance = solve_options(noise, whole);
    with_covariance.compute_covariance = true;
    const CalibrationResult fit_60_covariance = calibrate(model, od_60, initial, with_covariance);
    errors.od_60_kappa_sd = fit_60_covariance.stddev("kappa");
    errors.od_60_fx_sd = fit_60_covariance.stddev("fx");
    errors.od_60 = parameter_errors(model, fit_60.parameters, truth);
    r.errors.push_back(errors);

    // Fig. 2.7: validation residuals before and after.
    const auto before = residuals(model, initial, split.validation);
    const auto after = residuals(model, fit_60.parameters, split.validation);
    for (size_t i = 0; i < split.validation.size(); ++i) {
      auto& chain = r.residuals[split.validation[i].end_effector];
      chain.before.push_back(before[i]);
      chain.after.push_back(after[i]);
      squared_before += before[i].squaredNorm();
      squared_after += after[i].squaredNorm();
    }
    validated_count += split.validation.size();

    outlier_experiment(od_60, true);
    log(o, "outliers", f, elapsed());

    // Fig. 2.5: arms and legs on their own.
    if (o.parts) {
      for (auto [part, od, random, all] : {std::tuple{&arms, &r.arms_od, &r.arms_random, &r.arms_all_rmse},
                                           std::tuple{&legs, &r.legs_od, &r.legs_random, &r.legs_all_rmse}}) {
        const Split s = split_of(db, fold_of, f, *part, model);
        all->push_back(validated(model, initial, s.training, s.validation, solve_options(noise, *part)));
        const int part_largest = *std::max_element(o.part_sizes.begin(), o.part_sizes.end());
        add_prefix_curve(model, initial, s,
                         select(model, s, initial, ObservabilityIndex::D, part_largest, noise, *part, o.restarts, seed),
                         noise, *part, *od);
        add_random_curve(model, initial, s, noise, *part, o.random_repetitions, seed, *random);
      }
      log(o, "arms and legs", f, elapsed());
    }
  }
  r.od.samples = r.indices[0].samples;
  r.initial_rmse = std::sqrt(squared_before / std::max<size_t>(validated_count, 1));
  r.final_rmse_60 = std::sqrt(squared_after / std::max<size_t>(validated_count, 1));
  return r;
}

}  // namespace humanav::calibration::bench
