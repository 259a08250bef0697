#include <humanav/calibration/marker_projection.hpp>
#include <humanav/calibration/noise_model.hpp>
#include <humanav/calibration/optimizer.hpp>

#include <ceres/ceres.h>
#include <Eigen/Eigenvalues>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

namespace humanav::calibration {
namespace {

using robot::JointVector;

// Jets of 8 derivatives: a chain has 15 + (4 or 5) parameters, so two or three passes.
constexpr int kJetStride = 8;

/// e_i of (2.7) for one observation, whitened by W_i^(1/2) (noise_model.hpp; the identity in
/// the thesis' unweighted (2.6)); parameter blocks: intrinsics (5), camera translation (3),
/// camera rotation (4, quaternion), marker (3), then one block per calibrated joint of the chain.
struct MarkerReprojectionCost {
  const CalibrationModel* model;
  int end_effector;
  JointVector<double> joints;
  Eigen::Vector2d observed;
  Eigen::Matrix2d whitener = Eigen::Matrix2d::Identity();

  template <class T>
  bool operator()(T const* const* blocks, T* residual) const {
    const auto predicted =
        predict_marker<T>(*model, end_effector, joints, blocks[0], blocks[1], blocks[2], blocks[3], blocks + 4);
    const T ex = T(observed.x()) - predicted.x(), ey = T(observed.y()) - predicted.y();
    residual[0] = whitener(0, 0) * ex + whitener(0, 1) * ey;
    residual[1] = whitener(1, 0) * ex + whitener(1, 1) * ey;
    return true;
  }
};

using MarkerCostFunction = ceres::DynamicAutoDiffCostFunction<MarkerReprojectionCost, kJetStride>;

std::unique_ptr<MarkerCostFunction> make_cost(const CalibrationModel& model, int eef, const JointVector<double>& joints,
                                              const Eigen::Vector2d& observed,
                                              const Eigen::Matrix2d& whitener = Eigen::Matrix2d::Identity()) {
  auto cost = std::make_unique<MarkerCostFunction>(new MarkerReprojectionCost{&model, eef, joints, observed, whitener});
  for (int size : {5, 3, 4, 3}) cost->AddParameterBlock(size);
  for (size_t k = 0; k < model.end_effectors()[eef].calibrated_joints.size(); ++k) cost->AddParameterBlock(1);
  cost->SetNumResiduals(2);
  return cost;
}

/// The blocks of one residual, in make_cost's order.
std::vector<double*> blocks_of(ParameterBlocks& b, const CalibrationModel& model, int eef) {
  std::vector<double*> blocks{b.intrinsics.data(), b.camera_translation.data(), b.camera_rotation.data(),
                              b.markers[eef].data()};
  for (int j : model.end_effectors()[eef].calibrated_joints) blocks.push_back(&b.joint_offsets[j]);
  return blocks;
}

/// First column in theta of each of blocks_of's blocks.
std::vector<int> theta_columns_of(const CalibrationModel& model, int eef) {
  const auto& layout = model.layout();
  std::vector<int> columns{ParameterLayout::kIntrinsics, ParameterLayout::kCameraTranslation,
                           ParameterLayout::kCameraRotation, layout.marker(eef)};
  for (int j : model.end_effectors()[eef].calibrated_joints) columns.push_back(layout.joint(j));
  return columns;
}

/// Indices of the usable observations of calibrated end effectors; the others go to `skipped`
/// (with a logged warning if something is wrong with them).
std::vector<int> usable_observations(const CalibrationModel& model, const std::vector<Observation>& observations,
                                     const ParameterSelection& selection, std::vector<SkippedObservation>& skipped) {
  std::vector<int> used;
  for (size_t i = 0; i < observations.size(); ++i) {
    const int index = static_cast<int>(i);
    if (std::string problem = observation_problem(model, observations[i]); !problem.empty()) {
      spdlog::warn("calibration: skipping observation {}: {}", i, problem);
      skipped.push_back({index, problem});
    } else if (!selection.uses(model, observations[i].end_effector)) {
      skipped.push_back({index, "end effector " + model.end_effectors()[observations[i].end_effector].name +
                                    " is not calibrated in this run"});
    } else {
      used.push_back(index);
    }
  }
  return used;
}

/// The selection narrowed to the end effectors that were actually observed: an unobserved
/// chain's marker and joints cannot be estimated and stay at their initial values.
ParameterSelection observed_selection(const CalibrationModel& model, const std::vector<Observation>& observations,
                                      const std::vector<int>& used, const ParameterSelection& selection) {
  if (used.empty()) return selection;   // nothing to reduce: 2n >= L is checked on what was asked for
  std::vector<bool> seen(model.end_effectors().size(), false);
  for (int i : used) seen[observations[i].end_effector] = true;
  ParameterSelection s = selection;
  s.end_effectors.clear();
  for (size_t e = 0; e < seen.size(); ++e) {
    if (seen[e]) s.end_effectors.push_back(model.end_effectors()[e].name);
    else if (selection.uses(model, static_cast<int>(e)))
      spdlog::warn("calibration: no observation of {}: its marker and joints keep their initial values",
                   model.end_effectors()[e].name);
  }
  return s;
}

struct BuiltProblem {
  std::unique_ptr<ceres::Problem> problem;
  std::vector<double*> estimated_blocks;   // in theta order, for the covariance
  ceres::LossFunctionWrapper* huber = nullptr;   // lets the scale change between rounds
};

BuiltProblem build_problem(const CalibrationModel& model, const std::vector<Observation>& observations,
                           const std::vector<Eigen::Matrix2d>& whiteners, const std::vector<int>& used,
                           const SolveOptions& options, const ParameterSelection& selection, ParameterBlocks& blocks) {
  BuiltProblem built{std::make_unique<ceres::Problem>(), {}, nullptr};
  ceres::Problem& problem = *built.problem;
  // One kernel shared by all residuals (the problem deletes it once). (2.20) vs (2.6).
  ceres::LossFunction* loss = nullptr;
  if (options.loss == Loss::huber)
    loss = built.huber = new ceres::LossFunctionWrapper(new ceres::HuberLoss(options.huber_scale_px), ceres::TAKE_OWNERSHIP);
  for (int i : used) {
    const Observation& o = observations[i];
    problem.AddResidualBlock(make_cost(model, o.end_effector, o.joints, o.pixel, whiteners[i]).release(), loss,
                             blocks_of(blocks, model, o.end_effector));
  }
  // The camera rotation lives on SO(3): no Euler-angle singularities (unlike 2.2).
  problem.SetManifold(blocks.camera_rotation.data(), new ceres::EigenQuaternionManifold);

  auto keep = [&](double* block, bool estimated) {
    if (!problem.HasParameterBlock(block)) return;
    if (estimated) built.estimated_blocks.push_back(block);
    else problem.SetParameterBlockConstant(block);
  };
  keep(blocks.intrinsics.data(), selection.intrinsics);
  keep(blocks.camera_translation.data(), selection.camera_pose);
  keep(blocks.camera_rotation.data(), selection.camera_pose);
  for (auto& m : blocks.markers) keep(m.data(), selection.markers);
  for (auto& j : blocks.joint_offsets) keep(&j, selection.joint_offsets);
  return built;
}

ceres::Solver::Options solver_options(const SolveOptions& options) {
  ceres::Solver::Options o;
  o.minimizer_type = ceres::TRUST_REGION;
  o.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  o.linear_solver_type = ceres::DENSE_QR;   // L ~ 41: dense is fastest and most robust
  o.max_num_iterations = options.max_iterations;
  o.function_tolerance = 1e-10;
  o.gradient_tolerance = 1e-12;
  o.parameter_tolerance = 1e-10;
  o.num_threads = 1;
  o.logging_type = ceres::SILENT;
  o.minimizer_progress_to_stdout = false;
  return o;
}

/// Whether the (robustified) Jacobian of the estimated blocks has full column rank, judged on
/// the column-normalised J as (2.28) does. Checked here so that Ceres' covariance is only asked
/// for a well-posed problem (it logs an error through glog otherwise).
bool full_rank(ceres::Problem& problem, const std::vector<double*>& blocks) {
  ceres::Problem::EvaluateOptions evaluate;
  evaluate.parameter_blocks = blocks;
  evaluate.num_threads = 1;
  ceres::CRSMatrix crs;
  if (!problem.Evaluate(evaluate, nullptr, nullptr, nullptr, &crs)) return false;
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int r = 0; r < crs.num_rows; ++r)
    for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k) J(r, crs.cols[k]) = crs.values[k];
  for (Eigen::Index c = 0; c < J.cols(); ++c) {
    const double norm = J.col(c).norm();
    if (norm == 0) return false;
    J.col(c) /= norm;
  }
  const Eigen::VectorXd eigenvalues =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(J.transpose() * J, Eigen::EigenvaluesOnly).eigenvalues();
  return eigenvalues.minCoeff() > 1e-14 * eigenvalues.maxCoeff();
}

/// sigma^2 (J^T J)^-1 over the estimated blocks (2.23), the rotation as a rotation vector of a
/// left perturbation (Ceres' quaternion tangent is half of it: its rows and columns double).
bool covariance_of(ceres::Problem& problem, const std::vector<double*>& blocks, const double* rotation, double sigma2,
                   Eigen::MatrixXd& out) {
  if (!full_rank(problem, blocks)) return false;
  ceres::Covariance::Options options;
  options.algorithm_type = ceres::DENSE_SVD;
  options.num_threads = 1;
  ceres::Covariance covariance(options);
  std::vector<std::pair<const double*, const double*>> pairs;
  for (size_t a = 0; a < blocks.size(); ++a)
    for (size_t b = a; b < blocks.size(); ++b) pairs.emplace_back(blocks[a], blocks[b]);
  if (!covariance.Compute(pairs, &problem)) return false;
  std::vector<const double*> const_blocks(blocks.begin(), blocks.end());
  int size = 0;
  for (double* b : blocks) size += problem.ParameterBlockTangentSize(b);
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> m(size, size);
  if (!covariance.GetCovarianceMatrixInTangentSpace(const_blocks, m.data())) return false;
  Eigen::VectorXd to_rotation_vector = Eigen::VectorXd::Ones(size);
  int offset = 0;
  for (double* b : blocks) {
    if (b == rotation) to_rotation_vector.segment(offset, 3).setConstant(2.0);
    offset += problem.ParameterBlockTangentSize(b);
  }
  out = sigma2 * to_rotation_vector.asDiagonal() * m * to_rotation_vector.asDiagonal();
  return true;
}

/// The inliers' sigma per axis: median absolute residual component (MAD about 0, robust to up
/// to half outliers), inflated by sqrt(2n / (2n - L)) for the fitted parameters.
double inlier_sigma(const std::vector<Eigen::Vector2d>& residuals, int num_parameters) {
  std::vector<double> components;
  for (const auto& r : residuals) components.insert(components.end(), {std::abs(r.x()), std::abs(r.y())});
  std::nth_element(components.begin(), components.begin() + components.size() / 2, components.end());
  const double m = static_cast<double>(components.size());
  const double dof = std::max(1.0, m - num_parameters);
  return 1.4826 * components[components.size() / 2] * std::sqrt(m / dof);
}

double adapted_huber_scale(const std::vector<Eigen::Vector2d>& residuals, int num_parameters, const SolveOptions& o) {
  return std::clamp(inlier_sigma(residuals, num_parameters), o.min_huber_scale_px, o.max_huber_scale_px);
}

double rms_of(const std::vector<Eigen::Vector2d>& e) {
  if (e.empty()) return std::nan("");
  double sum = 0;
  for (const auto& r : e) sum += r.squaredNorm();
  return std::sqrt(sum / static_cast<double>(e.size()));
}

}  // namespace

// ---- ParameterBlocks ----

ParameterBlocks ParameterBlocks::from(const CalibrationParameters& p) {
  ParameterBlocks b;
  b.intrinsics = {p.intrinsics.fx, p.intrinsics.fy, p.intrinsics.cx, p.intrinsics.cy, p.intrinsics.kappa};
  const Eigen::Vector3d t = p.camera_in_reference.translation();
  b.camera_translation = {t.x(), t.y(), t.z()};
  const Eigen::Quaterniond q(p.camera_in_reference.linear());
  b.camera_rotation = {q.x(), q.y(), q.z(), q.w()};
  for (const auto& m : p.markers) b.markers.push_back({m.x(), m.y(), m.z()});
  b.joint_offsets = p.joint_offsets;
  return b;
}

CalibrationParameters ParameterBlocks::to_parameters(const camera::Intrinsics& image) const {
  CalibrationParameters p;
  p.intrinsics = image;
  p.intrinsics.fx = intrinsics[0];
  p.intrinsics.fy = intrinsics[1];
  p.intrinsics.cx = intrinsics[2];
  p.intrinsics.cy = intrinsics[3];
  p.intrinsics.kappa = intrinsics[4];
  Eigen::Quaterniond q(camera_rotation[3], camera_rotation[0], camera_rotation[1], camera_rotation[2]);
  p.camera_in_reference = Pose3::Identity();
  p.camera_in_reference.linear() = q.normalized().toRotationMatrix();
  p.camera_in_reference.translation() = Eigen::Vector3d(camera_translation[0], camera_translation[1], camera_translation[2]);
  for (const auto& m : markers) p.markers.emplace_back(m[0], m[1], m[2]);
  p.joint_offsets = joint_offsets;
  return p;
}

// ---- errors and checks ----

InsufficientObservations::InsufficientObservations(int parameters, int required, int available)
    : std::runtime_error("calibration needs at least " + std::to_string(required) + " observations for " +
                         std::to_string(parameters) + " parameters (2n >= L), got " + std::to_string(available) +
                         ": " + std::to_string(required - available) + " missing"),
      parameters_(parameters),
      required_(required),
      available_(available) {}

double CalibrationResult::stddev(const std::string& name) const {
  if (!covariance_valid) return std::nan("");
  for (size_t i = 0; i < parameter_names.size(); ++i)
    if (parameter_names[i] == name) return std::sqrt(covariance(i, i));
  return std::nan("");
}

std::string observation_problem(const CalibrationModel& model, const Observation& o) {
  if (o.end_effector < 0 || o.end_effector >= static_cast<int>(model.end_effectors().size()))
    return "unknown end effector index " + std::to_string(o.end_effector);
  if (o.joints.size() != static_cast<Eigen::Index>(model.robot().num_variables()))
    return "joint readings have " + std::to_string(o.joints.size()) + " entries, the robot has " +
           std::to_string(model.robot().num_variables());
  for (int v : model.end_effectors()[o.end_effector].chain_variables)
    if (!std::isfinite(o.joints[v])) return "joint reading " + model.robot().variable_name(v) + " missing";
  if (!o.pixel.allFinite()) return "marker pixel is not finite";
  return {};
}

// ---- prediction ----

Eigen::Vector2d predict(const CalibrationModel& model, const CalibrationParameters& p, int eef,
                        const JointVector<double>& joints) {
  ParameterBlocks b = ParameterBlocks::from(p);
  auto blocks = blocks_of(b, model, eef);
  return predict_marker<double>(model, eef, joints, blocks[0], blocks[1], blocks[2], blocks[3], blocks.data() + 4);
}

std::vector<Eigen::Vector2d> residuals(const CalibrationModel& model, const CalibrationParameters& p,
                                       const std::vector<Observation>& observations) {
  std::vector<Eigen::Vector2d> out;
  out.reserve(observations.size());
  for (const auto& o : observations) out.push_back(o.pixel - predict(model, p, o.end_effector, o.joints));
  return out;
}

double rmse_px(const CalibrationModel& model, const CalibrationParameters& p, const std::vector<Observation>& observations) {
  return rms_of(residuals(model, p, observations));
}

Eigen::Matrix<double, 2, Eigen::Dynamic> prediction_jacobian(const CalibrationModel& model,
                                                             const CalibrationParameters& p, int eef,
                                                             const JointVector<double>& joints) {
  ParameterBlocks b = ParameterBlocks::from(p);
  auto blocks = blocks_of(b, model, eef);
  auto cost = make_cost(model, eef, joints, Eigen::Vector2d::Zero());
  const auto& sizes = cost->parameter_block_sizes();
  std::vector<Eigen::Matrix<double, 2, Eigen::Dynamic, Eigen::RowMajor>> block_jacobians;
  std::vector<double*> jacobian_ptrs;
  for (int size : sizes) block_jacobians.emplace_back(2, size);
  for (auto& j : block_jacobians) jacobian_ptrs.push_back(j.data());
  double residual[2];
  cost->Evaluate(blocks.data(), residual, jacobian_ptrs.data());

  // The residual is observed - predicted, so the prediction's Jacobian is its negative. The
  // quaternion block is mapped to the rotation's tangent space with the manifold's Jacobian;
  // Ceres' tangent is half the rotation vector (q (+) d = [sin|d| d/|d|, cos|d|] q), hence 1/2.
  Eigen::Matrix<double, 2, Eigen::Dynamic> J = Eigen::Matrix<double, 2, Eigen::Dynamic>::Zero(2, model.num_parameters());
  const auto columns = theta_columns_of(model, eef);
  for (size_t k = 0; k < sizes.size(); ++k) {
    if (k == 2) {
      Eigen::Matrix<double, 4, 3, Eigen::RowMajor> plus;
      ceres::EigenQuaternionManifold().PlusJacobian(blocks[2], plus.data());
      J.middleCols(columns[k], 3) -= 0.5 * block_jacobians[k] * plus;
    } else {
      J.middleCols(columns[k], sizes[k]) -= block_jacobians[k];
    }
  }
  return J;
}

// ---- the solver ----

namespace {

/// e_i (px, unweighted) of the observations `used`.
std::vector<Eigen::Vector2d> residuals_of(const CalibrationModel& model, const CalibrationParameters& p,
                                          const std::vector<Observation>& observations, const std::vector<int>& used) {
  std::vector<Eigen::Vector2d> out;
  for (int i : used) out.push_back(observations[i].pixel - predict(model, p, observations[i].end_effector, observations[i].joints));
  return out;
}

/// W_i^(1/2) of every observation (aligned with `observations`; identity for the unused ones and
/// when the noise model is off), predicted at `theta` and relative to the used observations'
/// mean variance, so that whitened residuals stay in pixels of a typical observation.
std::vector<Eigen::Matrix2d> whiteners_of(const CalibrationModel& model, const std::vector<Observation>& observations,
                                          const std::vector<int>& used, const CalibrationParameters& theta,
                                          const NoiseModel& noise) {
  std::vector<Eigen::Matrix2d> out(observations.size(), Eigen::Matrix2d::Identity());
  if (!noise.enabled) return out;
  std::vector<Eigen::Matrix2d> covariances;
  for (int i : used)
    covariances.push_back(
        measurement_covariance(model, theta, observations[i].end_effector, observations[i].joints, noise).total());
  const double reference = reference_variance(covariances);
  for (size_t k = 0; k < used.size(); ++k) out[used[k]] = whitener(covariances[k], reference);
  return out;
}

/// The residuals the solver sees, W_i^(1/2) e_i, of the observations `used`.
std::vector<Eigen::Vector2d> whitened_residuals(const CalibrationModel& model, const CalibrationParameters& p,
                                                const std::vector<Observation>& observations,
                                                const std::vector<Eigen::Matrix2d>& whiteners,
                                                const std::vector<int>& used) {
  std::vector<Eigen::Vector2d> out;
  for (int i : used) {
    const Observation& o = observations[i];
    out.push_back(whiteners[i] * (o.pixel - predict(model, p, o.end_effector, o.joints)));
  }
  return out;
}

/// LM on the built problem; with the adaptive Huber kernel, re-solves after moving b to the
/// residuals' noise (SolveOptions::adapt_huber_scale). Records iterations and the final b.
ceres::Solver::Summary solve(const CalibrationModel& model, const std::vector<Observation>& observations,
                             const std::vector<Eigen::Matrix2d>& whiteners, int num_parameters,
                             const SolveOptions& options, const camera::Intrinsics& image, BuiltProblem& built,
                             const ParameterBlocks& blocks, CalibrationResult& result) {
  constexpr int kMaxSolves = 3;
  ceres::Solver::Summary summary;
  double b = options.huber_scale_px;
  for (int solve = 1;; ++solve) {
    ceres::Solve(solver_options(options), built.problem.get(), &summary);
    result.iterations += summary.num_successful_steps + summary.num_unsuccessful_steps;
    if (!built.huber || !options.adapt_huber_scale || solve == kMaxSolves) break;
    const double adapted = adapted_huber_scale(
        whitened_residuals(model, blocks.to_parameters(image), observations, whiteners, result.used), num_parameters,
        options);
    if (adapted > 0.8 * b && adapted < 1.25 * b) break;   // settled
    b = adapted;
    built.huber->Reset(new ceres::HuberLoss(b), ceres::TAKE_OWNERSHIP);
  }
  result.huber_scale_px = built.huber ? b : 0.0;
  return summary;
}

/// Whether dropping observation `index` would leave fewer than ceil(L/2) observations or a
/// chain without any (its parameters would lose every observation).
bool may_drop(const CalibrationModel& model, const std::vector<Observation>& observations, const std::vector<int>& used,
              int index, int num_parameters) {
  if (static_cast<int>(used.size()) - 1 < required_observations(num_parameters)) return false;
  const int chain = observations[index].end_effector;
  return std::count_if(used.begin(), used.end(), [&](int i) { return observations[i].end_effector == chain; }) > 1;
}

/// Data snooping (Baarda) on the robust solve, SolveOptions::reject_outliers_sigmas: the used
/// observation with the largest standardised residual t_i = sqrt(e_i^T (I - H_ii)^-1 e_i) /
/// sigma, if t_i exceeds the threshold (and |e_i| > min_reject_px). e_i is whitened, H_ii the
/// 2 x 2 block of the hat matrix J (J^T J)^-1 J^T of the estimated parameters: (I - H_ii) sigma^2
/// is the covariance of an inlier's residual, so t_i accounts for leverage (with 60
/// observations for 41 parameters an average residual keeps only ~2/3 of its error), and an
/// observation without redundancy (I - H_ii ~ 0: nothing else checks it) is never tested.
/// sigma is the inliers' noise from the MAD. -1 if none qualifies.
int worst_outlier(const CalibrationModel& model, const std::vector<Observation>& observations,
                  const std::vector<Eigen::Matrix2d>& whiteners, const std::vector<int>& used,
                  const std::vector<int>& active, const SolveOptions& options, const CalibrationParameters& estimate,
                  std::string& reason) {
  constexpr double kMinRedundancy = 0.05;
  const int L = static_cast<int>(active.size());
  const auto e = whitened_residuals(model, estimate, observations, whiteners, used);
  const double sigma = inlier_sigma(e, L);
  Eigen::MatrixXd J(2 * used.size(), L);
  for (size_t k = 0; k < used.size(); ++k) {
    const Observation& o = observations[used[k]];
    const Eigen::Matrix<double, 2, Eigen::Dynamic> full =
        whiteners[used[k]] * prediction_jacobian(model, estimate, o.end_effector, o.joints);
    for (int c = 0; c < L; ++c) J.block<2, 1>(2 * k, c) = full.col(active[c]);
  }
  const Eigen::MatrixXd N = J.transpose() * J + 1e-12 * Eigen::MatrixXd::Identity(L, L);
  const Eigen::MatrixXd projected = J * N.ldlt().solve(J.transpose());   // hat matrix
  int worst = -1;
  double worst_t = options.reject_outliers_sigmas;
  for (size_t k = 0; k < used.size(); ++k) {
    const Eigen::Matrix2d redundancy = Eigen::Matrix2d::Identity() - projected.block<2, 2>(2 * k, 2 * k);
    if (Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(redundancy).eigenvalues().minCoeff() < kMinRedundancy) continue;
    const double t = std::sqrt(e[k].dot(redundancy.inverse() * e[k])) / sigma;
    if (t > worst_t && e[k].norm() > options.min_reject_px && may_drop(model, observations, used, used[k], L)) {
      worst = static_cast<int>(k);
      worst_t = t;
    }
  }
  if (worst >= 0)
    reason = fmt::format("outlier: standardised residual {:.1f} > {:.1f} ({:.1f} px, sigma {:.2f} px) after the robust solve",
                         worst_t, options.reject_outliers_sigmas, e[worst].norm(), sigma);
  return worst;
}

}  // namespace

CalibrationResult calibrate(const CalibrationModel& model, const std::vector<Observation>& observations,
                            const CalibrationParameters& initial, const SolveOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  CalibrationResult result;
  result.used = usable_observations(model, observations, options.parameters, result.skipped);
  const ParameterSelection selection = observed_selection(model, observations, result.used, options.parameters);
  const std::vector<int> active = active_parameters(model, selection);
  const int L = static_cast<int>(active.size());
  int n = static_cast<int>(result.used.size());
  if (n < required_observations(L)) throw InsufficientObservations(L, required_observations(L), n);
  result.initial_rmse_px = rms_of(residuals_of(model, initial, observations, result.used));
  const std::vector<Eigen::Matrix2d> whiteners = whiteners_of(model, observations, result.used, initial, options.noise);

  ParameterBlocks blocks = ParameterBlocks::from(initial);
  BuiltProblem built = build_problem(model, observations, whiteners, result.used, options, selection, blocks);
  ceres::Solver::Summary summary = solve(model, observations, whiteners, L, options, initial.intrinsics, built, blocks, result);
  // Huber bounds an outlier's pull to b but never removes it, and with few redundant
  // observations (2n - L ~ 20) a handful of gross ones pulling with b bend theta: the Huber
  // minimum itself moves (it is reached from the truth as well). So drop the worst one at a
  // time while it is one (data snooping) and solve again from where theta is.
  for (std::string reason; built.huber && options.reject_outliers_sigmas > 0;) {
    const int k = worst_outlier(model, observations, whiteners, result.used, active, options,
                                blocks.to_parameters(initial.intrinsics), reason);
    if (k < 0) break;
    spdlog::info("calibration: observation {} dropped, {}", result.used[k], reason);
    result.skipped.push_back({result.used[k], reason});
    result.used.erase(result.used.begin() + k);
    built = build_problem(model, observations, whiteners, result.used, options, selection, blocks);
    summary = solve(model, observations, whiteners, L, options, initial.intrinsics, built, blocks, result);
  }
  n = static_cast<int>(result.used.size());

  result.parameters = blocks.to_parameters(initial.intrinsics);
  result.residuals = residuals_of(model, result.parameters, observations, result.used);
  result.rmse_px = rms_of(result.residuals);
  result.converged = summary.termination_type == ceres::CONVERGENCE;
  result.termination = summary.BriefReport();
  const auto all_names = model.parameter_names();
  for (int a : active) result.parameter_names.push_back(all_names[a]);
  if (options.compute_covariance && 2 * n > L) {
    // Residual variance from the (robustified, whitened) final cost: 2 * cost = sum rho(||W^(1/2) e_i||^2).
    const double sigma2 = 2.0 * summary.final_cost / (2.0 * n - L);
    result.covariance_valid = covariance_of(*built.problem, built.estimated_blocks, blocks.camera_rotation.data(), sigma2,
                                            result.covariance);
    if (!result.covariance_valid) spdlog::warn("calibration: J is rank deficient, no covariance");
  }
  result.solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace humanav::calibration
