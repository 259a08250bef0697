// Scene -> OctoMap: rasterise the static solids into a dense voxel grid, then fill the octree.

#include <humanav/sim/mesh.hpp>
#include <humanav/sim/octomap_export.hpp>

#include <stdexcept>
#include <vector>

namespace humanav::sim {

namespace {

/// Voxel grid aligned with the octree's keys over the scene bounds.
struct VoxelGrid {
  octomap::OcTreeKey first;
  int nx = 0, ny = 0, nz = 0;
  std::vector<uint8_t> occupied;

  size_t index(int x, int y, int z) const { return (static_cast<size_t>(z) * ny + y) * nx + x; }
  octomap::OcTreeKey key(int x, int y, int z) const {
    return octomap::OcTreeKey(static_cast<octomap::key_type>(first[0] + x), static_cast<octomap::key_type>(first[1] + y),
                              static_cast<octomap::key_type>(first[2] + z));
  }
};

octomap::OcTreeKey key_of(const octomap::OcTree& tree, const Eigen::Vector3d& p) {
  octomap::OcTreeKey key;
  if (!tree.coordToKeyChecked(p.x(), p.y(), p.z(), key))
    throw std::runtime_error("scene bounds exceed the OctoMap key range at this resolution");
  return key;
}

void rasterise(const SceneObject& object, const Solid& solid, const octomap::OcTree& tree, const Eigen::AlignedBox3d& bounds,
               VoxelGrid& grid, double margin) {
  const Eigen::AlignedBox3d box = solid.bounds(object.pose, margin).intersection(bounds);
  if (box.isEmpty()) return;
  const octomap::OcTreeKey lo = key_of(tree, box.min()), hi = key_of(tree, box.max());
  auto clamp_axis = [&](int k, int axis_size, int key_lo, int key_hi, int& from, int& to) {
    from = std::max(0, key_lo - static_cast<int>(grid.first[k]));
    to = std::min(axis_size - 1, key_hi - static_cast<int>(grid.first[k]));
  };
  int x0, x1, y0, y1, z0, z1;
  clamp_axis(0, grid.nx, lo[0], hi[0], x0, x1);
  clamp_axis(1, grid.ny, lo[1], hi[1], y0, y1);
  clamp_axis(2, grid.nz, lo[2], hi[2], z0, z1);
  const geometry::Pose3 object_from_world = object.pose.inverse();
  for (int z = z0; z <= z1; ++z)
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        uint8_t& cell = grid.occupied[grid.index(x, y, z)];
        if (cell) continue;
        const octomap::point3d c = tree.keyToCoord(grid.key(x, y, z));
        cell = solid.contains(object_from_world * Eigen::Vector3d(c.x(), c.y(), c.z()), margin);
      }
}

}  // namespace

std::unique_ptr<octomap::OcTree> static_octree(const Scene& scene, const OctomapExportOptions& options) {
  auto tree = std::make_unique<octomap::OcTree>(options.resolution);
  VoxelGrid grid;
  grid.first = key_of(*tree, scene.bounds_min);
  const octomap::OcTreeKey last = key_of(*tree, scene.bounds_max);
  grid.nx = last[0] - grid.first[0] + 1;
  grid.ny = last[1] - grid.first[1] + 1;
  grid.nz = last[2] - grid.first[2] + 1;
  grid.occupied.assign(static_cast<size_t>(grid.nx) * grid.ny * grid.nz, 0);

  const double margin = 0.5 * options.resolution;
  const Eigen::AlignedBox3d bounds(scene.bounds_min, scene.bounds_max);
  for (const auto& object : scene.objects)
    if (object.is_static)
      for (const auto& solid : solids_of(object)) rasterise(object, solid, *tree, bounds, grid, margin);

  const float occupied = tree->getClampingThresMaxLog(), free = tree->getClampingThresMinLog();
  for (int z = 0; z < grid.nz; ++z)
    for (int y = 0; y < grid.ny; ++y)
      for (int x = 0; x < grid.nx; ++x) {
        const bool occ = grid.occupied[grid.index(x, y, z)];
        if (occ || options.mark_free) tree->setNodeValue(grid.key(x, y, z), occ ? occupied : free, true);
      }
  tree->updateInnerOccupancy();
  tree->prune();
  return tree;
}

void write_static_octomap(const Scene& scene, const std::string& path, const OctomapExportOptions& options) {
  auto tree = static_octree(scene, options);
  if (!tree->writeBinary(path)) throw std::runtime_error("cannot write OctoMap '" + path + "'");
}

}  // namespace humanav::sim
