// Contract of the calibration node with the simulated Nao (issue 4): it moves the robot through
// the selected postures, publishes robot/calibration latched (late joiners get it), reports
// progress on calibration/status, writes the YAML file, and the result matches the simulator's
// true robot (the test may read sim/*; the node does not). Bad input: a calibration file or
// parameters that do not fit the robot model exit with a message naming the field; too few
// observations are refused, saying how many are missing.
#include <humanav/calibration/calibration_io.hpp>
#include <humanav/calibration/evaluation.hpp>
#include <humanav/calibration/robot_calibration.hpp>
#include <humanav/contract/harness.hpp>
#include <humanav/msg/calibration.hpp>
#include <humanav/topics.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>

using namespace std::chrono_literals;
namespace cal = humanav::calibration;
namespace contract = humanav::contract;
namespace msg = humanav::msg;
namespace topics = humanav::topics;

namespace {

// Only the top camera, at a rate that keeps the wait for the next image short (rendering is
// most of the simulator's work); no RGB-D, no label images, ground truth, IMU and odometry
// (unused here) at low rates: the simulator then runs several times faster than real time.
constexpr const char* kSimParams =
    "scene: calibration_stage\nseed: 5\nreal_time_factor: 0\nrender_labels: false\n"
    "rates: {top_camera_hz: 5, rgbd_hz: 0, ground_truth_hz: 1, imu_hz: 10, odometry_hz: 10}\n";

const cal::CalibrationModel& nao() {
  static const cal::CalibrationModel model(humanav::robot::RobotModel::nao(), cal::CalibrationSetup::nao());
  return model;
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("humanav-calibration-" + std::to_string(getpid()) + "-" + name)).string();
}

std::string status_text(const humanav_msg_CalibrationStatus& s) {
  return std::to_string(s.state) + " " + std::to_string(s.postures_done) + "/" + std::to_string(s.postures_total) +
         " skipped " + std::to_string(s.postures_skipped) + ": " + std::string(msg::view(s.message));
}

}  // namespace

TEST(CalibrationContract, CalibratesTheSimulatedNaoAndPublishesItLatched) {
  const int domain = contract::unique_domain();
  const std::string output = temp_path("result.yaml");
  std::filesystem::remove(output);
  contract::Bus bus(domain);
  auto status = bus.reader(topics::calibration_status, humanav::dds::reader_qos(msg::QosProfile::command, 256));
  auto truth_reader = bus.reader(topics::sim_true_calibration);
  contract::ComponentUnderTest sim("sim", domain, kSimParams);
  // A small pool and N = 24 (thesis 2.3.1: 25 postures already give a close-to-best result),
  // moved briskly: the test's wall time stays near a minute.
  contract::ComponentUnderTest node(
      "calibration", domain,
      "pool: {postures_per_end_effector: 120, seed: 3}\nselection: {postures: 24}\n"
      "motion: {max_speed_rad_s: 2.0, min_duration_s: 0.3}\noutput: " + output + "\n");

  std::vector<humanav_msg_CalibrationState> states;
  uint32_t done = 0;
  std::optional<humanav::dds::Received<humanav_msg_CalibrationStatus>> last;
  auto final_status = bus.wait_for(*status, [&](const humanav_msg_CalibrationStatus& s) {
    EXPECT_GE(s.postures_done, done) << "progress never goes back";
    done = s.postures_done;
    if (states.empty() || states.back() != s.state) states.push_back(s.state);
    return s.state == humanav_msg_CALIBRATION_CALIBRATED || s.state == humanav_msg_CALIBRATION_FAILED;
  }, 240s);
  ASSERT_TRUE(final_status) << node.output_text();
  ASSERT_EQ(final_status->data->state, humanav_msg_CALIBRATION_CALIBRATED) << status_text(*final_status->data);
  EXPECT_EQ(final_status->data->postures_done, 24u);
  EXPECT_EQ(final_status->data->postures_total, 24u);
  EXPECT_LT(final_status->data->rmse_px, 1.0);
  ASSERT_GE(states.size(), 2u);
  // Collecting, then (possibly too briefly to be seen) optimising the final set, then calibrated.
  EXPECT_NE(std::find(states.begin(), states.end() - 1, humanav_msg_CALIBRATION_COLLECTING), states.end() - 1)
      << "collected before it calibrated";
  EXPECT_EQ(states.back(), humanav_msg_CALIBRATION_CALIBRATED);
  EXPECT_TRUE(node.wait_for_log(R"(\[12/24\] posture 12)", 1s)) << "progress on the console";

  // A reader created after the fact still gets the calibration (latched), and the node is
  // still up serving it.
  std::this_thread::sleep_for(200ms);
  auto late = bus.reader(topics::robot_calibration);
  auto published = bus.wait_for(*late, [](const humanav_msg_Calibration&) { return true; }, 10s);
  ASSERT_TRUE(published) << node.output_text();
  EXPECT_TRUE(node.running());
  const humanav_msg_Calibration& m = *published->data;
  EXPECT_EQ(m.state, humanav_msg_CALIBRATION_CALIBRATED);
  EXPECT_EQ(m.num_observations, 24u);
  EXPECT_LT(m.rmse_px, 1.0);
  EXPECT_EQ(m.joint_offsets._length, 18u);
  EXPECT_EQ(m.covariance.parameter_names._length, 41u) << "the Ceres covariance comes with the result";
  EXPECT_EQ(m.covariance.values._length, 41u * 41u);
  const auto estimate_rc = msg::calibration_for_model(m, nao().robot());   // what every component accepts
  const auto estimate = cal::from_robot_calibration(nao(), estimate_rc, {});

  // The YAML file holds the same calibration and reads back against the model.
  ASSERT_TRUE(std::filesystem::exists(output)) << node.output_text();
  const cal::CalibrationRecord record = cal::read_calibration_yaml(output, nao());
  EXPECT_EQ(record.num_observations, 24);
  EXPECT_NEAR(record.parameters.intrinsics.fx, estimate.intrinsics.fx, 1e-6);
  EXPECT_NEAR(record.parameters.joint_offsets[3], estimate.joint_offsets[3], 1e-12);

  // Against the simulator's true robot (redundant offsets folded in, 2.3).
  auto truth_msg = bus.wait_for(*truth_reader, [](const humanav_msg_Calibration&) { return true; }, 10s);
  ASSERT_TRUE(truth_msg);
  const auto truth = cal::from_robot_calibration(nao(), msg::from_calibration_msg(*truth_msg->data), {});
  const cal::ParameterErrors e = cal::parameter_errors(nao(), estimate, truth);
  std::printf("24 postures: joint offsets %.3f deg RMS (max %.3f), fx %.2f %% fy %.2f %% cx %.2f %% cy %.2f %% "
              "kappa %.1f %%, camera %.2f mm %.3f deg, RMSE %.3f px\n",
              e.joint_offset_rms_deg, e.joint_offset_max_deg, e.fx_percent, e.fy_percent, e.cx_percent, e.cy_percent,
              e.kappa_percent, e.camera_translation_mm, e.camera_rotation_deg, m.rmse_px);
  EXPECT_LT(e.joint_offset_rms_deg, 0.35);       // true offsets: 1.2 deg sigma
  EXPECT_LT(e.intrinsics_max_percent, 2.0);      // fx, fy, cx, cy; true errors ~2 %
  EXPECT_LT(e.camera_rotation_deg, 0.5);         // true error ~2.5 deg
  for (const auto& marker : e.markers_mm) EXPECT_LT(marker.value, 3.0) << marker.name;   // true error ~5.6 mm

  const auto stopped = node.stop();
  EXPECT_TRUE(stopped.success()) << stopped.describe() << node.output_text();
  std::filesystem::remove(output);
}

TEST(CalibrationContract, RefusesToOptimiseWithTooFewObservationsSayingHowManyAreMissing) {
  const int domain = contract::unique_domain();
  contract::Bus bus(domain);
  auto status = bus.reader(topics::calibration_status, humanav::dds::reader_qos(msg::QosProfile::command, 256));
  auto result = bus.reader(topics::robot_calibration);
  contract::ComponentUnderTest sim("sim", domain, kSimParams);
  // The left arm alone: 19 parameters, at least 10 observations. A detector looking for a
  // 7 x 5 board finds none of the 4 x 3 markers: every posture is skipped with the reason.
  contract::ComponentUnderTest node(
      "calibration", domain,
      "solve: {end_effectors: [l_hand]}\npool: {postures_per_end_effector: 11}\nselection: {postures: 10}\n"
      "detector: {board_columns: 7, board_rows: 5}\nmotion: {max_speed_rad_s: 3.0, min_duration_s: 0.2}\n"
      "output: ''\nexit_when_done: true\n");
  auto refused = bus.wait_for(*status, [](const humanav_msg_CalibrationStatus& s) {
    return s.state == humanav_msg_CALIBRATION_FAILED;
  }, 120s);
  ASSERT_TRUE(refused) << node.output_text();
  const std::string message(msg::view(refused->data->message));
  EXPECT_NE(message.find("at least 10 observations for 19 parameters"), std::string::npos) << message;
  EXPECT_NE(message.find("got 0: 10 missing"), std::string::npos) << message;
  EXPECT_EQ(refused->data->postures_skipped, 11u);
  auto exit = node.wait_exit(10s);
  ASSERT_TRUE(exit) << node.output_text();
  EXPECT_TRUE(exit->exited && exit->code == 1) << exit->describe();
  EXPECT_TRUE(node.wait_for_log("10 missing", 1s));
  EXPECT_TRUE(node.wait_for_log("skipped: no marker", 1s)) << "each posture's reason is logged";
  EXPECT_TRUE(bus.collect(*result, 300ms).empty()) << "nothing is published";
}

TEST(CalibrationContract, ACalibrationFileOrParametersThatDoNotFitTheRobotAreRejected) {
  const int domain = contract::unique_domain();
  // A calibration of this robot, then the same with a joint the Nao does not have.
  cal::CalibrationRecord record;
  record.parameters = cal::nominal_parameters(nao(), {640, 480, 544, 544, 320, 240, 0});
  const std::string good = cal::calibration_to_yaml(nao(), record);
  const std::string path = temp_path("initial.yaml");
  std::ofstream(path) << std::regex_replace(good, std::regex("LElbowYaw:"), "LElbowTwist:");
  {
    contract::ComponentUnderTest node("calibration", domain, "initial_calibration: " + path + "\n");
    auto exit = node.wait_exit(20s);
    ASSERT_TRUE(exit) << node.output_text();
    EXPECT_EQ(exit->code, 2) << exit->describe();
    EXPECT_TRUE(node.wait_for_log("initial_calibration.*unknown joint 'LElbowTwist'", 1s)) << node.output_text();
  }
  std::ofstream(path) << std::regex_replace(good, std::regex("robot_model: nao_h25_v4"), "robot_model: pepper");
  {
    contract::ComponentUnderTest node("calibration", domain, "initial_calibration: " + path + "\n");
    auto exit = node.wait_exit(20s);
    ASSERT_TRUE(exit);
    EXPECT_EQ(exit->code, 2);
    EXPECT_TRUE(node.wait_for_log("field 'robot_model' is 'pepper'", 1s)) << node.output_text();
  }
  {
    contract::ComponentUnderTest node("calibration", domain, "selection: {postures: 12}\n");
    auto exit = node.wait_exit(20s);
    ASSERT_TRUE(exit);
    EXPECT_EQ(exit->code, 2);
    EXPECT_TRUE(node.wait_for_log("selection.postures.*at least 21", 1s)) << node.output_text();
  }
  {
    contract::ComponentUnderTest node("calibration", domain, "markers: {end_effectors: [l_hand], links: [l_tail_marker]}\n");
    auto exit = node.wait_exit(20s);
    ASSERT_TRUE(exit);
    EXPECT_EQ(exit->code, 2);
    EXPECT_TRUE(node.wait_for_log("l_tail_marker", 1s)) << node.output_text();
  }
  std::filesystem::remove(path);
}
