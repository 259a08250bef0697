#pragma once
// The projected 2D obstacle map (thesis 4.4): each cell gets the maximum occupancy of the voxels
// above it within the robot's vertical extent over the current floor level; voxels up to
// floor_clearance above the floor are floor and filtered out (4.1). Per voxel, the local map
// (4.3) is used where it knows the voxel and the static map elsewhere ("we simply use the
// information from the static map, where no local information is available yet").
//
// The voxels of the band are kept densely (one byte each, column by column), so a map update
// touches only the voxels the last cloud changed (LocalMap's observer) and recomputes only their
// columns; a change of the floor level rebuilds the band from both trees.

#include <humanav/grid/grid2d.hpp>

#include <octomap/OcTree.h>

#include <memory>
#include <optional>
#include <vector>

namespace humanav::mapping {

struct ProjectionOptions {
  double robot_height = 0.58;      // m: the Nao is 0.574 m tall (Appendix B); the vertical extent of 4.4
  double floor_clearance = 0.01;   // m: voxels whose centres lie lower above the floor level are floor (4.1)
};

/// Top of the floor under (x, y): the first occupied voxel of `map` found going down from z_from
/// to z_to; nullopt when there is none.
std::optional<double> floor_top_below(const octomap::OcTree& map, double x, double y, double z_from, double z_to);

class ProjectedMap {
 public:
  /// `extent`: the grid's geometry (its resolution must equal `voxel_resolution`, the local
  /// map's). The cells are unknown until set_floor() is called.
  ProjectedMap(const grid::Grid2D& extent, double voxel_resolution, const ProjectionOptions& options = {});

  /// The static map (nullptr: none); takes effect at the next set_floor() or rebuild().
  void set_static_map(std::shared_ptr<const octomap::OcTree> static_map);
  /// Band from the floor level under the robot; rebuilds from the trees when the band moved (or
  /// `force`). Returns true when it rebuilt.
  bool set_floor(double floor_top, const octomap::OcTree& local, bool force = false);
  /// The local map's voxel `key` now has `log_odds` (LocalMap's observer).
  void on_local_voxel(const octomap::OcTreeKey& key, float log_odds);
  /// Recomputes the columns that changed and returns the grid.
  const grid::Grid2D& update();

  const grid::Grid2D& grid() const { return grid_; }
  bool has_band() const { return band_floor_.has_value(); }
  std::optional<double> floor_level() const { return band_floor_; }
  /// Heights (voxel centres) of the band's lowest and highest layer.
  double band_bottom() const;
  double band_top() const;
  int layers() const { return layers_; }

 private:
  /// 0 = unknown, 1 + occupancy percent otherwise.
  static uint8_t encode(float log_odds);
  void fill_from_tree(const octomap::OcTree& tree, std::vector<uint8_t>& band) const;
  void recompute(size_t cell);

  grid::Grid2D grid_;
  double res_;
  ProjectionOptions options_;
  std::shared_ptr<const octomap::OcTree> static_map_;
  std::optional<double> band_floor_;
  int first_z_key_ = 0, layers_ = 0;      // octree z keys of the band: first_z_key_ ... + layers_ - 1
  int first_x_key_ = 0, first_y_key_ = 0; // octree keys of cell (0, 0)
  std::vector<uint8_t> local_, static_;   // cell-major: [cell * layers_ + layer]
  std::vector<uint8_t> dirty_flag_;
  std::vector<uint32_t> dirty_;
};

}  // namespace humanav::mapping
