#pragma once
// The static OctoMap as a dense, bricked distance grid for fast ray casting: the expected range
// d(r_t,k) of the observation model (thesis 4.12), floor levels for the torso height (4.8) and
// free space for global initialisation.
//
// Semantics are those of octomap::OcTree::castRay(origin, direction, end, ignoreUnknown = true,
// maxRange) on the same tree: the ray walks the finest voxels (Amanatides-Woo), a voxel is a hit
// when the tree's node there isNodeOccupied(), unknown voxels are passed, the walk ends (miss) at
// the first voxel whose centre is farther than maxRange from the origin, and the range returned
// is |centre of the hit voxel - origin|. test_ray_cast_map checks the two agree within a voxel.
//
// Data layout (like small_gicp's / KISS-ICP's notes on their voxel maps):
//   * The grid covers the tree's metric bounding box, voxels aligned with the tree's keys at its
//     finest resolution: voxel (ix, iy, iz) is key (k_min + i) and spans
//     [origin + i * res, origin + (i + 1) * res).
//   * One byte per voxel: the Euclidean distance from the voxel's centre to the nearest occupied
//     voxel's centre, in voxels, floored and clamped to 255 (0 = occupied). Computed once with the
//     exact separable squared EDT of Felzenszwalb and Huttenlocher (2012): O(voxels), about 0.1 s
//     for the 6 x 4 x 2 m lab at 2 cm (7.5 M voxels, 7.5 MB).
//   * Bytes are stored in bricks of 4 x 4 x 4 voxels = 64 bytes = one cache line, bricks in
//     x-fastest order; inside a brick x is fastest. A ray, whichever way it points, reads about
//     one cache line per 4 voxels it crosses, and the rays of neighbouring particles share lines.
//
// Ray casting (cast()): empty-space skipping, then the exact voxel walk.
//   1. Sphere tracing: at the ray point p (in voxel v) nothing occupied is nearer than
//      D(v) - sqrt(3) (D from v's centre, p within sqrt(3)/2 of it, an occupied voxel's box
//      within sqrt(3)/2 of its centre), so the ray advances by D - sqrt(3) while D >= 3.
//   2. Amanatides-Woo from there to the first occupied voxel, with castRay's range test per voxel.
// Rays through the open room take a handful of steps, grazing rays to the floor a few dozen.

#include <octomap/OcTree.h>

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

namespace humanav::localization {

class RayCastMap {
 public:
  static constexpr float kMiss = std::numeric_limits<float>::infinity();

  /// Rasterises the tree (throws std::invalid_argument when it is empty or the grid would exceed
  /// `max_voxels`).
  explicit RayCastMap(const octomap::OcTree& tree, size_t max_voxels = size_t(1) << 30);

  double resolution() const { return resolution_; }
  /// Metric extent of the grid.
  Eigen::Vector3d min_corner() const { return origin_; }
  Eigen::Vector3d max_corner() const { return origin_ + resolution_ * Eigen::Vector3d(nx_, ny_, nz_); }
  Eigen::Vector3i size() const { return {nx_, ny_, nz_}; }
  size_t bytes() const { return cell_count_; }
  size_t occupied_voxels() const { return occupied_count_; }

  /// Range (m) from `origin` to the centre of the first occupied voxel along the unit
  /// `direction`, or kMiss when there is none within `max_range` (castRay semantics, above).
  float cast(const float origin[3], const float direction[3], float max_range) const;
  float cast(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float max_range) const {
    return cast(origin.data(), direction.data(), max_range);
  }

  /// Bundles of nearby rays (the particles' copies of one camera ray) share their free space.
  /// The reference ray's sphere-tracing samples: the ball of radius r[j] around the point at
  /// t[j] holds no occupied voxel (both in voxel units).
  struct FreeSpace {
    static constexpr int kMax = 48;
    float t[kMax], r[kMax];
    int n = 0;
  };
  /// Samples of the reference ray (empty when its origin is outside the grid).
  void free_space(const float origin[3], const float direction[3], float max_range, FreeSpace& out) const;
  /// How far (m) a ray is known free when its origin is `offset` m from the reference origin
  /// and its unit direction differs from the reference's by `spread` (|d - d_ref|): the point at
  /// t lies within offset + t * spread of the reference's, so the balls shrunk by that bound
  /// still cover it. Start cast() there (exact: the same result as from 0).
  float known_free(const FreeSpace& f, float offset, float spread) const;
  /// cast() with the ray known free up to `free_until` m (from known_free()).
  float cast_from(const float origin[3], const float direction[3], float max_range, float free_until) const;

  /// Whether the voxel containing p is occupied (false outside the grid).
  bool occupied(const Eigen::Vector3d& p) const;
  /// Distance (m) from the centre of p's voxel to the nearest occupied voxel centre (clamped
  /// at 255 voxels); nullopt outside the grid.
  std::optional<double> clearance(const Eigen::Vector3d& p) const;

  /// The floor level below p (thesis 4.8): the top surface of the highest occupied voxel of p's
  /// column lying at least `min_depth` below p whose voxel above is not occupied, as the height
  /// of that voxel's centre (the export grows solids by half a voxel, so the centre is an
  /// unbiased estimate of the surface). nullopt when there is none (outside the map).
  std::optional<double> floor_below(const Eigen::Vector3d& p, double min_depth = 0.0) const;
  /// Every floor level of the column at (x, y) with at least `headroom` metres not occupied above
  /// it (where a robot could stand), lowest first.
  std::vector<double> floor_levels(double x, double y, double headroom) const;

 private:
  size_t index(int ix, int iy, int iz) const {
    return ((static_cast<size_t>(iz >> 2) * nby_ + static_cast<size_t>(iy >> 2)) * nbx_ + static_cast<size_t>(ix >> 2)) * 64 +
           static_cast<size_t>(((iz & 3) << 4) | ((iy & 3) << 2) | (ix & 3));
  }
  bool inside(int ix, int iy, int iz) const {
    return static_cast<unsigned>(ix) < static_cast<unsigned>(nx_) && static_cast<unsigned>(iy) < static_cast<unsigned>(ny_) &&
           static_cast<unsigned>(iz) < static_cast<unsigned>(nz_);
  }
  uint8_t cell(int ix, int iy, int iz) const { return cells_.get()[index(ix, iy, iz)]; }
  bool voxel_of(const Eigen::Vector3d& p, int& ix, int& iy, int& iz) const;

  double resolution_ = 0;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();   // metric corner of voxel (0, 0, 0)
  int nx_ = 0, ny_ = 0, nz_ = 0;
  size_t nbx_ = 0, nby_ = 0, nbz_ = 0;                  // bricks per axis
  struct Free {
    void operator()(uint8_t* p) const;
  };
  std::unique_ptr<uint8_t, Free> cells_;                // bricked distance bytes (layout above), 64-byte aligned
  size_t cell_count_ = 0;
  float inv_resolution_ = 0;
  float origin_f_[3] = {0, 0, 0};
  size_t occupied_count_ = 0;
};

}  // namespace humanav::localization
