#include <humanav/msg/pcl.hpp>

#include <cmath>

namespace humanav::msg {

pcl::PointCloud<pcl::PointXYZ>::Ptr to_pcl(const humanav_msg_PointCloud& cloud, bool keep_organized) {
  auto out = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  const size_t n = cloud.xyz._length / 3;
  const float* xyz = cloud.xyz._buffer;
  if (keep_organized) {
    out->width = cloud.width;
    out->height = cloud.height;
    out->is_dense = cloud.is_dense;
    out->points.resize(n);
    for (size_t i = 0; i < n; ++i) out->points[i] = pcl::PointXYZ(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
    return out;
  }
  out->points.reserve(n);
  for (size_t i = 0; i < n; ++i)
    if (std::isfinite(xyz[3 * i]) && std::isfinite(xyz[3 * i + 1]) && std::isfinite(xyz[3 * i + 2]))
      out->points.emplace_back(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
  out->width = static_cast<uint32_t>(out->points.size());
  out->height = 1;
  out->is_dense = true;
  return out;
}

void to_cloud_msg(const pcl::PointCloud<pcl::PointXYZ>& in, humanav_msg_PointCloud& out) {
  out.width = in.width;
  out.height = in.height;
  out.is_dense = in.is_dense;
  auto xyz = resize(out.xyz, in.points.size() * 3);
  for (size_t i = 0; i < in.points.size(); ++i) {
    xyz[3 * i] = in.points[i].x;
    xyz[3 * i + 1] = in.points[i].y;
    xyz[3 * i + 2] = in.points[i].z;
  }
  resize(out.rgb, 0);
}

}  // namespace humanav::msg
