#include <humanav/grid/grid2d.hpp>

#include <cmath>

namespace humanav::grid {

Grid2D Grid2D::covering(const Eigen::Vector2d& min, const Eigen::Vector2d& max, double resolution, int8_t value) {
  Grid2D g;
  g.resolution = resolution;
  g.origin_x = std::floor(min.x() / resolution) * resolution;
  g.origin_y = std::floor(min.y() / resolution) * resolution;
  g.width = std::max(1, static_cast<int>(std::ceil((max.x() - g.origin_x) / resolution - 1e-9)));
  g.height = std::max(1, static_cast<int>(std::ceil((max.y() - g.origin_y) / resolution - 1e-9)));
  g.cells.assign(static_cast<size_t>(g.width) * static_cast<size_t>(g.height), value);
  return g;
}

Cell Grid2D::cell_unchecked(double x, double y) const {
  return {static_cast<int>(std::floor((x - origin_x) / resolution)), static_cast<int>(std::floor((y - origin_y) / resolution))};
}

std::optional<Cell> Grid2D::cell_of(double x, double y) const {
  if (!std::isfinite(x) || !std::isfinite(y)) return std::nullopt;
  const Cell c = cell_unchecked(x, y);
  return contains(c) ? std::optional<Cell>(c) : std::nullopt;
}

Eigen::Vector2d Grid2D::center(Cell c) const {
  return {origin_x + (c.x + 0.5) * resolution, origin_y + (c.y + 0.5) * resolution};
}

bool Grid2D::same_geometry(const Grid2D& o) const {
  return width == o.width && height == o.height && resolution == o.resolution && origin_x == o.origin_x &&
         origin_y == o.origin_y;
}

}  // namespace humanav::grid
