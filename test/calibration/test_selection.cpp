// Pool generation (2.2.1), observability indices (2.22-2.28), Algorithms 1 and 2 (2.2.2).

#include "synthetic_robot.hpp"

#include <humanav/calibration/selection.hpp>

#include <gtest/gtest.h>

#include <random>

using namespace humanav;
using namespace humanav::calibration;
using namespace humanav::calibration::test;

namespace {

const ObservabilityIndex kAllIndices[] = {ObservabilityIndex::D, ObservabilityIndex::A, ObservabilityIndex::NAI,
                                          ObservabilityIndex::E};

const PoolJacobian& nominal_jacobian() {
  static const PoolJacobian J(scenario().robot.model, scenario().robot.nominal, scenario().pool.postures);
  return J;
}

std::vector<int> random_set(int pool_size, int size, uint64_t seed) { return select_random(pool_size, size, seed); }

/// The fast value agrees with the SVD of the set; a singular set (smallest singular value ~0:
/// e.g. a marker seen once) has index 0.
void expect_same_index(double fast, const PoolJacobian& J, const std::vector<int>& set, ObservabilityIndex index,
                       ColumnScaling scaling, const std::string& what) {
  if (observability_index(ObservabilityIndex::E, J, set, scaling) < 1e-6) {
    EXPECT_EQ(fast, 0.0) << what << " (singular)";
    return;
  }
  const double reference = observability_index(index, J, set, scaling);
  EXPECT_NEAR(fast, reference, 1e-6 * reference) << what;
}

}  // namespace

TEST(Pool, AcceptedPosturesPassEveryCheck) {
  const Scenario& s = scenario();
  ASSERT_EQ(s.pool.postures.size(), 600u);   // 150 per end effector
  PoolConfig config;
  PostureValidator validator(s.robot.model, s.robot.nominal, config);
  const camera::CameraModel camera(s.robot.nominal.intrinsics);
  for (size_t i = 0; i < s.pool.postures.size(); i += 10) {
    const Posture& p = s.pool.postures[i];
    EXPECT_EQ(validator.check(p.end_effector, p.joints), PostureCheck::ok);
    EXPECT_TRUE(camera.in_image(p.predicted, config.image_margin_px));
    EXPECT_TRUE(s.robot.model.robot().violated_limit(p.joints).empty());
  }
  for (const auto& stats : s.pool.statistics) {
    EXPECT_EQ(stats.accepted, 150) << stats.end_effector;
    long total = 0;
    for (long n : stats.outcomes) total += n;
    EXPECT_EQ(total, stats.draws);
  }
  // The arms get rejected for every reason the thesis names.
  for (int check = 1; check < 6; ++check) EXPECT_GT(s.pool.statistics[0].outcomes[check], 0) << to_string(PostureCheck(check));
}

TEST(Pool, IsSeededAndSamplesOnlyTheObservedChain) {
  const Scenario& s = scenario();
  PoolConfig config;
  config.postures_per_end_effector = 5;
  config.end_effectors = {"r_hand"};
  config.seed = 3;
  const Pool a = generate_pool(s.robot.model, s.robot.nominal, config);
  const Pool b = generate_pool(s.robot.model, s.robot.nominal, config);
  ASSERT_EQ(a.postures.size(), 5u);
  const auto neutral = s.robot.model.neutral_configuration();
  const auto& chain = s.robot.model.end_effectors()[1].chain_variables;
  for (size_t i = 0; i < a.postures.size(); ++i) {
    EXPECT_EQ(a.postures[i].joints, b.postures[i].joints);
    EXPECT_EQ(a.postures[i].end_effector, 1);
    for (int v = 0; v < neutral.size(); ++v)
      if (std::find(chain.begin(), chain.end(), v) == chain.end()) {
        EXPECT_EQ(a.postures[i].joints[v], neutral[v]);
      }
  }
}

TEST(Pool, SightCylinderDetectsOcclusion) {
  const Scenario& s = scenario();
  PoolConfig wide;
  wide.sight_radius_m = 0.3;   // a cylinder this thick always grazes the body
  PostureValidator validator(s.robot.model, s.robot.nominal, wide);
  int occluded = 0;
  for (int i = 0; i < 40; ++i)
    occluded += validator.check(s.pool.postures[i].end_effector, s.pool.postures[i].joints) == PostureCheck::occluded;
  EXPECT_GT(occluded, 30);
}

TEST(Observability, FastIndicesMatchTheSvdOfTheScaledJacobian) {
  const PoolJacobian& J = nominal_jacobian();
  ASSERT_EQ(J.num_parameters(), 41);
  for (ColumnScaling scaling : {ColumnScaling::pool, ColumnScaling::per_set}) {
    const std::vector<int> set = random_set(J.size(), 25, 4);
    SetInformation info(J, set, scaling);
    const std::vector<int> candidates{30, 31, 200, 450};
    for (ObservabilityIndex index : kAllIndices) {
      const std::string name = to_string(index);
      expect_same_index(info.index(index), J, set, index, scaling, name);
      const auto with = info.with_each(index, candidates);
      for (size_t k = 0; k < candidates.size(); ++k) {
        auto bigger = set;
        bigger.push_back(candidates[k]);
        expect_same_index(with[k], J, bigger, index, scaling, name + " + " + std::to_string(candidates[k]));
      }
      const auto without = info.without_each(index);
      int singular = 0;
      for (size_t k = 0; k < set.size(); ++k) {
        auto smaller = set;
        smaller.erase(smaller.begin() + k);
        expect_same_index(without[k], J, smaller, index, scaling, name + " - " + std::to_string(set[k]));
        singular += without[k] == 0.0;
      }
      EXPECT_LT(singular, 5);
    }
  }
}

TEST(Observability, SingularSetsScoreZero) {
  const PoolJacobian& J = nominal_jacobian();
  const std::vector<int> too_small = random_set(J.size(), 15, 2);   // 30 rows < 41 columns
  SetInformation info(J, too_small);
  for (ObservabilityIndex index : kAllIndices) {
    EXPECT_EQ(observability_index(index, J, too_small), 0.0) << to_string(index);
    EXPECT_EQ(info.index(index), 0.0) << to_string(index);
  }
}

TEST(Selection, ExchangeNeverDecreasesTheIndex) {
  const Scenario& s = scenario();
  const PoolJacobian& J = nominal_jacobian();
  const Availability all(J.size(), true);
  std::mt19937_64 rng(9);
  for (ObservabilityIndex index : kAllIndices) {
    for (int start = 0; start < 2; ++start) {
      const auto set = sample_proportional_to_dof(s.robot.model, s.pool.postures, 21, all, rng);
      SearchOptions options;
      options.max_swaps = 15;   // enough to see it climb; keeps the spectral indices quick
      const auto exchanged = exchange(index, J, set, all, options);
      EXPECT_EQ(exchanged.size(), set.size());
      const double before = observability_index(index, J, set), after = observability_index(index, J, exchanged);
      EXPECT_GE(after, before * (1 - 1e-9)) << to_string(index);
      EXPECT_GT(after, before) << to_string(index);   // from a random start there is always a better set
    }
  }
}

TEST(Selection, SamplesInProportionToChainDof) {
  const Scenario& s = scenario();
  Availability available(s.pool.postures.size(), true);
  std::mt19937_64 rng(1);
  const auto sample = sample_proportional_to_dof(s.robot.model, s.pool.postures, 21, available, rng);
  ASSERT_EQ(sample.size(), 21u);
  std::vector<int> per(4, 0);
  for (int q : sample) ++per[s.pool.postures[q].end_effector];
  // Arms move 7 joints from the head, legs 8: 21 * 7/30 = 4.9, 21 * 8/30 = 5.6.
  EXPECT_EQ(per[0] + per[1], 10);
  EXPECT_EQ(per[2] + per[3], 11);
  for (int n : per) EXPECT_TRUE(n == 5 || n == 6);
  // Unavailable postures are never drawn; a chain with none left gives its share to the others.
  for (size_t q = 0; q < available.size(); ++q) available[q] = s.pool.postures[q].end_effector != 0;
  for (int q : sample_proportional_to_dof(s.robot.model, s.pool.postures, 21, available, rng))
    EXPECT_NE(s.pool.postures[q].end_effector, 0);
}

TEST(Selection, ODSelectBeatsRandomPostures) {
  const Scenario& s = scenario();
  SelectionConfig config;
  config.target_postures = 25;
  config.restarts = 5;
  const auto measure = [&](int q) { return MeasureOutcome::ok(s.observations[q]); };
  const SelectionResult selected = select_postures(s.robot.model, s.pool.postures, s.robot.nominal, config, measure);
  ASSERT_EQ(selected.selected.size(), 25u);
  EXPECT_EQ(selected.solves, 5);   // line 7 and one per added posture (21 -> 25)
  const double od_rmse = rmse_px(s.robot.model, selected.calibration.parameters, s.validation);

  double random_rmse = 0;
  const int repetitions = 5;
  for (int r = 0; r < repetitions; ++r) {
    const auto observations = pick(s.observations, select_random(static_cast<int>(s.pool.postures.size()), 25, 100 + r));
    SolveOptions options;
    options.compute_covariance = false;
    random_rmse += rmse_px(s.robot.model, calibrate(s.robot.model, observations, s.robot.nominal, options).parameters,
                           s.validation) / repetitions;
  }
  std::printf("25 postures: O_D-select %.3f px, random %.3f px (validation RMSE), selection %.2f s\n", od_rmse,
              random_rmse, selected.seconds);
  EXPECT_LT(od_rmse, 0.5 * random_rmse);
  EXPECT_LT(od_rmse, 1.0);
}

TEST(Selection, SkipsPosturesWhoseMeasurementFails) {
  const Scenario& s = scenario();
  SelectionConfig config;
  config.target_postures = 24;
  config.restarts = 2;
  config.reoptimize = false;
  std::set<int> asked;
  const auto measure = [&](int q) {
    asked.insert(q);
    if (q % 3 == 0) return MeasureOutcome::failed("no marker found");
    if (q % 3 == 1 && q % 2 == 0) {   // a joint reading missing
      Observation o = s.observations[q];
      o.joints[s.robot.model.end_effectors()[o.end_effector].chain_variables[0]] = std::nan("");
      return MeasureOutcome::ok(o);
    }
    return MeasureOutcome::ok(s.observations[q]);
  };
  const SelectionResult r = select_postures(s.robot.model, s.pool.postures, s.robot.nominal, config, measure);
  EXPECT_EQ(r.selected.size(), 24u);
  EXPECT_FALSE(r.skipped.empty());
  const auto fails = [](int q) { return q % 3 == 0 || (q % 3 == 1 && q % 2 == 0); };
  for (int q : r.selected) EXPECT_FALSE(fails(q)) << q;
  for (const auto& skipped : r.skipped) {
    EXPECT_TRUE(fails(skipped.pool_index)) << skipped.pool_index;
    EXPECT_TRUE(skipped.reason == "no marker found" || skipped.reason.find("missing") != std::string::npos)
        << skipped.reason;
  }
  EXPECT_EQ(asked.size(), r.selected.size() + r.skipped.size());   // each posture asked once
  EXPECT_EQ(r.calibration.used.size(), 24u);
}
