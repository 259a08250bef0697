// Camera sensor model: motion blur, auto exposure and noise on top of a clean render.

#include <humanav/sim/camera_sensor.hpp>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace humanav::sim {

namespace {

constexpr double kDisplayGamma = 2.2;       // sRGB levels are about linear light ^ (1 / 2.2)
constexpr double kMinBlurPixels = 0.5;      // below this the blur is invisible: skip the filter
constexpr int kBrightnessStride = 8;        // meter every 8th pixel in x and y

/// Inverse CDF of the standard normal (Acklam's rational approximation, |error| < 1.2e-9).
double normal_quantile(double p) {
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                             1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01,  -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00, 3.754408661907416e+00};
  const double low = 0.02425;
  if (p < low) {
    double q = std::sqrt(-2 * std::log(p));
    return (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) / ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  }
  if (p > 1 - low) return -normal_quantile(1 - p);
  double q = p - 0.5, r = q * q;
  return (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
         (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
}

/// A normalised kernel that averages along the segment from -extent/2 to +extent/2 (bilinear splats).
cv::Mat line_kernel(const Eigen::Vector2d& extent) {
  const int half = static_cast<int>(std::ceil(0.5 * extent.cwiseAbs().maxCoeff())) + 1;
  cv::Mat kernel = cv::Mat::zeros(2 * half + 1, 2 * half + 1, CV_32F);
  const int samples = static_cast<int>(std::ceil(4 * extent.norm())) + 2;
  for (int s = 0; s < samples; ++s) {
    const Eigen::Vector2d p = (static_cast<double>(s) / (samples - 1) - 0.5) * extent + Eigen::Vector2d(half, half);
    const int x = static_cast<int>(std::floor(p.x())), y = static_cast<int>(std::floor(p.y()));
    const float fx = static_cast<float>(p.x() - x), fy = static_cast<float>(p.y() - y);
    kernel.at<float>(y, x) += (1 - fx) * (1 - fy);
    kernel.at<float>(y, x + 1) += fx * (1 - fy);
    kernel.at<float>(y + 1, x) += (1 - fx) * fy;
    kernel.at<float>(y + 1, x + 1) += fx * fy;
  }
  return kernel / cv::sum(kernel)[0];
}

}  // namespace

const std::array<float, 65536>& standard_normal_table() {
  static const std::array<float, 65536> table = [] {
    std::array<float, 65536> t{};
    for (size_t i = 0; i < t.size(); ++i) t[i] = static_cast<float>(normal_quantile((i + 0.5) / t.size()));
    return t;
  }();
  return table;
}

CameraSensor::CameraSensor(const camera::CameraModel& camera, CameraSensorModel model, uint64_t seed)
    : intrinsics_(camera.intrinsics()),
      model_(model),
      rng_(seed),
      noise_state_(seed * 0x9E3779B97F4A7C15ULL + 1),
      gaussian_(standard_normal_table()) {}

Eigen::Vector2d CameraSensor::blur_extent(const Eigen::Vector3d& w) const {
  // A static point at the image centre moves with -w x (0, 0, 1) in the optical frame
  // (x right, y down, z forward); rotation about the optical axis does not move the centre.
  return model_.exposure_time * Eigen::Vector2d(-intrinsics_.fx * w.y(), intrinsics_.fy * w.x());
}

cv::Mat CameraSensor::capture(const cv::Mat& clean, const Eigen::Vector3d& angular_velocity, double dt) {
  cv::Mat out;
  capture(clean, angular_velocity, dt, out);
  return out;
}

void CameraSensor::capture(const cv::Mat& clean, const Eigen::Vector3d& angular_velocity, double dt, cv::Mat& out) {
  CV_Assert(clean.type() == CV_8UC3);
  const Eigen::Vector2d extent = blur_extent(angular_velocity);
  const cv::Mat* exposed = &clean;
  if (extent.norm() >= kMinBlurPixels) {
    blur(clean, extent, blurred_);
    exposed = &blurred_;
  }
  double sum = 0;
  int count = 0;
  for (int y = kBrightnessStride / 2; y < exposed->rows; y += kBrightnessStride) {
    const uint8_t* row = exposed->ptr<uint8_t>(y);
    for (int x = kBrightnessStride / 2; x < exposed->cols; x += kBrightnessStride, ++count)
      sum += row[3 * x] + row[3 * x + 1] + row[3 * x + 2];
  }
  update_gain(count ? sum / (3.0 * 255.0 * count) : model_.target_brightness, dt);
  expose_and_add_noise(*exposed, out);
}

void CameraSensor::blur(const cv::Mat& in, const Eigen::Vector2d& extent, cv::Mat& out) const {
  cv::filter2D(in, out, -1, line_kernel(extent), cv::Point(-1, -1), 0, cv::BORDER_REFLECT);
}

void CameraSensor::update_gain(double measured, double dt) {
  // The gain that would bring the scene to the target brightness (levels ~ light^(1/gamma)).
  const double wanted = std::pow(model_.target_brightness / std::max(measured, 1e-3), kDisplayGamma);
  const double log_wanted = std::log(std::clamp(wanted, model_.gain_min, model_.gain_max));
  if (first_frame_) {
    adapted_gain_ = std::exp(log_wanted);   // a camera that has been running is settled
    first_frame_ = false;
  } else {
    const double blend = 1.0 - std::exp(-model_.adaptation_rate * std::max(dt, 0.0));
    adapted_gain_ = std::exp(std::log(adapted_gain_) + blend * (log_wanted - std::log(adapted_gain_)));
  }
  // Ornstein-Uhlenbeck drift of the log gain: slow brightness wander like a hunting auto exposure.
  std::normal_distribution<double> unit(0.0, 1.0);
  drift_ += -model_.gain_drift_reversion * drift_ * dt + model_.gain_drift_sigma * std::sqrt(std::max(dt, 0.0)) * unit(rng_);
}

void CameraSensor::expose_and_add_noise(const cv::Mat& in, cv::Mat& out) {
  // Gain acts on linear light; a 256-entry table per frame maps input level to exposed level and
  // its noise sigma (read noise plus photon noise growing with the signal).
  const double g = gain();
  std::array<float, 256> level{}, sigma{};
  for (int i = 0; i < 256; ++i) {
    const double linear = std::pow(i / 255.0, kDisplayGamma) * g;
    level[i] = static_cast<float>(255.0 * std::pow(std::min(linear, 1.0), 1.0 / kDisplayGamma));
    sigma[i] = static_cast<float>(std::sqrt(model_.read_noise_sigma * model_.read_noise_sigma + model_.shot_noise * level[i]));
  }
  out.create(in.size(), CV_8UC3);
  const size_t n = in.total() * 3;
  const uint8_t* src = in.ptr<uint8_t>();
  uint8_t* dst = out.ptr<uint8_t>();
  uint64_t state = noise_state_;
  for (size_t i = 0; i < n; i += 4) {
    // One 64-bit draw gives four 16-bit table indices.
    const uint64_t r = splitmix64(state);
    for (size_t k = 0; k < 4 && i + k < n; ++k) {
      const uint8_t s = src[i + k];
      const float v = level[s] + sigma[s] * gaussian_[(r >> (16 * k)) & 0xFFFF];
      dst[i + k] = static_cast<uint8_t>(std::clamp(v + 0.5f, 0.0f, 255.0f));
    }
  }
  noise_state_ = state;
}

}  // namespace humanav::sim
