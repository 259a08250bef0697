#include <humanav/calibration/observability.hpp>
#include <humanav/calibration/optimizer.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>

namespace humanav::calibration {
namespace {

constexpr double kMinusInfinity = -std::numeric_limits<double>::infinity();
// Ridge that keeps H factorisable for rank-deficient sets, relative to the pre-scaled units
// (one posture contributes ~1 to each diagonal entry): negligible for any full-rank set.
constexpr double kRidge = 1e-10;
// An eigenvalue of H below this (pre-scaled units) is a direction the set does not constrain:
// the set is singular and every index is 0, as its smallest singular value is.
constexpr double kSingular = 1e-8;

// A determinant-lemma factor with an eigenvalue below this is checked on the downdated matrix.
constexpr double kRecheckFactor = 1e-4;

double smallest_eigenvalue(const Eigen::Matrix2d& m) {
  const double half_trace = 0.5 * (m(0, 0) + m(1, 1));
  const double det = m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0);
  return half_trace - std::sqrt(std::max(0.0, half_trace * half_trace - det));
}


/// (2.28): s_k = 1/sqrt(H_kk), or 1 for a zero column.
Eigen::VectorXd column_scaling(const Eigen::VectorXd& diagonal) {
  Eigen::VectorXd s(diagonal.size());
  for (Eigen::Index k = 0; k < diagonal.size(); ++k) s[k] = diagonal[k] > 0 ? 1.0 / std::sqrt(diagonal[k]) : 1.0;
  return s;
}

}  // namespace

std::string to_string(ObservabilityIndex index) {
  switch (index) {
    case ObservabilityIndex::D: return "D";
    case ObservabilityIndex::A: return "A";
    case ObservabilityIndex::NAI: return "NAI";
    case ObservabilityIndex::E: return "E";
  }
  return "?";
}

std::optional<ObservabilityIndex> parse_observability_index(const std::string& name) {
  std::string n = name.rfind("O_", 0) == 0 ? name.substr(2) : name;
  for (auto i : {ObservabilityIndex::D, ObservabilityIndex::A, ObservabilityIndex::NAI, ObservabilityIndex::E})
    if (n == to_string(i)) return i;
  return std::nullopt;
}

// ---- PoolJacobian ----

PoolJacobian::PoolJacobian(const CalibrationModel& model, const CalibrationParameters& theta,
                           const std::vector<Posture>& pool, const ParameterSelection& selection,
                           const NoiseModel& noise) {
  const std::vector<int> columns = active_parameters(model, selection);
  rows_.resize(2 * static_cast<Eigen::Index>(pool.size()), static_cast<Eigen::Index>(columns.size()));
  std::vector<Eigen::Matrix2d> covariances;
  if (noise.enabled)
    for (const Posture& p : pool)
      covariances.push_back(measurement_covariance(model, theta, p.end_effector, p.joints, noise).total());
  const double reference = reference_variance(covariances);
  for (size_t i = 0; i < pool.size(); ++i) {
    Eigen::Matrix<double, 2, Eigen::Dynamic> J = prediction_jacobian(model, theta, pool[i].end_effector, pool[i].joints);
    if (noise.enabled) J = whitener(covariances[i], reference) * J;   // W_i^(1/2) J_i
    for (size_t c = 0; c < columns.size(); ++c) rows_.block<2, 1>(2 * i, c) = J.col(columns[c]);
  }
  prescale();
}

PoolJacobian::PoolJacobian(Eigen::MatrixXd stacked_rows) : rows_(std::move(stacked_rows)) { prescale(); }

// (2.28) on the pool's Jacobian, normalised per posture: s_k = sqrt(|Q|) / ||j_k^Q||.
void PoolJacobian::prescale() {
  if (rows_.rows() == 0) return;
  for (Eigen::Index c = 0; c < rows_.cols(); ++c) {
    const double rms_per_posture = rows_.col(c).norm() / std::sqrt(static_cast<double>(size()));
    if (rms_per_posture > 0) rows_.col(c) /= rms_per_posture;
  }
}

// ---- indices ----

double index_from_singular_values(ObservabilityIndex index, const Eigen::VectorXd& sigma) {
  const Eigen::Index L = sigma.size();
  if (L == 0) return 0.0;
  const double smallest = sigma.minCoeff(), largest = sigma.maxCoeff();
  if (smallest <= 0) return 0.0;
  switch (index) {
    case ObservabilityIndex::D: return std::exp(sigma.array().log().mean()) / std::sqrt(static_cast<double>(L));
    case ObservabilityIndex::A: return 1.0 / sigma.cwiseInverse().sum();
    case ObservabilityIndex::NAI: return smallest * smallest / largest;
    case ObservabilityIndex::E: return smallest;
  }
  return 0.0;
}

double observability_index(ObservabilityIndex index, const PoolJacobian& jacobian, const std::vector<int>& set,
                           ColumnScaling scaling) {
  const int L = jacobian.num_parameters();
  Eigen::MatrixXd J(2 * set.size(), L);
  for (size_t i = 0; i < set.size(); ++i) J.middleRows(2 * i, 2) = jacobian.block(set[i]);
  if (scaling == ColumnScaling::per_set) {
    for (int c = 0; c < L; ++c) {   // (2.28) on the set's own columns
      const double norm = J.col(c).norm();
      if (norm > 0) J.col(c) /= norm;
    }
  }
  Eigen::VectorXd sigma = Eigen::VectorXd::Zero(L);   // fewer rows than columns: zeros
  const Eigen::VectorXd s = Eigen::JacobiSVD<Eigen::MatrixXd>(J).singularValues();   // (2.22)
  sigma.head(s.size()) = s;
  return index_from_singular_values(index, sigma);
}

// ---- SetInformation ----

SetInformation::SetInformation(const PoolJacobian& jacobian, std::vector<int> set, ColumnScaling scaling)
    : jacobian_(jacobian), set_(std::move(set)), scaling_(scaling) {
  refresh();
}

bool SetInformation::contains(int posture) const { return std::find(set_.begin(), set_.end(), posture) != set_.end(); }

void SetInformation::add(int posture) {
  set_.push_back(posture);
  refresh();
}

void SetInformation::remove(int posture) {
  set_.erase(std::find(set_.begin(), set_.end(), posture));
  refresh();
}

// Rebuilt from the set on every change (|S| 2 x L blocks and one L x L Cholesky: a few
// microseconds) so that repeated exchanges cannot accumulate round-off.
void SetInformation::refresh() {
  const int L = jacobian_.num_parameters();
  information_ = kRidge * Eigen::MatrixXd::Identity(L, L);
  for (int i : set_) information_.selfadjointView<Eigen::Lower>().rankUpdate(jacobian_.block(i).transpose());
  information_.triangularView<Eigen::StrictlyUpper>() = information_.transpose();
  Eigen::LLT<Eigen::MatrixXd> llt(information_);
  inverse_ = llt.solve(Eigen::MatrixXd::Identity(L, L));
  log_det_ = 2.0 * llt.matrixLLT().diagonal().array().log().sum();
}

double SetInformation::log_od(double log_det, const Eigen::VectorXd& diagonal) const {
  // (2.24) with (2.28). Pool scaling: the columns already carry it (PoolJacobian). Per set:
  // log det(S H S) = log det H - sum_k log H_kk.
  const double L = static_cast<double>(diagonal.size());
  if (scaling_ == ColumnScaling::pool) return log_det / (2.0 * L) - 0.5 * std::log(L);
  double log_diagonal = 0;
  for (Eigen::Index k = 0; k < diagonal.size(); ++k)
    if (diagonal[k] > kRidge) log_diagonal += std::log(diagonal[k]);
  return (log_det - log_diagonal) / (2.0 * L) - 0.5 * std::log(L);
}

double SetInformation::spectral_index(ObservabilityIndex index, const Eigen::MatrixXd& information) const {
  Eigen::VectorXd eigenvalues;
  if (scaling_ == ColumnScaling::pool) {
    eigenvalues = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(information, Eigen::EigenvaluesOnly).eigenvalues();
  } else {
    const Eigen::VectorXd s = column_scaling(information.diagonal().array() - kRidge);
    const Eigen::MatrixXd scaled = s.asDiagonal() * information * s.asDiagonal();
    eigenvalues = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(scaled, Eigen::EigenvaluesOnly).eigenvalues();
  }
  if (eigenvalues.minCoeff() <= kSingular) return 0.0;
  return index_from_singular_values(index, eigenvalues.cwiseSqrt());
}

double SetInformation::index(ObservabilityIndex index) const {
  if (index == ObservabilityIndex::D) {
    const double smallest =
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(information_, Eigen::EigenvaluesOnly).eigenvalues().minCoeff();
    return smallest > kSingular ? std::exp(log_od(log_det_, information_.diagonal())) : 0.0;
  }
  return spectral_index(index, information_);
}

// Matrix determinant lemma for all postures at once: W = H^-1 B^T is one product.
std::vector<double> SetInformation::log_od_changes(const std::vector<int>& postures, double sign) const {
  const int L = jacobian_.num_parameters();
  Eigen::MatrixXd B(2 * postures.size(), L);
  for (size_t j = 0; j < postures.size(); ++j) B.middleRows(2 * j, 2) = jacobian_.block(postures[j]);
  const Eigen::MatrixXd W = inverse_ * B.transpose();
  const Eigen::VectorXd diagonal = information_.diagonal();
  std::vector<double> out(postures.size());
  for (size_t j = 0; j < postures.size(); ++j) {
    const auto b = B.middleRows(2 * j, 2);
    const Eigen::Matrix2d m = Eigen::Matrix2d::Identity() + sign * b * W.middleCols(2 * j, 2);
    // log det of the 2 x 2 factor, -inf if it makes the set singular. Its smallest eigenvalue is
    // the share of information left in the direction the posture leaves weakest: ridge / info
    // there when nothing else constrains it, but above kSingular for a direction only weakly
    // constrained (info ~1e-3). Near that the downdated matrix itself decides.
    const double smallest = smallest_eigenvalue(m);
    double change = smallest > kSingular ? std::log(m.determinant()) : kMinusInfinity;
    if (std::isfinite(change) && sign < 0 && smallest < kRecheckFactor) {
      const Eigen::MatrixXd after = information_ - b.transpose() * b;
      if (Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(after, Eigen::EigenvaluesOnly).eigenvalues().minCoeff() <= kSingular)
        change = kMinusInfinity;
    }
    out[j] = std::isfinite(change)
                 ? log_od(log_det_ + change, diagonal + sign * b.colwise().squaredNorm().transpose())
                 : kMinusInfinity;
  }
  return out;
}

std::vector<double> SetInformation::with_each(ObservabilityIndex index, const std::vector<int>& candidates) const {
  std::vector<double> out;
  if (index == ObservabilityIndex::D) {
    out = log_od_changes(candidates, +1.0);
    for (double& v : out) v = std::exp(v);
    return out;
  }
  for (int q : candidates) {
    const auto b = jacobian_.block(q);
    out.push_back(spectral_index(index, information_ + b.transpose() * b));
  }
  return out;
}

std::vector<double> SetInformation::without_each(ObservabilityIndex index) const {
  std::vector<double> out;
  if (index == ObservabilityIndex::D) {
    out = log_od_changes(set_, -1.0);
    for (double& v : out) v = std::exp(v);
    return out;
  }
  for (int q : set_) {
    const auto b = jacobian_.block(q);
    out.push_back(spectral_index(index, information_ - b.transpose() * b));
  }
  return out;
}

}  // namespace humanav::calibration
