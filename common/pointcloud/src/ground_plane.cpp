#include <humanav/pointcloud/ground_plane.hpp>

#include <pcl/ModelCoefficients.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <algorithm>
#include <cmath>

namespace humanav::pointcloud {

GroundPlane find_ground_plane(const pcl::PointCloud<pcl::PointXYZ>& cloud, const GroundPlaneOptions& o) {
  GroundPlane result;
  // (4.2) pre-filter by height, consistent with the expected floor
  auto candidates = pcl::make_shared<std::vector<int>>();
  for (size_t i = 0; i < cloud.points.size(); ++i) {
    const auto& p = cloud.points[i];
    if (std::isfinite(p.z) && std::abs(p.z - o.expected_height) < o.height_window) candidates->push_back(static_cast<int>(i));
  }
  if (static_cast<int>(candidates->size()) < o.min_inliers) return result;

  // (4.2) RANSAC for the dominant plane whose normal points upward
  pcl::SACSegmentation<pcl::PointXYZ> seg;
  seg.setOptimizeCoefficients(true);
  seg.setModelType(pcl::SACMODEL_PERPENDICULAR_PLANE);
  seg.setAxis(Eigen::Vector3f::UnitZ());
  seg.setEpsAngle(o.max_tilt);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(o.distance_threshold);
  seg.setMaxIterations(o.max_iterations);
  seg.setInputCloud(cloud.makeShared());
  seg.setIndices(candidates);
  pcl::ModelCoefficients coefficients;
  pcl::PointIndices inliers;
  seg.segment(inliers, coefficients);
  if (static_cast<int>(inliers.indices.size()) < o.min_inliers || coefficients.values.size() != 4) return result;

  Eigen::Vector4f c(coefficients.values[0], coefficients.values[1], coefficients.values[2], coefficients.values[3]);
  c /= c.head<3>().norm();
  if (c[2] < 0) c = -c;
  result.found = true;
  result.coefficients = c;
  result.inliers = std::move(inliers.indices);
  std::sort(result.inliers.begin(), result.inliers.end());
  return result;
}

std::vector<int> non_ground_indices(size_t cloud_size, const GroundPlane& plane) {
  std::vector<int> out;
  out.reserve(cloud_size - std::min(cloud_size, plane.inliers.size()));
  size_t k = 0;
  for (int i = 0; i < static_cast<int>(cloud_size); ++i) {
    if (k < plane.inliers.size() && plane.inliers[k] == i) {
      ++k;
      continue;
    }
    out.push_back(i);
  }
  return out;
}

}  // namespace humanav::pointcloud
