// Depth odometry (thesis 5.1) on a synthetic cluttered floor: combined clouds only from stops
// with both head views, GICP recovers an odometry error, and failures fall back to odometry.
#include "synthetic_stop.hpp"

#include <humanav/depth_odometry/depth_odometry.hpp>

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <random>

namespace {

using humanav::geometry::Pose3;
using humanav::geometry::pose_from_xyz_rpy;
namespace dodo = humanav::depth_odometry;
namespace test = humanav::test;

constexpr int64_t kSecond = 1'000'000'000;

struct Fixture : ::testing::Test {
  humanav::robot::RobotModel model = humanav::robot::RobotModel::nao();
  test::StopFeeder feeder{model};

  /// One stop; returns the steps the estimator produced and collects the outcomes' notes.
  std::vector<dodo::OdometryStep> stop(dodo::DepthOdometry& d, int64_t t0, const test::SyntheticWorld& w, const Pose3& odom,
                                       const Pose3& truth, std::vector<std::string>* notes = nullptr) {
    std::vector<dodo::OdometryStep> steps;
    feeder.stand(
        t0, w, odom, truth, [&](int64_t t, const Pose3& p, const Pose3& s) { ASSERT_EQ(d.add_odometry(t, p, s), ""); },
        [&](int64_t t, const Eigen::VectorXd& q) { ASSERT_EQ(d.add_joints(t, q), ""); },
        [&](int64_t t, const pcl::PointCloud<pcl::PointXYZ>& c) {
          auto out = d.add_cloud(t, "RgbdCamera_optical", c);
          EXPECT_EQ(out.error, "");
          if (notes) notes->push_back(out.not_used);
          if (out.step) steps.push_back(*out.step);
        });
    return steps;
  }

  std::optional<dodo::OdometryStep> stop_after_height_drift(const dodo::DepthOdometryOptions& o, double& z_error);
};

Pose3 standing(double x, double y, double yaw) { return pose_from_xyz_rpy(x, y, 0.31, 0, 0, yaw); }

/// Tall walls only, ahead and to the left (a passage): nothing horizontal once the floor is removed.
test::SyntheticWorld walls_without_tops() {
  test::SyntheticWorld w;
  w.boxes = {{{0.9, -1.0, 0}, {1.0, 1.0, 1.0}}, {{0.3, 0.45, 0}, {0.9, 0.55, 1.0}}};
  return w;
}

TEST_F(Fixture, OneCombinedCloudPerStopOnceBothViewsArrived) {
  dodo::DepthOdometry d(model);
  std::vector<std::string> notes;
  auto steps = stop(d, kSecond, test::cluttered_world(), standing(0, 0, 0), standing(0, 0, 0), &notes);
  ASSERT_EQ(steps.size(), 1u);
  EXPECT_TRUE(steps[0].first);
  ASSERT_EQ(notes.size(), 2u);
  EXPECT_NE(notes[0].find("kept as a view (head yaw 17 deg)"), std::string::npos) << notes[0];
  // Standing on at the same place: no second combined cloud from the same look ...
  notes.clear();
  EXPECT_TRUE(stop(d, 3 * kSecond, test::cluttered_world(), standing(0, 0, 0), standing(0, 0, 0), &notes).empty());
  EXPECT_NE(notes.front().find("already gave"), std::string::npos) << notes.front();
  // ... but looking again seconds later (no plan yet: a planner that started late waits for a
  // pose) gives the stop's pose again, without aligning.
  auto again = stop(d, 6 * kSecond, test::cluttered_world(), standing(0, 0, 0), standing(0, 0, 0));
  ASSERT_EQ(again.size(), 1u);
  EXPECT_TRUE(again[0].same_place);
  EXPECT_FALSE(again[0].aligned);
  EXPECT_TRUE(again[0].fallback.empty());
  EXPECT_LT((again[0].estimate.translation() - steps[0].estimate.translation()).norm(), 1e-9);
}

TEST_F(Fixture, APairAtAnotherPitchRightAfterIsASamePlaceCloudAtOnce) {
  // The navigator's near views: a pair 35 deg down (aligned), then at once a pair 50 deg down at
  // the same stop, for the map alone; the same look again at once is still refused.
  dodo::DepthOdometry d(model);
  feeder.head_pitch = 5 * M_PI / 180;
  ASSERT_EQ(stop(d, kSecond, test::cluttered_world(), standing(0, 0, 0), standing(0, 0, 0)).size(), 1u);
  feeder.head_pitch = 20 * M_PI / 180;   // its views 0.9 and 1.6 s after the first pair's cloud (repeat_after_s: 2 s)
  const auto near = stop(d, 2610 * kSecond / 1000, test::cluttered_world(), standing(0, 0, 0), standing(0, 0, 0));
  ASSERT_EQ(near.size(), 1u);
  EXPECT_TRUE(near[0].same_place);
  EXPECT_FALSE(near[0].aligned);
  std::vector<std::string> notes;
  EXPECT_TRUE(stop(d, 4220 * kSecond / 1000, test::cluttered_world(), standing(0, 0, 0), standing(0, 0, 0), &notes).empty());
  EXPECT_NE(notes.front().find("already gave"), std::string::npos) << notes.front();
  feeder.head_pitch = 20 * M_PI / 180;
}

TEST_F(Fixture, TheViewsMayTurnTowardUnknownTerrain) {
  feeder.centre_yaw = 30 * M_PI / 180;   // views at 47 and 13 deg: a pair about a turned centre
  dodo::DepthOdometry d(model);
  EXPECT_EQ(stop(d, kSecond, test::cluttered_world(), standing(0, 0, 0), standing(0, 0, 0)).size(), 1u);
  feeder.centre_yaw = 0;
  feeder.view_yaw = 8 * M_PI / 180;      // 16 deg apart: not a left/right pair of 2 x 17 deg
  dodo::DepthOdometry other(model);
  std::vector<std::string> notes;
  EXPECT_TRUE(stop(other, kSecond, test::cluttered_world(), standing(0, 0, 0), standing(0, 0, 0), &notes).empty());
  EXPECT_NE(notes.back().find("waiting for one 34 deg beside it"), std::string::npos) << notes.back();
}

TEST_F(Fixture, RecoversTheOdometryErrorBetweenTwoStops) {
  dodo::DepthOdometry d(model);
  const auto world = test::cluttered_world();
  ASSERT_EQ(stop(d, kSecond, world, standing(0, 0, 0), standing(0, 0, 0)).size(), 1u);
  // The robot walked to (0.15, 0.02, 2 deg); odometry believes (0.18, 0.0, 0.5 deg).
  const Pose3 truth = standing(0.15, 0.02, 2 * M_PI / 180), odom = standing(0.18, 0.0, 0.5 * M_PI / 180);
  auto steps = stop(d, 4 * kSecond, world, odom, truth);
  ASSERT_EQ(steps.size(), 1u);
  const auto& s = steps[0];
  ASSERT_TRUE(s.aligned) << s.fallback;
  EXPECT_GT(s.ground_points, 1000u);   // the floor was removed before GICP
  EXPECT_NEAR((s.estimate.translation() - truth.translation()).head<2>().norm(), 0.0, 0.006);
  EXPECT_NEAR(humanav::geometry::rotation_angle(s.estimate.linear(), truth.linear()), 0.0, 0.3 * M_PI / 180);
  EXPECT_TRUE(s.odometry.isApprox(odom));
}

TEST_F(Fixture, ATiltedOdometryIsLevelledWithTheFloor) {
  // The IMU's noise tilts FK odometry: the stop's cloud shows the floor inclined; the estimate
  // is rotated about the stance sole until the floor is level again.
  dodo::DepthOdometry d(model);
  const auto world = test::cluttered_world();
  ASSERT_EQ(stop(d, kSecond, world, standing(0, 0, 0), standing(0, 0, 0)).size(), 1u);
  const Pose3 truth = standing(0.15, 0, 0), tilted = pose_from_xyz_rpy(0.15, 0, 0.31, 0, 0.5 * M_PI / 180, 0);
  auto steps = stop(d, 4 * kSecond, world, tilted, truth);
  ASSERT_EQ(steps.size(), 1u);
  EXPECT_GT(steps[0].levelled, 0.0);   // what GICP left of the tilt (box tops constrain it a little)
  const Eigen::Vector3d up = steps[0].estimate.linear().col(2);
  EXPECT_NEAR(std::acos(up.z()) * 180 / M_PI, 0.0, 0.1);   // the torso's z axis is vertical again
}

TEST_F(Fixture, ABarAloneLeavesSlidingAlongItToOdometry) {
  // Only a bar across the way (clutter_course): GICP fixes the distance to it but not the
  // position along it; that direction keeps the odometry (degeneracy-aware remapping).
  test::SyntheticWorld bar;
  bar.boxes = {{{0.8, -1.5, 0}, {0.84, 1.5, 0.06}}};
  dodo::DepthOdometry d(model);
  ASSERT_EQ(stop(d, kSecond, bar, standing(0, 0, 0), standing(0, 0, 0)).size(), 1u);
  const Pose3 truth = standing(0.15, 0.0, 0), odom = standing(0.175, 0.02, 0);
  auto steps = stop(d, 4 * kSecond, bar, odom, truth);
  ASSERT_EQ(steps.size(), 1u);
  ASSERT_TRUE(steps[0].aligned) << steps[0].fallback;
  EXPECT_GE(steps[0].alignment.degenerate_directions, 1);
  EXPECT_NEAR(steps[0].estimate.translation().x(), 0.15, 0.006);   // toward the bar: measured
  EXPECT_NEAR(steps[0].estimate.translation().y(), 0.02, 0.003);   // along it: odometry's
}

TEST_F(Fixture, WallsWithoutTopsLeaveTheHeightToOdometry) {
  // Tall walls only (a passage): with the floor removed nothing horizontal is left, so GICP
  // cannot measure z; the remapping keeps odometry's height while walls fix x, y and yaw.
  const test::SyntheticWorld walls = walls_without_tops();
  dodo::DepthOdometry d(model);
  ASSERT_EQ(stop(d, kSecond, walls, standing(0, 0, 0), standing(0, 0, 0)).size(), 1u);
  const Pose3 truth = standing(0.15, 0.0, 0), odom = standing(0.17, 0.015, 0);
  auto steps = stop(d, 4 * kSecond, walls, odom, truth);
  ASSERT_EQ(steps.size(), 1u);
  ASSERT_TRUE(steps[0].aligned) << steps[0].fallback;
  EXPECT_GE(steps[0].alignment.degenerate_directions, 1);
  EXPECT_NEAR(steps[0].estimate.translation().x(), 0.15, 0.006);   // the walls fix x and y
  EXPECT_NEAR(steps[0].estimate.translation().y(), 0.0, 0.006);
  EXPECT_NEAR(steps[0].estimate.translation().z(), odom.translation().z(), 0.001);   // z: odometry's
}

/// Two stops among walls without tops (GICP keeps odometry's z); at the second odometry's height
/// is 8 mm too high. Returns the second stop's step; nullopt (and a test failure) without one.
std::optional<dodo::OdometryStep> Fixture::stop_after_height_drift(const dodo::DepthOdometryOptions& o, double& z_error) {
  const test::SyntheticWorld walls = walls_without_tops();
  dodo::DepthOdometry d(model, o);
  if (stop(d, kSecond, walls, standing(0, 0, 0), standing(0, 0, 0)).size() != 1u) return std::nullopt;
  const Pose3 truth = standing(0.15, 0.0, 0), odom = pose_from_xyz_rpy(0.16, 0.01, 0.31 + 0.008, 0, 0, 0);
  auto steps = stop(d, 4 * kSecond, walls, odom, truth);
  if (steps.size() != 1u) return std::nullopt;
  z_error = steps[0].estimate.translation().z() - truth.translation().z();
  return steps[0];
}

TEST_F(Fixture, OdometrysHeightErrorOnTheSameFloorIsRemoved) {
  // FK odometry's height drifts on flat floor; nothing but the floor shows it (walls without
  // tops: GICP keeps odometry's z). The floor under the robot keeps the previous stop's height.
  for (bool hold : {true, false}) {
    dodo::DepthOdometryOptions o;
    o.hold_floor_height = hold;
    double z_error = 0;
    const auto step = stop_after_height_drift(o, z_error);
    ASSERT_TRUE(step.has_value());
    if (hold) {
      EXPECT_NEAR(z_error, 0.0, 0.002);
      EXPECT_NEAR(step->floor_held, -0.008, 0.002);
    } else {
      EXPECT_NEAR(z_error, 0.008, 0.002);   // what it was before: odometry's
      EXPECT_EQ(step->floor_held, 0.0);
    }
  }
}

TEST_F(Fixture, WithoutTheFloorInViewTheSameSurfaceStillKeepsItsHeight) {
  // Before a riser the views hold little floor: ground removal finds none or a fragment
  // (min_floor_points). Odometry's height drift was then kept, and on clutter_steps the treads
  // came out 2-4 cm rough. The stance sole stands on its surface: odometry's z step of less than
  // max_floor_change is still drift. (A huge min_floor_points: no stop sees its floor.)
  for (size_t min_floor_points : {size_t{0}, size_t{100000000}}) {
    dodo::DepthOdometryOptions o;
    o.min_floor_points = min_floor_points;
    double z_error = 1;
    const auto step = stop_after_height_drift(o, z_error);
    ASSERT_TRUE(step.has_value());
    EXPECT_NEAR(z_error, 0.0, 0.002) << min_floor_points << " floor points needed";
    EXPECT_NEAR(step->floor_held, -0.008, 0.002);
  }
}

TEST_F(Fixture, AStepOntoIsANewSurfaceAtTheHeightThePreviousCloudSawIt) {
  // The robot climbs a 5 cm platform: odometry measures the climb (a new surface, no drift) with
  // an error of its own, which the platform as the previous stop saw it removes; on the platform
  // the next stop's drift is removed against the platform, not the floor.
  test::SyntheticWorld platform;
  platform.boxes = {{{1.0, -1.5, 0}, {3.0, 1.5, 0.05}}};
  const auto on_platform = [](double x, double z_error) { return pose_from_xyz_rpy(x, 0, 0.36 + z_error, 0, 0, 0); };
  for (bool hold : {true, false}) {
    dodo::DepthOdometryOptions o;
    o.hold_floor_height = hold;
    dodo::DepthOdometry d(model, o);
    ASSERT_EQ(stop(d, kSecond, platform, standing(0.75, 0, 0), standing(0.75, 0, 0)).size(), 1u);
    auto climbed = stop(d, 4 * kSecond, platform, on_platform(1.15, 0.012), on_platform(1.15, 0));
    ASSERT_EQ(climbed.size(), 1u);
    auto next = stop(d, 7 * kSecond, platform, on_platform(1.3, 0.02), on_platform(1.3, 0));
    ASSERT_EQ(next.size(), 1u);
    const double climbed_error = climbed[0].estimate.translation().z() - 0.36, next_error = next[0].estimate.translation().z() - 0.36;
    if (hold) {
      EXPECT_NEAR(climbed[0].floor_held, -0.012, 0.003);
      EXPECT_NEAR(climbed_error, 0.0, 0.003);
      EXPECT_NEAR(next[0].floor_held, -0.008, 0.003);
      EXPECT_NEAR(next_error, 0.0, 0.003);
    } else {
      EXPECT_GT(next_error, 0.015);   // odometry's
    }
  }
}

TEST_F(Fixture, ARaisedCloudAlsoMeetsTheLastRaisedOne) {
  // Low, raised, low, raised views at four stops: each cloud's target is the previous cloud and,
  // at another pitch than its own, the newest earlier cloud at its pitch (match_view_pitch).
  const auto world = test::cluttered_world();
  for (bool match : {true, false}) {
    dodo::DepthOdometryOptions o;
    o.match_view_pitch = match;
    dodo::DepthOdometry d(model, o);
    std::vector<size_t> clouds;
    for (int i = 0; i < 4; ++i) {
      feeder.head_pitch = (i % 2 ? -10 : 20) * M_PI / 180;
      const auto steps = stop(d, (1 + 4 * i) * kSecond, world, standing(0.1 * i, 0, 0), standing(0.1 * i, 0, 0));
      ASSERT_EQ(steps.size(), 1u) << "stop " << i;
      clouds.push_back(steps[0].model_clouds);
    }
    EXPECT_EQ(clouds, (match ? std::vector<size_t>{0, 1, 2, 2} : std::vector<size_t>{0, 1, 1, 1})) << "match " << match;
  }
  feeder.head_pitch = 20 * M_PI / 180;
}

TEST_F(Fixture, ASamePlaceCloudAtANewPitchIsThatPitchsTarget) {
  // The navigator's first stop with alternating raised views: a raised pair, at once a low pair
  // at the same place; the next stop is low. With the low pair kept, that stop's target is the
  // raised cloud and the low one; without it, the raised cloud alone, which a low cloud meets
  // far less in the scenarios (5-9 % within 2 cm; here, noise-free, both fit).
  const auto world = test::cluttered_world();
  for (bool pair : {true, false}) {
    dodo::DepthOdometry d(model);
    feeder.head_pitch = -10 * M_PI / 180;
    ASSERT_EQ(stop(d, kSecond, world, standing(0, 0, 0), standing(0, 0, 0)).size(), 1u);
    feeder.head_pitch = 20 * M_PI / 180;
    if (pair) {
      const auto low = stop(d, 2610 * kSecond / 1000, world, standing(0, 0, 0), standing(0, 0, 0));
      ASSERT_EQ(low.size(), 1u);
      EXPECT_TRUE(low[0].same_place);
      EXPECT_TRUE(low[0].pitch_target);
    }
    const auto next = stop(d, 6 * kSecond, world, standing(0.13, 0, 0), standing(0.1, 0, 0));
    ASSERT_EQ(next.size(), 1u);
    EXPECT_EQ(next[0].model_clouds, pair ? 2u : 1u) << "pair " << pair;
    EXPECT_TRUE(next[0].aligned) << next[0].fallback;
    EXPECT_NEAR(next[0].estimate.translation().x(), 0.1, 0.01) << "pair " << pair;
  }
}

TEST_F(Fixture, BothPairsOfAStopAreAlignedAsOneToTheLastStops) {
  // Two stops, each a raised pair and then a low pair at the same place (align_stop_pairs); the
  // second stop's odometry is 3 cm long. The raised pair's alignment recovers it, and the two
  // pairs as one against the last stop's two keep it; the model's cloud follows.
  const auto world = test::cluttered_world();
  dodo::DepthOdometryOptions o;
  o.align_stop_pairs = true;
  dodo::DepthOdometry d(model, o);
  const auto pair_at = [&](int64_t t0, const Pose3& odom, const Pose3& truth) {
    feeder.head_pitch = -10 * M_PI / 180;
    const auto first = stop(d, t0, world, odom, truth);
    feeder.head_pitch = 20 * M_PI / 180;
    const auto second = stop(d, t0 + 1610 * kSecond / 1000, world, odom, truth);
    EXPECT_EQ(first.size(), 1u);
    EXPECT_EQ(second.size(), 1u);
    return second.empty() ? dodo::OdometryStep{} : second[0];
  };
  const auto at_start = pair_at(kSecond, standing(0, 0, 0), standing(0, 0, 0));
  EXPECT_TRUE(at_start.same_place);
  EXPECT_FALSE(at_start.pair_aligned) << "nothing to align to yet";
  const auto next = pair_at(8 * kSecond, standing(0.13, 0, 0), standing(0.1, 0, 0));
  EXPECT_TRUE(next.pair_aligned) << next.pair_failure;
  EXPECT_NEAR(next.estimate.translation().x(), 0.1, 0.01);
  EXPECT_NEAR(d.correction().translation().x(), -0.03, 0.01);
}

TEST_F(Fixture, AFeaturelessFloorFallsBackToOdometryAndSaysWhy) {
  dodo::DepthOdometry d(model);
  const test::SyntheticWorld floor_only;
  ASSERT_EQ(stop(d, kSecond, floor_only, standing(0, 0, 0), standing(0, 0, 0)).size(), 1u);
  const Pose3 odom = standing(0.2, 0, 0);
  auto steps = stop(d, 4 * kSecond, floor_only, odom, standing(0.17, 0.01, 0));
  ASSERT_EQ(steps.size(), 1u);
  EXPECT_FALSE(steps[0].aligned);
  EXPECT_NE(steps[0].fallback.find("too few points"), std::string::npos) << steps[0].fallback;
  // x_t = x_{t-1} (+) odometry delta, with x_{t-1} = odometry (the floor levelling moves it by the plane fit's noise only)
  EXPECT_LT((steps[0].estimate.translation() - odom.translation()).norm(), 1e-3);
  EXPECT_LT(humanav::geometry::rotation_angle(steps[0].estimate.linear(), odom.linear()), 0.1 * M_PI / 180);
}

TEST_F(Fixture, ACorrectionBeyondTheBoundFallsBackToOdometry) {
  dodo::DepthOdometryOptions o;
  o.max_jump_translation = 0.01;   // the 3 cm error exceeds it
  o.max_jump_share_of_motion = 0;
  dodo::DepthOdometry d(model, o);
  const auto world = test::cluttered_world();
  ASSERT_EQ(stop(d, kSecond, world, standing(0, 0, 0), standing(0, 0, 0)).size(), 1u);
  const Pose3 odom = standing(0.18, 0, 0);
  auto steps = stop(d, 4 * kSecond, world, odom, standing(0.15, 0, 0));
  ASSERT_EQ(steps.size(), 1u);
  EXPECT_FALSE(steps[0].aligned);
  EXPECT_NE(steps[0].fallback.find("bound"), std::string::npos) << steps[0].fallback;
  EXPECT_LT((steps[0].estimate.translation() - odom.translation()).norm(), 1e-3);
  EXPECT_LT(humanav::geometry::rotation_angle(steps[0].estimate.linear(), odom.linear()), 0.1 * M_PI / 180);
}

TEST_F(Fixture, ATurnInPlaceThatSlippedBeyondTheFixedBoundIsCorrected) {
  // Odometry believes a 40 deg turn; the feet slipped and the robot turned 34 deg: a 6 deg error,
  // beyond the fixed 4 deg bound but within its share of the turn.
  dodo::DepthOdometry d(model);
  const auto world = test::cluttered_world();
  ASSERT_EQ(stop(d, kSecond, world, standing(0, 0, 0), standing(0, 0, 0)).size(), 1u);
  const Pose3 truth = standing(0, 0, -34 * M_PI / 180), odom = standing(0, 0, -40 * M_PI / 180);
  auto steps = stop(d, 4 * kSecond, world, odom, truth);
  ASSERT_EQ(steps.size(), 1u);
  ASSERT_TRUE(steps[0].aligned) << steps[0].fallback;
  EXPECT_NEAR(humanav::geometry::rotation_angle(steps[0].estimate.linear(), truth.linear()), 0.0, 0.5 * M_PI / 180);

  dodo::DepthOdometryOptions fixed;
  fixed.max_jump_share_of_motion = 0;
  dodo::DepthOdometry d_fixed(model, fixed);
  ASSERT_EQ(stop(d_fixed, kSecond, world, standing(0, 0, 0), standing(0, 0, 0)).size(), 1u);
  steps = stop(d_fixed, 4 * kSecond, world, odom, truth);
  ASSERT_EQ(steps.size(), 1u);
  EXPECT_FALSE(steps[0].aligned);
  EXPECT_NE(steps[0].fallback.find("bound"), std::string::npos) << steps[0].fallback;
}

TEST_F(Fixture, CloudsWhileWalkingOrLookingAheadAreNotViews) {
  dodo::ViewCollector c(model);
  const auto world = test::cluttered_world();
  const int64_t ms = 1'000'000;
  for (int64_t t = 0; t <= 1000; t += 10) {   // walking: the torso moves 10 cm/s
    const Pose3 torso = standing(1e-4 * t, 0, 0);
    if (t % 20 == 0) {
      ASSERT_EQ(c.add_odometry(kSecond + t * ms, torso, torso), "");
    }
    ASSERT_EQ(c.add_joints(kSecond + t * ms, feeder.joints(17 * M_PI / 180)), "");
  }
  auto moving = c.add_cloud(kSecond + 1000 * ms, "RgbdCamera_optical", test::depth_cloud(world, feeder.camera(standing(0.1, 0, 0), 0.3)));
  EXPECT_EQ(moving.error, "");
  EXPECT_NE(moving.not_used.find("moving"), std::string::npos) << moving.not_used;
  c.add_walk_status(kSecond + 1000 * ms, true);
  for (int64_t t = 1010; t <= 2500; t += 10) {   // standing, head straight ahead, but the status says walking until 2.0 s
    if (t % 20 == 0) {
      ASSERT_EQ(c.add_odometry(kSecond + t * ms, standing(0.1, 0, 0), standing(0.1, 0, 0)), "");
    }
    ASSERT_EQ(c.add_joints(kSecond + t * ms, feeder.joints(0)), "");
    if (t == 2000) c.add_walk_status(kSecond + t * ms, false);
  }
  auto walking = c.add_cloud(kSecond + 2200 * ms, "RgbdCamera_optical", test::depth_cloud(world, feeder.camera(standing(0.1, 0, 0), 0)));
  EXPECT_NE(walking.not_used.find("walking"), std::string::npos) << walking.not_used;
  auto ahead = c.add_cloud(kSecond + 2500 * ms + 1, "RgbdCamera_optical", test::depth_cloud(world, feeder.camera(standing(0.1, 0, 0), 0)));
  EXPECT_NE(ahead.not_used.find("waiting for one 34 deg beside it"), std::string::npos) << ahead.not_used;
  EXPECT_FALSE(ahead.combined);
}

TEST_F(Fixture, BadCloudsAreRefusedWithTheReason) {
  dodo::ViewCollector c(model);
  const auto world = test::cluttered_world();
  feeder.stand(
      kSecond, world, standing(0, 0, 0), standing(0, 0, 0), [&](int64_t t, const Pose3& p, const Pose3& s) { c.add_odometry(t, p, s); },
      [&](int64_t t, const Eigen::VectorXd& q) { c.add_joints(t, q); }, [](int64_t, const pcl::PointCloud<pcl::PointXYZ>&) {});
  const auto cloud = test::depth_cloud(world, feeder.camera(standing(0, 0, 0), -17 * M_PI / 180));
  EXPECT_NE(c.add_cloud(2'600'000'000, "NoSuchCamera", cloud).error.find("unknown camera frame 'NoSuchCamera'"), std::string::npos);
  pcl::PointCloud<pcl::PointXYZ> empty(4, 4, pcl::PointXYZ(NAN, NAN, NAN));
  EXPECT_NE(c.add_cloud(2'600'000'000, "RgbdCamera_optical", empty).error.find("no finite point"), std::string::npos);
  EXPECT_NE(c.add_joints(3 * kSecond, Eigen::VectorXd::Zero(3)), "");
  EXPECT_NE(c.add_odometry(3 * kSecond, Pose3(Eigen::Matrix4d::Constant(NAN)), Pose3::Identity()), "");
}

TEST_F(Fixture, StructureOutOfViewForAStopStillAnchorsTheNextInTheLocalModel) {
  // Stop 1 sees a bar and a block; stop 2 the bar alone (the block hidden): the direction along
  // the bar keeps odometry's 2 cm error. Stop 3 sees the block again: aligned to the local model
  // (stops 1 and 2 in the corrected frame) the error is measured; aligned to stop 2 alone
  // (the thesis' frame-to-frame) it cannot be.
  test::SyntheticWorld both, bar_only;
  bar_only.boxes = {{{0.8, -1.5, 0}, {0.84, 1.5, 0.06}}};
  both.boxes = bar_only.boxes;
  both.boxes.push_back({{0.9, 0.3, 0}, {1.1, 0.5, 0.15}});
  both.boxes.push_back({{0.95, -0.6, 0}, {1.05, -0.4, 0.1}});
  auto run = [&](int model_clouds) {
    dodo::DepthOdometryOptions o;
    o.model_clouds = model_clouds;
    dodo::DepthOdometry d(model, o);
    EXPECT_EQ(stop(d, kSecond, both, standing(0, 0, 0), standing(0, 0, 0)).size(), 1u);
    EXPECT_EQ(stop(d, 4 * kSecond, bar_only, standing(0.1, 0.02, 0), standing(0.1, 0, 0)).size(), 1u);
    auto steps = stop(d, 7 * kSecond, both, standing(0.2, 0.02, 0), standing(0.2, 0, 0));
    EXPECT_EQ(steps.size(), 1u);
    return steps.empty() ? dodo::OdometryStep{} : steps[0];
  };
  const auto model = run(3), frame_to_frame = run(1);
  ASSERT_TRUE(model.aligned) << model.fallback;
  EXPECT_EQ(model.model_clouds, 2u);
  EXPECT_EQ(frame_to_frame.model_clouds, 1u);
  EXPECT_GT(model.model_points, frame_to_frame.model_points);
  EXPECT_NEAR(model.estimate.translation().y(), 0.0, 0.006);
  EXPECT_GT(std::abs(frame_to_frame.estimate.translation().y()), 0.012);
}

TEST_F(Fixture, AfterAFallbackTheNextCloudsAreReAnchoredToTheCloudBeforeIt) {
  // Stop 1 sees the bar and two blocks (A); stop 2 three other blocks alone (B), which A does not
  // hold: the alignment is refused and odometry's 3 deg of slip stay in cloud 2. Stop 3 sees A
  // and B: aligned to cloud 2 alone (the chain) the 3 deg stay; aligned to cloud 1 (the anchor,
  // placed before the fallback) they are measured.
  const auto all = test::cluttered_world();
  test::SyntheticWorld a, b;
  a.boxes.assign(all.boxes.begin(), all.boxes.begin() + 3);
  b.boxes.assign(all.boxes.begin() + 3, all.boxes.end());
  const double slip = 3 * M_PI / 180;
  auto run = [&](int reanchor_stops) {
    dodo::DepthOdometryOptions o;
    o.reanchor_stops = reanchor_stops;
    dodo::DepthOdometry d(model, o);
    EXPECT_EQ(stop(d, kSecond, a, standing(0, 0, 0), standing(0, 0, 0)).size(), 1u);
    auto second = stop(d, 4 * kSecond, b, standing(0.1, 0, slip), standing(0.1, 0, 0));
    EXPECT_EQ(second.size(), 1u);
    if (!second.empty()) {
      EXPECT_FALSE(second[0].aligned) << "B alone does not fit A";
    }
    auto third = stop(d, 7 * kSecond, all, standing(0.1 + 0.1 * std::cos(slip), 0.1 * std::sin(slip), slip), standing(0.2, 0, 0));
    EXPECT_EQ(third.size(), 1u);
    return third.empty() ? dodo::OdometryStep{} : third[0];
  };
  const auto yaw_error = [](const dodo::OdometryStep& s) { return std::abs(humanav::geometry::yaw_of(s.estimate)) * 180 / M_PI; };
  const auto reanchored = run(8), chained = run(0);
  ASSERT_TRUE(reanchored.reanchored) << reanchored.reanchor_failure;
  EXPECT_NEAR(reanchored.reanchor_yaw * 180 / M_PI, -3.0, 0.5);
  EXPECT_LT(yaw_error(reanchored), 0.4);
  EXPECT_NEAR((reanchored.estimate.translation() - standing(0.2, 0, 0).translation()).head<2>().norm(), 0.0, 0.01);
  EXPECT_FALSE(chained.reanchored);
  EXPECT_GT(yaw_error(chained), 2.0) << "frame to frame, the slip of the refused stop stays";
}

/// The surfaces of the cluttered world's boxes, 1 cm apart (no floor).
pcl::PointCloud<pcl::PointXYZ> cluttered_surface_cloud() {
  pcl::PointCloud<pcl::PointXYZ> scene;
  for (const auto& b : test::cluttered_world().boxes)
    for (double x = b.min.x(); x <= b.max.x() + 1e-9; x += 0.01)
      for (double y = b.min.y(); y <= b.max.y() + 1e-9; y += 0.01)
        for (double z = 0.01; z <= b.max.z() + 1e-9; z += 0.01) {
          const bool surface = x < b.min.x() + 0.005 || x > b.max.x() - 0.005 || y < b.min.y() + 0.005 ||
                               y > b.max.y() - 0.005 || z > b.max.z() - 0.005;
          if (surface) scene.push_back(pcl::PointXYZ(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)));
        }
  return scene;
}

/// `scene` in the frame of a sensor that moved by `motion`.
pcl::PointCloud<pcl::PointXYZ> seen_after(const pcl::PointCloud<pcl::PointXYZ>& scene, const Pose3& motion) {
  pcl::PointCloud<pcl::PointXYZ> moved;
  for (const auto& p : scene) {
    pcl::PointXYZ q;
    q.getVector3fMap() = (motion.inverse() * p.getVector3fMap().cast<double>()).cast<float>();
    moved.push_back(q);
  }
  return moved;
}

TEST(Aligner, PlanarStepKeepsTheGuessTiltAndFindsYaw) {
  // A cluttered scene (ground removed) and the same scene turned by 2 deg yaw and tilted by
  // 1 deg: without estimate_tilt GICP solves x, y, z and yaw only - the roll and pitch stay the
  // guess's (the floor levelled them); with it, PCL's 6-DoF step finds the tilt as well.
  const auto scene = cluttered_surface_cloud();
  const auto moved = seen_after(scene, pose_from_xyz_rpy(0.01, -0.01, 0, 0, 1.0 * M_PI / 180, 2.0 * M_PI / 180));
  for (bool tilt : {false, true}) {
    dodo::AlignerOptions o;
    o.remove_ground = false;
    o.estimate_tilt = tilt;
    o.degeneracy_ratio = 0;
    dodo::Aligner aligner(o);
    auto source = aligner.prepare(moved, 0), target = aligner.prepare(scene, 0);
    const auto a = aligner.align(source, target, Pose3::Identity(), Eigen::Vector3d(1.2, 0, 0));
    ASSERT_TRUE(a.converged) << a.failure;
    EXPECT_GE(a.iterations, 1);
    EXPECT_LE(a.iterations, o.max_iterations);
    EXPECT_NEAR(humanav::geometry::yaw_of(a.transform), 2.0 * M_PI / 180, 0.2 * M_PI / 180) << "estimate_tilt " << tilt;
    const double tilt_found = std::acos(std::clamp(a.transform.linear()(2, 2), -1.0, 1.0));
    if (tilt)
      EXPECT_NEAR(tilt_found, 1.0 * M_PI / 180, 0.2 * M_PI / 180);
    else
      EXPECT_LT(tilt_found, 1e-6);
  }
}

TEST(Aligner, AGuessTooFarOffForTheCorrespondenceDistanceIsFoundByTheWideRetry) {
  // A turn in place that slipped 10 deg: the boxes 1-2 m away sit 17-35 cm from where the guess
  // puts them, beyond the 8 cm correspondence distance; GICP stops at -7 deg and the fit test
  // refuses it.
  const auto scene = cluttered_surface_cloud();
  const auto moved = seen_after(scene, pose_from_xyz_rpy(0, 0, 0, 0, 0, 10.0 * M_PI / 180));
  int normal_basin_iterations = 0;
  for (double retry : {0.0, 0.2}) {
    dodo::AlignerOptions o;
    o.remove_ground = false;
    o.degeneracy_ratio = 0;
    o.retry_correspondence_distance = retry;
    dodo::Aligner aligner(o);
    auto source = aligner.prepare(moved, 0), target = aligner.prepare(scene, 0);
    const auto a = aligner.align(source, target, Pose3::Identity(), Eigen::Vector3d::Zero());
    if (retry == 0) {
      EXPECT_NE(a.failure, "") << "the normal basin already finds it: the test does not test the retry";
      normal_basin_iterations = a.iterations;
      continue;
    }
    ASSERT_EQ(a.failure, "");
    EXPECT_TRUE(a.retried);
    EXPECT_GT(a.iterations, normal_basin_iterations);   // the first run's, then the wide basin's and the refinement's
    EXPECT_NEAR(humanav::geometry::yaw_of(a.transform), 10.0 * M_PI / 180, 0.3 * M_PI / 180);
  }
}

TEST(Aligner, FarPointsNoiseCountsInUnitsOfTheRangeSquared) {
  // Depth noise sigma = k d^2: a right alignment of a scene whose far points are noisy. Judged by
  // the raw RMS it is refused; with distances beyond 1 m counted in units of d^2 it fits.
  const auto scene = cluttered_surface_cloud();
  std::mt19937 random(3);
  std::normal_distribution<float> unit;
  pcl::PointCloud<pcl::PointXYZ> noisy;
  for (const auto& p : scene) {
    const Eigen::Vector3f v = p.getVector3fMap();
    pcl::PointXYZ q;
    q.getVector3fMap() = v + v.normalized() * (4e-3f * v.squaredNorm() * unit(random));
    noisy.push_back(q);
  }
  std::vector<double> rms;
  for (double reference : {0.0, 1.0}) {
    dodo::AlignerOptions o;
    o.remove_ground = false;
    o.degeneracy_ratio = 0;
    o.retry_correspondence_distance = 0;
    o.max_inlier_rms = 0.008;
    o.noise_reference_range = reference;
    dodo::Aligner aligner(o);
    auto source = aligner.prepare(noisy, 0), target = aligner.prepare(scene, 0);
    const auto a = aligner.align(source, target, Pose3::Identity(), Eigen::Vector3d::Zero());
    ASSERT_TRUE(a.converged);
    rms.push_back(a.inlier_rms);
    if (reference == 0) {
      EXPECT_NE(a.failure.find("does not fit"), std::string::npos) << "RMS " << a.inlier_rms;
    } else {
      EXPECT_EQ(a.failure, "");
      EXPECT_LT(a.transform.translation().norm(), 0.01);
    }
  }
  EXPECT_LT(rms[1], rms[0]);
}

TEST(Aligner, ModelCloudsKeepTheirCovariancesWhenMovedAndMerged) {
  pcl::PointCloud<pcl::PointXYZ> wall;   // a plane x = 1: GICP's covariance is flat along x
  for (double y = -0.5; y <= 0.5; y += 0.02)
    for (double z = 0; z <= 0.4; z += 0.02) wall.push_back(pcl::PointXYZ(1.0f, static_cast<float>(y), static_cast<float>(z)));
  dodo::AlignerOptions no_ground;
  no_ground.remove_ground = false;
  dodo::Aligner a(no_ground);
  auto cloud = a.prepare(wall, 0);
  a.ensure_covariances(cloud);
  ASSERT_TRUE(cloud.covariances);
  // Turned by 90 deg about z the plane's normal is y: the covariance's flat direction turns with it.
  const auto turned = dodo::Aligner::transformed(cloud, pose_from_xyz_rpy(0, 0, 0, 0, 0, M_PI / 2));
  using Covariances = std::vector<Eigen::Matrix3d, Eigen::aligned_allocator<Eigen::Matrix3d>>;
  const auto& c = std::static_pointer_cast<Covariances>(turned.covariances)->at(cloud.points->size() / 2);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(c);
  EXPECT_GT(std::abs(eig.eigenvectors().col(0).y()), 0.99);
  EXPECT_NEAR(turned.points->at(0).y, cloud.points->at(0).x, 1e-5);
  const auto merged = dodo::Aligner::merged({&cloud, &turned});
  EXPECT_EQ(merged.points->size(), 2 * cloud.points->size());
  EXPECT_EQ(std::static_pointer_cast<Covariances>(merged.covariances)->size(), merged.points->size());
}

TEST(DepthOdometryOptions, AreValidated) {
  dodo::DepthOdometryOptions o;
  EXPECT_EQ(dodo::validate(o), "");
  o.views.yaw_tolerance = o.views.view_yaw;
  EXPECT_NE(dodo::validate(o), "");
  o = {};
  o.aligner.min_overlap = 2;
  EXPECT_NE(dodo::validate(o), "");
  o = {};
  o.model_clouds = 0;
  EXPECT_NE(dodo::validate(o), "");
  o = {};
  o.max_floor_change = -0.01;
  EXPECT_NE(dodo::validate(o), "");
  o = {};
  o.max_jump_share_of_motion = -0.1;
  EXPECT_NE(dodo::validate(o), "");
  o = {};
  o.reanchor_stops = -1;
  EXPECT_NE(dodo::validate(o), "");
}

}  // namespace

namespace {

namespace dodo = humanav::depth_odometry;

/// Two 5 cm risers across x (at x 0.8 and 1.1, running along y) on a 5 mm grid with +-1 mm of
/// noise, every point moved by `placed` (the error of where the alignment put the cloud).
pcl::PointCloud<pcl::PointXYZ> two_risers(const humanav::geometry::Pose3& placed, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> noise(-0.001f, 0.001f);
  pcl::PointCloud<pcl::PointXYZ> cloud;
  for (double x = 0.3; x < 1.5; x += 0.005)
    for (double y = -0.6; y < 0.6; y += 0.005) {
      const double z = x < 0.8 ? 0.0 : x < 1.1 ? 0.05 : 0.10;
      const Eigen::Vector3d p = placed * Eigen::Vector3d(x, y, z);
      cloud.push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()) + noise(rng)));
    }
  return cloud;
}

humanav::geometry::Pose3 planar_error(double dx, double dy, double yaw) {
  humanav::geometry::Pose3 p = humanav::geometry::Pose3::Identity();
  p.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  p.translation() = Eigen::Vector3d(dx, dy, 0.004);   // and a height offset, which ECC ignores
  return p;
}

}  // namespace

TEST(HeightEdges, RisersFixYawAndTheDistanceToThemButNotTheWayAlongThem) {
  const auto error = planar_error(0.012, 0.02, 0.8 * M_PI / 180);
  const auto target = two_risers(humanav::geometry::Pose3::Identity(), 1), source = two_risers(error, 2);
  const dodo::HeightEdgeOptions options;
  const Eigen::Vector2d centre(0.2, 0.0);
  const auto fit = dodo::fit_height_edges(target, source, centre, options);
  ASSERT_TRUE(fit.ok) << fit.failure;
  EXPECT_GT(fit.edge_cells, 100);
  // GICP fixed nothing: the edges give x and yaw; y (along the risers) they leave free
  const Eigen::Vector3d taken = dodo::free_part(fit, Eigen::Matrix3d::Zero(), options);
  const auto corrected = dodo::planar_increment(taken, centre) * error;
  EXPECT_NEAR(humanav::geometry::yaw_of(corrected), 0.0, 0.1 * M_PI / 180);
  EXPECT_NEAR((corrected * Eigen::Vector3d(1.0, 0, 0)).x(), 1.0, 0.003);   // the risers back in place
  EXPECT_NEAR(taken.y(), 0.0, 0.002);   // not along them: no information there
  // GICP fixed x and yaw: nothing is taken
  const Eigen::Matrix3d gicp_fixed = Eigen::Vector3d(500, 0, 500).asDiagonal();
  EXPECT_LT(dodo::free_part(fit, gicp_fixed, options).norm(), 1e-9);
}

TEST(HeightEdges, AFlatFloorHasNoEdgesAndADropsShadowIsItsEdge) {
  pcl::PointCloud<pcl::PointXYZ> floor;
  for (double x = 0.3; x < 1.5; x += 0.005)
    for (double y = -0.6; y < 0.6; y += 0.005) floor.push_back(pcl::PointXYZ(static_cast<float>(x), static_cast<float>(y), 0.0f));
  const dodo::HeightEdgeOptions options;
  const auto flat = dodo::fit_height_edges(floor, floor, {0.2, 0.0}, options);
  EXPECT_FALSE(flat.ok);
  EXPECT_NE(flat.failure.find("too few height edges"), std::string::npos) << flat.failure;
  // A 5 cm drop at x 0.9 seen from x < 0: the 6 cm behind its edge are out of sight.
  const auto drop = [](const humanav::geometry::Pose3& placed) {
    pcl::PointCloud<pcl::PointXYZ> cloud;
    for (double x = 0.3; x < 1.5; x += 0.005)
      for (double y = -0.6; y < 0.6; y += 0.005) {
        if (x >= 0.9 && x < 0.96) continue;
        const Eigen::Vector3d p = placed * Eigen::Vector3d(x, y, x < 0.9 ? 0.05 : 0.0);
        cloud.push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())));
      }
    return cloud;
  };
  const auto error = planar_error(0.01, 0.0, -0.6 * M_PI / 180);
  const auto fit = dodo::fit_height_edges(drop(humanav::geometry::Pose3::Identity()), drop(error), {0.2, 0.0}, options);
  ASSERT_TRUE(fit.ok) << fit.failure;
  const auto corrected = dodo::planar_increment(dodo::free_part(fit, Eigen::Matrix3d::Zero(), options), {0.2, 0.0}) * error;
  // the edge of the upper surface back in place; of the 0.6 deg, 0.2 are left (one edge, 1 cm cells)
  EXPECT_NEAR(humanav::geometry::yaw_of(corrected), 0.0, 0.25 * M_PI / 180);
  EXPECT_NEAR((corrected * Eigen::Vector3d(0.9, 0, 0)).x(), 0.9, 0.003);
}
