// Contract of the sim node: the topics a real robot driver speaks (types, frames, sizes, rates,
// QoS, sim-time stamps), ground truth on sim/*, commands executed, bad commands refused with a
// reason on control/walk_status while the node keeps running.
#include <humanav/contract/harness.hpp>
#include <humanav/msg/eigen.hpp>
#include <humanav/topics.hpp>

#include <gtest/gtest.h>

#include <cmath>

using namespace std::chrono_literals;
namespace contract = humanav::contract;
namespace topics = humanav::topics;
namespace msg = humanav::msg;

namespace {

constexpr const char* kParams =
    "scene: two_level\nseed: 3\nrates: {top_camera_hz: 10, rgbd_hz: 5, joints_hz: 100, imu_hz: 50, "
    "odometry_hz: 50, ground_truth_hz: 20}\n";

class SimContract : public ::testing::Test {
 protected:
  int domain = contract::unique_domain();
  contract::Bus bus{domain};
  std::unique_ptr<humanav::dds::Reader<humanav_msg_Image>> image = bus.reader(topics::camera_top_image);
  std::unique_ptr<humanav::dds::Reader<humanav_msg_Image>> depth = bus.reader(topics::rgbd_depth);
  std::unique_ptr<humanav::dds::Reader<humanav_msg_PointCloud>> points = bus.reader(topics::rgbd_points);
  std::unique_ptr<humanav::dds::Reader<humanav_msg_JointState>> joints =
      bus.reader(topics::joints_state, humanav::dds::reader_qos(humanav::msg::QosProfile::sensor, 256));
  std::unique_ptr<humanav::dds::Reader<humanav_msg_Clock>> clock = bus.reader(topics::clock);
  std::unique_ptr<humanav::dds::Reader<humanav_msg_WalkStatus>> status = bus.reader(topics::control_walk_status);
  std::unique_ptr<humanav::dds::Reader<humanav_msg_GroundTruth>> truth = bus.reader(topics::sim_ground_truth);
  contract::ComponentUnderTest node{"sim", domain, kParams};

  void SetUp() override { ASSERT_TRUE(image->wait_for_writers(1, 30s)) << node.output_text(); }

  // The whole received sample: its strings live as long as it does.
  humanav::dds::Received<humanav_msg_WalkStatus> wait_status(std::function<bool(const humanav_msg_WalkStatus&)> pred) {
    auto s = bus.wait_for(*status, pred, 20s);
    EXPECT_TRUE(s) << node.output_text();
    return s ? std::move(*s) : humanav::dds::Received<humanav_msg_WalkStatus>{};
  }
};

}  // namespace

TEST_F(SimContract, PublishesSensorsOnSimTime) {
  auto frames = bus.collect(*image, 3000ms);
  ASSERT_GE(frames.size(), 5u) << node.output_text();
  int64_t last = 0;
  for (auto& f : frames) {
    EXPECT_EQ(f.data->width, 640u);
    EXPECT_EQ(f.data->height, 480u);
    EXPECT_EQ(msg::view(f.data->encoding), "rgb8");
    EXPECT_EQ(msg::view(f.data->header.frame_id), "CameraTop_optical");
    EXPECT_GT(f.data->header.stamp_ns, last);
    EXPECT_EQ(f.info.source_timestamp, f.data->header.stamp_ns);
    last = f.data->header.stamp_ns;
  }
  // 10 Hz on the sim clock, whatever the wall-clock speed of the machine.
  double span = 1e-9 * static_cast<double>(frames.back().data->header.stamp_ns - frames.front().data->header.stamp_ns);
  EXPECT_NEAR(static_cast<double>(frames.size() - 1) / span, 10.0, 0.5);

  auto d = bus.wait_for(*depth, [](const humanav_msg_Image&) { return true; }, 10s);
  ASSERT_TRUE(d);
  EXPECT_EQ(msg::view(d->data->encoding), "32FC1");
  EXPECT_EQ(d->data->width, 320u);
  EXPECT_EQ(msg::view(d->data->header.frame_id), "RgbdCamera_optical");
  auto p = bus.wait_for(*points, [](const humanav_msg_PointCloud&) { return true; }, 10s);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->data->width * p->data->height * 3, p->data->xyz._length);
  size_t finite = 0;
  for (float v : msg::view(p->data->xyz)) finite += std::isfinite(v);
  EXPECT_GT(finite, p->data->xyz._length / 4) << "the depth camera sees the floor";

  auto js = bus.collect(*joints, 1000ms);
  ASSERT_GE(js.size(), 20u);
  EXPECT_EQ(js.back().data->name._length, 26u);
  double js_span = 1e-9 * static_cast<double>(js.back().data->header.stamp_ns - js.front().data->header.stamp_ns);
  EXPECT_NEAR(static_cast<double>(js.size() - 1) / js_span, 100.0, 10.0);

  auto c = bus.wait_for(*clock, [](const humanav_msg_Clock&) { return true; }, 5s);
  ASSERT_TRUE(c);
  EXPECT_GE(c->data->now_ns, last);
  EXPECT_GT(c->data->now_ns, 1'000'000'000) << "sim time starts at 1 s";
}

TEST_F(SimContract, QosProfilesAndLatchedTruth) {
  // Sensor streams are best effort: a reliable reader does not match them.
  auto reliable = bus.reader(topics::camera_top_image, humanav::dds::reader_qos(humanav::msg::QosProfile::command));
  std::this_thread::sleep_for(500ms);
  EXPECT_EQ(reliable->matched_writers(), 0u);
  // The true calibration is latched: a late reader still gets it.
  auto late = bus.reader(topics::sim_true_calibration);
  auto cal = bus.wait_for(*late, [](const humanav_msg_Calibration&) { return true; }, 10s);
  ASSERT_TRUE(cal);
  EXPECT_EQ(msg::view(cal->data->camera), "CameraTop");
  EXPECT_EQ(cal->data->markers._length, 4u);
  EXPECT_GT(cal->data->intrinsics.fx, 400.0);
  auto gt = bus.wait_for(*truth, [](const humanav_msg_GroundTruth&) { return true; }, 10s);
  ASSERT_TRUE(gt);
  EXPECT_TRUE(msg::is_valid(gt->data->torso));
  EXPECT_FALSE(gt->data->fallen);
}

TEST_F(SimContract, WalksOnCommandAndRefusesBadCommands) {
  auto walk = bus.writer(topics::control_walk);
  auto footsteps = bus.writer(topics::control_footsteps);
  auto trajectory = bus.writer(topics::control_joint_trajectory);
  ASSERT_TRUE(walk.wait_for_readers(1, 10s));
  ASSERT_TRUE(footsteps.wait_for_readers(1, 10s));
  ASSERT_TRUE(trajectory.wait_for_readers(1, 10s));
  auto start = bus.wait_for(*truth, [](const humanav_msg_GroundTruth&) { return true; }, 10s);
  ASSERT_TRUE(start);
  double x0 = start->data->torso.position.x;

  // Not finite: refused by the node's validation.
  msg::Owned<humanav_msg_FootstepCommand> bad;
  bad->id = 11;
  auto& step = msg::push_back(bad->steps);
  step.swing_foot = humanav_msg_FOOT_LEFT;
  step.displacement.y = std::nan("");
  footsteps.write(*bad);
  auto refused = wait_status([](const humanav_msg_WalkStatus& s) { return s.command_id == 11; });
  EXPECT_EQ(refused.data->state, humanav_msg_WALK_REJECTED);
  EXPECT_NE(msg::view(refused.data->reason).find("not finite"), std::string::npos);

  // Outside the controller's limits: refused by the walking engine, the robot stays put.
  step.displacement = {0.5, 0.1, 0.0};
  bad->id = 12;
  footsteps.write(*bad);
  auto limits = wait_status([](const humanav_msg_WalkStatus& s) { return s.command_id == 12; });
  EXPECT_EQ(limits.data->state, humanav_msg_WALK_REJECTED);
  EXPECT_FALSE(msg::view(limits.data->reason).empty());

  // A joint that does not exist.
  msg::Owned<humanav_msg_JointTrajectory> t;
  t->id = 13;
  msg::assign(msg::push_back(t->joint_names), "NoSuchJoint");
  auto& point = msg::push_back(t->points);
  point.time_from_start_ns = 1'000'000'000;
  msg::push_back(point.positions) = 0.1;
  trajectory.write(*t);
  auto unknown = wait_status([](const humanav_msg_WalkStatus& s) { return s.command_id == 13; });
  EXPECT_EQ(unknown.data->state, humanav_msg_WALK_REJECTED);
  EXPECT_NE(msg::view(unknown.data->reason).find("NoSuchJoint"), std::string::npos);
  EXPECT_TRUE(node.wait_for_log("dropped a sample on control/joint_trajectory", 1s)) << node.output_text();

  // A good command after the bad ones: the robot walks forward.
  humanav_msg_WalkCommand go{};
  go.id = 14;
  go.vx = 0.08;
  walk.write(go);
  wait_status([](const humanav_msg_WalkStatus& s) { return s.command_id == 14 && s.state == humanav_msg_WALK_WALKING; });
  auto moved = bus.wait_for(*truth, [&](const humanav_msg_GroundTruth& g) { return g.torso.position.x > x0 + 0.05; }, 30s);
  ASSERT_TRUE(moved) << node.output_text();
  EXPECT_EQ(moved->data->collisions_total, 0u);
  EXPECT_TRUE(node.running());
}
