#include <humanav/msg/heightmap.hpp>

#include <cmath>

namespace humanav::msg {
namespace {

std::string check_cells(std::span<const float> heights, std::span<const float> variances) {
  for (size_t i = 0; i < heights.size(); ++i) {
    if (std::isnan(heights[i])) continue;   // unknown cell: its variance does not matter
    if (!std::isfinite(heights[i])) return "heightmap cell " + std::to_string(i) + " has an infinite height";
    if (!std::isfinite(variances[i]) || !(variances[i] > 0))
      return "heightmap cell " + std::to_string(i) + " is known but its variance " + std::to_string(variances[i]) +
             " is not a positive finite number";
  }
  return "";
}

std::string check_geometry(double resolution, size_t width, size_t height, size_t heights, size_t variances) {
  if (!(resolution > 0) || !std::isfinite(resolution)) return "heightmap resolution must be positive";
  if (width == 0 || height == 0) return "heightmap is empty";
  if (width * height != heights || width * height != variances)
    return "heightmap has " + std::to_string(heights) + " heights and " + std::to_string(variances) +
           " variances, expected width x height = " + std::to_string(width * height);
  return "";
}

}  // namespace

std::string to_height_grid(const humanav_msg_Heightmap& m, grid::HeightGrid& out) {
  if (auto why = check_geometry(m.resolution, m.width, m.height, m.heights._length, m.variances._length); !why.empty())
    return why;
  const auto& p = m.origin.position;
  const auto& q = m.origin.orientation;
  if (!std::isfinite(p.x) || !std::isfinite(p.y)) return "heightmap origin is not finite";
  if (std::abs(q.x) > 1e-6 || std::abs(q.y) > 1e-6 || std::abs(q.z) > 1e-6 || std::abs(std::abs(q.w) - 1) > 1e-6)
    return "heightmap origin is rotated (only axis-aligned maps are supported)";
  if (auto why = check_cells(view(m.heights), view(m.variances)); !why.empty()) return why;
  out.resolution = m.resolution;
  out.origin_x = p.x;
  out.origin_y = p.y;
  out.width = static_cast<int>(m.width);
  out.height = static_cast<int>(m.height);
  out.heights.assign(m.heights._buffer, m.heights._buffer + m.heights._length);
  out.variances.assign(m.variances._buffer, m.variances._buffer + m.variances._length);
  return "";
}

std::string validate_height_grid(const grid::HeightGrid& g) {
  if (g.width < 0 || g.height < 0) return "heightmap has a negative size";
  if (auto why = check_geometry(g.resolution, static_cast<size_t>(g.width), static_cast<size_t>(g.height),
                                g.heights.size(), g.variances.size());
      !why.empty())
    return why;
  if (!std::isfinite(g.origin_x) || !std::isfinite(g.origin_y)) return "heightmap origin is not finite";
  return check_cells(g.heights, g.variances);
}

void to_heightmap_msg(const grid::HeightGrid& g, humanav_msg_Heightmap& out) {
  out.resolution = g.resolution;
  out.width = static_cast<uint32_t>(g.width);
  out.height = static_cast<uint32_t>(g.height);
  out.origin = humanav_msg_Pose{{g.origin_x, g.origin_y, 0.0}, {0.0, 0.0, 0.0, 1.0}};
  assign(out.heights, std::span<const float>(g.heights));
  assign(out.variances, std::span<const float>(g.variances));
}

}  // namespace humanav::msg
