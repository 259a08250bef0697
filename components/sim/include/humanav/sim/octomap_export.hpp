#pragma once
// The static part of a scene as an OctoMap, the map the planner gets (the thesis modelled its
// map in CAD and converted it; here it comes straight from the scene file). Non-static objects
// (clutter, people, balls) are left out: they are what the robot must discover itself.

#include <humanav/sim/scene.hpp>

#include <octomap/OcTree.h>

#include <memory>
#include <string>

namespace humanav::sim {

struct OctomapExportOptions {
  double resolution = 0.02;   // m, edge of the smallest voxel
  bool mark_free = true;      // the rest of the scene bounds is free (else unknown)
};

/// Voxels of the scene bounds whose centre lies inside a static object's solids grown by half a
/// voxel are occupied (thin planes become one voxel thick), the others free. Pruned.
std::unique_ptr<octomap::OcTree> static_octree(const Scene& scene, const OctomapExportOptions& options = {});

/// static_octree written as a binary .bt file; throws std::runtime_error when it cannot be written.
void write_static_octomap(const Scene& scene, const std::string& path, const OctomapExportOptions& options = {});

}  // namespace humanav::sim
