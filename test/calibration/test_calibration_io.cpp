// Calibration YAML: round trip and rejection of files that do not match the robot model.

#include "synthetic_robot.hpp"

#include <humanav/calibration/calibration_io.hpp>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <functional>

using namespace humanav;
using namespace humanav::calibration;
using namespace humanav::calibration::test;

namespace {

const CalibrationModel& nao() {
  static const CalibrationModel model(robot::RobotModel::nao(), CalibrationSetup::nao());
  return model;
}

CalibrationRecord example_record() {
  CalibrationRecord r;
  r.parameters = nominal_parameters(nao(), nominal_intrinsics());
  r.parameters.intrinsics.fx = 551.123456789;
  r.parameters.intrinsics.kappa = -0.0512345;
  r.parameters.camera_in_reference =
      r.parameters.camera_in_reference * geometry::pose_from_xyz_rpy(0.001, -0.002, 0.0005, 0.01, -0.02, 0.015);
  for (size_t j = 0; j < r.parameters.joint_offsets.size(); ++j) r.parameters.joint_offsets[j] = 0.001 * (j + 1) - 0.01;
  r.parameters.markers[2] += Eigen::Vector3d(0.003, -0.001, 0.002);
  r.rmse_px = 0.4321;
  r.num_observations = 60;
  r.covariance_names = nao().parameter_names();
  const Eigen::MatrixXd a = Eigen::MatrixXd::Random(41, 41);
  r.covariance = a * a.transpose() * 1e-6;
  return r;
}

/// Edits the YAML of the example record and expects reading it to fail naming `expected`.
void expect_rejected(const std::function<void(YAML::Node&)>& edit, const std::string& expected) {
  YAML::Node root = YAML::Load(calibration_to_yaml(nao(), example_record()));
  edit(root);
  try {
    calibration_from_yaml(YAML::Dump(root), nao());
    ADD_FAILURE() << "accepted a file that should mention: " << expected;
  } catch (const CalibrationFileError& e) {
    EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(CalibrationFile, RoundTrips) {
  const CalibrationRecord written = example_record();
  const auto path = std::filesystem::temp_directory_path() / ("humanav_calibration_" + std::to_string(::getpid()) + ".yaml");
  write_calibration_yaml(path.string(), nao(), written);
  const CalibrationRecord read = read_calibration_yaml(path.string(), nao());
  std::filesystem::remove(path);

  const auto& a = written.parameters;
  const auto& b = read.parameters;
  EXPECT_NEAR(b.intrinsics.fx, a.intrinsics.fx, 1e-9);
  EXPECT_NEAR(b.intrinsics.kappa, a.intrinsics.kappa, 1e-12);
  EXPECT_EQ(b.intrinsics.width, 640);
  EXPECT_TRUE(b.camera_in_reference.isApprox(a.camera_in_reference, 1e-12));
  for (size_t j = 0; j < a.joint_offsets.size(); ++j) EXPECT_NEAR(b.joint_offsets[j], a.joint_offsets[j], 1e-14);
  for (size_t e = 0; e < a.markers.size(); ++e) EXPECT_TRUE(b.markers[e].isApprox(a.markers[e], 1e-12));
  EXPECT_NEAR(read.rmse_px, 0.4321, 1e-12);
  EXPECT_EQ(read.num_observations, 60);
  EXPECT_EQ(read.covariance_names, written.covariance_names);
  EXPECT_TRUE(read.covariance.isApprox(written.covariance, 1e-12));
}

TEST(CalibrationFile, WritesJointsAndMarkersByName) {
  const std::string yaml = calibration_to_yaml(nao(), example_record());
  const YAML::Node root = YAML::Load(yaml);
  EXPECT_EQ(root["robot_model"].as<std::string>(), "nao_h25_v4");
  EXPECT_EQ(root["reference_link"].as<std::string>(), "Head");
  EXPECT_EQ(root["joint_offsets"].size(), 18u);
  EXPECT_TRUE(root["joint_offsets"]["LHipYawPitch"]);
  EXPECT_EQ(root["markers"]["r_foot"]["link"].as<std::string>(), "r_ankle");
  EXPECT_NE(yaml.find("rpy (deg)"), std::string::npos);
}

TEST(CalibrationFile, RejectsAnUnknownJoint) {
  expect_rejected([](YAML::Node& r) { r["joint_offsets"]["LToePitch"] = 0.1; }, "unknown joint 'LToePitch'");
}

TEST(CalibrationFile, RejectsJointsWithoutAnOffsetParameter) {
  expect_rejected([](YAML::Node& r) { r["joint_offsets"]["RHipYawPitch"] = 0.1; }, "'RHipYawPitch' has no offset parameter: mimics");
  expect_rejected([](YAML::Node& r) { r["joint_offsets"]["HeadPitch"] = 0.0; }, "'HeadPitch' has no offset parameter");
}

TEST(CalibrationFile, RejectsAMissingJoint) {
  expect_rejected([](YAML::Node& r) { r["joint_offsets"].remove("LKneePitch"); }, "missing joint offset 'LKneePitch'");
}

TEST(CalibrationFile, RejectsAnotherRobot) {
  expect_rejected([](YAML::Node& r) { r["robot_model"] = "pepper"; }, "robot_model");
  expect_rejected([](YAML::Node& r) { r["camera"] = "CameraBottom"; }, "field 'camera'");
}

TEST(CalibrationFile, RejectsUnknownFields) {
  expect_rejected([](YAML::Node& r) { r["colour"] = "blue"; }, "unknown field 'colour'");
  expect_rejected([](YAML::Node& r) { r["intrinsics"]["skew"] = 0.0; }, "unknown field 'intrinsics.skew'");
  expect_rejected([](YAML::Node& r) { r["intrinsics"].remove("cy"); }, "missing field 'intrinsics.cy'");
  expect_rejected([](YAML::Node& r) { r["intrinsics"]["fx"] = "wide"; }, "'intrinsics.fx' is not a number");
}

TEST(CalibrationFile, RejectsMismatchedMarkers) {
  expect_rejected([](YAML::Node& r) { r["markers"]["l_hand"]["link"] = "l_gripper"; }, "markers.l_hand.link");
  expect_rejected([](YAML::Node& r) { r["markers"]["tail"] = r["markers"]["l_hand"]; }, "unknown end effector 'tail'");
  expect_rejected([](YAML::Node& r) { r["markers"].remove("r_foot"); }, "missing marker of end effector 'r_foot'");
}

TEST(CalibrationFile, RejectsBadValues) {
  expect_rejected([](YAML::Node& r) { r["camera_in_head"]["rotation_xyzw"][3] = 2.0; }, "unit quaternion");
  expect_rejected([](YAML::Node& r) { r["covariance"]["parameter_names"][0] = "focal"; }, "unknown parameter 'focal'");
  EXPECT_THROW(calibration_from_yaml("intrinsics: [1, 2", nao()), CalibrationFileError);
}

TEST(CalibrationFile, ResultBecomesARecord) {
  CalibrationResult result;
  result.parameters = example_record().parameters;
  result.rmse_px = 0.5;
  result.used = {1, 2, 3};
  const CalibrationRecord record = record_of(result);   // no valid covariance: none written
  EXPECT_EQ(record.num_observations, 3);
  EXPECT_EQ(record.covariance.size(), 0);
  EXPECT_EQ(calibration_to_yaml(nao(), record).find("covariance"), std::string::npos);
}
