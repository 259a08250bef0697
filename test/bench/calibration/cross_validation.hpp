#pragma once
// The evaluation of thesis 2.3 on a recorded database: 5-fold cross-validation of O_x-select
// (Algorithm 1) against random selection and against a calibration on all training postures,
// the four observability indices, arms and legs on their own, the outlier experiment of 2.3.2
// (Huber vs quadratic), residuals before/after (Fig. 2.7), and what the thesis could not
// measure: every recovered parameter against the simulator's true robot.

#include "database.hpp"

#include <humanav/calibration/evaluation.hpp>
#include <humanav/calibration/observability.hpp>

#include <cmath>
#include <string>
#include <vector>

namespace humanav::calibration::bench {

/// Validation RMSE (px) per selection size, one sample per fold (and repetition).
struct Curve {
  std::string name;
  std::vector<int> sizes;
  std::vector<std::vector<double>> samples;   // [size][fold x repetition]

  void add(int size_index, double value) { samples.at(size_index).push_back(value); }
  double mean(size_t i) const;
  double stddev(size_t i) const;
  double median(size_t i) const;
  int index_of(int size) const;   // -1 if absent
};

struct ChainResiduals {
  std::string end_effector;
  std::vector<Eigen::Vector2d> before, after;   // validation residuals, all folds overlaid
};

struct FoldErrors {
  ParameterErrors all, od_25, od_60;
  double od_60_kappa_sd = 0, od_60_fx_sd = 0;   // Ceres covariance of the O_D 60 solve
};

struct CrossValidationOptions {
  int folds = 5;
  int random_repetitions = 3;
  std::vector<int> sizes{21, 23, 25, 28, 32, 36, 40, 45, 50, 55, 60};
  std::vector<int> part_sizes{14, 17, 21, 25, 30, 40, 50, 60};   // arms (26 parameters) or legs (27)
  std::vector<int> corrupted{0, 2, 4, 6, 8, 10};                  // of 60 (0-16.7 %)
  bool compare_indices = true;
  bool parts = true;
  /// Measurement noise model of every solve and selection (off: the thesis' unweighted (2.6)).
  NoiseModel noise;
  /// Per fold, re-estimate the noise model's variance components from a calibration on all
  /// training postures (estimate_noise_model); `noise` is then the prior.
  bool estimate_noise = true;
  int restarts = 60;   // T of Algorithm 1: the best start set stops changing by ~60 (100 gives the same)
  /// Diagnostics: only the outlier experiment (no curves), and a report per robust solve.
  bool outliers_only = false;
  Loss curve_loss = Loss::huber;   // of the O_x curves and the all-postures reference
  bool diagnose_outliers = false;   // T of Algorithm 1 (node default 10; cheap on a pool of a few hundred)
  uint64_t seed = 1;
  bool progress = true;
};

struct CrossValidationResult {
  int folds = 0;
  std::vector<double> all_rmse;      // per fold: calibrated on every training posture
  Curve od, random;                  // Fig. 2.4 top
  std::vector<Curve> indices;        // Fig. 2.4 bottom: D, A, NAI, E
  Curve arms_od, arms_random, legs_od, legs_random;   // Fig. 2.5
  std::vector<double> arms_all_rmse, legs_all_rmse;
  Curve huber, quadratic;            // Fig. 2.6, sizes = corrupted measurements of 60
  std::vector<ChainResiduals> residuals;   // Fig. 2.7
  std::vector<FoldErrors> errors;    // against the true robot
  std::vector<double> solve_60_cpu_s, select_25_cpu_s;
  std::vector<int> training_sizes;
  /// Detector + encoder error (against the true projection) of the 25 O_D-selected and of all
  /// training observations, per fold: whether the selection favours noisier observations.
  std::vector<double> od_25_truth_rms_px, training_truth_rms_px;
  std::vector<double> od_25_predicted_rms_px, training_predicted_rms_px;   // by the noise model
  std::vector<double> detector_sigma_px, encoder_sigma_deg;   // estimated noise model per fold
  double initial_rmse = 0;           // nominal model on all validation postures
  double final_rmse_60 = 0;          // O_D 60 on validation, all folds pooled
};

/// The detector against the true projection of the marker centre (grading only): how far the
/// detected centres are from where the true robot projects the centre for the encoder readings
/// at rest, and the part of that error that looks like radial distortion (the kappa it would
/// add: radial error = dkappa * fx * r^3 fitted by least squares over r = normalised radius).
struct DetectionErrors {
  double rms_px = 0;
  double mean_x_px = 0, mean_y_px = 0;
  double kappa_equivalent = 0;
  int count = 0;
};
DetectionErrors detection_errors(const CalibrationModel& model, const CalibrationParameters& truth, const Database& db);

/// Runs every experiment; `truth` is the true robot in theta's parameterisation.
CrossValidationResult cross_validate(const CalibrationModel& model, const CalibrationParameters& initial,
                                     const CalibrationParameters& truth, const Database& db,
                                     const CrossValidationOptions& options);

}  // namespace humanav::calibration::bench
