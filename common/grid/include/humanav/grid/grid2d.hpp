#pragma once
// A 2D map on the floor plane (thesis 4.4): axis-aligned, row-major, cell (0, 0) has its lower
// corner at the origin, x runs along a row. Values as in the OccupancyGrid message: -1 unknown,
// 0 free ... 100 occupied (the occupancy probability in percent).

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <vector>

namespace humanav::grid {

inline constexpr int8_t kUnknown = -1;
inline constexpr int8_t kFree = 0;
inline constexpr int8_t kOccupied = 100;

struct Cell {
  int x = 0, y = 0;
  bool operator==(const Cell&) const = default;
};

struct Grid2D {
  double resolution = 0.05;          // m per cell
  double origin_x = 0, origin_y = 0; // world position of cell (0, 0)'s lower corner
  int width = 0, height = 0;         // cells along x and y
  std::vector<int8_t> cells;         // width * height, row-major

  /// An unknown grid covering [min, max] (rounded outward to whole cells).
  static Grid2D covering(const Eigen::Vector2d& min, const Eigen::Vector2d& max, double resolution,
                         int8_t value = kUnknown);

  bool contains(Cell c) const { return c.x >= 0 && c.y >= 0 && c.x < width && c.y < height; }
  size_t index(Cell c) const { return static_cast<size_t>(c.y) * static_cast<size_t>(width) + static_cast<size_t>(c.x); }
  int8_t at(Cell c) const { return cells[index(c)]; }
  int8_t& at(Cell c) { return cells[index(c)]; }
  /// The cell containing a world point, or nullopt outside the grid.
  std::optional<Cell> cell_of(double x, double y) const;
  /// The cell containing a world point without the bounds check (may lie outside).
  Cell cell_unchecked(double x, double y) const;
  /// World position of a cell's centre.
  Eigen::Vector2d center(Cell c) const;
  bool same_geometry(const Grid2D& other) const;
};

}  // namespace humanav::grid
