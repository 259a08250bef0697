#include <humanav/grid/height_grid.hpp>

#include <algorithm>
#include <fstream>

namespace humanav::grid {

HeightGrid median_filtered(const HeightGrid& g, int radius, int min_known) {
  HeightGrid out = g;
  std::vector<float> window;
  window.reserve(static_cast<size_t>((2 * radius + 1) * (2 * radius + 1)));
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      if (!g.known(g.index(x, y))) continue;
      window.clear();
      for (int wy = std::max(0, y - radius); wy <= std::min(g.height - 1, y + radius); ++wy)
        for (int wx = std::max(0, x - radius); wx <= std::min(g.width - 1, x + radius); ++wx) {
          const float h = g.heights[g.index(wx, wy)];
          if (!std::isnan(h)) window.push_back(h);
        }
      if (static_cast<int>(window.size()) < min_known) continue;
      const auto mid = window.begin() + static_cast<std::ptrdiff_t>(window.size() / 2);
      std::nth_element(window.begin(), mid, window.end());
      out.heights[g.index(x, y)] = *mid;
    }
  return out;
}

HeightGrid covering(const HeightGrid& g, double xmin, double ymin, double xmax, double ymax) {
  if (g.width == 0) return g;
  const int left = std::max(0, -static_cast<int>(std::floor((xmin - g.origin_x) / g.resolution)));
  const int below = std::max(0, -static_cast<int>(std::floor((ymin - g.origin_y) / g.resolution)));
  const int right = std::max(0, static_cast<int>(std::ceil((xmax - g.origin_x) / g.resolution)) - g.width);
  const int above = std::max(0, static_cast<int>(std::ceil((ymax - g.origin_y) / g.resolution)) - g.height);
  if (left + below + right + above == 0) return g;
  HeightGrid out = HeightGrid::unknown(g.resolution, g.origin_x - left * g.resolution, g.origin_y - below * g.resolution,
                                       g.width + left + right, g.height + below + above);
  for (int y = 0; y < g.height; ++y) {
    std::copy_n(&g.heights[g.index(0, y)], g.width, &out.heights[out.index(left, y + below)]);
    if (g.variances.size() == g.cells())   // a grid may carry heights only (the footstep planner's terrain)
      std::copy_n(&g.variances[g.index(0, y)], g.width, &out.variances[out.index(left, y + below)]);
  }
  if (g.variances.size() != g.cells()) out.variances.clear();
  return out;
}

bool write_height_dump(const std::string& path, const HeightGrid& g, std::string* error) {
  std::ofstream f(path, std::ios::binary);
  f.precision(std::numeric_limits<double>::max_digits10);
  f << g.width << " " << g.height << " " << g.resolution << " " << g.origin_x << " " << g.origin_y << "\n";
  f.write(reinterpret_cast<const char*>(g.heights.data()), static_cast<std::streamsize>(g.heights.size() * sizeof(float)));
  if (!f && error) *error = "cannot write " + path;
  return static_cast<bool>(f);
}

std::optional<HeightGrid> read_height_dump(const std::string& path, std::string* error) {
  const auto fail = [&](const std::string& why) -> std::optional<HeightGrid> {
    if (error) *error = path + ": " + why;
    return std::nullopt;
  };
  std::ifstream f(path, std::ios::binary);
  if (!f) return fail("cannot open");
  HeightGrid g;
  if (!(f >> g.width >> g.height >> g.resolution >> g.origin_x >> g.origin_y) || g.width <= 0 || g.height <= 0 ||
      !(g.resolution > 0) || g.cells() > (size_t{1} << 28))
    return fail("not a heightmap dump (header \"width height resolution origin_x origin_y\")");
  f.get();   // the header's newline
  g.heights.assign(g.cells(), HeightGrid::kUnknown);
  f.read(reinterpret_cast<char*>(g.heights.data()), static_cast<std::streamsize>(g.heights.size() * sizeof(float)));
  if (!f) return fail("fewer heights than width * height");
  g.variances.assign(g.cells(), HeightGrid::kUnknown);
  for (size_t i = 0; i < g.cells(); ++i)
    if (g.known(i)) g.variances[i] = 0.0f;   // not dumped
  return g;
}

}  // namespace humanav::grid
