#include <humanav/msg/cloud.hpp>

#include <cmath>
#include <cstring>
#include <stdexcept>

namespace humanav::msg {

void to_cloud_msg(const cv::Mat& xyz, const cv::Mat& rgb, humanav_msg_PointCloud& cloud) {
  if (xyz.type() != CV_32FC3) throw std::invalid_argument("to_cloud_msg: xyz must be CV_32FC3");
  if (!rgb.empty() && (rgb.type() != CV_8UC3 || rgb.size() != xyz.size()))
    throw std::invalid_argument("to_cloud_msg: rgb must be CV_8UC3 of the cloud's size");
  cloud.width = static_cast<uint32_t>(xyz.cols);
  cloud.height = static_cast<uint32_t>(xyz.rows);
  auto points = resize(cloud.xyz, size_t(xyz.total()) * 3);
  bool dense = true;
  for (int r = 0; r < xyz.rows; ++r) {
    const float* row = xyz.ptr<float>(r);
    std::memcpy(&points[size_t(r) * xyz.cols * 3], row, sizeof(float) * 3 * xyz.cols);
    for (int c = 0; c < xyz.cols && dense; ++c) dense = std::isfinite(row[3 * c + 2]);
  }
  cloud.is_dense = dense;
  if (rgb.empty()) {
    resize(cloud.rgb, 0);
    return;
  }
  auto colours = resize(cloud.rgb, size_t(rgb.total()) * 3);
  for (int r = 0; r < rgb.rows; ++r) std::memcpy(&colours[size_t(r) * rgb.cols * 3], rgb.ptr(r), size_t(rgb.cols) * 3);
}

std::string validate_cloud(const humanav_msg_PointCloud& cloud) {
  size_t n = size_t{cloud.width} * cloud.height;
  if (n == 0) return "empty cloud";
  if (cloud.xyz._length != 3 * n)
    return "xyz holds " + std::to_string(cloud.xyz._length) + " floats, expected 3*width*height = " + std::to_string(3 * n);
  if (cloud.rgb._length != 0 && cloud.rgb._length != 3 * n) return "rgb must be empty or 3 bytes per point";
  if (cloud.is_dense)
    for (size_t i = 0; i < 3 * n; ++i)
      if (!std::isfinite(cloud.xyz._buffer[i])) return "cloud marked dense holds non-finite coordinates";
  return "";
}

}  // namespace humanav::msg
