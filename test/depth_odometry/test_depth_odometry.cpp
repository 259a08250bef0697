// Depth odometry (thesis 5.1) on a synthetic cluttered floor: combined clouds only from stops
// with both head views, GICP recovers an odometry error, and failures fall back to odometry.
#include "synthetic_stop.hpp"

#include <humanav/depth_odometry/depth_odometry.hpp>

#include <gtest/gtest.h>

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
};

Pose3 standing(double x, double y, double yaw) { return pose_from_xyz_rpy(x, y, 0.31, 0, 0, yaw); }

TEST_F(Fixture, OneCombinedCloudPerStopOnceBothViewsArrived) {
  dodo::DepthOdometry d(model);
  std::vector<std::string> notes;
  auto steps = stop(d, kSecond, test::cluttered_world(), standing(0, 0, 0), standing(0, 0, 0), &notes);
  ASSERT_EQ(steps.size(), 1u);
  EXPECT_TRUE(steps[0].first);
  ASSERT_EQ(notes.size(), 2u);
  EXPECT_NE(notes[0].find("kept as a view (head yaw 17 deg)"), std::string::npos) << notes[0];
  // Standing on at the same place: no second combined cloud.
  notes.clear();
  EXPECT_TRUE(stop(d, 3 * kSecond, test::cluttered_world(), standing(0, 0, 0), standing(0, 0, 0), &notes).empty());
  EXPECT_NE(notes.back().find("already gave"), std::string::npos) << notes.back();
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

TEST_F(Fixture, CloudsWhileWalkingOrLookingAheadAreNotViews) {
  dodo::ViewCollector c(model);
  const auto world = test::cluttered_world();
  const int64_t ms = 1'000'000;
  for (int64_t t = 0; t <= 1000; t += 10) {   // walking: the torso moves 10 cm/s
    const Pose3 torso = standing(1e-4 * t, 0, 0);
    if (t % 20 == 0) ASSERT_EQ(c.add_odometry(kSecond + t * ms, torso, torso), "");
    ASSERT_EQ(c.add_joints(kSecond + t * ms, feeder.joints(17 * M_PI / 180)), "");
  }
  auto moving = c.add_cloud(kSecond + 1000 * ms, "RgbdCamera_optical", test::depth_cloud(world, feeder.camera(standing(0.1, 0, 0), 0.3)));
  EXPECT_EQ(moving.error, "");
  EXPECT_NE(moving.not_used.find("moving"), std::string::npos) << moving.not_used;
  c.add_walk_status(kSecond + 1000 * ms, true);
  for (int64_t t = 1010; t <= 2500; t += 10) {   // standing, head straight ahead, but the status says walking until 2.0 s
    if (t % 20 == 0) ASSERT_EQ(c.add_odometry(kSecond + t * ms, standing(0.1, 0, 0), standing(0.1, 0, 0)), "");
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

TEST(DepthOdometryOptions, AreValidated) {
  dodo::DepthOdometryOptions o;
  EXPECT_EQ(dodo::validate(o), "");
  o.views.yaw_tolerance = o.views.view_yaw;
  EXPECT_NE(dodo::validate(o), "");
  o = {};
  o.aligner.min_overlap = 2;
  EXPECT_NE(dodo::validate(o), "");
}

}  // namespace
