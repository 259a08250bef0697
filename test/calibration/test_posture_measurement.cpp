// Measuring one posture: the trajectory to it and the session that waits for the robot to
// finish, settle and show the marker (what the node and the benchmark run).

#include "checkerboard_images.hpp"

#include <humanav/calibration/posture_measurement.hpp>

#include <gtest/gtest.h>

#include <cmath>

using namespace humanav;
using namespace humanav::calibration;

namespace {

constexpr int64_t kMs = 1'000'000;

const robot::RobotModel& nao() {
  static const robot::RobotModel model = robot::RobotModel::nao();
  return model;
}

robot::JointVector<double> zeros() { return nao().zero_configuration(); }

}  // namespace

TEST(PostureTrajectory, CommandsEveryServoWithinItsLimitsAtTheConfiguredSpeed) {
  robot::JointVector<double> to = zeros();
  to[nao().variable_index("LShoulderPitch")] = 1.2;
  to[nao().variable_index("LElbowRoll")] = -5.0;   // beyond the limit: clamped
  MotionConfig config;
  config.max_speed_rad_s = 1.0;
  config.min_duration_s = 0.5;
  const TrajectoryPlan plan = plan_posture_trajectory(nao(), zeros(), to, std::nullopt, config);
  EXPECT_EQ(plan.joint_names.size(), nao().num_variables() - 1) << "the mimic RHipYawPitch is not commanded";
  EXPECT_EQ(std::count(plan.joint_names.begin(), plan.joint_names.end(), "RHipYawPitch"), 0);
  ASSERT_EQ(plan.points.size(), 1u);
  for (size_t k = 0; k < plan.joint_names.size(); ++k) {
    const auto& joint = nao().joints()[nao().joint_index(plan.joint_names[k])];
    EXPECT_GE(plan.points[0].positions[k], joint.lower) << joint.name;
    EXPECT_LE(plan.points[0].positions[k], joint.upper) << joint.name;
  }
  // LElbowRoll moves furthest (to its lower limit -1.5446): smoothstep peak speed 1.5 d / T.
  const auto& elbow = nao().joints()[nao().joint_index("LElbowRoll")];
  EXPECT_NEAR(1e-9 * static_cast<double>(plan.duration_ns()), 1.5 * std::abs(elbow.lower + 1e-3), 1e-6);

  const TrajectoryPlan via = plan_posture_trajectory(nao(), zeros(), to, zeros(), config);
  ASSERT_EQ(via.points.size(), 2u);
  EXPECT_EQ(via.points[0].time_from_start_ns, 500 * kMs) << "no motion to the via point: the minimum duration";
  EXPECT_GT(via.points[1].time_from_start_ns, via.points[0].time_from_start_ns);
}

TEST(PostureSession, CapturesTheFirstImageAfterTheJointsStayedStill) {
  SettleConfig config;   // 0.3 s still within 0.3 deg
  PostureSession s(7, 1000 * kMs, 0, config);
  robot::JointVector<double> q = zeros();
  s.on_status({3, MotionState::done, ""}, 10 * kMs);   // an older command's status
  EXPECT_EQ(s.phase(), PostureSession::Phase::waiting_ack);
  s.on_status({7, MotionState::moving, ""}, 20 * kMs);
  EXPECT_EQ(s.phase(), PostureSession::Phase::moving);
  cv::Mat image(480, 640, CV_8UC3, cv::Scalar(1, 2, 3));
  EXPECT_FALSE(s.wants_image(500 * kMs));
  s.on_status({7, MotionState::done, ""}, 1000 * kMs);
  EXPECT_EQ(s.phase(), PostureSession::Phase::settling);
  // Encoder flicker of one quantisation step (0.1 deg) is not motion; a 1 deg jump is.
  int64_t t = 1000 * kMs;
  for (int i = 0; i < 20; ++i, t += 10 * kMs) {
    q[0] = (i % 2) * 0.1 * M_PI / 180;
    s.on_joints(t, q);
  }
  q[0] = 1.0 * M_PI / 180;
  s.on_joints(t, q);
  t += 10 * kMs;
  EXPECT_EQ(s.phase(), PostureSession::Phase::settling);
  for (int i = 0; i < 31; ++i, t += 10 * kMs) {
    q[0] = 1.0 * M_PI / 180 + (i % 3 == 0) * 0.1 * M_PI / 180;
    s.on_joints(t, q);
  }
  ASSERT_EQ(s.phase(), PostureSession::Phase::waiting_image);
  const int64_t settled = t - 10 * kMs;
  EXPECT_FALSE(s.wants_image(settled - 40 * kMs)) << "an image from before the robot was still";
  s.on_image(settled - 40 * kMs, image);
  EXPECT_EQ(s.phase(), PostureSession::Phase::waiting_image);
  s.on_image(settled + 20 * kMs, image);
  ASSERT_EQ(s.phase(), PostureSession::Phase::captured);
  const Capture& c = *s.capture();
  EXPECT_EQ(c.image_stamp_ns, settled + 20 * kMs);
  EXPECT_EQ(c.image.at<cv::Vec3b>(0, 0)[2], 3);
  EXPECT_GE(c.joint_samples, 31);
  EXPECT_NEAR(c.joints[0], (1.0 + 0.1 / 3) * M_PI / 180, 0.02 * M_PI / 180) << "the mean of the readings at rest";
}

TEST(PostureSession, FailsWithTheReason) {
  SettleConfig config;
  {
    PostureSession s(2, 500 * kMs, 0, config);
    s.on_status({2, MotionState::rejected, "LShoulderPitch target 2.5 rad is outside its limits"}, 10 * kMs);
    ASSERT_EQ(s.phase(), PostureSession::Phase::failed);
    EXPECT_NE(s.failure().find("outside its limits"), std::string::npos) << s.failure();
  }
  {
    PostureSession s(2, 500 * kMs, 0, config);
    s.on_joints(2500 * kMs, zeros());
    ASSERT_EQ(s.phase(), PostureSession::Phase::failed);
    EXPECT_NE(s.failure().find("not acknowledged"), std::string::npos) << s.failure();
  }
  {
    PostureSession s(2, 500 * kMs, 0, config);
    s.on_status({2, MotionState::moving, ""}, 10 * kMs);
    s.advance(4000 * kMs);
    ASSERT_EQ(s.phase(), PostureSession::Phase::failed);
    EXPECT_NE(s.failure().find("not reached"), std::string::npos) << s.failure();
  }
  {
    PostureSession s(2, 500 * kMs, 0, config);
    s.on_status({2, MotionState::done, ""}, 500 * kMs);
    robot::JointVector<double> q = zeros();
    for (int64_t t = 500 * kMs; t < 4000 * kMs; t += 10 * kMs) {
      q[3] = 0.01 * std::sin(1e-8 * static_cast<double>(t));   // drifting
      s.on_joints(t, q);
    }
    ASSERT_EQ(s.phase(), PostureSession::Phase::failed);
    EXPECT_NE(s.failure().find("did not settle"), std::string::npos) << s.failure();
  }
}

TEST(PostureSession, AMissingJointStaysMissing) {
  SettleConfig config;
  PostureSession s(1, 0, 0, config);
  s.on_status({1, MotionState::done, ""}, 0);
  robot::JointVector<double> q = zeros();
  q[5] = std::nan("");
  for (int64_t t = 0; t <= 400 * kMs; t += 10 * kMs) s.on_joints(t, q);
  ASSERT_TRUE(s.wants_image(410 * kMs));
  s.on_image(410 * kMs, cv::Mat(4, 4, CV_8UC1, cv::Scalar(0)));
  ASSERT_TRUE(s.capture());
  EXPECT_TRUE(std::isnan(s.capture()->joints[5]));
  EXPECT_EQ(s.capture()->joints[4], 0.0);
}

TEST(PostureObservation, DetectsTheMarkerNearItsPrediction) {
  using namespace humanav::calibration::test;
  const BoardTexture texture(BoardSize{4, 3}, 12.0);
  const camera::CameraModel camera(camera::Intrinsics{640, 480, 544, 544, 320, 240, 0});
  const geometry::Pose3 board = geometry::pose_from_xyz_rpy(-0.012, -0.009, 0.25, 0.2, -0.1, 0.05);
  cv::Mat grey = render_view(texture, 0.006, camera, board);
  Capture capture;
  capture.image = grey;
  capture.joints = zeros();
  Posture posture;
  posture.end_effector = 2;
  posture.joints = zeros();
  posture.predicted = *camera.project(board * Eigen::Vector3d(0.009, 0.006, 0)) + Eigen::Vector2d(30, -20);
  ObservationCheck check;
  MeasureOutcome ok = observation_from_capture(posture, capture, check);
  ASSERT_TRUE(ok.observation) << ok.failure;
  EXPECT_EQ(ok.observation->end_effector, 2);
  EXPECT_LT((ok.observation->pixel - posture.predicted).norm(), 40.0);

  posture.predicted += Eigen::Vector2d(200, 0);
  MeasureOutcome far = observation_from_capture(posture, capture, check);
  EXPECT_FALSE(far.observation);
  EXPECT_NE(far.failure.find("another end effector"), std::string::npos) << far.failure;

  capture.image = cv::Mat(480, 640, CV_8UC1, cv::Scalar(128));
  MeasureOutcome none = observation_from_capture(posture, capture, check);
  EXPECT_FALSE(none.observation);
  EXPECT_NE(none.failure.find("no marker"), std::string::npos) << none.failure;
}
