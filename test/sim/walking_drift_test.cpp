// Odometry drift statistics of the simulated Nao against thesis 5.5.2: over 20 seeded 3 m walks
// the mean FK-odometry drift per metre matches 15.3 cm and 1.76 deg within +-30 %.

#include "drift_experiment.hpp"

#include <gtest/gtest.h>

namespace humanav::bench {
namespace {

TEST(WalkingDrift, MatchesTheThesisWithinThirtyPercent) {
  const DriftSummary s = run_drift_statistics(20, 1, DriftOptions{});
  ASSERT_EQ(s.runs.size(), 20u);
  for (const auto& run : s.runs) {
    EXPECT_GT(run.distance, 2.4) << "seed " << run.seed;   // 3 m of odometry, a shorter true walk
    EXPECT_LT(run.distance, 3.2) << "seed " << run.seed;
  }
  EXPECT_NEAR(s.ratio_cm(), 1.0, 0.3) << s.mean_cm_per_m << " cm/m";
  EXPECT_NEAR(s.ratio_deg(), 1.0, 0.3) << s.mean_deg_per_m << " deg/m";
}

TEST(WalkingDrift, SameSeedSameWalk) {
  DriftOptions o;
  o.distance = 0.5;
  const DriftRun a = run_drift_walk(11, o), b = run_drift_walk(11, o);
  EXPECT_EQ(a.xy_error, b.xy_error);
  EXPECT_EQ(a.yaw_error, b.yaw_error);
  EXPECT_EQ(a.distance, b.distance);
}

}  // namespace
}  // namespace humanav::bench
