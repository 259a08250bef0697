#pragma once
// What the Nao's top camera makes of a clean render: motion blur from the head's rotation during
// the exposure, an auto-exposure gain that adapts to the scene and drifts, and pixel noise.
// Seeded: the same seed and inputs give the same images.

#include <humanav/camera/camera_model.hpp>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>

namespace humanav::sim {

/// Quantiles of the standard normal at (i + 0.5) / 65536: sensor noise by table lookup with a
/// 16-bit random index (the sensors draw millions of samples per second).
const std::array<float, 65536>& standard_normal_table();

/// splitmix64: a fast generator whose every output bit is well mixed (16-bit table indices).
inline uint64_t splitmix64(uint64_t& state) {
  uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

struct CameraSensorModel {
  double exposure_time = 0.015;        // s; blur length = image motion during the exposure
  double read_noise_sigma = 1.5;       // 8-bit levels, every pixel
  double shot_noise = 0.04;            // variance (levels^2) per level of signal: photon noise
  double target_brightness = 0.42;     // mean output (0..1) that the auto exposure steers to
  double adaptation_rate = 2.0;        // 1/s: how fast the gain follows the scene brightness
  double gain_min = 0.3, gain_max = 4.0;
  double gain_drift_sigma = 0.04;      // log-gain random walk per sqrt(s) (exposure hunting)
  double gain_drift_reversion = 0.5;   // 1/s pull of the drift back to 0
};

class CameraSensor {
 public:
  CameraSensor(const camera::CameraModel& camera, CameraSensorModel model, uint64_t seed);

  /// Turns a clean CV_8UC3 render into a captured frame. `angular_velocity` is the camera's in
  /// its optical frame (rad/s), `dt` the time since the previous frame (drives exposure changes).
  cv::Mat capture(const cv::Mat& clean, const Eigen::Vector3d& angular_velocity, double dt);
  void capture(const cv::Mat& clean, const Eigen::Vector3d& angular_velocity, double dt, cv::Mat& out);

  /// Image-space blur of a rotation during the exposure, in pixels (du, dv) at the image centre.
  Eigen::Vector2d blur_extent(const Eigen::Vector3d& angular_velocity) const;
  /// The exposure gain of the last frame (linear light multiplier).
  double gain() const { return std::clamp(adapted_gain_ * std::exp(drift_), model_.gain_min, model_.gain_max); }
  const CameraSensorModel& model() const { return model_; }

 private:
  void blur(const cv::Mat& in, const Eigen::Vector2d& extent, cv::Mat& out) const;
  void update_gain(double measured_brightness, double dt);
  void expose_and_add_noise(const cv::Mat& in, cv::Mat& out);

  camera::Intrinsics intrinsics_;
  CameraSensorModel model_;
  std::mt19937_64 rng_;
  uint64_t noise_state_;
  double adapted_gain_ = 1.0, drift_ = 0.0;
  bool first_frame_ = true;
  const std::array<float, 65536>& gaussian_;
  cv::Mat blurred_;
};

}  // namespace humanav::sim
