#include <humanav/calibration/marker_projection.hpp>
#include <humanav/calibration/noise_model.hpp>

#include <ceres/jet.h>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>

namespace humanav::calibration {
namespace {

constexpr int kJetSize = 8;   // a Nao chain has 7 (arm) or 8 (leg) variables: one pass
using Jet = ceres::Jet<double, kJetSize>;

/// theta's blocks as constant jets, in predict_marker's argument order.
struct JetBlocks {
  std::array<Jet, 5> intrinsics;
  std::array<Jet, 3> translation;
  std::array<Jet, 4> rotation;
  std::array<Jet, 3> marker;
  std::vector<Jet> offsets;
  std::vector<const Jet*> offset_pointers;

  JetBlocks(const CalibrationModel& model, const CalibrationParameters& p, int eef) {
    const ParameterBlocks b = ParameterBlocks::from(p);
    for (int k = 0; k < 5; ++k) intrinsics[k] = Jet(b.intrinsics[k]);
    for (int k = 0; k < 3; ++k) translation[k] = Jet(b.camera_translation[k]), marker[k] = Jet(b.markers[eef][k]);
    for (int k = 0; k < 4; ++k) rotation[k] = Jet(b.camera_rotation[k]);
    for (int j : model.end_effectors()[eef].calibrated_joints) offsets.emplace_back(b.joint_offsets[j]);
    for (const Jet& o : offsets) offset_pointers.push_back(&o);
  }
};

}  // namespace

MarkerView predict_marker_view(const CalibrationModel& model, const CalibrationParameters& p, int eef,
                               const robot::JointVector<double>& joints, double board_square_m) {
  const EndEffector& e = model.end_effectors()[eef];
  robot::JointVector<double> q = joints;   // (2.3) q = q_hat + q_off
  for (size_t k = 0; k < e.calibrated_joints.size(); ++k)
    q[model.joints()[e.calibrated_joints[k]].variable] += p.joint_offsets[e.calibrated_joints[k]];
  const Pose3 optical_from_eef =
      model.optical_from_camera() * p.camera_in_reference.inverse() * e.chain.transform<double>(model.robot(), q);
  const Eigen::Vector3d marker = optical_from_eef * p.markers[eef];
  const Eigen::Vector3d normal = optical_from_eef.linear() * e.plate_normal;
  MarkerView view;
  const double params[5] = {p.intrinsics.fx, p.intrinsics.fy, p.intrinsics.cx, p.intrinsics.cy, p.intrinsics.kappa};
  view.pixel = camera::project<double>(params, marker);
  view.distance_m = marker.norm();
  view.cos_view = std::clamp(std::abs(normal.dot(marker)) / std::max(view.distance_m, 1e-9), 0.0, 1.0);
  const double focal = 0.5 * (p.intrinsics.fx + p.intrinsics.fy);
  view.square_px = focal * board_square_m / std::max(view.distance_m, 1e-9) * std::sqrt(view.cos_view);
  return view;
}

Eigen::Matrix<double, 2, Eigen::Dynamic> reading_jacobian(const CalibrationModel& model, const CalibrationParameters& p,
                                                          int eef, const robot::JointVector<double>& joints) {
  const std::vector<int>& variables = model.end_effectors()[eef].chain_variables;
  const JetBlocks blocks(model, p, eef);
  Eigen::Matrix<double, 2, Eigen::Dynamic> J(2, static_cast<Eigen::Index>(variables.size()));
  // Chunks of kJetSize variables: the readings of one chunk carry unit infinitesimals.
  for (size_t first = 0; first < variables.size(); first += kJetSize) {
    robot::JointVector<Jet> q = joints.cast<Jet>();
    const size_t count = std::min<size_t>(kJetSize, variables.size() - first);
    for (size_t k = 0; k < count; ++k) q[variables[first + k]].v[static_cast<Eigen::Index>(k)] = 1.0;
    const Eigen::Matrix<Jet, 2, 1> pixel =
        predict_marker<Jet, Jet>(model, eef, q, blocks.intrinsics.data(), blocks.translation.data(),
                                 blocks.rotation.data(), blocks.marker.data(), blocks.offset_pointers.data());
    for (size_t k = 0; k < count; ++k) {
      J(0, static_cast<Eigen::Index>(first + k)) = pixel.x().v[static_cast<Eigen::Index>(k)];
      J(1, static_cast<Eigen::Index>(first + k)) = pixel.y().v[static_cast<Eigen::Index>(k)];
    }
  }
  return J;
}

MeasurementCovariance measurement_covariance(const CalibrationModel& model, const CalibrationParameters& p, int eef,
                                             const robot::JointVector<double>& joints, const NoiseModel& noise) {
  MeasurementCovariance c;
  if (!noise.enabled) return c;   // the same for every observation: (2.6)
  const MarkerView view = predict_marker_view(model, p, eef, joints, noise.board_square_m);
  const double sigma = noise.detector_sigma_px *
                       std::pow(noise.reference_square_px / std::max(view.square_px, 1e-3), noise.detector_exponent);
  c.detector = sigma * sigma * Eigen::Matrix2d::Identity();
  const auto Jq = reading_jacobian(model, p, eef, joints);
  c.encoders = noise.encoder_sigma_rad * noise.encoder_sigma_rad * Jq * Jq.transpose();
  return c;
}

NoiseModel estimate_noise_model(const CalibrationModel& model, const CalibrationParameters& theta,
                                const std::vector<int>& end_effectors,
                                const std::vector<robot::JointVector<double>>& joints,
                                const std::vector<Eigen::Vector2d>& residuals, int num_parameters,
                                const NoiseModel& prior) {
  const size_t n = residuals.size();
  if (n == 0 || 2 * n <= static_cast<size_t>(num_parameters)) return prior;
  // Sigma_i = a D_i + c Q_i with D_i, Q_i the prior's covariance parts at unit variances.
  NoiseModel unit = prior;
  unit.enabled = true;
  unit.detector_sigma_px = 1.0;
  unit.encoder_sigma_rad = 1.0;
  std::vector<Eigen::Matrix2d> D(n), Q(n);
  for (size_t i = 0; i < n; ++i) {
    const MeasurementCovariance c = measurement_covariance(model, theta, end_effectors[i], joints[i], unit);
    D[i] = c.detector, Q[i] = c.encoders;
  }
  const double inflation = 2.0 * n / (2.0 * n - num_parameters);
  Eigen::Vector2d v(std::pow(prior.detector_sigma_px, 2), std::pow(prior.encoder_sigma_rad, 2));
  for (int iteration = 0; iteration < 50; ++iteration) {
    // Fisher scoring: score s_k = 1/2 sum (e^T S^-1 V_k S^-1 e - tr(S^-1 V_k)),
    // information F_kl = 1/2 sum tr(S^-1 V_k S^-1 V_l).
    Eigen::Vector2d score = Eigen::Vector2d::Zero();
    Eigen::Matrix2d information = Eigen::Matrix2d::Zero();
    for (size_t i = 0; i < n; ++i) {
      const Eigen::Matrix2d S_inverse = (v[0] * D[i] + v[1] * Q[i]).inverse();
      const Eigen::Vector2d w = S_inverse * residuals[i] * std::sqrt(inflation);
      const Eigen::Matrix2d A[2] = {S_inverse * D[i], S_inverse * Q[i]};
      const Eigen::Matrix2d* V[2] = {&D[i], &Q[i]};
      for (int k = 0; k < 2; ++k) {
        score[k] += 0.5 * (w.dot(*V[k] * w) - A[k].trace());
        for (int l = 0; l < 2; ++l) information(k, l) += 0.5 * (A[k] * A[l]).trace();
      }
    }
    const Eigen::Vector2d next = (v + information.ldlt().solve(score)).cwiseMax(1e-4 * v);   // stay positive
    const bool settled = ((next - v).array().abs() <= 1e-6 * v.array()).all();
    v = next;
    if (settled) break;
  }
  NoiseModel out = prior;
  out.detector_sigma_px = std::sqrt(v[0]);
  out.encoder_sigma_rad = std::sqrt(v[1]);
  return out;
}

Eigen::Matrix2d whitener(const Eigen::Matrix2d& covariance, double reference_variance) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(covariance);
  const Eigen::Vector2d inverse_root = eigen.eigenvalues().cwiseMax(1e-12 * reference_variance).cwiseSqrt().cwiseInverse();
  return std::sqrt(reference_variance) * eigen.eigenvectors() * inverse_root.asDiagonal() * eigen.eigenvectors().transpose();
}

double reference_variance(const std::vector<Eigen::Matrix2d>& covariances) {
  if (covariances.empty()) return 1.0;
  double sum = 0;
  for (const auto& c : covariances) sum += 0.5 * c.trace();
  return sum / static_cast<double>(covariances.size());
}

}  // namespace humanav::calibration
