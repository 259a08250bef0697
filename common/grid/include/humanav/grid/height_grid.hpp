#pragma once
// A heightmap on the floor plane (thesis 5.2): axis-aligned, row-major, cell (0, 0) has its
// lower corner at the origin, x along a row, like Grid2D. Each cell holds the belief
// N(height, variance) about the z coordinate of the surface; NaN height = never observed.
// Shared by the heightmap component (which builds it) and the footstep planner (which reads it);
// messages convert through common/msg/heightmap.hpp.

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace humanav::grid {

struct HeightGrid {
  static constexpr float kUnknown = std::numeric_limits<float>::quiet_NaN();

  double resolution = 0.004;          // m per cell (thesis 5.5.1: 4 mm)
  double origin_x = 0, origin_y = 0;  // world position of cell (0, 0)'s lower corner
  int width = 0, height = 0;          // cells along x and y
  std::vector<float> heights;         // width * height, row-major, NaN unknown
  std::vector<float> variances;       // m^2, NaN where the height is unknown

  /// An unknown grid of width x height cells.
  static HeightGrid unknown(double resolution, double origin_x, double origin_y, int width, int height) {
    HeightGrid g;
    g.resolution = resolution;
    g.origin_x = origin_x;
    g.origin_y = origin_y;
    g.width = width;
    g.height = height;
    g.heights.assign(g.cells(), kUnknown);
    g.variances.assign(g.cells(), kUnknown);
    return g;
  }

  size_t cells() const { return static_cast<size_t>(width) * static_cast<size_t>(height); }
  bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
  size_t index(int x, int y) const { return static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x); }
  bool known(size_t i) const { return !std::isnan(heights[i]); }
  /// Column and row of the cell containing a world point (may lie outside the grid).
  int column_of(double x) const { return static_cast<int>(std::floor((x - origin_x) / resolution)); }
  int row_of(double y) const { return static_cast<int>(std::floor((y - origin_y) / resolution)); }
  /// The height at a world point, or nullopt outside the grid or where unknown.
  std::optional<float> height_at(double x, double y) const {
    if (!std::isfinite(x) || !std::isfinite(y)) return std::nullopt;
    const int cx = column_of(x), cy = row_of(y);
    if (!contains(cx, cy) || !known(index(cx, cy))) return std::nullopt;
    return heights[index(cx, cy)];
  }
  /// World position of a cell's centre.
  double center_x(int x) const { return origin_x + (x + 0.5) * resolution; }
  double center_y(int y) const { return origin_y + (y + 0.5) * resolution; }
};

/// Every known cell replaced by the median of the known cells within `radius` cells (a
/// (2 radius + 1)^2 window), when at least `min_known` of them are known; unknown cells stay
/// unknown, variances are kept. Removes single-cell measurement noise (a depth camera's per-cell
/// maxima far away) and keeps edges wider than the window (a median does not blur a step).
HeightGrid median_filtered(const HeightGrid& g, int radius, int min_known);

/// `g` on the same lattice, grown with unknown cells to cover [xmin, xmax] x [ymin, ymax] (a
/// planner treats unknown cells as free, thesis 5.5: a goal beyond what was seen is plannable).
HeightGrid covering(const HeightGrid& g, double xmin, double ymin, double xmax, double ymax);

/// A heightmap dump for replaying a planning problem offline (footstep_planner's
/// `failure_dump_dir`, humanav_fsp_plan_on_dump): a text line "width height resolution origin_x
/// origin_y" and the width * height float32 heights (native byte order), row-major, NaN unknown.
/// No variances.
/// Returns false (and `error`) when the file cannot be written.
bool write_height_dump(const std::string& path, const HeightGrid& g, std::string* error = nullptr);
/// The heights of a dump (variance 0 where known); nullopt and `error` when it is unreadable or short.
std::optional<HeightGrid> read_height_dump(const std::string& path, std::string* error = nullptr);

}  // namespace humanav::grid
