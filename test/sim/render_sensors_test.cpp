// Sensor models on clean renders: the RGB-D depth model (range limits, sigma = k d^2, grazing
// dropouts, point clouds) and the camera model (noise, blur, auto exposure, determinism).

#include <humanav/sim/camera_sensor.hpp>
#include <humanav/sim/depth_sensor.hpp>

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstring>

namespace {

using namespace humanav;
using namespace humanav::sim;

double nan_fraction(const cv::Mat& m) {
  int n = 0;
  for (size_t i = 0; i < m.total(); ++i) n += std::isnan(m.ptr<float>()[i]);
  return static_cast<double>(n) / m.total();
}

/// Mean and standard deviation of the finite values of a CV_32F image minus `truth`.
std::pair<double, double> error_stats(const cv::Mat& m, double truth) {
  double sum = 0, sq = 0;
  int n = 0;
  for (size_t i = 0; i < m.total(); ++i) {
    const float v = m.ptr<float>()[i];
    if (!std::isfinite(v)) continue;
    sum += v - truth, sq += (v - truth) * (v - truth), ++n;
  }
  const double mean = sum / n;
  return {mean, std::sqrt(sq / n - mean * mean)};
}

TEST(DepthSensor, RgbdIntrinsicsHaveTheXtionFieldOfView) {
  const camera::Intrinsics k = rgbd_intrinsics();
  EXPECT_EQ(k.width, 320);
  EXPECT_EQ(k.height, 240);
  EXPECT_NEAR(2 * std::atan(0.5 * k.width / k.fx) * 180 / M_PI, 58.0, 1e-9);
  EXPECT_NEAR(2 * std::atan(0.5 * k.height / k.fy) * 180 / M_PI, 45.0, 1e-9);
}

TEST(DepthSensor, RangeLimitsAndQuadraticNoise) {
  const camera::CameraModel camera(rgbd_intrinsics());
  DepthSensor sensor(camera, {}, 3);
  const cv::Mat head_on(240, 320, CV_32F, cv::Scalar(1.0f));
  for (double d : {0.3, 0.49, 5.2, 8.0}) EXPECT_EQ(nan_fraction(sensor.measure(cv::Mat(240, 320, CV_32F, cv::Scalar(d)), head_on)), 1.0) << d;
  for (double d : {1.0, 2.0, 4.0}) {
    const auto [mean, sigma] = error_stats(sensor.measure(cv::Mat(240, 320, CV_32F, cv::Scalar(d)), head_on), d);
    const double expected = 1.5e-3 * d * d;
    EXPECT_NEAR(sigma, expected, 0.05 * expected) << d;
    EXPECT_NEAR(mean, 0.0, 0.05 * expected) << d;
  }
  const cv::Mat nothing(240, 320, CV_32F, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  EXPECT_EQ(nan_fraction(sensor.measure(nothing, head_on)), 1.0);
}

TEST(DepthSensor, DropoutsGrowAtGrazingAngles) {
  const camera::CameraModel camera(rgbd_intrinsics());
  DepthSensor sensor(camera, {}, 4);
  const cv::Mat depth(240, 320, CV_32F, cv::Scalar(2.0f));
  auto dropped_at = [&](double degrees) {
    return nan_fraction(sensor.measure(depth, cv::Mat(240, 320, CV_32F, cv::Scalar(std::cos(degrees * M_PI / 180)))));
  };
  EXPECT_EQ(dropped_at(0), 0.0);
  EXPECT_EQ(dropped_at(70), 0.0);
  EXPECT_NEAR(dropped_at(81.5), 0.5, 0.02);   // halfway between 75 and 88 deg
  EXPECT_EQ(dropped_at(89), 1.0);
  EXPECT_NEAR(sensor.dropout_probability(81.5 * M_PI / 180), 0.5, 1e-9);
}

TEST(DepthSensor, PointCloudIsOrganizedInTheOpticalFrame) {
  const camera::CameraModel camera(rgbd_intrinsics());
  DepthSensor sensor(camera, {}, 5);
  cv::Mat depth(240, 320, CV_32F, cv::Scalar(2.0f));
  depth.at<float>(10, 20) = std::numeric_limits<float>::quiet_NaN();
  const cv::Mat cloud = sensor.point_cloud(depth);
  ASSERT_EQ(cloud.type(), CV_32FC3);
  ASSERT_EQ(cloud.size(), depth.size());
  const auto& k = camera.intrinsics();
  const cv::Vec3f p = cloud.at<cv::Vec3f>(200, 300);
  EXPECT_NEAR(p[0], (300 - k.cx) / k.fx * 2.0, 1e-5);
  EXPECT_NEAR(p[1], (200 - k.cy) / k.fy * 2.0, 1e-5);
  EXPECT_FLOAT_EQ(p[2], 2.0f);
  EXPECT_TRUE(std::isnan(cloud.at<cv::Vec3f>(10, 20)[0]));
  // Back through the camera model: the pixel it came from.
  const auto pixel = camera.project(Eigen::Vector3d(p[0], p[1], p[2]));
  EXPECT_NEAR(pixel->x(), 300, 1e-3);
  EXPECT_NEAR(pixel->y(), 200, 1e-3);
}

TEST(DepthSensor, SameSeedSameMeasurements) {
  const camera::CameraModel camera(rgbd_intrinsics());
  const cv::Mat depth(240, 320, CV_32F, cv::Scalar(3.0f)), grazing(240, 320, CV_32F, cv::Scalar(0.2f));
  DepthSensor a(camera, {}, 9), b(camera, {}, 9), c(camera, {}, 10);
  const cv::Mat ma = a.measure(depth, grazing), mb = b.measure(depth, grazing), mc = c.measure(depth, grazing);
  EXPECT_EQ(std::memcmp(ma.data, mb.data, ma.total() * sizeof(float)), 0);
  EXPECT_NE(std::memcmp(ma.data, mc.data, ma.total() * sizeof(float)), 0);
}

TEST(CameraSensor, NoiseHasTheModelledSigma) {
  const camera::CameraModel camera(camera::Intrinsics{});
  CameraSensorModel model;
  model.gain_drift_sigma = 0;
  model.target_brightness = 100 / 255.0;   // the auto exposure keeps mid grey where it is
  CameraSensor sensor(camera, model, 1);
  const cv::Mat grey(480, 640, CV_8UC3, cv::Scalar::all(100));
  const cv::Mat out = sensor.capture(grey, Eigen::Vector3d::Zero(), 1.0 / 30);
  cv::Scalar mean, stddev;
  cv::meanStdDev(out.reshape(1), mean, stddev);
  const double expected = std::sqrt(model.read_noise_sigma * model.read_noise_sigma + model.shot_noise * 100);
  EXPECT_NEAR(mean[0], 100, 0.5);
  EXPECT_NEAR(stddev[0], expected, 0.05 * expected);
  EXPECT_NEAR(sensor.gain(), 1.0, 1e-6);
}

TEST(CameraSensor, MotionBlurFollowsTheAngularVelocity) {
  const camera::CameraModel camera(camera::Intrinsics{});
  CameraSensorModel model;
  model.read_noise_sigma = 0, model.shot_noise = 0, model.gain_drift_sigma = 0, model.target_brightness = 0.5;
  CameraSensor sensor(camera, model, 1);
  // Yawing (about the optical y axis) smears along image x: fx * w * exposure pixels.
  const Eigen::Vector2d extent = sensor.blur_extent({0, 1.0, 0});
  EXPECT_NEAR(std::abs(extent.x()), 544 * 0.015, 1e-9);
  EXPECT_NEAR(extent.y(), 0.0, 1e-12);
  cv::Mat edge(480, 640, CV_8UC3, cv::Scalar::all(40));
  edge.colRange(320, 640).setTo(cv::Scalar::all(200));
  auto ramp_width = [](const cv::Mat& img) {   // columns of row 240 strictly between the two levels
    int n = 0;
    for (int u = 0; u < img.cols; ++u) {
      const int g = img.at<cv::Vec3b>(240, u)[0];
      n += g > 50 && g < 190;
    }
    return n;
  };
  EXPECT_LE(ramp_width(sensor.capture(edge, Eigen::Vector3d::Zero(), 0.0)), 1);
  EXPECT_NEAR(ramp_width(sensor.capture(edge, {0, 1.0, 0}, 0.0)), 8, 2);
  EXPECT_LE(ramp_width(sensor.capture(edge, {1.0, 0, 0}, 0.0)), 1) << "pitching blurs vertically, not across this edge";
}

TEST(CameraSensor, AutoExposureAdaptsToTheScene) {
  const camera::CameraModel camera(camera::Intrinsics{});
  CameraSensorModel model;
  model.gain_drift_sigma = 0;
  CameraSensor sensor(camera, model, 1);
  const cv::Mat bright(480, 640, CV_8UC3, cv::Scalar::all(180)), dark(480, 640, CV_8UC3, cv::Scalar::all(70));
  sensor.capture(bright, Eigen::Vector3d::Zero(), 0.0);
  const double bright_gain = sensor.gain();
  EXPECT_LT(bright_gain, 1.0);
  std::vector<double> gains;
  for (int i = 0; i < 60; ++i) {   // two seconds in a dark room
    sensor.capture(dark, Eigen::Vector3d::Zero(), 1.0 / 30);
    gains.push_back(sensor.gain());
  }
  EXPECT_GT(gains[0], bright_gain);
  EXPECT_LT(gains[0], gains[10]) << "adapts gradually";
  EXPECT_GT(gains.back(), 2.0);
  EXPECT_LE(gains.back(), model.gain_max + 1e-9);
  const cv::Mat settled = sensor.capture(dark, Eigen::Vector3d::Zero(), 1.0 / 30);
  EXPECT_NEAR(cv::mean(settled)[0] / 255.0, model.target_brightness, 0.05);
}

TEST(CameraSensor, DeterministicPerSeedAndDrifting) {
  const camera::CameraModel camera(camera::Intrinsics{});
  CameraSensor a(camera, {}, 5), b(camera, {}, 5), c(camera, {}, 6);
  const cv::Mat grey(480, 640, CV_8UC3, cv::Scalar::all(110));
  double min_gain = 1e9, max_gain = 0;
  for (int i = 0; i < 300; ++i) {
    const cv::Mat fa = a.capture(grey, {0.1, 0.2, 0}, 1.0 / 30), fb = b.capture(grey, {0.1, 0.2, 0}, 1.0 / 30);
    ASSERT_EQ(cv::norm(fa, fb, cv::NORM_INF), 0.0);
    min_gain = std::min(min_gain, a.gain()), max_gain = std::max(max_gain, a.gain());
  }
  // Zero(), not {}: Eigen's default constructor leaves the coefficients uninitialised, and a
  // garbage angular velocity asked the blur for a kernel of terabytes (CI, 25 Dec).
  EXPECT_GT(cv::norm(a.capture(grey, Eigen::Vector3d::Zero(), 0.0), c.capture(grey, Eigen::Vector3d::Zero(), 0.0), cv::NORM_L1), 0.0);
  EXPECT_GT(max_gain / min_gain, 1.01) << "the gain wanders (auto-exposure-like brightness variation)";
}

}  // namespace
