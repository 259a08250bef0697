#pragma once
// The head-mounted RGB-D camera (Asus Xtion Pro Live, Appendix B) as a depth sensor: no depth
// nearer than ~0.5 m or beyond 5 m, noise growing with the square of the distance (Khoshelham and
// Oude Elberink, 2012), and dropouts where the surface is seen at a grazing angle. Seeded.

#include <humanav/camera/camera_model.hpp>

#include <opencv2/core.hpp>

#include <array>
#include <cstdint>

namespace humanav::sim {

struct DepthSensorModel {
  double min_range = 0.5;                // m: projector-camera baseline clips the near range
  double max_range = 5.0;                // m: beyond, the measurements are unusable
  double noise_per_square_metre = 1.5e-3;  // sigma = k d^2 (1/m); Khoshelham & Oude Elberink: 1.425e-3
  double grazing_start_deg = 75.0;       // angle between ray and surface normal where dropouts begin
  double grazing_full_deg = 88.0;        // ... and where no pixel survives (probability rises linearly)
};

/// Intrinsics of the RGB-D camera: 58 x 45 deg field of view, pinhole (320 x 240 as humanav runs it).
camera::Intrinsics rgbd_intrinsics(int width = 320, int height = 240);

class DepthSensor {
 public:
  DepthSensor(const camera::CameraModel& camera, DepthSensorModel model, uint64_t seed);

  /// A measured depth image (CV_32F, metres along z, NaN = no measurement) from a clean render's
  /// depth and incidence channels (Renderer: kDepth | kIncidence).
  void measure(const cv::Mat& depth, const cv::Mat& incidence, cv::Mat& out);
  cv::Mat measure(const cv::Mat& depth, const cv::Mat& incidence);

  /// Organized point cloud of a depth image of this camera: CV_32FC3, (x, y, z) in the optical
  /// frame per pixel, NaN where the depth is invalid.
  cv::Mat point_cloud(const cv::Mat& depth) const;

  /// Probability that a pixel seen at `angle` (rad, between ray and normal) drops out.
  double dropout_probability(double angle) const;
  const DepthSensorModel& model() const { return model_; }

 private:
  camera::CameraModel camera_;
  DepthSensorModel model_;
  uint64_t state_;
  cv::Mat normalized_;                        // CV_32FC2: (x/z, y/z) of every pixel
  const std::array<float, 65536>& gaussian_;   // standard_normal_table()
};

}  // namespace humanav::sim
