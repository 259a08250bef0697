// Contract of depth_odometry and heightmap, black boxes over DDS, fed a synthetic robot standing
// at three stops (odometry, joints, the two head views of a cluttered floor):
//  * depth_odometry publishes depth_odometry/pose once per stop, corrected at the second;
//  * heightmap publishes map/heightmap (latched, frame odom) with a finite positive variance in
//    every known cell (NaN points in the clouds never reach it);
//  * bad input is dropped with a log line and both keep running: an all-NaN cloud, an unknown
//    camera frame, a NaN odometry pose; a featureless stop makes GICP fail: odometry is used for
//    that step and the log says so.
#include "synthetic_stop.hpp"

#include <humanav/contract/harness.hpp>
#include <humanav/msg/eigen.hpp>
#include <humanav/msg/heightmap.hpp>
#include <humanav/msg/joints.hpp>
#include <humanav/msg/pcl.hpp>
#include <humanav/topics.hpp>

#include <gtest/gtest.h>

using namespace std::chrono_literals;
namespace contract = humanav::contract;
namespace msg = humanav::msg;
namespace topics = humanav::topics;
using humanav::geometry::Pose3;

namespace {

struct Feed {
  explicit Feed(contract::Bus& b) : bus(b) {}
  contract::Bus& bus;
  humanav::dds::Writer<humanav_msg_Odometry> odometry = bus.writer(topics::odometry);
  humanav::dds::Writer<humanav_msg_JointState> joints = bus.writer(topics::joints_state);
  humanav::dds::Writer<humanav_msg_PointCloud> clouds = bus.writer(topics::rgbd_points);
  std::vector<std::string> names;

  void send_odometry(int64_t t, const Pose3& torso, const Pose3& sole) {
    msg::Owned<humanav_msg_Odometry> m;
    m->header.stamp_ns = t;
    msg::assign(m->header.frame_id, "odom");
    msg::assign(m->child_frame_id, "torso");
    m->pose = msg::to_pose_msg(torso);
    m->stance_foot_pose = msg::to_pose_msg(sole);
    odometry.write(*m, t);
  }
  void send_joints(int64_t t, const Eigen::VectorXd& q) {
    msg::Owned<humanav_msg_JointState> m;
    m->header.stamp_ns = t;
    msg::to_joint_state_msg(names, q, *m);
    joints.write(*m, t);
    std::this_thread::sleep_for(1ms);   // the readers keep 64 samples: do not outrun them
  }
  void send_cloud(int64_t t, const pcl::PointCloud<pcl::PointXYZ>& c, const char* frame = "RgbdCamera_optical") {
    msg::Owned<humanav_msg_PointCloud> m;
    msg::to_cloud_msg(c, *m);
    m->header.stamp_ns = t;
    msg::assign(m->header.frame_id, frame);
    std::this_thread::sleep_for(30ms);   // the cloud reader keeps the latest only
    clouds.write(*m, t);
    std::this_thread::sleep_for(30ms);
  }
};

Pose3 standing(double x, double y, double yaw) { return humanav::geometry::pose_from_xyz_rpy(x, y, 0.31, 0, 0, yaw); }

}  // namespace

TEST(DepthOdometryContract, PosesAndHeightmapFromStopsAndBadInputSurvived) {
  const int domain = contract::unique_domain();
  contract::Bus bus(domain);
  auto poses = bus.reader(topics::depth_odometry_pose);
  auto maps = bus.reader(topics::map_heightmap);
  contract::ComponentUnderTest odometry_node("depth_odometry", domain);
  contract::ComponentUnderTest map_node("heightmap", domain, "resolution: 0.01\nestimate_wait_s: 1.0\n");
  ASSERT_TRUE(odometry_node.wait_for_log("combining views", 30s)) << odometry_node.output_text();
  ASSERT_TRUE(map_node.wait_for_log("heightmap at 0.01 m", 30s)) << map_node.output_text();
  const auto model = humanav::robot::RobotModel::nao();
  Feed feed{bus};
  feed.names = model.variable_names();
  ASSERT_TRUE(feed.clouds.wait_for_readers(2, 10s) && feed.joints.wait_for_readers(2, 10s) && feed.odometry.wait_for_readers(2, 10s));

  humanav::test::StopFeeder feeder{model};
  auto stop = [&](int64_t t0, const humanav::test::SyntheticWorld& w, const Pose3& odom, const Pose3& truth) {
    feeder.stand(
        t0, w, odom, truth, [&](int64_t t, const Pose3& p, const Pose3& s) { feed.send_odometry(t, p, s); },
        [&](int64_t t, const Eigen::VectorXd& q) { feed.send_joints(t, q); },
        [&](int64_t t, const pcl::PointCloud<pcl::PointXYZ>& c) { feed.send_cloud(t, c); });
  };
  const auto world = humanav::test::cluttered_world();
  stop(1'000'000'000, world, standing(0, 0, 0), standing(0, 0, 0));
  auto first = bus.wait_for(*poses, [](const humanav_msg_Odometry& m) { return m.header.stamp_ns == 2'500'000'000; }, 20s);
  ASSERT_TRUE(first) << odometry_node.output_text();
  EXPECT_EQ(msg::view(first->data->header.frame_id), "odom");

  // Bad input between the stops.
  pcl::PointCloud<pcl::PointXYZ> nan_cloud(8, 6, pcl::PointXYZ(NAN, NAN, NAN));
  feed.send_cloud(2'600'000'000, nan_cloud);
  feed.send_cloud(2'610'000'000, humanav::test::depth_cloud(world, feeder.camera(standing(0, 0, 0), 0.3)), "NoSuchCamera");
  feed.send_odometry(2'620'000'000, Pose3(Eigen::Matrix4d::Constant(NAN)), Pose3::Identity());
  EXPECT_TRUE(odometry_node.wait_for_log("unknown camera frame 'NoSuchCamera'", 10s)) << odometry_node.output_text();
  EXPECT_TRUE(map_node.wait_for_log("unknown camera frame 'NoSuchCamera'", 10s)) << map_node.output_text();
  EXPECT_TRUE(odometry_node.wait_for_log("dropped a sample on odometry", 10s)) << odometry_node.output_text();

  // Second stop: odometry 3 cm off; depth_odometry corrects it.
  const Pose3 truth = standing(0.15, 0.0, 0.02), odom = standing(0.18, 0.0, 0.01);
  stop(4'000'000'000, world, odom, truth);
  auto second = bus.wait_for(*poses, [](const humanav_msg_Odometry& m) { return m.header.stamp_ns == 5'500'000'000; }, 20s);
  ASSERT_TRUE(second) << odometry_node.output_text();
  const Pose3 estimate = msg::to_pose3(second->data->pose);
  EXPECT_LT((estimate.translation() - truth.translation()).head<2>().norm(), 0.01) << odometry_node.output_text();

  auto map = bus.wait_for(*maps, [](const humanav_msg_Heightmap& m) { return m.header.stamp_ns == 5'500'000'000; }, 20s);
  ASSERT_TRUE(map) << map_node.output_text();
  humanav::grid::HeightGrid grid;
  ASSERT_EQ(msg::to_height_grid(*map->data, grid), "");
  EXPECT_DOUBLE_EQ(grid.resolution, 0.01);
  size_t known = 0;
  for (size_t i = 0; i < grid.cells(); ++i) {
    if (!grid.known(i)) continue;
    ++known;
    ASSERT_TRUE(std::isfinite(grid.variances[i]) && grid.variances[i] > 0) << "cell " << i;
  }
  EXPECT_GT(known, 1000u);

  // Third stop on a featureless floor: GICP has nothing to align, odometry is used and logged.
  const humanav::test::SyntheticWorld floor_only;
  stop(7'000'000'000, floor_only, standing(0.35, 0, 0.01), standing(0.3, 0, 0.02));
  auto third = bus.wait_for(*poses, [](const humanav_msg_Odometry& m) { return m.header.stamp_ns == 8'500'000'000; }, 20s);
  ASSERT_TRUE(third) << odometry_node.output_text();
  EXPECT_TRUE(odometry_node.wait_for_log("alignment not used, odometry for this step: too few points", 5s)) << odometry_node.output_text();

  EXPECT_TRUE(odometry_node.running());
  EXPECT_TRUE(map_node.running());
  for (auto* node : {&odometry_node, &map_node}) {
    const auto status = node->stop();
    EXPECT_TRUE(status.success()) << status.describe() << node->output_text();
  }
}
