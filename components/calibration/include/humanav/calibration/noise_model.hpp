#pragma once
// Per-observation measurement noise (a generalisation of thesis 2.1.2). (2.6) weighs every
// marker observation equally, i.e. it assumes i.i.d. pixel noise, and the observability
// indices (2.22-2.28) assume the same. A marker centre is, however, measured with an error that
// depends on the posture:
//   - the detector: the board centre comes from corners whose accuracy scales with how large
//     and how obliquely the board appears (a far foot's 6 mm squares span a few pixels);
//   - the encoders: the prediction (2.8) uses the readings q_hat, whose quantisation error
//     (Nao: 0.1 deg resolution, Appendix B) moves the predicted marker by J_q dq, where J_q =
//     d predict / d q_hat is large for outstretched chains and close markers.
// Its predicted covariance (first order, independent sources)
//   Sigma_i = sigma_det(view_i)^2 I_2 + J_q,i diag(sigma_q^2) J_q,i^T
// turns (2.6) into weighted least squares, sum e_i^T W_i e_i with W_i = Sigma_i^-1 (what g2o,
// the thesis' solver, supports as each edge's information matrix), and, whitened, makes the
// i.i.d. assumption of the indices true (selection.hpp). Everything is predicted from theta and
// the joint readings, never from the measured image or the true robot, so that the same model
// weighs candidate postures before they are measured.

#include <humanav/calibration/calibration_model.hpp>

#include <Eigen/Core>

#include <cmath>
#include <vector>

namespace humanav::calibration {

struct NoiseModel {
  /// false: every observation has the same covariance, exactly the thesis' (2.6) and (2.28).
  bool enabled = true;
  /// Detector: per-axis standard deviation of a board centre, sigma_det = detector_sigma_px *
  /// (reference_square_px / square_px)^detector_exponent with the apparent square size
  /// (MarkerView). Exponent 0 (default): the same in pixels for every board, as corner-based
  /// calibration usually assumes; the simulator's rendered boards show no measurable dependence
  /// on their size or obliqueness (docs/calibration.md), and the encoders dominate anyway. 0.05 px:
  /// the homography centre of 12 corners refined to ~0.07 px RMS (the camera-only mode's corner
  /// residual on the rendered hand boards).
  double detector_sigma_px = 0.05;
  double reference_square_px = 10.0;
  double detector_exponent = 0.0;
  /// Side of one checkerboard square of the markers (the bench's and the simulator's boards).
  double board_square_m = 0.006;
  /// Standard deviation of one encoder reading: a resolution of 0.1 deg (Appendix B) rounds
  /// uniformly, sigma = 0.1 deg / sqrt(12); averaging readings at rest does not remove it.
  double encoder_sigma_rad = 0.1 * M_PI / 180.0 / std::sqrt(12.0);
};

/// What the detector will see of a marker, predicted from theta and the readings.
struct MarkerView {
  Eigen::Vector2d pixel{0, 0};   // predicted centre (2.8)
  double distance_m = 0;         // camera to marker centre
  double cos_view = 1;           // cosine between the plate normal and the line of sight
  /// Apparent side of one square in pixels: f s / d, shrunk by sqrt(cos_view) (the geometric
  /// mean of the foreshortened and the unforeshortened side).
  double square_px = 0;
};
MarkerView predict_marker_view(const CalibrationModel& model, const CalibrationParameters& p, int end_effector,
                               const robot::JointVector<double>& joints, double board_square_m);

/// J_q = d predict / d q_hat (2 x chain variables of the end effector, EndEffector::chain_variables
/// order; mimic joints follow their master), by automatic differentiation of (2.8).
Eigen::Matrix<double, 2, Eigen::Dynamic> reading_jacobian(const CalibrationModel& model, const CalibrationParameters& p,
                                                          int end_effector, const robot::JointVector<double>& joints);

/// The parts of Sigma_i: detector and encoders.
struct MeasurementCovariance {
  Eigen::Matrix2d detector = Eigen::Matrix2d::Identity();
  Eigen::Matrix2d encoders = Eigen::Matrix2d::Zero();
  Eigen::Matrix2d total() const { return detector + encoders; }
};
MeasurementCovariance measurement_covariance(const CalibrationModel& model, const CalibrationParameters& p,
                                             int end_effector, const robot::JointVector<double>& joints,
                                             const NoiseModel& noise);

/// Maximum-likelihood variance components (Helmert's variance-component estimation, Fisher
/// scoring): detector_sigma_px and encoder_sigma_rad of `prior` re-estimated from the residuals
/// e_i of a calibration on many observations (2n >> L), with e_i ~ N(0, s_d^2 D_i + s_q^2 J_q J_q^T)
/// and D_i the prior's detector shape. The residuals are scaled by sqrt(2n / (2n - L)) for the
/// fitted parameters. Uses only measurements and theta: what a calibration of the robot's own
/// database can do (the thesis' 2.3 records one before selecting).
NoiseModel estimate_noise_model(const CalibrationModel& model, const CalibrationParameters& theta,
                                const std::vector<int>& end_effectors,
                                const std::vector<robot::JointVector<double>>& joints,
                                const std::vector<Eigen::Vector2d>& residuals, int num_parameters,
                                const NoiseModel& prior = {});

/// The square root of an observation's information matrix relative to a reference variance,
/// W^(1/2) = sigma_ref Sigma^(-1/2) (symmetric root): whitened residuals W^(1/2) e stay in pixels
/// of a typical observation, so that a Huber scale, the MAD and outlier thresholds keep their
/// meaning in px.
Eigen::Matrix2d whitener(const Eigen::Matrix2d& covariance, double reference_variance);
/// sigma_ref^2: the mean per-axis variance tr(Sigma_i) / 2 over a set of observations.
double reference_variance(const std::vector<Eigen::Matrix2d>& covariances);

}  // namespace humanav::calibration
