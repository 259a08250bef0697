#include <humanav/calibration/marker_projection.hpp>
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

/// e_i of (2.7) for one observation; parameter blocks: intrinsics (5), camera translation (3),
/// camera rotation (4, quaternion), marker (3), then one block per calibrated joint of the chain.
struct MarkerReprojectionCost {
  const CalibrationModel* model;
  int end_effector;
  JointVector<double> joints;
  Eigen::Vector2d observed;

  template <class T>
  bool operator()(T const* const* blocks, T* residual) const {
    const auto predicted =
        predict_marker<T>(*model, end_effector, joints, blocks[0], blocks[1], blocks[2], blocks[3], blocks + 4);
    residual[0] = T(observed.x()) - predicted.x();
    residual[1] = T(observed.y()) - predicted.y();
    return true;
  }
};

using MarkerCostFunction = ceres::DynamicAutoDiffCostFunction<MarkerReprojectionCost, kJetStride>;

std::unique_ptr<MarkerCostFunction> make_cost(const CalibrationModel& model, int eef, const JointVector<double>& joints,
                                              const Eigen::Vector2d& observed) {
  auto cost = std::make_unique<MarkerCostFunction>(new MarkerReprojectionCost{&model, eef, joints, observed});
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
                           const std::vector<int>& used, const SolveOptions& options, const ParameterSelection& selection,
                           ParameterBlocks& blocks) {
  BuiltProblem built{std::make_unique<ceres::Problem>(), {}, nullptr};
  ceres::Problem& problem = *built.problem;
  // One kernel shared by all residuals (the problem deletes it once). (2.20) vs (2.6).
  ceres::LossFunction* loss = nullptr;
  if (options.loss == Loss::huber)
    loss = built.huber = new ceres::LossFunctionWrapper(new ceres::HuberLoss(options.huber_scale_px), ceres::TAKE_OWNERSHIP);
  for (int i : used) {
    const Observation& o = observations[i];
    problem.AddResidualBlock(make_cost(model, o.end_effector, o.joints, o.pixel).release(), loss,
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

/// LM on the built problem; with the adaptive Huber kernel, re-solves after moving b to the
/// residuals' noise (SolveOptions::adapt_huber_scale). Records iterations and the final b.
ceres::Solver::Summary solve(const CalibrationModel& model, const std::vector<Observation>& used, int num_parameters,
                             const SolveOptions& options, const camera::Intrinsics& image, BuiltProblem& built,
                             const ParameterBlocks& blocks, CalibrationResult& result) {
  constexpr int kMaxSolves = 3;
  ceres::Solver::Summary summary;
  double b = options.huber_scale_px;
  for (int solve = 1;; ++solve) {
    ceres::Solve(solver_options(options), built.problem.get(), &summary);
    result.iterations += summary.num_successful_steps + summary.num_unsuccessful_steps;
    if (!built.huber || !options.adapt_huber_scale || solve == kMaxSolves) break;
    const double adapted = adapted_huber_scale(residuals(model, blocks.to_parameters(image), used), num_parameters, options);
    if (adapted > 0.8 * b && adapted < 1.25 * b) break;   // settled
    b = adapted;
    built.huber->Reset(new ceres::HuberLoss(b), ceres::TAKE_OWNERSHIP);
  }
  result.huber_scale_px = built.huber ? b : 0.0;
  return summary;
}

/// SolveOptions::reject_outliers_sigmas: moves the gross outliers of a robust solve from
/// result.used to result.skipped (if at least ceil(L/2) observations remain). True if any.
bool reject_outliers(const CalibrationModel& model, const std::vector<Observation>& observations, int num_parameters,
                     const SolveOptions& options, const CalibrationParameters& estimate, CalibrationResult& result) {
  std::vector<Observation> used;
  for (int i : result.used) used.push_back(observations[i]);
  const auto e = residuals(model, estimate, used);
  const double threshold =
      std::max(options.reject_outliers_sigmas * inlier_sigma(e, num_parameters), options.min_reject_px);
  std::vector<int> kept;
  std::vector<SkippedObservation> rejected;
  for (size_t k = 0; k < e.size(); ++k) {
    if (e[k].norm() <= threshold) kept.push_back(result.used[k]);
    else rejected.push_back({result.used[k], fmt::format("outlier: residual {:.1f} px > {:.2f} px after the robust solve",
                                                         e[k].norm(), threshold)});
  }
  if (rejected.empty() || static_cast<int>(kept.size()) < required_observations(num_parameters)) return false;
  std::vector<int> before(model.end_effectors().size(), 0), after(model.end_effectors().size(), 0);
  for (int i : result.used) ++before[observations[i].end_effector];
  for (int i : kept) ++after[observations[i].end_effector];
  for (size_t c = 0; c < before.size(); ++c)
    if (before[c] > 0 && after[c] == 0) return false;   // a chain's parameters would lose every observation
  for (const auto& r : rejected) spdlog::info("calibration: observation {} dropped, {}", r.index, r.reason);
  result.used = std::move(kept);
  result.skipped.insert(result.skipped.end(), rejected.begin(), rejected.end());
  return true;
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

  std::vector<Observation> used;
  for (int i : result.used) used.push_back(observations[i]);
  result.initial_rmse_px = rmse_px(model, initial, used);

  ParameterBlocks blocks = ParameterBlocks::from(initial);
  BuiltProblem built = build_problem(model, observations, result.used, options, selection, blocks);
  ceres::Solver::Summary summary = solve(model, used, L, options, initial.intrinsics, built, blocks, result);
  if (built.huber && options.reject_outliers_sigmas > 0 &&
      reject_outliers(model, observations, L, options, blocks.to_parameters(initial.intrinsics), result)) {
    used.clear();
    for (int i : result.used) used.push_back(observations[i]);
    built = build_problem(model, observations, result.used, options, selection, blocks);
    summary = solve(model, used, L, options, initial.intrinsics, built, blocks, result);
    n = static_cast<int>(result.used.size());
  }

  result.parameters = blocks.to_parameters(initial.intrinsics);
  result.residuals = residuals(model, result.parameters, used);
  result.rmse_px = rms_of(result.residuals);
  result.converged = summary.termination_type == ceres::CONVERGENCE;
  result.termination = summary.BriefReport();
  const auto all_names = model.parameter_names();
  for (int a : active) result.parameter_names.push_back(all_names[a]);
  if (options.compute_covariance && 2 * n > L) {
    // Residual variance from the (robustified) final cost: 2 * cost = sum rho(||e_i||^2).
    const double sigma2 = 2.0 * summary.final_cost / (2.0 * n - L);
    result.covariance_valid = covariance_of(*built.problem, built.estimated_blocks, blocks.camera_rotation.data(), sigma2,
                                            result.covariance);
    if (!result.covariance_valid) spdlog::warn("calibration: J is rank deficient, no covariance");
  }
  result.solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace humanav::calibration
