#include <humanav/footstep_planner/terrain.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace humanav::footstep_planner {

TerrainMap TerrainMap::from(const grid::HeightGrid& g) {
  TerrainMap m;
  m.resolution = g.resolution;
  m.width = g.width, m.height = g.height;
  m.origin_x = g.origin_x, m.origin_y = g.origin_y;
  m.heights = g.heights;
  return m;
}

TerrainMap TerrainMap::flat(double size_x, double size_y, double resolution, double origin_x, double origin_y) {
  TerrainMap m;
  m.resolution = resolution;
  m.width = static_cast<int>(std::lround(size_x / resolution));
  m.height = static_cast<int>(std::lround(size_y / resolution));
  m.origin_x = origin_x, m.origin_y = origin_y;
  m.heights.assign(static_cast<size_t>(m.width) * m.height, 0.0f);
  return m;
}

float TerrainMap::height_at(double x, double y) const {
  const int ix = cell_x(x), iy = cell_y(y);
  return inside(ix, iy) ? at(ix, iy) : std::numeric_limits<float>::quiet_NaN();
}

float TerrainMap::max_known() const {
  float best = -std::numeric_limits<float>::infinity();
  for (float h : heights)
    if (std::isfinite(h)) best = std::max(best, h);
  return best;
}

void TerrainMap::fill_box(double x0, double y0, double x1, double y1, float z) {
  for (int iy = std::max(0, cell_y(y0)); iy <= std::min(height - 1, cell_y(y1)); ++iy)
    for (int ix = std::max(0, cell_x(x0)); ix <= std::min(width - 1, cell_x(x1)); ++ix) {
      const double cx = centre_x(ix), cy = centre_y(iy);
      if (cx >= x0 && cx <= x1 && cy >= y0 && cy <= y1) at(ix, iy) = z;
    }
}

std::string validate_terrain(const TerrainMap& map, const std::vector<float>& variances) {
  std::ostringstream why;
  if (!std::isfinite(map.resolution) || map.resolution <= 0) {
    why << "resolution " << map.resolution << " is not a positive number";
  } else if (map.width <= 0 || map.height <= 0) {
    why << "empty grid " << map.width << " x " << map.height;
  } else if (map.heights.size() != static_cast<size_t>(map.width) * map.height) {
    why << map.heights.size() << " heights for " << map.width << " x " << map.height << " cells";
  } else if (!variances.empty() && variances.size() != map.heights.size()) {
    why << variances.size() << " variances for " << map.heights.size() << " heights";
  } else if (!std::isfinite(map.origin_x) || !std::isfinite(map.origin_y)) {
    why << "origin (" << map.origin_x << ", " << map.origin_y << ") is not finite";
  } else {
    for (size_t i = 0; i < map.heights.size(); ++i) {
      const float h = map.heights[i];
      if (std::isinf(h)) {
        why << "cell " << i << " has an infinite height";
        break;
      }
      if (!std::isnan(h) && !variances.empty() && !(std::isfinite(variances[i]) && variances[i] >= 0)) {
        why << "cell " << i << " has height " << h << " but variance " << variances[i];
        break;
      }
    }
  }
  return why.str();
}

TerrainIndex::TerrainIndex(const TerrainMap& map, int tile) : map_(&map), tile_(tile) { rebuild(map); }

void TerrainIndex::rebuild(const TerrainMap& map) {
  map_ = &map;
  const int tile = tile_;
  tiles_x_ = (map.width + tile - 1) / tile, tiles_y_ = (map.height + tile - 1) / tile;
  row_blocks_ = (map.width + kRowBlock - 1) / kRowBlock;
  const float inf = std::numeric_limits<float>::infinity();
  const size_t n = static_cast<size_t>(map.width + 1) * (map.height + 1);
  sum_.assign(n, 0.0), sum_sq_.assign(n, 0.0), count_.assign(n, 0);
  tile_top_.assign(static_cast<size_t>(tiles_x_) * tiles_y_, -inf);
  block_top_.assign(static_cast<size_t>(row_blocks_) * map.height, -inf);
  block_bottom_.assign(block_top_.size(), inf);
  row_known_.assign(static_cast<size_t>(map.width + 1) * map.height, 0);
  // Row by row: the running sums of the row plus the integral image of the row above (no
  // dependency on the cell to the left through memory, no divisions per cell).
  for (int y = 0; y < map.height; ++y) {
    const float* heights = &map.heights[static_cast<size_t>(y) * map.width];
    const size_t above = at(0, y), here = at(0, y + 1);
    const size_t row = static_cast<size_t>(y) * (map.width + 1);
    double run = 0, run_sq = 0;
    int run_known = 0;
    float* tiles = &tile_top_[static_cast<size_t>(y / tile) * tiles_x_];
    float* tops = &block_top_[static_cast<size_t>(y) * row_blocks_];
    float* bottoms = &block_bottom_[static_cast<size_t>(y) * row_blocks_];
    for (int x = 0; x < map.width; ++x) {
      const float h = heights[x];
      const bool known = !std::isnan(h);
      const double v = known ? h : 0.0;
      run += v, run_sq += v * v, run_known += known;
      sum_[here + x + 1] = sum_[above + x + 1] + run;
      sum_sq_[here + x + 1] = sum_sq_[above + x + 1] + run_sq;
      count_[here + x + 1] = count_[above + x + 1] + run_known;
      row_known_[row + x + 1] = run_known;
    }
    for (int x0 = 0, t = 0; x0 < map.width; x0 += tile, ++t) {   // tile and row-block extrema
      float top = tiles[t];
      for (int x = x0; x < std::min(map.width, x0 + tile); ++x)
        if (!std::isnan(heights[x])) top = std::max(top, heights[x]);
      tiles[t] = top;
    }
    for (int x0 = 0, b = 0; x0 < map.width; x0 += kRowBlock, ++b) {
      float top = -inf, bottom = inf;
      for (int x = x0; x < std::min(map.width, x0 + kRowBlock); ++x)
        if (!std::isnan(heights[x])) top = std::max(top, heights[x]), bottom = std::min(bottom, heights[x]);
      tops[b] = top, bottoms[b] = bottom;
    }
  }
  coarse_x_ = (tiles_x_ + kCoarse - 1) / kCoarse, coarse_y_ = (tiles_y_ + kCoarse - 1) / kCoarse;
  coarse_top_.assign(static_cast<size_t>(coarse_x_) * coarse_y_, -inf);
  for (int ty = 0; ty < tiles_y_; ++ty)
    for (int tx = 0; tx < tiles_x_; ++tx) {
      float& c = coarse_top_[static_cast<size_t>(ty / kCoarse) * coarse_x_ + tx / kCoarse];
      c = std::max(c, tile_top_[static_cast<size_t>(ty) * tiles_x_ + tx]);
    }
  // Dilated tile maxima (separable max filter): any circle of radius <= kDilation tiles around a
  // point lies in the (2 kDilation + 1)^2 tiles around the point's tile.
  std::vector<float> rows(tile_top_.size(), -inf);
  near_top_.assign(tile_top_.size(), -inf);
  for (int ty = 0; ty < tiles_y_; ++ty)
    for (int tx = 0; tx < tiles_x_; ++tx)
      for (int d = std::max(0, tx - kDilation); d <= std::min(tiles_x_ - 1, tx + kDilation); ++d)
        rows[static_cast<size_t>(ty) * tiles_x_ + tx] = std::max(rows[static_cast<size_t>(ty) * tiles_x_ + tx], tile_top_[static_cast<size_t>(ty) * tiles_x_ + d]);
  for (int ty = 0; ty < tiles_y_; ++ty)
    for (int tx = 0; tx < tiles_x_; ++tx)
      for (int d = std::max(0, ty - kDilation); d <= std::min(tiles_y_ - 1, ty + kDilation); ++d)
        near_top_[static_cast<size_t>(ty) * tiles_x_ + tx] = std::max(near_top_[static_cast<size_t>(ty) * tiles_x_ + tx], rows[static_cast<size_t>(d) * tiles_x_ + tx]);
}

void TerrainIndex::add_row_span(int iy, int ix0, int ix1, FootprintSupport& out) const {
  const size_t row = static_cast<size_t>(iy) * (map_->width + 1);
  const int known = row_known_[row + ix1 + 1] - row_known_[row + ix0];
  if (known == 0) return;
  out.known += known;
  auto cell = [&](int ix) {
    const float h = map_->at(ix, iy);
    if (std::isnan(h)) return;
    out.top = std::max(out.top, static_cast<double>(h));
    out.bottom = std::min(out.bottom, static_cast<double>(h));
  };
  const int b0 = (ix0 + kRowBlock - 1) / kRowBlock, b1 = (ix1 + 1) / kRowBlock;   // whole blocks [b0, b1)
  if (b1 <= b0) {
    for (int ix = ix0; ix <= ix1; ++ix) cell(ix);
    return;
  }
  for (int ix = ix0; ix < b0 * kRowBlock; ++ix) cell(ix);
  const size_t blocks = static_cast<size_t>(iy) * row_blocks_;
  for (int b = b0; b < b1; ++b) {
    out.top = std::max(out.top, static_cast<double>(block_top_[blocks + b]));
    out.bottom = std::min(out.bottom, static_cast<double>(block_bottom_[blocks + b]));
  }
  for (int ix = b1 * kRowBlock; ix <= ix1; ++ix) cell(ix);
}

std::optional<FootprintSupport> TerrainIndex::uniform_box(int x0, int y0, int x1, int y1) const {
  if (x0 < 0 || y0 < 0 || x1 >= map_->width || y1 >= map_->height || x1 < x0 || y1 < y0) return std::nullopt;
  auto box = [&](const auto& v) { return v[at(x1 + 1, y1 + 1)] - v[at(x0, y1 + 1)] - v[at(x1 + 1, y0)] + v[at(x0, y0)]; };
  const int n = box(count_);
  FootprintSupport out;
  out.known = n;
  if (n == 0) {
    out.top = out.bottom = std::numeric_limits<double>::quiet_NaN();
    return out;
  }
  const double mean = box(sum_) / n, var = box(sum_sq_) / n - mean * mean;
  if (var > 1e-10 + 1e-9 * mean * mean) return std::nullopt;
  out.top = out.bottom = mean;
  return out;
}

float TerrainIndex::top_near(double x, double y, double radius) const {
  const double t = tile_ * map_->resolution;
  if (radius <= kDilation * t) {
    const int tx = static_cast<int>(std::floor((x - map_->origin_x) / t)), ty = static_cast<int>(std::floor((y - map_->origin_y) / t));
    if (tx >= 0 && ty >= 0 && tx < tiles_x_ && ty < tiles_y_) return near_top_[static_cast<size_t>(ty) * tiles_x_ + tx];
  }
  return top_within(x, y, radius);
}

float TerrainIndex::top_near_coarse(double x, double y, double radius) const {
  const double t = kCoarse * tile_ * map_->resolution;
  const int x0 = std::max(0, static_cast<int>(std::floor((x - radius - map_->origin_x) / t)));
  const int x1 = std::min(coarse_x_ - 1, static_cast<int>(std::floor((x + radius - map_->origin_x) / t)));
  const int y0 = std::max(0, static_cast<int>(std::floor((y - radius - map_->origin_y) / t)));
  const int y1 = std::min(coarse_y_ - 1, static_cast<int>(std::floor((y + radius - map_->origin_y) / t)));
  float best = -std::numeric_limits<float>::infinity();
  for (int ty = y0; ty <= y1; ++ty)
    for (int tx = x0; tx <= x1; ++tx) best = std::max(best, coarse_top_[static_cast<size_t>(ty) * coarse_x_ + tx]);
  return best;
}

float TerrainIndex::top_within(double x, double y, double radius) const {
  const double t = tile_ * map_->resolution;
  const int x0 = std::max(0, static_cast<int>(std::floor((x - radius - map_->origin_x) / t)));
  const int x1 = std::min(tiles_x_ - 1, static_cast<int>(std::floor((x + radius - map_->origin_x) / t)));
  const int y0 = std::max(0, static_cast<int>(std::floor((y - radius - map_->origin_y) / t)));
  const int y1 = std::min(tiles_y_ - 1, static_cast<int>(std::floor((y + radius - map_->origin_y) / t)));
  float best = -std::numeric_limits<float>::infinity();
  for (int ty = y0; ty <= y1; ++ty)
    for (int tx = x0; tx <= x1; ++tx) best = std::max(best, tile_top_[static_cast<size_t>(ty) * tiles_x_ + tx]);
  return best;
}

namespace {

// Cell columns [ix0, ix1] of row iy whose centres lie in the rotated box (centre cx, cy; axes
// c, s; half sizes hx, hy): the intersection of the two slabs |c dx + s dy| <= hx and
// |-s dx + c dy| <= hy along the row. False when the row misses the box.
bool row_span(const TerrainMap& map, int iy, double cx, double cy, double c, double s, double hx, double hy, int& ix0, int& ix1) {
  const double dy = map.centre_y(iy) - cy;
  double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
  auto slab = [&](double a, double b, double h) {   // |a dx + b| <= h
    if (std::abs(a) < 1e-12) {
      if (std::abs(b) > h) lo = 1, hi = 0;
      return;
    }
    double u = (-h - b) / a, v = (h - b) / a;
    if (u > v) std::swap(u, v);
    lo = std::max(lo, u), hi = std::min(hi, v);
  };
  slab(c, s * dy, hx);
  slab(-s, c * dy, hy);
  if (!(lo <= hi)) return false;
  ix0 = std::max(0, static_cast<int>(std::ceil((cx + lo - map.origin_x) / map.resolution - 0.5)));
  ix1 = std::min(map.width - 1, static_cast<int>(std::floor((cx + hi - map.origin_x) / map.resolution - 0.5)));
  return ix0 <= ix1;
}

}  // namespace

FootprintSupport footprint_support(const TerrainMap& map, const Pose2& sole, Foot foot, const EngineLimits& limits,
                                   FootprintMargin grow, const TerrainIndex* index) {
  const double hx = 0.5 * limits.foot.length + grow.along, hy = 0.5 * limits.foot.width + grow.across;
  const double c = std::cos(sole.theta), s = std::sin(sole.theta);
  const Eigen::Vector2d in_sole = limits.foot.centre(foot);   // rotated here: the search's hot path
  const double cx = sole.x + c * in_sole.x() - s * in_sole.y(), cy = sole.y + s * in_sole.x() + c * in_sole.y();
  const double ex = std::abs(c) * hx + std::abs(s) * hy, ey = std::abs(s) * hx + std::abs(c) * hy;
  FootprintSupport out;
  out.top = -std::numeric_limits<double>::infinity();
  out.bottom = std::numeric_limits<double>::infinity();
  if (index)
    if (auto uniform = index->uniform_box(map.cell_x(cx - ex), map.cell_y(cy - ey), map.cell_x(cx + ex), map.cell_y(cy + ey)))
      return *uniform;   // no relief anywhere around the sole
  const int y0 = std::max(0, map.cell_y(cy - ey)), y1 = std::min(map.height - 1, map.cell_y(cy + ey));
  for (int iy = y0; iy <= y1; ++iy) {
    int ix0 = 0, ix1 = -1;
    if (!row_span(map, iy, cx, cy, c, s, hx, hy, ix0, ix1)) continue;
    if (index) {
      index->add_row_span(iy, ix0, ix1, out);
      continue;
    }
    for (int ix = ix0; ix <= ix1; ++ix) {
      const float h = map.at(ix, iy);
      if (std::isnan(h)) continue;   // unknown: free
      out.top = std::max(out.top, static_cast<double>(h));
      out.bottom = std::min(out.bottom, static_cast<double>(h));
      ++out.known;
    }
  }
  if (out.known == 0) out.top = out.bottom = std::numeric_limits<double>::quiet_NaN();
  return out;
}

}  // namespace humanav::footstep_planner
