#pragma once
// A known map for the localization tests: axis-aligned boxes (floor, walls, a platform, a pillar,
// a crate), voxelised like the simulator's export (voxel centre inside a box grown by half a voxel)
// and rendered analytically (exact ray-box intersections, sigma = k d^2 noise along the ray) into
// organized depth clouds in a camera's optical frame.

#include <humanav/geometry/se3.hpp>

#include <octomap/OcTree.h>

#include <Eigen/Core>

#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <vector>

namespace humanav::test {

struct Box {
  Eigen::Vector3d lo, hi;
};

struct SyntheticWorld {
  std::vector<Box> boxes;
  Eigen::Vector3d bounds_lo{-0.2, -0.2, -0.1}, bounds_hi{4.2, 3.2, 1.2};

  /// A 4 x 3 m room with 1 m walls, a 0.1 m platform in one corner, a pillar and a crate.
  static SyntheticWorld room() {
    SyntheticWorld w;
    w.boxes = {
        {{-0.1, -0.1, -0.05}, {4.1, 3.1, 0.0}},    // floor, top at z = 0
        {{-0.1, -0.1, 0.0}, {0.0, 3.1, 1.0}},      // west wall
        {{4.0, -0.1, 0.0}, {4.1, 3.1, 1.0}},       // east wall
        {{-0.1, -0.1, 0.0}, {4.1, 0.0, 1.0}},      // south wall
        {{-0.1, 3.0, 0.0}, {4.1, 3.1, 1.0}},       // north wall
        {{3.0, 2.2, 0.0}, {4.0, 3.0, 0.1}},        // platform (a second floor level at 0.1)
        {{2.4, 0.6, 0.0}, {2.55, 0.75, 1.0}},      // pillar
        {{0.7, 2.1, 0.0}, {1.1, 2.5, 0.3}},        // crate
        {{1.6, 1.9, 0.0}, {1.75, 3.0, 0.6}},       // partition
    };
    return w;
  }

  std::unique_ptr<octomap::OcTree> octree(double resolution, bool mark_free = true) const {
    auto tree = std::make_unique<octomap::OcTree>(resolution);
    const double margin = 0.5 * resolution;
    octomap::OcTreeKey lo = tree->coordToKey(bounds_lo.x(), bounds_lo.y(), bounds_lo.z());
    octomap::OcTreeKey hi = tree->coordToKey(bounds_hi.x(), bounds_hi.y(), bounds_hi.z());
    for (unsigned kz = lo[2]; kz <= hi[2]; ++kz)
      for (unsigned ky = lo[1]; ky <= hi[1]; ++ky)
        for (unsigned kx = lo[0]; kx <= hi[0]; ++kx) {
          const octomap::OcTreeKey key(kx, ky, kz);
          const octomap::point3d c = tree->keyToCoord(key);
          bool occupied = false;
          for (const auto& b : boxes)
            occupied |= c.x() >= b.lo.x() - margin && c.x() <= b.hi.x() + margin && c.y() >= b.lo.y() - margin &&
                        c.y() <= b.hi.y() + margin && c.z() >= b.lo.z() - margin && c.z() <= b.hi.z() + margin;
          if (occupied || mark_free)
            tree->setNodeValue(key, occupied ? tree->getClampingThresMaxLog() : tree->getClampingThresMinLog(), true);
        }
    tree->updateInnerOccupancy();
    tree->prune();
    return tree;
  }

  /// Nearest intersection t > 0 of the ray o + t d with the boxes, or infinity.
  double intersect(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& b : boxes) {
      double t0 = 0, t1 = best;
      bool hit = true;
      for (int a = 0; a < 3 && hit; ++a) {
        if (std::abs(d[a]) < 1e-12) {
          hit = o[a] >= b.lo[a] && o[a] <= b.hi[a];
          continue;
        }
        double ta = (b.lo[a] - o[a]) / d[a], tb = (b.hi[a] - o[a]) / d[a];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
        hit = t0 <= t1;
      }
      if (hit && t0 > 1e-9) best = std::min(best, t0);
    }
    return best;
  }

  /// Organized cloud (width x height, xyz interleaved, NaN = no reading) in the optical frame
  /// (z forward, x right, y down) of a pinhole camera with the given fields of view; readings
  /// outside [min_range, max_range] are NaN; noise sigma = k d^2 along the ray.
  std::vector<float> render(const geometry::Pose3& map_from_optical, int width, int height, double hfov, double vfov,
                            double noise_per_m2, std::mt19937_64& rng, double min_range = 0.5, double max_range = 5.0) const {
    std::vector<float> xyz(3 * static_cast<size_t>(width) * height, std::numeric_limits<float>::quiet_NaN());
    const double fx = 0.5 * width / std::tan(0.5 * hfov), fy = 0.5 * height / std::tan(0.5 * vfov);
    std::normal_distribution<double> n01(0, 1);
    for (int v = 0; v < height; ++v)
      for (int u = 0; u < width; ++u) {
        const Eigen::Vector3d ray = Eigen::Vector3d((u + 0.5 - 0.5 * width) / fx, (v + 0.5 - 0.5 * height) / fy, 1.0).normalized();
        const double t = intersect(map_from_optical.translation(), map_from_optical.linear() * ray);
        if (!(t >= min_range && t <= max_range)) continue;
        const double noisy = t + noise_per_m2 * t * t * n01(rng);
        const Eigen::Vector3d p = ray * noisy;
        const size_t i = 3 * (static_cast<size_t>(v) * width + u);
        xyz[i] = static_cast<float>(p.x());
        xyz[i + 1] = static_cast<float>(p.y());
        xyz[i + 2] = static_cast<float>(p.z());
      }
    return xyz;
  }
};

}  // namespace humanav::test
