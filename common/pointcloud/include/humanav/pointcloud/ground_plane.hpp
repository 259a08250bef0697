#pragma once
// The floor in a depth-camera cloud (thesis 4.2): points are pre-filtered by their height near
// the expected floor, then RANSAC finds the dominant plane whose normal points up. Used by
// localization (ground vs. vertical rays), mapping (ground endpoints are not obstacles) and
// depth odometry / heightmap (ground removed before alignment).

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>

#include <vector>

namespace humanav::pointcloud {

struct GroundPlaneOptions {
  double expected_height = 0.0;      // floor height in the cloud's frame (z up), e.g. the current level
  double height_window = 0.08;       // pre-filter: |z - expected_height| below this (m)
  double distance_threshold = 0.015; // RANSAC inlier distance (m)
  double max_tilt = 0.1745;          // rad (10 deg): the plane's normal within this of +z
  int max_iterations = 200;
  int min_inliers = 30;
};

struct GroundPlane {
  bool found = false;
  Eigen::Vector4f coefficients = Eigen::Vector4f::Zero();   // n . p + d = 0, n unit and pointing up
  std::vector<int> inliers;                                  // indices into the input cloud, sorted
  /// Signed distance of a point above the plane.
  float height_above(const pcl::PointXYZ& p) const {
    return coefficients[0] * p.x + coefficients[1] * p.y + coefficients[2] * p.z + coefficients[3];
  }
};

/// Finds the floor in a cloud expressed in a frame whose z axis points up (map, odom, or a
/// gravity-aligned robot frame). Deterministic (PCL's RANSAC with its fixed seed).
GroundPlane find_ground_plane(const pcl::PointCloud<pcl::PointXYZ>& cloud, const GroundPlaneOptions& options = {});

/// Indices of the points that are not ground (complement of plane.inliers).
std::vector<int> non_ground_indices(size_t cloud_size, const GroundPlane& plane);

}  // namespace humanav::pointcloud
