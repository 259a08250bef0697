// The parameter set derived from the URDF and the chains (thesis 2.1.1, 2.3).

#include "synthetic_robot.hpp"

#include <humanav/calibration/calibration_model.hpp>
#include <humanav/calibration/optimizer.hpp>

#include <gtest/gtest.h>

using namespace humanav;
using namespace humanav::calibration;

namespace {

const CalibrationModel& nao() {
  static const CalibrationModel model(robot::RobotModel::nao(), CalibrationSetup::nao());
  return model;
}

std::vector<std::string> joint_names(const CalibrationModel& m) {
  std::vector<std::string> names;
  for (const auto& j : m.joints()) names.push_back(j.name);
  return names;
}

std::string reason_for(const CalibrationModel& m, const std::string& joint) {
  for (const auto& x : m.excluded_joints())
    if (x.name == joint) return x.reason;
  return {};
}

}  // namespace

TEST(CalibrationModel, NaoHas41ParametersAndThe18ObservableJoints) {
  EXPECT_EQ(nao().num_parameters(), 41);
  const std::vector<std::string> expected{
      "HeadYaw",       "LShoulderPitch", "LShoulderRoll", "LElbowYaw",    "LElbowRoll", "RShoulderPitch",
      "RShoulderRoll", "RElbowYaw",      "RElbowRoll",    "LHipYawPitch", "LHipRoll",   "LHipPitch",
      "LKneePitch",    "LAnklePitch",    "RHipRoll",      "RHipPitch",    "RKneePitch", "RAnklePitch"};
  EXPECT_EQ(joint_names(nao()), expected);
  EXPECT_EQ(nao().parameter_names().size(), 41u);
  EXPECT_EQ(nao().parameter_names().front(), "fx");
  EXPECT_EQ(nao().parameter_names()[10], "camera.rz");
  EXPECT_EQ(nao().parameter_names().back(), "offset.RAnklePitch");
}

TEST(CalibrationModel, ExplainsEveryLeftOutJoint) {
  EXPECT_NE(reason_for(nao(), "HeadPitch").find("camera pose"), std::string::npos);
  for (const char* last : {"LWristYaw", "RWristYaw", "LAnkleRoll", "RAnkleRoll"})
    EXPECT_NE(reason_for(nao(), last).find("marker position"), std::string::npos) << last;
  EXPECT_NE(reason_for(nao(), "RHipYawPitch").find("mimics LHipYawPitch"), std::string::npos);
  for (const char* hand : {"LHand", "RHand"}) EXPECT_NE(reason_for(nao(), hand).find("no observed marker"), std::string::npos);
  EXPECT_EQ(nao().excluded_joints().size() + nao().joints().size(), nao().robot().num_variables());
}

TEST(CalibrationModel, DerivesChainsFromTheUrdf) {
  const auto& m = nao();
  EXPECT_EQ(m.reference_link_name(), "Head");
  const auto& l_hand = m.end_effectors()[m.end_effector_index("l_hand")];
  EXPECT_EQ(m.robot().links()[l_hand.eef_link].name, "l_wrist");
  EXPECT_EQ(l_hand.chain_variables.size(), 7u);   // HeadPitch, HeadYaw, 5 arm joints
  EXPECT_TRUE(l_hand.nominal_marker.isApprox(Eigen::Vector3d(0.045, 0, 0.0175)));
  EXPECT_TRUE(l_hand.plate_normal.isApprox(Eigen::Vector3d::UnitZ()));
  const auto& r_foot = m.end_effectors()[m.end_effector_index("r_foot")];
  EXPECT_EQ(m.robot().links()[r_foot.eef_link].name, "r_ankle");
  // The right leg's hip is the mimic joint, calibrated through its master.
  EXPECT_EQ(m.joints()[r_foot.calibrated_joints[1]].name, "LHipYawPitch");
  EXPECT_TRUE(m.nominal_camera_in_reference().translation().isApprox(Eigen::Vector3d(0.05871, 0, 0.06364)));
}

TEST(CalibrationModel, OtherSetupsGiveOtherParameterSets) {
  CalibrationSetup hands = CalibrationSetup::nao();
  hands.end_effectors.resize(2);
  const CalibrationModel m(robot::RobotModel::nao(), hands);
  EXPECT_EQ(m.num_parameters(), 5 + 6 + 2 * 3 + 9);
  EXPECT_NE(reason_for(m, "LHipYawPitch").find("no observed marker"), std::string::npos);

  CalibrationSetup wrong = CalibrationSetup::nao();
  wrong.end_effectors[0].marker_link = "l_hand_sticker";
  try {
    CalibrationModel bad(robot::RobotModel::nao(), wrong);
    FAIL() << "accepted an unknown marker link";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("l_hand_sticker"), std::string::npos);
  }
}

TEST(CalibrationModel, SelectsParametersOfSubsets) {
  EXPECT_EQ(active_parameters(nao(), {}).size(), 41u);
  EXPECT_EQ(active_parameters(nao(), ParameterSelection::only({"l_hand", "r_hand"})).size(), 26u);
  EXPECT_EQ(active_parameters(nao(), ParameterSelection::only({"l_foot", "r_foot"})).size(), 5u + 6 + 6 + 10);
  ParameterSelection no_intrinsics;
  no_intrinsics.intrinsics = false;
  EXPECT_EQ(active_parameters(nao(), no_intrinsics).size(), 36u);
  EXPECT_THROW(active_parameters(nao(), ParameterSelection::only({"tail"})), std::out_of_range);
}

TEST(CalibrationModel, OffsetsPerVariableFollowTheMimicJoint) {
  CalibrationParameters p = nominal_parameters(nao(), test::nominal_intrinsics());
  p.joint_offsets[*nao().calibrated_joint_index("LHipYawPitch")] = 0.02;
  p.joint_offsets[*nao().calibrated_joint_index("HeadYaw")] = -0.01;
  const auto offsets = offsets_per_variable(nao(), p);
  const auto& robot = nao().robot();
  EXPECT_EQ(offsets[robot.variable_index("RHipYawPitch")], 0.02);
  EXPECT_EQ(offsets[robot.variable_index("HeadYaw")], -0.01);
  EXPECT_EQ(offsets[robot.variable_index("HeadPitch")], 0.0);
  EXPECT_EQ(offsets[robot.variable_index("LHand")], 0.0);
}

TEST(CalibrationModel, CalibratedRobotReproducesThePrediction) {
  // (2.8) by the residual code and by plain FK of the calibrated URDF must agree.
  const test::SyntheticRobot truth(3);
  CalibrationParameters p = nominal_parameters(nao(), test::nominal_intrinsics());
  p.intrinsics.kappa = -0.05;
  p.camera_in_reference = p.camera_in_reference * geometry::pose_from_xyz_rpy(0.002, 0.001, -0.003, 0.02, -0.01, 0.03);
  for (size_t j = 0; j < p.joint_offsets.size(); ++j) p.joint_offsets[j] = 0.003 * (static_cast<double>(j) - 9);
  for (auto& m : p.markers) m += Eigen::Vector3d(0.002, -0.003, 0.001);
  const robot::RobotModel calibrated = calibrated_robot(nao(), p);
  const camera::CameraModel camera(p.intrinsics);
  robot::JointVector<double> q = nao().neutral_configuration();
  q[calibrated.variable_index("HeadPitch")] = 0.3;
  q[calibrated.variable_index("LShoulderPitch")] = -0.2;
  q[calibrated.variable_index("LHipPitch")] = -1.2;
  for (int e = 0; e < 4; ++e) {
    const auto poses = calibrated.link_poses<double>(q + offsets_per_variable(nao(), p));
    const Eigen::Vector3d marker = poses[nao().end_effectors()[e].marker_link].translation();
    const geometry::Pose3& optical = poses[calibrated.link_index("CameraTop_optical")];
    auto expected = camera.project(optical.inverse() * marker, -10.0);
    ASSERT_TRUE(expected);
    EXPECT_LT((predict(nao(), p, e, q) - *expected).norm(), 1e-9 * (1.0 + expected->norm())) << nao().end_effectors()[e].name;
  }
}

TEST(CalibrationModel, NeutralPostureIsWithinLimits) {
  const auto q = nao().neutral_configuration();
  EXPECT_TRUE(nao().robot().violated_limit(q).empty()) << nao().robot().violated_limit(q);
  EXPECT_EQ(q[nao().robot().variable_index("LShoulderPitch")], 1.5);
}
