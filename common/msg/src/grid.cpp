#include <humanav/msg/grid.hpp>

#include <cmath>

namespace humanav::msg {

std::string to_grid(const humanav_msg_OccupancyGrid& m, grid::Grid2D& out) {
  if (!(m.resolution > 0) || !std::isfinite(m.resolution)) return "grid resolution must be positive";
  if (m.width == 0 || m.height == 0) return "grid is empty";
  if (static_cast<size_t>(m.width) * m.height != m.data._length)
    return "grid has " + std::to_string(m.data._length) + " cells, expected width x height = " +
           std::to_string(static_cast<size_t>(m.width) * m.height);
  const auto& p = m.origin.position;
  const auto& q = m.origin.orientation;
  if (!std::isfinite(p.x) || !std::isfinite(p.y)) return "grid origin is not finite";
  if (std::abs(q.x) > 1e-6 || std::abs(q.y) > 1e-6 || std::abs(q.z) > 1e-6 || std::abs(std::abs(q.w) - 1) > 1e-6)
    return "grid origin is rotated (only axis-aligned grids are supported)";
  for (int8_t v : view(m.data))
    if (v < -1 || v > 100) return "grid cell value " + std::to_string(v) + " outside -1 ... 100";
  out.resolution = m.resolution;
  out.origin_x = p.x;
  out.origin_y = p.y;
  out.width = static_cast<int>(m.width);
  out.height = static_cast<int>(m.height);
  out.cells.assign(m.data._buffer, m.data._buffer + m.data._length);
  return "";
}

void to_grid_msg(const grid::Grid2D& g, humanav_msg_OccupancyGrid& out) {
  out.resolution = g.resolution;
  out.width = static_cast<uint32_t>(g.width);
  out.height = static_cast<uint32_t>(g.height);
  out.origin = humanav_msg_Pose{{g.origin_x, g.origin_y, 0.0}, {0.0, 0.0, 0.0, 1.0}};
  assign(out.data, std::span<const int8_t>(g.cells));
}

}  // namespace humanav::msg
