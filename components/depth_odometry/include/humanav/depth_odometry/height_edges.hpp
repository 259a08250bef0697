#pragma once
// Planar refinement from height edges (an extension of thesis 5.1; docs/depth_odometry.md
// "Height edges"). With the ground removed, GICP sees on the clutter course's steps only
// horizontal treads: no x, y or yaw at all, and each stop keeps odometry's ~0.7 deg of yaw error.
// The treads' edges are there in the raw cloud - as steps of its height image. Both combined
// clouds (the previous one in the corrected frame, the new one as the alignment placed it) are
// rasterised as images of the highest point per cell, and OpenCV's ECC (Evangelidis and Psarakis
// 2008; zero-mean normalised, so a height offset between them does not matter) aligns them with
// a rigid planar motion. Only edges inform it: its information is built from the cells where the
// height changes by more than min_slope. It is used where GICP fixed no planar direction.

#include <humanav/geometry/se3.hpp>

#include <Eigen/Core>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <string>

namespace humanav::depth_odometry {

struct HeightEdgeOptions {
  bool enabled = true;
  double resolution = 0.01;       // m per image cell
  double radius = 1.6;            // m around the torso that is rasterised
  double min_slope = 0.5;         // height change per metre that makes a cell an edge (5 cm riser: ~1.7)
  double max_shadow = 0.12;       // m: an unseen gap this wide between two seen cells is a drop's shadow
  int min_edge_cells = 40;        // fewer edge cells in the overlap: no refinement
  int max_iterations = 30;        // ECC (30 iterations take ~50 ms on 320 x 320 cells)
  double min_correlation = 0.85;  // ECC's final correlation coefficient
  double max_translation = 0.03;  // m: a larger refinement (free_part) is not believed
  double max_rotation = 0.035;    // rad (2 deg)
  double min_information = 0.02;  // an edge direction counts with at least this share of the largest
  // GICP fixed no planar direction when its largest planar eigenvalue is below this: on treads
  // alone it is 0.4-15 (the normals' noise), with a bar or a riser in view 100-450 (voxel 2 cm);
  // ~30 points on a face across the direction.
  double min_alignment_information = 30;
};

/// Why the options are unusable (empty when fine).
std::string validate(const HeightEdgeOptions& options);

/// The planar motion that puts `source` (already placed) onto `target`, about `centre`:
/// source' = exp(delta) source, delta = (x, y, yaw) as a left increment in the target frame.
struct HeightEdgeFit {
  bool ok = false;
  std::string failure;            // why not (empty when ok)
  Eigen::Vector3d delta = Eigen::Vector3d::Zero();
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();   // sum J J^T over edge cells, J = [g_x, g_y, g x (c - p)]
  int edge_cells = 0;
  double correlation = 0;
  double seconds = 0;
};

/// Aligns the height images of `source` and `target` (the same frame) around `centre` (x, y).
HeightEdgeFit fit_height_edges(const pcl::PointCloud<pcl::PointXYZ>& target, const pcl::PointCloud<pcl::PointXYZ>& source,
                               const Eigen::Vector2d& centre, const HeightEdgeOptions& options);

/// Whether an alignment with planar information `constrained` fixed no planar direction (its
/// largest eigenvalue below min_alignment_information; zero after a fallback to odometry).
bool fixed_nothing(const Eigen::Matrix3d& constrained, const HeightEdgeOptions& options);

/// What to take of `fit.delta`: nothing where the alignment fixed a planar direction
/// (`constrained`, GICP's planar information in the same coordinates, has an eigenvalue of at least
/// min_alignment_information; zero after a fallback to odometry); else its components along the
/// directions the edges fix (eigenvalues of fit.information of at least min_information x its largest).
Eigen::Vector3d free_part(const HeightEdgeFit& fit, const Eigen::Matrix3d& constrained, const HeightEdgeOptions& options);

/// A planar left increment (x, y, yaw about `centre`) as a rigid motion of the frame.
geometry::Pose3 planar_increment(const Eigen::Vector3d& delta, const Eigen::Vector2d& centre);

}  // namespace humanav::depth_odometry
