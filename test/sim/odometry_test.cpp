// FK odometry through the stance foot (thesis Appendix B.1): exact without errors, drifting with
// joint offsets and slip, IMU correction of roll and pitch.

#include "walking_test_util.hpp"

#include <humanav/robot/odometry.hpp>
#include <humanav/sim/joint_sensors.hpp>

#include <gtest/gtest.h>

namespace humanav::sim {
namespace {

using namespace testing;

double position_error(const Pose3& a, const Pose3& b) { return (a.translation() - b.translation()).norm(); }

class Odometry : public ::testing::Test {
 protected:
  robot::RobotModel nominal = robot::RobotModel::nao();
  Scene scene = scene_with({});
};

TEST_F(Odometry, StartsAtTheStanceSoleOrAtAGivenTorsoPose) {
  robot::FkOdometry odometry(nominal);
  auto q = nominal.zero_configuration();
  q[nominal.variable_index("LKneePitch")] = q[nominal.variable_index("RKneePitch")] = 0.5;
  odometry.update(q, Foot::right);
  EXPECT_TRUE(odometry.stance_sole().isApprox(Pose3::Identity()));
  const Pose3 fk_torso = nominal.link_pose(nominal.link_index("r_sole"), q).inverse();
  EXPECT_LT(position_error(odometry.torso(), fk_torso), 1e-12);
  const Pose3 start = geometry::pose_from_xyz_rpy(1, 2, 0.3, 0, 0, 0.5);
  odometry.reset(q, Foot::left, start);
  EXPECT_LT(position_error(odometry.torso(), start), 1e-12);
  const int camera = nominal.link_index("CameraTop");
  EXPECT_LT(position_error(odometry.link(camera), start * nominal.link_pose(camera, q)), 1e-12);
}

TEST_F(Odometry, ConcatenatesTheRelativeTransformAtAStanceSwitch) {
  robot::FkOdometry odometry(nominal);
  auto q = nominal.zero_configuration();
  q[nominal.variable_index("LHipPitch")] = -0.3;   // left foot forward
  q[nominal.variable_index("RHipPitch")] = 0.2;
  odometry.update(q, Foot::right);
  const Pose3 right_to_left = nominal.link_pose(nominal.link_index("r_sole"), q).inverse() *
                              nominal.link_pose(nominal.link_index("l_sole"), q);
  odometry.update(q, Foot::left);
  EXPECT_EQ(odometry.stance_switches(), 1);
  EXPECT_TRUE(odometry.stance_sole().isApprox(right_to_left, 1e-12));
}

TEST_F(Odometry, ExactWithoutNoiseOffsetsOrSlip) {
  const TrueRobot exact = TrueRobot::exact(nominal);
  WalkingEngine e(exact, scene, exact_params());
  robot::FkOdometry odometry(nominal);
  odometry.reset(e.joint_positions(), e.stance_foot(), e.torso_pose());
  // A walk with turns, side steps and backward steps.
  ASSERT_TRUE(e.command(command_of({step(Foot::left, 0.06, 0.10, 0.3), step(Foot::right, 0.04, -0.095, 0.0),
                                    step(Foot::left, 0.0, 0.14, 0.0), step(Foot::right, -0.03, -0.10, -0.2),
                                    step(Foot::left, 0.05, 0.12, 0.0), step(Foot::right, 0.08, -0.09, 0.0)}))
                  .accepted);
  double worst = 0;
  run_until_still(e, 20, [&] {
    const auto rpy = geometry::rpy_from_rotation(e.torso_pose().linear());
    odometry.update(e.joint_positions(), e.stance_foot(), robot::ImuAttitude{rpy[0], rpy[1]});
    worst = std::max(worst, position_error(odometry.torso(), e.torso_pose()));
    worst = std::max(worst, geometry::rotation_angle(odometry.torso().linear(), e.torso_pose().linear()));
  });
  EXPECT_EQ(odometry.stance_switches(), 6);
  // Exact up to the leg IK's tolerance (20 um): landings are then settled flat on the floor.
  EXPECT_LT(worst, 5e-5);
}

TEST_F(Odometry, DriftsWithJointOffsetsAndSlip) {
  const TrueRobot errors = TrueRobot::draw(nominal, RobotErrorModel{});
  WalkingEngine e(errors, scene, WalkingParams{}, 3);
  JointEncoders encoders(nominal, errors.joint_offsets, EncoderModel{}, 4);
  robot::FkOdometry odometry(nominal);
  odometry.reset(encoders.read(e.joint_positions()), e.stance_foot(), e.torso_pose());
  ASSERT_TRUE(e.command(WalkCommand{1, 0.1, 0, 0}).accepted);
  run_for(e, 20.0, [&] { odometry.update(encoders.read(e.joint_positions()), e.stance_foot()); });
  // About 2 m: the thesis' Nao drifted 15 cm per metre (5.5.2).
  EXPECT_GT(position_error(odometry.torso(), e.torso_pose()), 0.05);
  // The odometry believes the commanded 5.5 cm per 0.55 s; the slipping feet walked less.
  EXPECT_GT(odometry.torso().translation().x(), e.torso_pose().translation().x());
}

TEST_F(Odometry, ImuCorrectionAlignsRollAndPitchButNotYaw) {
  robot::FkOdometry odometry(nominal);
  auto q = nominal.zero_configuration();
  q[nominal.variable_index("LKneePitch")] = q[nominal.variable_index("RKneePitch")] = 0.5;
  odometry.reset(q, Foot::right, geometry::pose_from_xyz_rpy(0, 0, 0.3, 0, 0, 0.4));
  const Eigen::Vector3d sole_before = odometry.stance_sole().translation();
  odometry.update(q, Foot::right, robot::ImuAttitude{0.05, -0.08});
  const auto rpy = geometry::rpy_from_rotation(odometry.torso().linear());
  EXPECT_NEAR(rpy[0], 0.05, 1e-9);
  EXPECT_NEAR(rpy[1], -0.08, 1e-9);
  EXPECT_NEAR(rpy[2], 0.4, 1e-9);
  // Rotated about the stance sole: it stays where it is, the torso moves.
  EXPECT_LT((odometry.stance_sole().translation() - sole_before).norm(), 1e-12);
  // Applying the same reading again changes nothing (no accumulation of the correction).
  const Pose3 once = odometry.torso();
  for (int i = 0; i < 1000; ++i) odometry.update(q, Foot::right, robot::ImuAttitude{0.05, -0.08});
  EXPECT_TRUE(odometry.torso().isApprox(once, 1e-12));
}

}  // namespace
}  // namespace humanav::sim
