// The parameter set derived from the URDF and the chains (thesis 2.1.1, 2.3).

#include "synthetic_robot.hpp"

#include <humanav/calibration/calibration_model.hpp>
#include <humanav/calibration/optimizer.hpp>
#include <humanav/calibration/robot_calibration.hpp>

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
  const auto& robot = nao().robot();
  const auto offsets = robot::offsets_per_variable(robot, to_robot_calibration(nao(), p));
  EXPECT_EQ(offsets[robot.variable_index("RHipYawPitch")], 0.02);
  EXPECT_EQ(offsets[robot.variable_index("HeadYaw")], -0.01);
  EXPECT_EQ(offsets[robot.variable_index("HeadPitch")], 0.0);
  EXPECT_EQ(offsets[robot.variable_index("LHand")], 0.0);
}

CalibrationParameters perturbed_parameters() {
  CalibrationParameters p = nominal_parameters(nao(), test::nominal_intrinsics());
  p.intrinsics.kappa = -0.05;
  p.camera_in_reference = p.camera_in_reference * geometry::pose_from_xyz_rpy(0.002, 0.001, -0.003, 0.02, -0.01, 0.03);
  for (size_t j = 0; j < p.joint_offsets.size(); ++j) p.joint_offsets[j] = 0.003 * (static_cast<double>(j) - 9);
  for (auto& m : p.markers) m += Eigen::Vector3d(0.002, -0.003, 0.001);
  return p;
}

robot::JointVector<double> test_posture() {
  robot::JointVector<double> q = nao().neutral_configuration();
  q[nao().robot().variable_index("HeadPitch")] = 0.3;
  q[nao().robot().variable_index("LShoulderPitch")] = -0.2;
  q[nao().robot().variable_index("LHipPitch")] = -1.2;
  return q;
}

/// The marker pixel by plain FK of a robot calibration (what every component computes).
Eigen::Vector2d pixel_by_fk(const robot::RobotCalibration& c, int eef, const robot::JointVector<double>& q_hat) {
  const robot::CalibratedRobot calibrated(nao().robot(), c);
  const auto poses = calibrated.model().link_poses<double>(calibrated.joint_angles(q_hat));
  const Eigen::Vector3d marker = poses[nao().end_effectors()[eef].marker_link].translation();
  const geometry::Pose3& optical = poses[calibrated.model().link_index("CameraTop_optical")];
  auto pixel = camera::CameraModel(*c.intrinsics).project(optical.inverse() * marker, -10.0);
  EXPECT_TRUE(pixel);
  return pixel.value_or(Eigen::Vector2d::Zero());
}

TEST(CalibrationModel, CalibratedRobotReproducesThePrediction) {
  // (2.8) by the residual code and by plain FK of the calibrated URDF must agree.
  const CalibrationParameters p = perturbed_parameters();
  const robot::RobotCalibration c = to_robot_calibration(nao(), p);
  EXPECT_EQ(robot::validate(nao().robot(), c), "");
  EXPECT_EQ(c.joint_offsets.size(), 18u);
  EXPECT_EQ(c.markers.count("l_hand_marker"), 1u);
  const auto q = test_posture();
  for (int e = 0; e < 4; ++e) {
    const Eigen::Vector2d expected = pixel_by_fk(c, e, q);
    EXPECT_LT((predict(nao(), p, e, q) - expected).norm(), 1e-9 * (1.0 + expected.norm())) << nao().end_effectors()[e].name;
  }
}

TEST(CalibrationModel, RobotCalibrationRoundTrips) {
  const CalibrationParameters p = perturbed_parameters();
  const CalibrationParameters back = from_robot_calibration(nao(), to_robot_calibration(nao(), p), test::nominal_intrinsics());
  EXPECT_EQ(back.intrinsics.kappa, p.intrinsics.kappa);
  EXPECT_TRUE(back.camera_in_reference.isApprox(p.camera_in_reference, 1e-12));
  for (size_t e = 0; e < p.markers.size(); ++e) EXPECT_TRUE(back.markers[e].isApprox(p.markers[e], 1e-12));
  for (size_t j = 0; j < p.joint_offsets.size(); ++j) EXPECT_NEAR(back.joint_offsets[j], p.joint_offsets[j], 1e-15);
}

TEST(CalibrationModel, RedundantOffsetsFoldIntoCameraAndMarkers) {
  // A calibration with an offset on every joint (what the simulator's true robot has): the 41
  // parameters represent it exactly (2.3), so every marker projects to the same pixel.
  robot::RobotCalibration c = to_robot_calibration(nao(), perturbed_parameters());
  const auto& robot = nao().robot();
  for (size_t v = 0; v < robot.num_variables(); ++v) {
    const std::string name = robot.variable_name(static_cast<int>(v));
    c.joint_offsets[name] = 0.02 * std::sin(3.0 * static_cast<double>(v) + 1.0);
  }
  const CalibrationParameters p = from_robot_calibration(nao(), c, test::nominal_intrinsics());
  EXPECT_FALSE(p.camera_in_reference.isApprox(perturbed_parameters().camera_in_reference, 1e-6))
      << "HeadPitch's offset moved the camera";
  for (const double head_pitch : {-0.4, 0.0, 0.3}) {
    auto q = test_posture();
    q[robot.variable_index("HeadPitch")] = head_pitch;
    q[robot.variable_index("LWristYaw")] = 0.7;
    q[robot.variable_index("RAnkleRoll")] = -0.2;
    for (int e = 0; e < 4; ++e) {
      const Eigen::Vector2d expected = pixel_by_fk(c, e, q);
      EXPECT_LT((predict(nao(), p, e, q) - expected).norm(), 1e-8) << nao().end_effectors()[e].name;
    }
  }
}

TEST(CalibrationModel, RobotCalibrationOfAnotherRobotIsRejected) {
  robot::RobotCalibration c = to_robot_calibration(nao(), perturbed_parameters());
  c.joint_offsets["LTailYaw"] = 0.01;
  try {
    from_robot_calibration(nao(), c, test::nominal_intrinsics());
    FAIL() << "accepted an unknown joint";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("LTailYaw"), std::string::npos) << e.what();
  }
  c = to_robot_calibration(nao(), perturbed_parameters());
  c.camera_link = "CameraBottom";
  EXPECT_THROW(from_robot_calibration(nao(), c, test::nominal_intrinsics()), std::invalid_argument);
}

TEST(CalibrationModel, NeutralPostureIsWithinLimits) {
  const auto q = nao().neutral_configuration();
  EXPECT_TRUE(nao().robot().violated_limit(q).empty()) << nao().robot().violated_limit(q);
  EXPECT_EQ(q[nao().robot().variable_index("LShoulderPitch")], 1.5);
}
