// Shared pieces of the depth-camera components: ground plane (4.2), PCL and OctoMap message
// conversions, time-indexed state buffers, calibration application (2.3).
#include <humanav/msg/calibration.hpp>
#include <humanav/msg/octomap.hpp>
#include <humanav/msg/pcl.hpp>
#include <humanav/pointcloud/ground_plane.hpp>
#include <humanav/robot/calibration.hpp>
#include <humanav/robot/state_buffer.hpp>

#include <gtest/gtest.h>

#include <random>

using namespace humanav;

TEST(GroundPlane, FindsTheTiltedFloorAndLeavesTheWall) {
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::mt19937 rng(1);
  std::normal_distribution<float> noise(0, 0.003f);
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j) {
      float x = 0.5f + 0.05f * i, y = -1.0f + 0.05f * j;
      cloud.push_back({x, y, 0.01f + 0.02f * x + noise(rng)});   // floor tilted ~1.1 deg
    }
  for (int i = 0; i < 20; ++i)
    for (int k = 0; k < 20; ++k) cloud.push_back({2.6f, -0.5f + 0.05f * i, 0.05f + 0.05f * k});   // wall
  auto plane = pointcloud::find_ground_plane(cloud, {.expected_height = 0.03, .height_window = 0.1});
  ASSERT_TRUE(plane.found);
  EXPECT_GT(plane.coefficients[2], 0.99f);
  EXPECT_GE(plane.inliers.size(), 1500u);
  for (int idx : plane.inliers) EXPECT_LT(cloud[idx].z, 0.1f) << "a wall point taken for floor";
  auto rest = pointcloud::non_ground_indices(cloud.size(), plane);
  EXPECT_EQ(rest.size() + plane.inliers.size(), cloud.size());
  EXPECT_FALSE(pointcloud::find_ground_plane(cloud, {.expected_height = 1.5, .height_window = 0.02}).found);
}

TEST(MsgPcl, RoundTripDropsNaNUnlessOrganized) {
  msg::Owned<humanav_msg_PointCloud> m;
  m->width = 2;
  m->height = 2;
  std::vector<float> xyz{0, 0, 1, NAN, NAN, NAN, 1, 2, 3, 4, 5, 6};
  msg::assign(m->xyz, std::span<const float>(xyz));
  EXPECT_EQ(msg::to_pcl(*m)->size(), 3u);
  auto organized = msg::to_pcl(*m, true);
  EXPECT_EQ(organized->size(), 4u);
  EXPECT_EQ(organized->width, 2u);
  msg::Owned<humanav_msg_PointCloud> back;
  msg::to_cloud_msg(*msg::to_pcl(*m), *back);
  EXPECT_EQ(back->xyz._length, 9u);
  EXPECT_FLOAT_EQ(back->xyz._buffer[8], 6.0f);
}

TEST(MsgOctomap, BinaryAndFullRoundTrip) {
  octomap::OcTree tree(0.05);
  tree.updateNode(octomap::point3d(1, 2, 0.5), true);
  tree.updateNode(octomap::point3d(0, 0, 0.2), false);
  for (bool binary : {true, false}) {
    msg::Owned<humanav_msg_OctoMap> m;
    msg::to_octomap_msg(tree, binary, *m);
    auto back = msg::to_octree(*m);
    ASSERT_TRUE(back);
    auto* node = back->search(1, 2, 0.5);
    ASSERT_NE(node, nullptr);
    EXPECT_TRUE(back->isNodeOccupied(node));
  }
  msg::Owned<humanav_msg_OctoMap> bad;
  msg::assign(bad->id, "ColorOcTree");
  bad->resolution = 0.05;
  EXPECT_THROW(msg::to_octree(*bad), std::invalid_argument);
}

TEST(StateBuffer, InterpolatesAndRefusesOutsideTheSpan) {
  robot::PoseBuffer poses(1'000'000'000, 10'000'000);
  EXPECT_TRUE(poses.add(100, geometry::pose_from_xyz_rpy(0, 0, 0, 0, 0, 0)));
  EXPECT_TRUE(poses.add(200, geometry::pose_from_xyz_rpy(1, 0, 0, 0, 0, 0.2)));
  EXPECT_FALSE(poses.add(150, geometry::Pose3::Identity())) << "older samples are refused";
  auto mid = poses.at(150);
  ASSERT_TRUE(mid);
  EXPECT_NEAR(mid->translation().x(), 0.5, 1e-12);
  EXPECT_NEAR(geometry::yaw_of(*mid), 0.1, 1e-9);
  EXPECT_TRUE(poses.at(205));                    // within tolerance of the newest
  EXPECT_FALSE(poses.at(20'000'300));            // far in the future
  robot::JointBuffer joints;
  joints.add(0, Eigen::VectorXd::Zero(2));
  joints.add(10, Eigen::VectorXd::Ones(2));
  EXPECT_NEAR((*joints.at(5))[1], 0.5, 1e-12);
}

TEST(Calibration, AppliesOffsetsAndMountsAndRejectsWhatDoesNotFit) {
  auto nao = robot::RobotModel::nao();
  robot::RobotCalibration c;
  c.joint_offsets = {{"HeadYaw", 0.01}, {"LHipYawPitch", -0.02}};
  c.camera_in_parent = geometry::pose_from_xyz_rpy(0.06, 0, 0.065, 0, 0.03, 0);
  c.markers["l_hand_marker"] = Eigen::Vector3d(0.05, 0.001, 0.018);
  robot::CalibratedRobot calibrated(nao, c);
  auto q = calibrated.joint_angles(nao.zero_configuration());
  EXPECT_DOUBLE_EQ(q[nao.variable_index("HeadYaw")], 0.01);
  EXPECT_DOUBLE_EQ(q[nao.variable_index("RHipYawPitch")], -0.02) << "the mimic joint follows its master";
  const auto& m = calibrated.model();
  EXPECT_NEAR(m.joints()[m.joint_index("CameraTop_joint")].origin.translation().x(), 0.06, 1e-12);
  EXPECT_NEAR(m.joints()[m.joint_index("l_hand_marker_joint")].origin.translation().y(), 0.001, 1e-12);

  c.joint_offsets["NoSuchJoint"] = 0.1;
  EXPECT_NE(robot::validate(nao, c).find("NoSuchJoint"), std::string::npos);
  EXPECT_THROW(robot::CalibratedRobot(nao, c), std::invalid_argument);

  c.joint_offsets.erase("NoSuchJoint");
  msg::Owned<humanav_msg_Calibration> message;
  msg::to_calibration_msg(c, nao, {}, *message);
  EXPECT_EQ(msg::view(message->markers._buffer[0].link), "l_wrist");
  auto back = msg::from_calibration_msg(*message);
  EXPECT_EQ(back.joint_offsets.at("LHipYawPitch"), -0.02);
  EXPECT_NEAR(back.camera_in_parent->linear()(0, 2), c.camera_in_parent->linear()(0, 2), 1e-12);
  message->camera_in_head.rotation.w = 7;
  EXPECT_THROW(msg::from_calibration_msg(*message), std::invalid_argument);
}
