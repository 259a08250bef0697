#include <humanav/localization/ray_sampler.hpp>

#include <algorithm>
#include <cmath>

namespace humanav::localization {
namespace {

/// k of `pool`'s indices drawn uniformly without replacement (partial Fisher-Yates).
void draw(std::vector<int>& pool, size_t k, std::mt19937_64& rng, std::span<const Eigen::Vector3f> points,
          std::vector<Eigen::Vector3f>& out) {
  k = std::min(k, pool.size());
  for (size_t i = 0; i < k; ++i) {
    std::uniform_int_distribution<size_t> pick(i, pool.size() - 1);
    std::swap(pool[i], pool[pick(rng)]);
    out.push_back(points[pool[i]]);
  }
}

}  // namespace

std::vector<Eigen::Vector3f> candidate_endpoints(std::span<const float> xyz, uint32_t width, uint32_t height,
                                                 const RaySamplingParams& p) {
  std::vector<Eigen::Vector3f> out;
  const size_t n = xyz.size() / 3;
  if (static_cast<size_t>(width) * height != n || n == 0) return out;
  const float lo2 = static_cast<float>(p.min_range * p.min_range), hi2 = static_cast<float>(p.max_range * p.max_range);
  const uint32_t stride = static_cast<uint32_t>(std::max(1, p.pixel_stride));
  auto take = [&](size_t i) {
    const Eigen::Vector3f q(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
    if (!q.allFinite()) return;   // no reading
    const float r2 = q.squaredNorm();
    if (r2 >= lo2 && r2 <= hi2) out.push_back(q);   // beyond the maximum range: ignored (4.2)
  };
  if (height > 1) {
    out.reserve(static_cast<size_t>(width / stride + 1) * (height / stride + 1));
    // offset by half a stride so the grid of candidates is centred in the image
    for (uint32_t v = stride / 2; v < height; v += stride)
      for (uint32_t u = stride / 2; u < width; u += stride) take(static_cast<size_t>(v) * width + u);
  } else {
    for (size_t i = 0; i < n; i += static_cast<size_t>(stride) * stride) take(i);
  }
  return out;
}

RaySample sample_rays(std::span<const Eigen::Vector3f> candidates, const geometry::Pose3& map_from_camera,
                      double floor_height, const RaySamplingParams& p, std::mt19937_64& rng) {
  RaySample s;
  // Endpoints in the map frame for the ground plane: height pre-filter and RANSAC with an
  // upward normal (thesis 4.2; common/pointcloud).
  pcl::PointCloud<pcl::PointXYZ> cloud;
  cloud.resize(candidates.size());
  const Eigen::Matrix3f R = map_from_camera.linear().cast<float>();
  const Eigen::Vector3f t = map_from_camera.translation().cast<float>();
  for (size_t i = 0; i < candidates.size(); ++i) {
    const Eigen::Vector3f q = R * candidates[i] + t;
    cloud[i] = pcl::PointXYZ(q.x(), q.y(), q.z());
  }
  pointcloud::GroundPlaneOptions options = p.ground;
  options.expected_height = floor_height;
  const pointcloud::GroundPlane plane = pointcloud::find_ground_plane(cloud, options);
  s.plane_found = plane.found;
  std::vector<int> ground = plane.found ? plane.inliers : std::vector<int>{};
  std::vector<int> vertical = pointcloud::non_ground_indices(candidates.size(), plane);
  s.ground_candidates = ground.size();
  s.vertical_candidates = vertical.size();

  const size_t total = static_cast<size_t>(std::max(0, p.rays));
  size_t want_ground = static_cast<size_t>(std::lround(static_cast<double>(total) * std::clamp(p.ground_fraction, 0.0, 1.0)));
  want_ground = std::min(want_ground, ground.size());
  const size_t want_vertical = std::min(total - want_ground, vertical.size());
  want_ground = std::min(total - want_vertical, ground.size());   // a short vertical group leaves its share to the ground
  s.endpoints.reserve(want_ground + want_vertical);
  draw(ground, want_ground, rng, candidates, s.endpoints);
  draw(vertical, want_vertical, rng, candidates, s.endpoints);
  s.ground = want_ground;
  s.vertical = want_vertical;
  return s;
}

}  // namespace humanav::localization
