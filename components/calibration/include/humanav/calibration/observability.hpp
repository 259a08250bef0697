#pragma once
// Observability indices of a set of postures (thesis 2.22-2.28), evaluated fast enough to
// select from thousands of candidates.
//
// With J_i the 2 x L Jacobian of posture i at theta, the set's information matrix is
// H = sum_i J_i^T J_i (of the column-scaled J, 2.28), and the singular values of the scaled J
// are the square roots of H's eigenvalues. Hence
//   log O_D = log det H / (2L) - log(L) / 2                                          (2.24)
// and one posture q (block B) more or less changes it by the matrix determinant lemma:
//   det(H +- B^T B) = det(H) det(I_2 +- B H^-1 B^T),   (H +- B^T B)_kk = H_kk +- |b_k|^2
// which costs O(L^2) per candidate given H^-1 (all candidates at once: one matrix product)
// instead of an SVD of the whole stacked J. O_A, O_NAI and O_E need the spectrum: they take
// one L x L eigen-decomposition per candidate (optionally only for a shortlist).
//
// Column scaling (2.28) makes the units of the parameters comparable. Two readings:
//  - pool (default): s_k = 1/||j_k|| of the pool's Jacobian, the same for every set. O_D is
//    then the classical D-optimal criterion (det J^T J, invariant to units); the indices of two
//    sets compare how much they constrain theta.
//  - per_set: s_k from each set's own J, as (2.28) is printed. Then det(S H S) = det H / prod
//    H_kk only measures how uncorrelated the columns are, not how large: adding information
//    can lower it. On the synthetic Nao its 25-posture selections validate ~6 % worse.
// See docs/calibration.md for the derivation and the comparison.

#include <humanav/calibration/calibration_model.hpp>
#include <humanav/calibration/noise_model.hpp>
#include <humanav/calibration/pool.hpp>

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace humanav::calibration {

enum class ObservabilityIndex {
  D,     // (2.24) (sigma_1 ... sigma_L)^(1/L) / sqrt(L)   ~ determinant of the covariance
  A,     // (2.25) 1 / (1/sigma_1 + ... + 1/sigma_L)      ~ trace
  NAI,   // (2.26) sigma_L^2 / sigma_1                    noise amplification index
  E,     // (2.27) sigma_L                                ~ largest covariance eigenvalue
};
std::string to_string(ObservabilityIndex index);
/// "D", "A", "NAI", "E" (also "O_D", ...); nullopt otherwise.
std::optional<ObservabilityIndex> parse_observability_index(const std::string& name);

/// The Jacobian blocks J_i of every pool posture at a linearisation point theta (2.13),
/// restricted to the estimated parameters, with the pool's column scaling (2.28) applied
/// (unit RMS per posture in every column; also what keeps H well conditioned).
/// With the noise model enabled each block is whitened first, W_i^(1/2) J_i (noise_model.hpp):
/// the indices (2.22-2.27) rank designs by the covariance of theta, sigma^2 (J^T J)^-1, which
/// holds only for i.i.d. residuals; for the whitened ones it does, H = sum J_i^T W_i J_i is the
/// information matrix of the weighted least squares the optimizer solves. Off: (2.28) as printed.
class PoolJacobian {
 public:
  PoolJacobian(const CalibrationModel& model, const CalibrationParameters& theta, const std::vector<Posture>& pool,
               const ParameterSelection& selection = {}, const NoiseModel& noise = {});
  /// From stacked 2-row blocks (tests, other measurement models).
  explicit PoolJacobian(Eigen::MatrixXd stacked_rows);

  int size() const { return static_cast<int>(rows_.rows() / 2); }
  int num_parameters() const { return static_cast<int>(rows_.cols()); }
  auto block(int posture) const { return rows_.middleRows(2 * posture, 2); }
  const Eigen::MatrixXd& rows() const { return rows_; }

 private:
  void prescale();
  Eigen::MatrixXd rows_;
};

enum class ColumnScaling { pool, per_set };

/// Index value from the singular values of the column-scaled Jacobian.
double index_from_singular_values(ObservabilityIndex index, const Eigen::VectorXd& singular_values);
/// Reference implementation: SVD of the stacked, column-scaled Jacobian of `set` (2.22, 2.28).
double observability_index(ObservabilityIndex index, const PoolJacobian& jacobian, const std::vector<int>& set,
                           ColumnScaling scaling = ColumnScaling::pool);

/// The information matrix of a set of postures with the scores of one-posture changes.
class SetInformation {
 public:
  SetInformation(const PoolJacobian& jacobian, std::vector<int> set, ColumnScaling scaling = ColumnScaling::pool);

  const std::vector<int>& set() const { return set_; }
  bool contains(int posture) const;
  double index(ObservabilityIndex index) const;
  /// index(S u {q}) for each candidate q (not in S).
  std::vector<double> with_each(ObservabilityIndex index, const std::vector<int>& candidates) const;
  /// index(S \ {q}) for each q in set(), in set() order.
  std::vector<double> without_each(ObservabilityIndex index) const;
  void add(int posture);
  void remove(int posture);

 private:
  void refresh();
  double log_od(double log_det, const Eigen::VectorXd& diagonal) const;
  double spectral_index(ObservabilityIndex index, const Eigen::MatrixXd& information) const;
  std::vector<double> log_od_changes(const std::vector<int>& postures, double sign) const;

  const PoolJacobian& jacobian_;
  std::vector<int> set_;
  ColumnScaling scaling_;
  Eigen::MatrixXd information_;   // H = J^T J of the set (+ a tiny ridge)
  Eigen::MatrixXd inverse_;       // H^-1
  double log_det_ = 0;
};

}  // namespace humanav::calibration
