#pragma once
// The sparse set of rays r_t taken from a depth image (thesis 4.2): rays without a reading within
// the maximum range are ignored; the endpoints are classified as ground (height pre-filter around
// the floor level, then RANSAC for the dominant plane with an upward normal, in the map frame:
// common/pointcloud's ground plane) or vertical structure (the rest), and half of the rays are
// drawn uniformly from each group. This compensates for the camera seeing mostly floor, which
// says nothing about x, y and yaw.

#include <humanav/geometry/se3.hpp>
#include <humanav/pointcloud/ground_plane.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <random>
#include <span>
#include <vector>

namespace humanav::localization {

struct RaySamplingParams {
  int rays = 100;                    // thesis 4.5: "approximately 100" rays per depth image
  double ground_fraction = 0.5;      // thesis 4.2: half from the ground plane, half from vertical objects
  double min_range = 0.5;            // m: the depth camera's near limit (Xtion)
  double max_range = 5.0;            // m: rays beyond are ignored (4.2; z_max of 4.12)
  int pixel_stride = 4;              // candidates: every 4th pixel of every 4th row (80 x 60 of 320 x 240)
  pointcloud::GroundPlaneOptions ground{.expected_height = 0.0, .height_window = 0.08, .distance_threshold = 0.02,
                                        .max_tilt = 0.1745, .max_iterations = 100, .min_inliers = 30};
};

/// Endpoints (camera frame) with a reading in [min_range, max_range], every pixel_stride-th
/// column and row of an organized cloud (every pixel_stride^2-th point of an unorganized one).
std::vector<Eigen::Vector3f> candidate_endpoints(std::span<const float> xyz, uint32_t width, uint32_t height,
                                                 const RaySamplingParams& params);

struct RaySample {
  std::vector<Eigen::Vector3f> endpoints;   // camera frame: ground rays first, then vertical ones
  size_t ground = 0, vertical = 0;          // rays drawn from each group
  size_t ground_candidates = 0, vertical_candidates = 0;
  bool plane_found = false;
};

/// Classifies the candidates with the ground plane in the map frame (candidates seen from
/// `map_from_camera`, floor expected at `floor_height`) and draws params.rays of them: half (the
/// ground fraction) from the ground, the rest from vertical structure, a group that is short
/// leaving its share to the other.
RaySample sample_rays(std::span<const Eigen::Vector3f> candidates, const geometry::Pose3& map_from_camera,
                      double floor_height, const RaySamplingParams& params, std::mt19937_64& rng);

}  // namespace humanav::localization
