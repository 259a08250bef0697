// Camera-only mode: intrinsics (A.11) from checkerboard views.

#include "checkerboard_images.hpp"

#include <humanav/calibration/calibration_io.hpp>
#include <humanav/calibration/camera_calibration.hpp>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <cstdlib>
#include <filesystem>
#include <random>

using namespace humanav;
using namespace humanav::calibration;
using namespace humanav::calibration::test;

namespace {

const camera::Intrinsics kTruth{640, 480, 548.3, 551.2, 315.4, 236.8, -0.052};
const CheckerboardSpec kSpec{{9, 6}, 0.025};

std::vector<Eigen::Vector3d> corner_points() {
  std::vector<Eigen::Vector3d> points;
  for (int r = 0; r < kSpec.board.rows; ++r)
    for (int c = 0; c < kSpec.board.columns; ++c) points.emplace_back(c * kSpec.square_m, r * kSpec.square_m, 0.0);
  return points;
}

/// Board poses spread over the image (corners reach its edges, where kappa shows) and tilted.
std::vector<geometry::Pose3> board_poses(int count, uint64_t seed) {
  const camera::CameraModel camera(kTruth);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(60, 580), v(60, 420), depth(0.3, 0.5), tilt(-0.5, 0.5), spin(-0.4, 0.4);
  const Eigen::Vector3d centre(4 * kSpec.square_m, 2.5 * kSpec.square_m, 0.0);
  std::vector<geometry::Pose3> poses;
  while (static_cast<int>(poses.size()) < count) {
    geometry::Pose3 pose = geometry::pose_from_xyz_rpy(0, 0, 0, tilt(rng), tilt(rng), spin(rng));
    const Eigen::Vector2d xy = camera.undistort_to_normalized({u(rng), v(rng)});
    pose.translation() = depth(rng) * Eigen::Vector3d(xy.x(), xy.y(), 1.0) - pose.linear() * centre;
    bool inside = true;
    for (const auto& p : corner_points()) {
      auto pixel = camera.project(pose * p);
      inside = inside && pixel && camera.in_image(*pixel, 15.0);
    }
    if (inside) poses.push_back(pose);
  }
  return poses;
}

std::vector<BoardView> synthetic_views(int count, double noise_px, uint64_t seed) {
  const camera::CameraModel camera(kTruth);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_px);
  std::vector<BoardView> views;
  for (const auto& pose : board_poses(count, seed)) {
    BoardView view{"view" + std::to_string(views.size()), {}};
    for (const auto& p : corner_points()) view.corners.push_back(*camera.project(pose * p) + Eigen::Vector2d(noise(rng), noise(rng)));
    views.push_back(view);
  }
  return views;
}

void expect_close(const camera::Intrinsics& k, double relative, double kappa_tolerance) {
  EXPECT_NEAR(k.fx, kTruth.fx, relative * kTruth.fx);
  EXPECT_NEAR(k.fy, kTruth.fy, relative * kTruth.fy);
  EXPECT_NEAR(k.cx, kTruth.cx, relative * kTruth.cx);
  EXPECT_NEAR(k.cy, kTruth.cy, relative * kTruth.cy);
  EXPECT_NEAR(k.kappa, kTruth.kappa, kappa_tolerance);
}

/// Renders views into a fresh folder of PNGs (once per test executable).
const std::string& rendered_folder() {
  static const std::string folder = [] {
    const auto dir = std::filesystem::temp_directory_path() / ("humanav_calib_images_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const BoardTexture texture(kSpec.board, 24.0);
    const camera::CameraModel camera(kTruth);
    int i = 0;
    for (const auto& pose : board_poses(8, 21)) {
      cv::Mat grey = render_view(texture, kSpec.square_m, camera, pose), bgr;
      cv::cvtColor(grey, bgr, cv::COLOR_GRAY2BGR);
      cv::imwrite((dir / ("board_" + std::to_string(i++) + ".png")).string(), bgr);
    }
    cv::imwrite((dir / "no_board.png").string(), cv::Mat(480, 640, CV_8UC3, cv::Scalar(90, 90, 90)));
    return dir.string();
  }();
  return folder;
}

}  // namespace

TEST(CameraCalibration, RecoversIntrinsicsFromCorners) {
  const CameraCalibrationResult r = calibrate_camera(synthetic_views(12, 0.1, 3), kSpec, 640, 480);
  expect_close(r.intrinsics, 0.003, 0.002);
  EXPECT_LT(r.rmse_px, 0.2);
  EXPECT_EQ(r.used_views.size(), 12u);
  EXPECT_TRUE(r.covariance_valid);
  for (int i = 0; i < 4; ++i) EXPECT_LT(std::sqrt(r.covariance(i, i)), 1.0);
  std::printf("corners: fx %.2f fy %.2f cx %.2f cy %.2f kappa %.4f, RMSE %.3f px (OpenCV start %.3f), %.3f s\n",
              r.intrinsics.fx, r.intrinsics.fy, r.intrinsics.cx, r.intrinsics.cy, r.intrinsics.kappa, r.rmse_px,
              r.initial_rmse_px, r.seconds);
}

TEST(CameraCalibration, RecoversIntrinsicsFromRenderedImages) {
  const auto images = list_images(rendered_folder());
  ASSERT_EQ(images.size(), 9u);
  const CameraCalibrationResult r = calibrate_camera_from_images(images, kSpec);
  ASSERT_EQ(r.used_views.size(), 8u);
  ASSERT_EQ(r.skipped.size(), 1u);
  EXPECT_NE(r.skipped[0].name.find("no_board"), std::string::npos);
  expect_close(r.intrinsics, 0.01, 0.005);
  EXPECT_LT(r.rmse_px, 0.5);

  const std::string yaml = intrinsics_to_yaml(r);
  const camera::Intrinsics read = intrinsics_from_yaml(yaml);
  EXPECT_NEAR(read.fx, r.intrinsics.fx, 1e-9);
  EXPECT_NEAR(read.kappa, r.intrinsics.kappa, 1e-13);
  EXPECT_EQ(read.width, 640);
}

TEST(CameraCalibration, ToolWritesIntrinsics) {
  const char* bin = std::getenv("HUMANAV_BIN_DIR");
  if (!bin) GTEST_SKIP() << "HUMANAV_BIN_DIR not set (run through ctest)";
  const std::string out = rendered_folder() + "/intrinsics.yaml";
  const std::string command = std::string(bin) + "/humanav_calibrate_camera " + rendered_folder() +
                              " --board 9x6 --square 0.025 -o " + out + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  expect_close(read_intrinsics_yaml(out), 0.01, 0.005);
  const std::string bad = std::string(bin) + "/humanav_calibrate_camera " + rendered_folder() + " --board 9by6 > /dev/null 2>&1";
  EXPECT_NE(std::system(bad.c_str()), 0);
}

TEST(CameraCalibration, RefusesTooFewViews) {
  try {
    calibrate_camera(synthetic_views(2, 0.1, 4), kSpec, 640, 480);
    FAIL() << "calibrated from two views";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("1 missing"), std::string::npos) << e.what();
  }
}
