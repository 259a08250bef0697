// The whole Monte Carlo localization of thesis 4.2 (Localizer) in the synthetic room: the Nao
// model's FK puts the RGB-D camera on the torso, the room is rendered into organized depth
// clouds from the true camera pose, odometry is the true motion with a drift. Convergence from an
// offset initial pose, tracking while walking, and refused input leaving the filter untouched.
#include "synthetic_world.hpp"

#include <humanav/localization/localizer.hpp>

#include <gtest/gtest.h>

#include <cmath>

using namespace humanav;
using namespace humanav::localization;
using geometry::pose_from_xyz_rpy;

namespace {

constexpr const char* kCameraFrame = "RgbdCamera_optical";
constexpr double kHfov = 1.01, kVfov = 0.785;   // Xtion: 58 x 45 deg

/// The robot standing in the room: configuration, the FK transforms the localizer will use.
struct Rig {
  robot::RobotModel nao = robot::RobotModel::nao();
  Eigen::VectorXd q = nao.zero_configuration();
  Pose3 torso_to_camera, torso_to_sole;
  test::SyntheticWorld world = test::SyntheticWorld::room();
  std::unique_ptr<octomap::OcTree> tree = world.octree(0.02);
  std::mt19937_64 rng{11};

  Rig() {
    // zero head pitch: the Xtion mount looks about 30 deg down, floor and walls in view
    torso_to_camera = nao.chain("torso", kCameraFrame).transform<double>(nao, q);
    torso_to_sole = nao.chain("torso", "l_sole").transform<double>(nao, q);
  }
  double torso_height() const { return -torso_to_sole.translation().z(); }
  /// The torso standing on the room's floor at (x, y) with heading yaw.
  Pose3 torso_at(double x, double y, double yaw) const { return pose_from_xyz_rpy(x, y, torso_height(), 0, 0, yaw); }

  /// Feeds odometry, joints and IMU at `stamp` (odometry: `odom_torso`, levelled), then a cloud
  /// rendered from the true torso pose.
  Localizer::Result step(Localizer& l, int64_t stamp, const Pose3& true_torso, const Pose3& odom_torso) {
    EXPECT_EQ(l.add_odometry(stamp, odom_torso, odom_torso * torso_to_sole), "");
    EXPECT_EQ(l.add_joints(stamp, q), "");
    EXPECT_EQ(l.add_imu(stamp, 0.0, 0.0), "");
    const auto cloud = world.render(true_torso * torso_to_camera, 160, 120, kHfov, kVfov, 0.0015, rng);
    return l.process_cloud(stamp, kCameraFrame, cloud, 160, 120);
  }
};

LocalizerOptions options(uint64_t seed = 1) {
  LocalizerOptions o;
  o.seed = seed;
  o.sampling.pixel_stride = 2;   // 80 x 60 candidates of the 160 x 120 test clouds
  return o;
}

double horizontal_error(const Pose3& a, const Pose3& b) { return (a.translation() - b.translation()).head<2>().norm(); }
double yaw_error(const Pose3& a, const Pose3& b) { return std::abs(geometry::normalize_angle(geometry::yaw_of(a) - geometry::yaw_of(b))); }

Matrix6d diagonal(double xy, double z, double angle, double yaw) {
  Vector6d s;
  s << xy, xy, z, angle, angle, yaw;
  return s.cwiseAbs2().asDiagonal();
}

}  // namespace

TEST(Localizer, WaitsForTheMapAndAnInitialPose) {
  Rig rig;
  Localizer l(rig.nao, options());
  auto r = rig.step(l, 100'000'000, rig.torso_at(1, 1, 0), rig.torso_at(1, 1, 0));
  EXPECT_EQ(r.error, "");
  EXPECT_NE(r.waiting.find("map"), std::string::npos) << r.waiting;
  ASSERT_EQ(l.set_map(*rig.tree), "");
  r = rig.step(l, 200'000'000, rig.torso_at(1, 1, 0), rig.torso_at(1, 1, 0));
  EXPECT_NE(r.waiting.find("initial pose"), std::string::npos) << r.waiting;
  EXPECT_FALSE(l.initialized());
}

TEST(Localizer, ConvergesFromAnOffsetInitialPose) {
  Rig rig;
  Localizer l(rig.nao, options(2));
  ASSERT_EQ(l.set_map(*rig.tree), "");
  // Standing still, looking at the room's south-west corner. The map's optimum is not exactly
  // the truth: faces on voxel boundaries (the floor at z = 0, walls at x = 0, y = 0) are grown
  // by a whole voxel (as in the simulator's export), which moves the likelihood's peak by 1-3 cm
  // along the weakly constrained lateral/yaw direction; a view of a single far wall does worse.
  const Pose3 truth = rig.torso_at(2.0, 1.5, -2.5);
  // 12 cm and 0.12 rad off, with a spread that covers it
  const Pose3 guess = rig.torso_at(2.1, 1.43, -2.38);
  const Matrix6d initial = diagonal(0.12, 0.01, 0.01, 0.15);
  ASSERT_EQ(l.set_initial_pose(50'000'000, guess, initial), "");
  std::optional<Localizer::Update> last;
  for (int i = 1; i <= 15; ++i) {
    const auto r = rig.step(l, i * 100'000'000LL, truth, truth);
    ASSERT_EQ(r.error, "");
    ASSERT_TRUE(r.update) << r.waiting;
    if (i == 1) {
      EXPECT_TRUE(r.update->initialized);
    }
    EXPECT_EQ(r.update->rays, 100u);
    EXPECT_TRUE(r.update->plane_found);
    EXPECT_EQ(r.update->ground_rays, 50u) << "half of the rays from the ground plane (4.2)";
    last = r.update;
  }
  const Estimate& e = last->estimate;
  EXPECT_LT(horizontal_error(e.mean, truth), 0.05);
  EXPECT_LT(yaw_error(e.mean, truth), 0.03);
  EXPECT_NEAR(e.mean.translation().z(), truth.translation().z(), 0.03) << "height over the floor (4.8)";
  // the 6 x 6 covariance: symmetric, positive, far tighter than the initial spread
  EXPECT_TRUE(e.covariance.isApprox(e.covariance.transpose()));
  EXPECT_GT(e.covariance.diagonal().minCoeff(), 0.0);
  EXPECT_LT(e.covariance(0, 0) + e.covariance(1, 1), 0.1 * (initial(0, 0) + initial(1, 1)));
  EXPECT_LT(e.covariance(5, 5), 0.1 * initial(5, 5));
  EXPECT_EQ(l.filter().size(), 500u);
}

TEST(Localizer, TracksWhileWalkingWithDriftingOdometry) {
  Rig rig;
  Localizer l(rig.nao, options(3));
  ASSERT_EQ(l.set_map(*rig.tree), "");
  Pose3 truth = rig.torso_at(0.8, 0.8, 0.2), odom = pose_from_xyz_rpy(0, 0, rig.torso_height(), 0, 0, 0);
  ASSERT_EQ(l.set_initial_pose(0, truth, diagonal(0.03, 0.01, 0.01, 0.03)), "");
  // 1.6 m forward with a turn; odometry overestimates the steps by 10 % and drifts 2 deg/step
  const Pose3 step_true = pose_from_xyz_rpy(0.04, 0.0, 0, 0, 0, 0.03);
  const Pose3 step_odom = pose_from_xyz_rpy(0.044, 0.003, 0, 0, 0, 0.03 + 0.035);
  double max_error = 0, sum_error = 0;
  Pose3 dead_reckoning = truth;
  int n = 0;
  for (int i = 1; i <= 40; ++i) {
    truth = truth * step_true;
    odom = odom * step_odom;
    dead_reckoning = dead_reckoning * step_odom;
    const auto r = rig.step(l, i * 100'000'000LL, truth, odom);
    ASSERT_EQ(r.error, "");
    ASSERT_TRUE(r.update) << r.waiting;
    const double e = horizontal_error(r.update->estimate.mean, truth);
    max_error = std::max(max_error, e);
    sum_error += e;
    ++n;
  }
  EXPECT_GT(horizontal_error(dead_reckoning, truth), 0.3) << "odometry alone drifts away";
  EXPECT_LT(sum_error / n, 0.05);
  EXPECT_LT(max_error, 0.12);
  EXPECT_LT(yaw_error(l.filter().estimate().mean, truth), 0.06);
}

TEST(Localizer, RefusedInputLeavesTheFilterAsItWas) {
  Rig rig;
  Localizer l(rig.nao, options(4));
  ASSERT_EQ(l.set_map(*rig.tree), "");
  const Pose3 truth = rig.torso_at(1.5, 1.0, 0.0);
  ASSERT_EQ(l.set_initial_pose(0, truth, diagonal(0.03, 0.01, 0.01, 0.03)), "");
  ASSERT_TRUE(rig.step(l, 1'000'000'000, truth, truth).update);
  const auto before = l.filter().particles();
  auto unchanged = [&] {
    const auto& now = l.filter().particles();
    if (now.size() != before.size()) return false;
    for (size_t i = 0; i < now.size(); ++i)
      if (!now[i].pose.isApprox(before[i].pose, 0) || now[i].weight != before[i].weight) return false;
    return true;
  };
  ASSERT_EQ(l.add_odometry(1'100'000'000, truth, truth * rig.torso_to_sole), "");
  ASSERT_EQ(l.add_joints(1'100'000'000, rig.q), "");
  const auto good = rig.world.render(truth * rig.torso_to_camera, 160, 120, kHfov, kVfov, 0.0, rig.rng);
  const std::vector<float> empty;
  const std::vector<float> nan(good.size(), std::numeric_limits<float>::quiet_NaN());

  EXPECT_NE(l.process_cloud(1'100'000'000, kCameraFrame, empty, 0, 0).error.find("empty"), std::string::npos);
  EXPECT_TRUE(unchanged());
  EXPECT_NE(l.process_cloud(1'100'000'000, kCameraFrame, nan, 160, 120).error.find("no valid points"), std::string::npos);
  EXPECT_TRUE(unchanged());
  EXPECT_NE(l.process_cloud(1'100'000'000, "kinect_link", good, 160, 120).error.find("unknown frame"), std::string::npos);
  EXPECT_TRUE(unchanged());
  EXPECT_NE(l.process_cloud(900'000'000, kCameraFrame, good, 160, 120).error.find("out of order"), std::string::npos);
  EXPECT_TRUE(unchanged());
  EXPECT_NE(l.process_cloud(1'000'000'000, kCameraFrame, good, 160, 120).error.find("out of order"), std::string::npos);
  EXPECT_NE(l.process_cloud(1'100'000'000, kCameraFrame, good, 160, 119).error, "") << "size mismatch";
  EXPECT_NE(l.process_cloud(5'000'000'000, kCameraFrame, good, 160, 120).error.find("no odometry"), std::string::npos)
      << "no odometry at that stamp yet";
  EXPECT_TRUE(unchanged());
  // odometry, joints and IMU out of order or not finite are refused too
  EXPECT_NE(l.add_odometry(1'050'000'000, truth, truth), "");
  Pose3 broken = truth;
  broken.translation().x() = NAN;
  EXPECT_NE(l.add_odometry(1'200'000'000, broken, truth), "");
  EXPECT_NE(l.add_joints(1'050'000'000, rig.q), "");
  EXPECT_NE(l.add_joints(1'200'000'000, Eigen::VectorXd::Zero(3)), "");
  EXPECT_NE(l.add_imu(1'200'000'000, NAN, 0), "");
  Matrix6d asymmetric = diagonal(0.03, 0.01, 0.01, 0.03);
  asymmetric(0, 1) = 0.5;
  EXPECT_NE(l.set_initial_pose(0, truth, asymmetric), "");
  EXPECT_TRUE(unchanged());
  // and the next good cloud is used
  const auto r = l.process_cloud(1'100'000'000, kCameraFrame, good, 160, 120);
  EXPECT_EQ(r.error, "");
  ASSERT_TRUE(r.update);
  EXPECT_LT(horizontal_error(r.update->estimate.mean, truth), 0.05);
}

TEST(Localizer, GlobalInitialisationFindsTheRobotInTheRoom) {
  Rig rig;
  LocalizerOptions o = options(5);
  o.global_init = true;
  o.global.particles = 4000;
  o.global.region = {0.3, 0.3, 2.3, 1.8};   // the open half of the room
  Localizer l(rig.nao, o);
  ASSERT_EQ(l.set_map(*rig.tree), "");
  const Pose3 truth = rig.torso_at(1.2, 1.0, 0.6);
  std::optional<Localizer::Update> last;
  for (int i = 1; i <= 25; ++i) {
    // turning on the spot shows the walls around, so the pose becomes unique
    const Pose3 t = truth * pose_from_xyz_rpy(0, 0, 0, 0, 0, 0.12 * i);
    const auto r = rig.step(l, i * 100'000'000LL, t, t);
    ASSERT_TRUE(r.update) << r.error << r.waiting;
    last = r.update;
    if (i == 1) {
      EXPECT_GE(l.filter().size(), 500u);
    }
  }
  const Pose3 t = truth * pose_from_xyz_rpy(0, 0, 0, 0, 0, 0.12 * 25);
  EXPECT_LT(horizontal_error(last->estimate.mean, t), 0.1);
  EXPECT_LT(yaw_error(last->estimate.mean, t), 0.1);
  EXPECT_EQ(l.filter().size(), 500u) << "resampled back to M";
}
