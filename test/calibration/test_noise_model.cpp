// The per-observation noise model (noise_model.hpp): J_q, the predicted covariance, the
// whitening, and what weighting buys in the least squares and in the selection.

#include "synthetic_robot.hpp"

#include <humanav/calibration/noise_model.hpp>
#include <humanav/calibration/observability.hpp>
#include <humanav/calibration/selection.hpp>

#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include <random>

using namespace humanav;
using namespace humanav::calibration;
using namespace humanav::calibration::test;

namespace {

constexpr double kDeg = M_PI / 180.0;

/// The first pool posture of each end effector.
std::vector<const Posture*> one_posture_per_chain(const Scenario& s) {
  std::vector<const Posture*> out(s.robot.model.end_effectors().size(), nullptr);
  for (const auto& p : s.pool.postures)
    if (!out[p.end_effector]) out[p.end_effector] = &p;
  return out;
}

/// RMS distance (px) between the estimate's and the true robot's marker pixels on the
/// validation postures: the error of theta, without the validation set's own noise.
double prediction_error_px(const SyntheticRobot& robot, const CalibrationParameters& p,
                           const std::vector<Observation>& postures) {
  double sum = 0;
  for (const auto& o : postures)
    sum += (predict(robot.model, p, o.end_effector, o.joints) - robot.true_pixel(o.end_effector, o.joints)).squaredNorm();
  return std::sqrt(sum / static_cast<double>(postures.size()));
}

}  // namespace

TEST(NoiseModel, ReadingJacobianMatchesFiniteDifferencesOfThePrediction) {
  const Scenario& s = scenario();
  const auto& m = s.robot.model;
  for (const Posture* p : one_posture_per_chain(s)) {
    const auto J = reading_jacobian(m, s.robot.nominal, p->end_effector, p->joints);
    const auto& variables = m.end_effectors()[p->end_effector].chain_variables;
    ASSERT_EQ(J.cols(), static_cast<Eigen::Index>(variables.size()));
    for (size_t k = 0; k < variables.size(); ++k) {
      constexpr double h = 1e-6;
      auto plus = p->joints, minus = p->joints;
      plus[variables[k]] += h, minus[variables[k]] -= h;
      m.robot().apply_mimic(plus), m.robot().apply_mimic(minus);   // a master moves its mimic joint
      const Eigen::Vector2d numeric = (predict(m, s.robot.nominal, p->end_effector, plus) -
                                       predict(m, s.robot.nominal, p->end_effector, minus)) / (2 * h);
      EXPECT_LT((J.col(k) - numeric).norm(), 1e-4 * (1.0 + numeric.norm()))
          << m.end_effectors()[p->end_effector].name << " " << m.robot().variable_name(variables[k]);
    }
    EXPECT_GT(J.norm(), 100.0);   // px/rad: a marker 0.2 m away moves ~2-3 px per degree
  }
}

TEST(NoiseModel, CovarianceIsDetectorPlusEncodersThroughTheReadingJacobian) {
  const Scenario& s = scenario();
  const auto& m = s.robot.model;
  const Posture& p = *one_posture_per_chain(s)[0];
  NoiseModel noise;
  noise.detector_sigma_px = 0.2;
  noise.encoder_sigma_rad = 0.05 * kDeg;
  const auto c = measurement_covariance(m, s.robot.nominal, p.end_effector, p.joints, noise);
  const auto Jq = reading_jacobian(m, s.robot.nominal, p.end_effector, p.joints);
  EXPECT_TRUE(c.detector.isApprox(0.04 * Eigen::Matrix2d::Identity()));
  EXPECT_TRUE(c.encoders.isApprox(std::pow(0.05 * kDeg, 2) * Jq * Jq.transpose()));
  EXPECT_GT(c.encoders.trace(), c.detector.trace()) << "0.05 deg moves a hand marker by more than 0.2 px";

  // The detector term follows the apparent board size when asked to: twice the squares, half the sigma.
  noise.detector_exponent = 1.0;
  const MarkerView view = predict_marker_view(m, s.robot.nominal, p.end_effector, p.joints, noise.board_square_m);
  EXPECT_GT(view.distance_m, 0.05);
  EXPECT_LE(view.cos_view, 1.0);
  EXPECT_GT(view.cos_view, 0.4);   // the pool keeps boards within 60 deg of face-on
  EXPECT_TRUE(view.pixel.isApprox(predict(m, s.robot.nominal, p.end_effector, p.joints)));
  const double sigma = std::sqrt(measurement_covariance(m, s.robot.nominal, p.end_effector, p.joints, noise).detector(0, 0));
  EXPECT_NEAR(sigma, 0.2 * noise.reference_square_px / view.square_px, 1e-9);
  noise.board_square_m *= 2;
  const double bigger =
      std::sqrt(measurement_covariance(m, s.robot.nominal, p.end_effector, p.joints, noise).detector(0, 0));
  EXPECT_NEAR(bigger, 0.5 * sigma, 0.02 * sigma);

  noise.enabled = false;   // the thesis' (2.6): the same for every observation
  const auto off = measurement_covariance(m, s.robot.nominal, p.end_effector, p.joints, noise);
  EXPECT_TRUE(off.total().isApprox(Eigen::Matrix2d::Identity()));
}

TEST(NoiseModel, WhitenerMakesTheCovarianceTheReferenceTimesIdentity) {
  Eigen::Matrix2d sigma;
  sigma << 0.09, 0.03, 0.03, 0.04;
  const double reference = 0.05;
  const Eigen::Matrix2d W = whitener(sigma, reference);
  EXPECT_TRUE((W * sigma * W.transpose()).isApprox(reference * Eigen::Matrix2d::Identity(), 1e-12));
  EXPECT_TRUE(W.isApprox(W.transpose()));
  EXPECT_NEAR(reference_variance({sigma, 2 * sigma}), 1.5 * 0.5 * sigma.trace(), 1e-15);
}

TEST(NoiseModel, PoolJacobianRowsAreWhitenedBeforeTheColumnScaling) {
  const Scenario& s = scenario();
  const auto& m = s.robot.model;
  std::vector<Posture> pool(s.pool.postures.begin(), s.pool.postures.begin() + 40);
  NoiseModel noise;
  noise.encoder_sigma_rad = 0.05 * kDeg;
  const PoolJacobian weighted(m, s.robot.nominal, pool, {}, noise);
  noise.enabled = false;
  const PoolJacobian plain(m, s.robot.nominal, pool, {}, noise);
  // Undo the column scaling (a positive diagonal D): weighted = W J D_w, plain = J D_p.
  // Hence for each posture the blocks relate by W_i up to the columns' factors, which are the
  // same for all postures: W_i^-1 weighted_i D_w^-1 = plain_i D_p^-1. Check the ratio of the
  // column factors is the same for two postures.
  noise.enabled = true;
  std::vector<Eigen::Matrix2d> covariances;
  for (const auto& p : pool) covariances.push_back(measurement_covariance(m, s.robot.nominal, p.end_effector, p.joints, noise).total());
  const double reference = reference_variance(covariances);
  Eigen::RowVectorXd ratio_first;
  for (int i : {0, 39}) {
    const Eigen::MatrixXd unwhitened = whitener(covariances[i], reference).inverse() * weighted.block(i);
    const Eigen::MatrixXd p = plain.block(i);
    Eigen::RowVectorXd ratio(p.cols());
    for (Eigen::Index c = 0; c < p.cols(); ++c) {
      const Eigen::Index r = std::abs(p(0, c)) > std::abs(p(1, c)) ? 0 : 1;
      ratio[c] = std::abs(p(r, c)) > 1e-9 ? unwhitened(r, c) / p(r, c) : 0.0;
      if (ratio[c] != 0.0) {
        EXPECT_NEAR(unwhitened(1 - r, c), ratio[c] * p(1 - r, c), 1e-6 * (1 + std::abs(p(r, c) * ratio[c])));
      }
    }
    if (i == 0) {
      ratio_first = ratio;
      continue;
    }
    for (Eigen::Index c = 0; c < ratio.size(); ++c) {
      if (ratio[c] != 0.0 && ratio_first[c] != 0.0) {
        EXPECT_NEAR(ratio[c], ratio_first[c], 1e-6 * std::abs(ratio_first[c]));
      }
    }
  }
}

/// A strongly posture-dependent noise: the detector's sigma grows with the square of the
/// board's distance (0.3 px per axis for 10 px squares), the encoders are exact.
NoiseModel distance_dependent_noise() {
  NoiseModel noise;
  noise.detector_sigma_px = 0.3;
  noise.detector_exponent = 2.0;
  noise.encoder_sigma_rad = 1e-9;
  return noise;
}

/// Observations of `postures` with pixel noise drawn from `noise`'s covariance at the truth's
/// neighbourhood (the nominal parameters: the board size hardly depends on the calibration).
std::vector<Observation> observe_with(const SyntheticRobot& robot, const std::vector<Posture>& postures,
                                      const NoiseModel& noise, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  std::vector<Observation> out;
  for (const auto& p : postures) {
    const Eigen::Matrix2d c = measurement_covariance(robot.model, robot.nominal, p.end_effector, p.joints, noise).total();
    const Eigen::Matrix2d root = Eigen::LLT<Eigen::Matrix2d>(c).matrixL();
    out.push_back({p.end_effector, p.joints, robot.true_pixel(p.end_effector, p.joints) + root * Eigen::Vector2d(unit(rng), unit(rng))});
  }
  return out;
}

// Gauss-Markov: with the correct per-observation covariance, weighted least squares estimates
// theta better than the unweighted (2.6).
TEST(NoiseModel, WeightedSolveBeatsUnweightedUnderPostureDependentNoise) {
  const Scenario& s = scenario();
  const auto& m = s.robot.model;
  SolveOptions weighted, unweighted;
  weighted.compute_covariance = unweighted.compute_covariance = false;
  weighted.noise = distance_dependent_noise();
  unweighted.noise.enabled = false;
  std::vector<Posture> postures;
  for (size_t i = 0; i < s.pool.postures.size(); i += 4) postures.push_back(s.pool.postures[i]);   // 150
  double error_weighted = 0, error_unweighted = 0;
  for (uint64_t draw = 1; draw <= 3; ++draw) {
    const auto observations = observe_with(s.robot, postures, weighted.noise, 100 + draw);
    const double w = prediction_error_px(s.robot, calibrate(m, observations, s.robot.nominal, weighted).parameters, s.validation);
    const double u = prediction_error_px(s.robot, calibrate(m, observations, s.robot.nominal, unweighted).parameters, s.validation);
    std::printf("draw %lu: prediction error against the truth: weighted %.3f px, unweighted %.3f px\n", draw, w, u);
    error_weighted += w, error_unweighted += u;
  }
  EXPECT_LT(error_weighted, 0.9 * error_unweighted);
}

// O_D (2.24) on the whitened Jacobian is the D-criterion of the weighted problem: it prefers
// the postures measured well and picks a better design for that noise than O_D on the plain J.
TEST(NoiseModel, WhitenedSelectionPrefersWellMeasuredPostures) {
  const Scenario& s = scenario();
  const auto& m = s.robot.model;
  const NoiseModel noise = distance_dependent_noise();
  NoiseModel off;
  off.enabled = false;
  const PoolJacobian whitened(m, s.robot.nominal, s.pool.postures, {}, noise);
  const PoolJacobian plain(m, s.robot.nominal, s.pool.postures, {}, off);
  const Availability all(s.pool.postures.size(), true);
  const auto select = [&](const PoolJacobian& J) {
    return select_at_fixed_theta(m, s.pool.postures, J, ObservabilityIndex::D, 21, 25, 3, 1, all);
  };
  const std::vector<int> chosen_weighted = select(whitened), chosen_plain = select(plain);
  const auto mean_sigma = [&](const std::vector<int>& set) {
    double sum = 0;
    for (int q : set) {
      const auto& p = s.pool.postures[q];
      sum += std::sqrt(measurement_covariance(m, s.robot.nominal, p.end_effector, p.joints, noise).total()(0, 0));
    }
    return sum / static_cast<double>(set.size());
  };
  const double od_weighted = SetInformation(whitened, chosen_weighted).index(ObservabilityIndex::D);
  const double od_plain = SetInformation(whitened, chosen_plain).index(ObservabilityIndex::D);
  std::printf("whitened selection: O_D %.4f, mean sigma %.3f px; unweighted selection: O_D %.4f, mean sigma %.3f px\n",
              od_weighted, mean_sigma(chosen_weighted), od_plain, mean_sigma(chosen_plain));
  EXPECT_GT(od_weighted, 1.1 * od_plain);
  EXPECT_LT(mean_sigma(chosen_weighted), 0.9 * mean_sigma(chosen_plain));
}

// Helmert's variance-component estimation recovers the two sigmas from residuals drawn with them.
TEST(NoiseModel, EstimatesDetectorAndEncoderSigmasFromResiduals) {
  const Scenario& s = scenario();
  const auto& m = s.robot.model;
  NoiseModel truth;
  truth.detector_sigma_px = 0.15;
  truth.encoder_sigma_rad = 0.01 * kDeg;
  std::vector<int> eefs;
  std::vector<robot::JointVector<double>> joints;
  std::vector<Eigen::Matrix2d> roots;
  for (const auto& p : s.pool.postures) {
    const Eigen::Matrix2d c = measurement_covariance(m, s.robot.nominal, p.end_effector, p.joints, truth).total();
    roots.push_back(Eigen::LLT<Eigen::Matrix2d>(c).matrixL());
    eefs.push_back(p.end_effector), joints.push_back(p.joints);
  }
  const NoiseModel prior;   // 0.05 px, 0.029 deg: off by 3x each
  double detector = 0, encoder = 0;
  constexpr int kDraws = 4;
  for (uint64_t draw = 0; draw < kDraws; ++draw) {
    std::mt19937_64 rng(3 + draw);
    std::normal_distribution<double> unit(0.0, 1.0);
    std::vector<Eigen::Vector2d> residuals;
    for (const auto& root : roots) residuals.push_back(root * Eigen::Vector2d(unit(rng), unit(rng)));
    const NoiseModel estimate = estimate_noise_model(m, s.robot.nominal, eefs, joints, residuals, 0, prior);
    std::printf("estimated detector %.4f px (true 0.15), encoder %.5f deg (true 0.01) from %zu residuals\n",
                estimate.detector_sigma_px, estimate.encoder_sigma_rad / kDeg, residuals.size());
    detector += estimate.detector_sigma_px / kDraws, encoder += estimate.encoder_sigma_rad / kDeg / kDraws;
  }
  EXPECT_NEAR(detector, 0.15, 0.015);
  EXPECT_NEAR(encoder, 0.01, 0.001);
}
