// RGB-D depth sensor model and depth-to-point-cloud conversion.

#include <humanav/sim/camera_sensor.hpp>
#include <humanav/sim/depth_sensor.hpp>

#include <cmath>
#include <limits>

namespace humanav::sim {

namespace {
constexpr double kDeg = M_PI / 180;
const float kNaN = std::numeric_limits<float>::quiet_NaN();
}  // namespace

camera::Intrinsics rgbd_intrinsics(int width, int height) {
  return camera::Intrinsics::from_fov(width, height, 58.0 * kDeg, 45.0 * kDeg);
}

DepthSensor::DepthSensor(const camera::CameraModel& camera, DepthSensorModel model, uint64_t seed)
    : camera_(camera), model_(model), state_(seed * 0xD1B54A32D192ED03ULL + 7), gaussian_(standard_normal_table()) {
  normalized_.create(camera.height(), camera.width(), CV_32FC2);
  for (int v = 0; v < camera.height(); ++v)
    for (int u = 0; u < camera.width(); ++u) {
      Eigen::Vector2d xy = camera.undistort_to_normalized(Eigen::Vector2d(u, v));
      normalized_.at<cv::Vec2f>(v, u) = cv::Vec2f(static_cast<float>(xy.x()), static_cast<float>(xy.y()));
    }
}

double DepthSensor::dropout_probability(double angle) const {
  const double start = model_.grazing_start_deg * kDeg, full = model_.grazing_full_deg * kDeg;
  return std::clamp((angle - start) / std::max(full - start, 1e-9), 0.0, 1.0);
}

void DepthSensor::measure(const cv::Mat& depth, const cv::Mat& incidence, cv::Mat& out) {
  CV_Assert(depth.type() == CV_32FC1 && incidence.type() == CV_32FC1 && depth.size() == incidence.size());
  // Dropouts are decided on the cosine: p rises linearly in angle between the two cosines.
  const float cos_start = static_cast<float>(std::cos(model_.grazing_start_deg * kDeg));
  const float k = static_cast<float>(model_.noise_per_square_metre);
  const float near = static_cast<float>(model_.min_range), far = static_cast<float>(model_.max_range);
  out.create(depth.size(), CV_32FC1);
  const float* d = depth.ptr<float>();
  const float* c = incidence.ptr<float>();
  float* o = out.ptr<float>();
  uint64_t state = state_;
  for (size_t i = 0; i < depth.total(); ++i) {
    const float z = d[i];
    if (!(z >= near && z <= far)) {   // also NaN: nothing hit
      o[i] = kNaN;
      continue;
    }
    const uint64_t r = splitmix64(state);
    if (c[i] < cos_start) {
      const double uniform = (r >> 40) * (1.0 / 16777216.0);
      if (uniform < dropout_probability(std::acos(std::clamp(static_cast<double>(c[i]), 0.0, 1.0)))) {
        o[i] = kNaN;
        continue;
      }
    }
    o[i] = z + k * z * z * gaussian_[r & 0xFFFF];
  }
  state_ = state;
}

cv::Mat DepthSensor::measure(const cv::Mat& depth, const cv::Mat& incidence) {
  cv::Mat out;
  measure(depth, incidence, out);
  return out;
}

cv::Mat DepthSensor::point_cloud(const cv::Mat& depth) const {
  CV_Assert(depth.type() == CV_32FC1 && depth.size() == normalized_.size());
  cv::Mat cloud(depth.size(), CV_32FC3);
  for (int v = 0; v < depth.rows; ++v) {
    const float* d = depth.ptr<float>(v);
    const cv::Vec2f* xy = normalized_.ptr<cv::Vec2f>(v);
    cv::Vec3f* p = cloud.ptr<cv::Vec3f>(v);
    for (int u = 0; u < depth.cols; ++u)
      p[u] = std::isfinite(d[u]) ? cv::Vec3f(xy[u][0] * d[u], xy[u][1] * d[u], d[u]) : cv::Vec3f(kNaN, kNaN, kNaN);
  }
  return cloud;
}

}  // namespace humanav::sim
