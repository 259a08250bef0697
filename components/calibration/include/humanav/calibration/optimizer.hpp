#pragma once
// Least-squares calibration (thesis 2.5-2.21) with Ceres: one reprojection residual per
// observed marker centre, automatic differentiation through the templated forward kinematics,
// Levenberg-Marquardt, and the Huber kernel (2.20/2.21) or the plain quadratic loss (2.6).

#include <humanav/calibration/calibration_model.hpp>
#include <humanav/calibration/noise_model.hpp>

#include <Eigen/Core>

#include <stdexcept>
#include <string>
#include <vector>

namespace humanav::calibration {

/// One camera observation of a marker (z_hat_i, q_hat_i of 2.7).
struct Observation {
  int end_effector = -1;
  robot::JointVector<double> joints;   // encoder readings of every robot variable; NaN = missing
  Eigen::Vector2d pixel{0, 0};         // detected marker centre
};

enum class Loss { quadratic, huber };

struct SolveOptions {
  Loss loss = Loss::huber;
  /// b of (2.21) in pixels: residuals up to b count quadratically, larger ones linearly, so a
  /// false detection (anywhere in the image, typically 100+ px off) pulls with force b
  /// instead of its full error. Robustness therefore needs b near the inliers' noise, not
  /// near the outliers': 1 px is the sub-pixel accuracy of a checkerboard centre plus encoder
  /// quantisation (~0.5-0.8 px on the Nao), i.e. ~1.345 sigma, Huber's classic tuning (and
  /// g2o's default kernel width, which the thesis used). With 0.3 px noise and 10/60
  /// outliers a fixed b = 5 px validates 3x worse than b = 1 px (see docs/calibration.md).
  double huber_scale_px = 1.0;
  /// b should follow the actual noise (a real Nao keeps ~5 px of unmodelled error): after the
  /// first solve, b = sigma, the inliers' per-axis noise from the MAD of the residuals (robust
  /// to < 50 % outliers, corrected for the fitted degrees of freedom), clamped to [min, max],
  /// and solve again if it moved by more than 25 % (at most three solves). The first solve
  /// with a small b is the robust one (nearly L1), so sigma comes from clean residuals. b =
  /// sigma rather than the textbook 1.345 sigma or 2 sigma: on the synthetic Nao (10/60
  /// outliers) it is the only factor that recovers from any starting b (0.3-5 px) and it costs
  /// nothing on clean data. Off: b stays huber_scale_px, exactly (2.21).
  bool adapt_huber_scale = true;
  double min_huber_scale_px = 0.25;
  double max_huber_scale_px = 10.0;
  /// Huber only: data snooping (Baarda) after the robust solve. The observation with the
  /// largest standardised residual t_i = sqrt(e_i^T (I - H_ii)^-1 e_i) / sigma (whitened e_i,
  /// H_ii its block of the hat matrix, sigma the inliers' noise from the MAD) is dropped if t_i >
  /// reject_outliers_sigmas and |e_i| > min_reject_px, theta is solved again, and so on. Huber
  /// bounds an outlier's pull to b but never removes it: with few redundant equations a handful
  /// of gross ones bend theta, and the Huber minimum itself is then wrong (docs/calibration.md).
  /// One at a time because a bent fit's largest residual is an outlier while the inliers it bent
  /// come back. 8: a Gaussian inlier never gets there. 0: off, exactly (2.20)/(2.21).
  double reject_outliers_sigmas = 8.0;
  double min_reject_px = 1.0;
  /// Weighted least squares: each residual whitened by its predicted covariance (detector +
  /// encoder readings through J_q, noise_model.hpp), evaluated at the initial theta. Huber's b,
  /// the MAD and the rejection threshold then apply to the whitened residuals, which are in
  /// pixels of an average observation. `noise.enabled = false`: the thesis' unweighted (2.6).
  NoiseModel noise;
  ParameterSelection parameters;   // what is estimated (e.g. arms only); the rest stays fixed
  int max_iterations = 100;
  bool compute_covariance = true;
};

struct SkippedObservation {
  int index;            // into the observations passed in
  std::string reason;
};

struct CalibrationResult {
  CalibrationParameters parameters;
  double initial_rmse_px = 0;
  double rmse_px = 0;                      // sqrt(mean ||e_i||^2) over the used observations
  std::vector<int> used;                   // indices of the observations used
  std::vector<Eigen::Vector2d> residuals;  // observed - predicted, per used observation (2.7)
  std::vector<SkippedObservation> skipped;
  std::vector<std::string> parameter_names;   // the estimated parameters, order of `covariance`
  /// Covariance of the estimated parameters (2.23), sigma^2 (J^T J)^-1 of the robustified J,
  /// with sigma^2 = sum rho(||e_i||^2) / (2n - L) so that it is in physical units. The rotation
  /// is a left-perturbation rotation vector (rad). valid = false if J is rank deficient.
  Eigen::MatrixXd covariance;
  bool covariance_valid = false;
  int iterations = 0;                      // LM iterations over all rounds
  double huber_scale_px = 0;               // b of the last round (0: quadratic loss)
  bool converged = false;
  double solve_seconds = 0;
  std::string termination;                 // Ceres' brief report

  int num_parameters() const { return static_cast<int>(parameter_names.size()); }
  /// Standard deviation of a named parameter (NaN if unknown or covariance invalid).
  double stddev(const std::string& parameter_name) const;
};

/// Thrown when 2n < L (2.1.2): fewer than ceil(L/2) usable observations.
class InsufficientObservations : public std::runtime_error {
 public:
  InsufficientObservations(int parameters, int required, int available);
  int parameters() const { return parameters_; }
  int required() const { return required_; }
  int available() const { return available_; }
  int missing() const { return required_ - available_; }

 private:
  int parameters_, required_, available_;
};

/// ceil(L / 2): each observation gives two equations.
inline int required_observations(int num_parameters) { return (num_parameters + 1) / 2; }

/// Why an observation cannot be used (empty if it can): unknown end effector, wrong joint
/// vector size, a missing (non-finite) joint reading of its chain, a non-finite pixel.
std::string observation_problem(const CalibrationModel& model, const Observation& o);

/// Solves (2.5) from `initial`. Unusable observations are skipped with a logged reason; throws
/// InsufficientObservations if fewer than ceil(L/2) remain.
CalibrationResult calibrate(const CalibrationModel& model, const std::vector<Observation>& observations,
                            const CalibrationParameters& initial, const SolveOptions& options = {});

/// predict_M_EEF(theta, q_hat) of (2.8).
Eigen::Vector2d predict(const CalibrationModel& model, const CalibrationParameters& p, int end_effector,
                        const robot::JointVector<double>& joints);
/// e_i = z_hat_i - predict (2.7) for each observation.
std::vector<Eigen::Vector2d> residuals(const CalibrationModel& model, const CalibrationParameters& p,
                                       const std::vector<Observation>& observations);
/// sqrt(mean ||e_i||^2) in pixels.
double rmse_px(const CalibrationModel& model, const CalibrationParameters& p, const std::vector<Observation>& observations);

/// Jacobian d predict / d theta (2 x L, tangent coordinates, all of theta) at p.
Eigen::Matrix<double, 2, Eigen::Dynamic> prediction_jacobian(const CalibrationModel& model,
                                                             const CalibrationParameters& p, int end_effector,
                                                             const robot::JointVector<double>& joints);

}  // namespace humanav::calibration
