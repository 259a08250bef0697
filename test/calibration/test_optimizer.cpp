// The least-squares calibration (thesis 2.1.2/2.1.3) on synthetic observations of a perturbed Nao.

#include "synthetic_robot.hpp"

#include <humanav/calibration/selection.hpp>

#include <gtest/gtest.h>

#include <algorithm>

#include <ctime>
#include <random>

using namespace humanav;
using namespace humanav::calibration;
using namespace humanav::calibration::test;

namespace {

/// 60 postures chosen by O_D at the nominal parameters (well-chosen, as in 2.3.2).
const std::vector<int>& well_chosen_60() {
  static const std::vector<int> set = [] {
    const Scenario& s = scenario();
    PoolJacobian J(s.robot.model, s.robot.nominal, s.pool.postures);
    Availability all(s.pool.postures.size(), true);
    return select_at_fixed_theta(s.robot.model, s.pool.postures, J, ObservabilityIndex::D, 21, 60, 3, 1, all);
  }();
  return set;
}

double relative_error(double estimate, double truth) { return std::abs(estimate / truth - 1.0); }

}  // namespace

TEST(Optimizer, RecoversJointOffsetsAndIntrinsicsFrom60Postures) {
  const Scenario& s = scenario();
  const auto observations = pick(s.observations, well_chosen_60());
  const std::clock_t cpu_start = std::clock();
  const CalibrationResult r = calibrate(s.robot.model, observations, s.robot.nominal);
  const double cpu_seconds = double(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  std::printf("60 postures: %d iterations, %.3f s wall, %.3f s cpu; RMSE %.2f -> %.3f px; validation %.3f px\n",
              r.iterations, r.solve_seconds, cpu_seconds, r.initial_rmse_px, r.rmse_px,
              rmse_px(s.robot.model, r.parameters, s.validation));

  EXPECT_TRUE(r.converged) << r.termination;
  EXPECT_GT(r.initial_rmse_px, 20.0);   // the perturbation is like an uncalibrated Nao
  EXPECT_LT(r.rmse_px, 0.5);            // 0.3 px noise per axis: 0.42 px expected, less by the fit
  EXPECT_LT(rmse_px(s.robot.model, r.parameters, s.validation), 0.6);
  EXPECT_LT(s.robot.joint_offset_rms_error_deg(r.parameters), 0.2);
  const auto& k = r.parameters.intrinsics;
  const auto& truth = s.robot.true_intrinsics;
  EXPECT_LT(relative_error(k.fx, truth.fx), 0.01);
  EXPECT_LT(relative_error(k.fy, truth.fy), 0.01);
  EXPECT_LT(relative_error(k.cx, truth.cx), 0.01);
  EXPECT_LT(relative_error(k.cy, truth.cy), 0.01);
  EXPECT_NEAR(k.kappa, truth.kappa, 0.005);
  EXPECT_LT(cpu_seconds, 0.5);   // target 0.2 s on one core; loose here against a loaded machine
}

TEST(Optimizer, ReportsCovarianceOfNamedParameters) {
  const Scenario& s = scenario();
  const CalibrationResult r = calibrate(s.robot.model, pick(s.observations, well_chosen_60()), s.robot.nominal);
  ASSERT_TRUE(r.covariance_valid);
  ASSERT_EQ(r.num_parameters(), 41);
  EXPECT_EQ(r.parameter_names, s.robot.model.parameter_names());
  ASSERT_EQ(r.covariance.rows(), 41);
  EXPECT_LT((r.covariance - r.covariance.transpose()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT(r.covariance.diagonal().minCoeff(), 0.0);
  // The estimate lies within a few standard deviations of the truth.
  for (size_t j = 0; j < s.robot.model.joints().size(); ++j) {
    const auto& joint = s.robot.model.joints()[j];
    const double sd = r.stddev("offset." + joint.name);
    EXPECT_GT(sd, 0.0);
    EXPECT_LT(std::abs(r.parameters.joint_offsets[j] - s.robot.true_offsets[joint.variable]), 5 * sd + 1e-4) << joint.name;
  }
  EXPECT_LT(std::abs(r.parameters.intrinsics.fx - s.robot.true_intrinsics.fx), 5 * r.stddev("fx"));
}

TEST(Optimizer, HuberResistsCorruptedMeasurementsWhereQuadraticDegrades) {
  // 2.3.2: 10 of 60 marker locations randomised over the whole image.
  const Scenario& s = scenario();
  const auto clean = pick(s.observations, well_chosen_60());
  auto corrupted = clean;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 640.0), v(0.0, 480.0);
  for (size_t i = 0; i < corrupted.size(); i += 6) corrupted[i].pixel = {u(rng), v(rng)};

  SolveOptions huber, quadratic;
  quadratic.loss = Loss::quadratic;
  const auto& m = s.robot.model;
  const double clean_rmse = rmse_px(m, calibrate(m, clean, s.robot.nominal, huber).parameters, s.validation);
  const double huber_rmse = rmse_px(m, calibrate(m, corrupted, s.robot.nominal, huber).parameters, s.validation);
  const double quadratic_rmse = rmse_px(m, calibrate(m, corrupted, s.robot.nominal, quadratic).parameters, s.validation);
  std::printf("validation RMSE: clean %.3f px, 10/60 corrupted: Huber %.3f px, quadratic %.3f px\n", clean_rmse,
              huber_rmse, quadratic_rmse);
  // (2.21) with a fixed b, not adapted to the noise: still far better than quadratic.
  SolveOptions fixed;
  fixed.adapt_huber_scale = false;
  fixed.huber_scale_px = 5.0;
  const double fixed_rmse = rmse_px(m, calibrate(m, corrupted, s.robot.nominal, fixed).parameters, s.validation);
  std::printf("fixed b = 5 px: %.3f px\n", fixed_rmse);
  EXPECT_LT(fixed_rmse, 0.01 * quadratic_rmse);
  EXPECT_LT(huber_rmse, 1.5 * clean_rmse);
  EXPECT_GT(quadratic_rmse, 5.0 * clean_rmse);
}

TEST(Optimizer, DropsTheGrossOutliersOfTheRobustSolveAndSaysWhy) {
  const Scenario& s = scenario();
  const auto& m = s.robot.model;
  const auto clean = pick(s.observations, well_chosen_60());
  auto corrupted = clean;
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0.0, 640.0), v(0.0, 480.0);
  std::vector<int> bad;
  for (int i = 3; i < 60; i += 6) bad.push_back(i), corrupted[i].pixel = {u(rng), v(rng)};

  const CalibrationResult fit = calibrate(m, corrupted, s.robot.nominal);
  std::vector<int> dropped;
  for (const auto& k : fit.skipped) {
    EXPECT_NE(k.reason.find("outlier: standardised residual"), std::string::npos) << k.reason;
    dropped.push_back(k.index);
  }
  std::sort(dropped.begin(), dropped.end());
  EXPECT_EQ(dropped, bad) << "exactly the corrupted ones";
  EXPECT_EQ(fit.used.size(), 50u);
  const double clean_rmse = rmse_px(m, calibrate(m, clean, s.robot.nominal).parameters, s.validation);
  EXPECT_LT(rmse_px(m, fit.parameters, s.validation), 1.2 * clean_rmse);

  SolveOptions plain;   // (2.20/2.21) alone keeps every observation
  plain.reject_outliers_sigmas = 0;
  EXPECT_TRUE(calibrate(m, corrupted, s.robot.nominal, plain).skipped.empty());
  EXPECT_TRUE(calibrate(m, clean, s.robot.nominal).skipped.empty()) << "no inlier is ever dropped";
}

// Gross outliers concentrated on one chain bend that chain's offsets during the Huber solve,
// so that its inliers get large residuals too; data snooping drops the worst one at a time and
// re-solves, which gives the bent inliers back (a one-shot threshold would drop them as well).
TEST(Optimizer, DataSnoopingRecoversFromOutliersConcentratedOnOneChain) {
  const Scenario& s = scenario();
  const auto& m = s.robot.model;
  const auto clean = pick(s.observations, well_chosen_60());
  auto corrupted = clean;
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(0.0, 640.0), v(0.0, 480.0);
  std::vector<int> bad;
  const int foot = m.end_effector_index("r_foot");
  for (int i = 0; i < 60 && bad.size() < 6; ++i)
    if (corrupted[i].end_effector == foot) bad.push_back(i), corrupted[i].pixel = {u(rng), v(rng)};
  ASSERT_EQ(bad.size(), 6u);
  const CalibrationResult fit = calibrate(m, corrupted, s.robot.nominal);
  std::vector<int> dropped;
  for (const auto& k : fit.skipped) dropped.push_back(k.index);
  std::sort(dropped.begin(), dropped.end());
  EXPECT_EQ(dropped, bad);
  const double clean_rmse = rmse_px(m, calibrate(m, clean, s.robot.nominal).parameters, s.validation);
  EXPECT_LT(rmse_px(m, fit.parameters, s.validation), 1.2 * clean_rmse);
}

TEST(Optimizer, RefusesWithoutObservationsCountingTheParametersAskedFor) {
  const Scenario& s = scenario();
  SolveOptions left_arm;
  left_arm.parameters = ParameterSelection::only({"l_hand"});
  try {
    calibrate(s.robot.model, {}, s.robot.nominal, left_arm);
    FAIL() << "calibrated without observations";
  } catch (const InsufficientObservations& e) {
    EXPECT_EQ(e.parameters(), 19) << "5 intrinsics, 6 camera, 3 marker, 5 offsets (HeadYaw + 4 arm joints)";
    EXPECT_EQ(e.missing(), 10);
  }
}

TEST(Optimizer, RefusesFewerThanHalfTheParameterCount) {
  const Scenario& s = scenario();
  const auto observations = pick(s.observations, {0, 1, 2, 3, 4, 200, 201, 202, 203, 204, 300, 301, 302, 303, 304,
                                                  450, 451, 452, 453, 454});   // 20 < ceil(41/2)
  try {
    calibrate(s.robot.model, observations, s.robot.nominal);
    FAIL() << "calibrated with 20 observations";
  } catch (const InsufficientObservations& e) {
    EXPECT_EQ(e.parameters(), 41);
    EXPECT_EQ(e.required(), 21);
    EXPECT_EQ(e.missing(), 1);
    EXPECT_NE(std::string(e.what()).find("1 missing"), std::string::npos) << e.what();
  }
}

TEST(Optimizer, SkipsUnusableObservationsWithAReason) {
  const Scenario& s = scenario();
  auto observations = pick(s.observations, well_chosen_60());
  const int missing_variable = s.robot.model.end_effectors()[observations[3].end_effector].chain_variables[2];
  observations[3].joints[missing_variable] = std::nan("");
  observations[4].joints.resize(3);
  observations[5].end_effector = 9;
  const CalibrationResult r = calibrate(s.robot.model, observations, s.robot.nominal);
  ASSERT_EQ(r.skipped.size(), 3u);
  EXPECT_EQ(r.used.size(), 57u);
  EXPECT_NE(r.skipped[0].reason.find(s.robot.model.robot().variable_name(missing_variable) + " missing"),
            std::string::npos)
      << r.skipped[0].reason;
  EXPECT_NE(r.skipped[1].reason.find("entries"), std::string::npos) << r.skipped[1].reason;
  EXPECT_NE(r.skipped[2].reason.find("end effector"), std::string::npos) << r.skipped[2].reason;
  EXPECT_LT(s.robot.joint_offset_rms_error_deg(r.parameters), 0.25);
}

TEST(Optimizer, CalibratesTheArmsAloneWithLegParametersHeld) {
  const Scenario& s = scenario();
  const auto& m = s.robot.model;
  std::vector<Observation> arms;
  for (const auto& o : pick(s.observations, well_chosen_60()))
    if (m.end_effectors()[o.end_effector].name.find("hand") != std::string::npos) arms.push_back(o);
  for (int i = 0; arms.size() < 40; i += 7)   // top up with pool postures of the arms
    if (m.end_effectors()[s.observations[i].end_effector].name.find("hand") != std::string::npos)
      arms.push_back(s.observations[i]);
  SolveOptions options;
  options.parameters = ParameterSelection::only({"l_hand", "r_hand"});
  const CalibrationResult r = calibrate(m, arms, s.robot.nominal, options);
  EXPECT_EQ(r.num_parameters(), 5 + 6 + 2 * 3 + 9);   // HeadYaw and 4 joints per arm
  for (int j : m.end_effectors()[m.end_effector_index("l_foot")].calibrated_joints)
    if (m.joints()[j].name != "HeadYaw") {
      EXPECT_EQ(r.parameters.joint_offsets[j], 0.0) << m.joints()[j].name;
    }
  EXPECT_EQ(r.parameters.markers[m.end_effector_index("r_foot")], s.robot.nominal.markers[m.end_effector_index("r_foot")]);
  double sum = 0;
  for (int j : {0, 1, 2, 3, 4, 5, 6, 7, 8}) {   // HeadYaw and the arm joints, model order
    const double e = r.parameters.joint_offsets[j] - s.robot.true_offsets[m.joints()[j].variable];
    sum += e * e;
  }
  EXPECT_LT(std::sqrt(sum / 9) * 180 / M_PI, 0.2);
  EXPECT_LT(r.rmse_px, 0.5);
}

TEST(Optimizer, PredictionJacobianMatchesFiniteDifferences) {
  const Scenario& s = scenario();
  const auto& m = s.robot.model;
  CalibrationParameters p = s.robot.nominal;
  p.intrinsics.kappa = -0.04;
  for (size_t j = 0; j < p.joint_offsets.size(); ++j) p.joint_offsets[j] = 0.01 * (j % 5);
  for (int posture : {5, 250, 400, 590}) {
    const auto& q = s.pool.postures[posture];
    const auto J = prediction_jacobian(m, p, q.end_effector, q.joints);
    const Eigen::Vector2d z0 = predict(m, p, q.end_effector, q.joints);
    const auto names = m.parameter_names();
    for (int c = 0; c < m.num_parameters(); ++c) {
      const double h = 1e-6;
      CalibrationParameters d = p;
      const auto& L = m.layout();
      if (c < 5) (&d.intrinsics.fx)[c] += h;   // fx fy cx cy kappa are consecutive
      else if (c < 8) d.camera_in_reference.translation()[c - 5] += h;
      else if (c < 11)   // left perturbation, as Ceres' quaternion manifold
        d.camera_in_reference.linear() = Eigen::AngleAxisd(h, Eigen::Vector3d::Unit(c - 8)).toRotationMatrix() *
                                         p.camera_in_reference.linear();
      else if (c < L.joint(0)) d.markers[(c - L.kMarkers) / 3][(c - L.kMarkers) % 3] += h;
      else d.joint_offsets[c - L.joint(0)] += h;
      const Eigen::Vector2d numeric = (predict(m, d, q.end_effector, q.joints) - z0) / h;
      EXPECT_NEAR((J.col(c) - numeric).norm(), 0.0, 1e-3 * (1.0 + numeric.norm()))
          << names[c] << " analytic " << J.col(c).transpose() << " numeric " << numeric.transpose();
    }
  }
}
