#include <humanav/heightmap/height_filter.hpp>
#include <humanav/process/cpu_time.hpp>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <limits>

namespace humanav::heightmap {
namespace {

using process::thread_cpu_seconds;

constexpr float kNone = std::numeric_limits<float>::quiet_NaN();

}  // namespace

std::string validate(const HeightFilterOptions& o) {
  if (!(o.resolution >= 0.001) || !(o.resolution <= 1.0)) return "resolution must be in [0.001, 1] m";
  if (!(o.sigma_per_square_metre > 0) || !(o.min_sigma > 0)) return "sigma_per_square_metre and min_sigma must be positive";
  if (!(o.drift_per_metre >= 0)) return "drift_per_metre must be >= 0";
  if (!(o.surface_gap >= 0)) return "surface_gap must be >= 0 (0: off)";
  if (!o.limit.allFinite() || !(o.limit[2] > o.limit[0]) || !(o.limit[3] > o.limit[1]))
    return "limit must be [xmin, ymin, xmax, ymax] with max > min";
  const double cells = (o.limit[2] - o.limit[0]) * (o.limit[3] - o.limit[1]) / (o.resolution * o.resolution);
  if (cells > 4e8) return "limit / resolution allow more than 4e8 cells (> 4.8 GB)";
  if (!(o.growth_step >= o.resolution)) return "growth_step must be at least the resolution";
  if (!(o.free_space_band >= 0)) return "free_space_band must be >= 0 (0: off)";
  if (!(o.free_space_margin > 0) || !(o.free_space_margin < o.free_space_band || o.free_space_band == 0))
    return "free_space_margin must be positive and below free_space_band";
  if (!(o.free_space_skip >= 0) || !(o.free_space_stride >= 1)) return "free_space_skip must be >= 0 and free_space_stride >= 1";
  return "";
}

HeightFilter::HeightFilter(const HeightFilterOptions& options) : options_(options) { grid_.resolution = options_.resolution; }

double HeightFilter::sigma_z(float range) const {
  return std::max(options_.min_sigma, options_.sigma_per_square_metre * static_cast<double>(range) * range);
}

void HeightFilter::grow_to(double xmin, double ymin, double xmax, double ymax) {
  const double step = options_.growth_step, r = options_.resolution;
  const auto& lim = options_.limit;
  // Whole growth steps on a lattice anchored at the limit's corner, clipped to the limit.
  auto down = [&](double v, double l) { return std::max(l, l + std::floor((v - l) / step) * step); };
  auto up = [&](double v, double l, double h) { return std::min(h, l + std::ceil((v - l) / step) * step); };
  if (grid_.width > 0) {
    xmin = std::min(xmin, grid_.origin_x);
    ymin = std::min(ymin, grid_.origin_y);
    xmax = std::max(xmax, grid_.origin_x + grid_.width * r);
    ymax = std::max(ymax, grid_.origin_y + grid_.height * r);
  }
  const double x0 = down(xmin, lim[0]), y0 = down(ymin, lim[1]);
  const double x1 = up(xmax, lim[0], lim[2]), y1 = up(ymax, lim[1], lim[3]);
  const int width = static_cast<int>(std::lround((x1 - x0) / r)), height = static_cast<int>(std::lround((y1 - y0) / r));
  const int dx = static_cast<int>(std::lround((grid_.origin_x - x0) / r)), dy = static_cast<int>(std::lround((grid_.origin_y - y0) / r));
  if (grid_.width > 0 && width == grid_.width && height == grid_.height && dx == 0 && dy == 0) return;
  grid::HeightGrid g = grid::HeightGrid::unknown(r, x0, y0, width, height);
  for (int y = 0; y < grid_.height; ++y) {
    std::copy_n(&grid_.heights[grid_.index(0, y)], grid_.width, &g.heights[g.index(dx, y + dy)]);
    std::copy_n(&grid_.variances[grid_.index(0, y)], grid_.width, &g.variances[g.index(dx, y + dy)]);
  }
  std::vector<float> walked(g.cells(), 0.f);
  for (int y = 0; y < grid_.height; ++y) std::copy_n(&walked_at_[grid_.index(0, y)], grid_.width, &walked[g.index(dx, y + dy)]);
  walked_at_ = std::move(walked);
  grid_ = std::move(g);
  scratch_.assign(grid_.cells(), kNone);
  scratch_range_.assign(grid_.cells(), 0.f);
  rebuild_tile_tops();
}

void HeightFilter::TileTops::reset(int width, int height) {
  nx = (width + size - 1) / size, ny = (height + size - 1) / size;
  top.assign(static_cast<size_t>(nx) * ny, -std::numeric_limits<float>::infinity());
}

float HeightFilter::TileTops::between(int x0, int y0, int x1, int y1) const {
  const int tx0 = std::min(x0, x1) / size, tx1 = std::max(x0, x1) / size;
  const int ty0 = std::min(y0, y1) / size, ty1 = std::max(y0, y1) / size;
  float t = -std::numeric_limits<float>::infinity();
  for (int ty = ty0; ty <= ty1; ++ty)
    for (int tx = tx0; tx <= tx1; ++tx) t = std::max(t, top[static_cast<size_t>(ty) * nx + tx]);
  return t;
}

void HeightFilter::rebuild_tile_tops() {
  fine_.reset(grid_.width, grid_.height);
  coarse_.reset(grid_.width, grid_.height);
  for (size_t c = 0; c < grid_.cells(); ++c)
    if (grid_.known(c)) raise_tile_top(c);
}

void HeightFilter::raise_tile_top(size_t cell) {
  const int x = static_cast<int>(cell % grid_.width), y = static_cast<int>(cell / grid_.width);
  fine_.raise(x, y, grid_.heights[cell]);
  coarse_.raise(x, y, grid_.heights[cell]);
}

std::optional<float> HeightFilter::tile_top_between(const TileTops& tiles, float x0, float y0, float x1, float y1) const {
  const int cx0 = grid_.column_of(x0), cy0 = grid_.row_of(y0), cx1 = grid_.column_of(x1), cy1 = grid_.row_of(y1);
  if (!grid_.contains(cx0, cy0) || !grid_.contains(cx1, cy1)) return std::nullopt;
  return tiles.between(cx0, cy0, cx1, cy1);
}

/// +1: z is a surface above the belief N(h, var_h), -1: below it, 0: the same surface (surface_gap).
int HeightFilter::other_surface(double h, double var_h, double z, double var_z) const {
  if (options_.surface_gap <= 0) return 0;
  const double gap = std::max(options_.surface_gap, 3 * std::sqrt(var_h + var_z));
  return z > h + gap ? 1 : z < h - gap ? -1 : 0;
}

// inline: both run per ray run; out of line they cost 3 % of an update (drift bench seed 1).
inline bool HeightFilter::passes_over(const TileTops& tiles, const Ray& ray, float t0, float t1) const {
  const auto top = tile_top_between(tiles, ray.x_at(t0), ray.y_at(t0), ray.x_at(t1), ray.y_at(t1));
  return top && *top < std::min(ray.z_at(t0), ray.z_at(t1)) + static_cast<float>(options_.free_space_margin);
}

inline bool HeightFilter::clear_cells_under(const Ray& ray, float t, int cells, InsertStats& s) {
  const float step = static_cast<float>(options_.resolution);
  const float band = static_cast<float>(options_.free_space_band), margin = static_cast<float>(options_.free_space_margin);
  for (int k = 0; k < cells; ++k) {
    const float tk = t + static_cast<float>(k) * step;
    if (!(tk < ray.length)) break;
    const float zk = ray.z_at(tk);
    if (zk + margin >= highest_) break;
    const int cx = grid_.column_of(ray.x_at(tk)), cy = grid_.row_of(ray.y_at(tk));
    if (!grid_.contains(cx, cy)) return false;
    const size_t c = grid_.index(cx, cy);
    if (!grid_.known(c)) continue;
    const float below = grid_.heights[c] - zk;
    if (below < band && below > std::max(margin, 3 * std::sqrt(grid_.variances[c]))) {
      grid_.heights[c] = kNone;
      grid_.variances[c] = kNone;
      --known_;
      ++s.cells_cleared;
    }
  }
  return true;
}

// Walks every free_space_stride-th ray back from its point toward its camera while it is low
// enough to pass under a known surface, and clears the cells it passes under (free_space_band,
// height_filter.hpp): in runs of half a coarse tile, then of half a fine tile, a run whose tiles
// hold nothing margin above the ray's lowest point in it is passed in one test; the others are
// walked cell by cell, and the ray stops where it leaves the grid.
void HeightFilter::clear_free_space(const pcl::PointCloud<pcl::PointXYZ>& points, const std::vector<char>& usable,
                                    const Viewpoints& from, InsertStats& s) {
  const float step = static_cast<float>(options_.resolution), skip = static_cast<float>(options_.free_space_skip);
  const float margin = static_cast<float>(options_.free_space_margin);
  constexpr int kRun = kTile / 2, kCoarseRun = kCoarseTile / 2;
  for (size_t i = 0; i < points.size(); i += static_cast<size_t>(options_.free_space_stride)) {
    if (!usable[i]) continue;
    const Eigen::Vector3f p = points[i].getVector3fMap(), d = from.of(i) - p;
    const float horizontal = d.head<2>().norm();
    if (!(horizontal > skip)) continue;
    const Ray ray{p, d.head<2>() / horizontal, d.z() / horizontal, horizontal};
    bool on_grid = true;
    for (float t = skip; t < horizontal && on_grid;) {
      if (ray.z_at(t) + margin >= highest_) break;   // no known surface is that far above the ray
      const float t_coarse = t + kCoarseRun * step;
      if (passes_over(coarse_, ray, t, std::min(t_coarse - step, horizontal))) {
        t = t_coarse;
        continue;
      }
      for (; t < std::min(t_coarse, horizontal) && on_grid; t += kRun * step) {
        if (ray.z_at(t) + margin >= highest_) break;
        if (!passes_over(fine_, ray, t, std::min(t + (kRun - 1) * step, horizontal))) on_grid = clear_cells_under(ray, t, kRun, s);
      }
    }
  }
}

InsertStats HeightFilter::insert(const pcl::PointCloud<pcl::PointXYZ>& points, const std::vector<float>& ranges, double walked,
                                 const Viewpoints* from) {
  InsertStats s;
  const double t0 = thread_cpu_seconds();
  s.points = points.size();
  const auto& lim = options_.limit;
  // The extent of the usable points decides whether the grid grows.
  double xmin = INFINITY, ymin = INFINITY, xmax = -INFINITY, ymax = -INFINITY;
  std::vector<char> usable(points.size(), 0);
  for (size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) || i >= ranges.size() || !std::isfinite(ranges[i])) {
      ++s.not_finite;
      continue;
    }
    if (p.x < lim[0] || p.y < lim[1] || p.x >= lim[2] || p.y >= lim[3]) {
      ++s.outside_limit;
      continue;
    }
    usable[i] = 1;
    xmin = std::min<double>(xmin, p.x), xmax = std::max<double>(xmax, p.x);
    ymin = std::min<double>(ymin, p.y), ymax = std::max<double>(ymax, p.y);
  }
  if (xmin <= xmax) grow_to(xmin, ymin, xmax, ymax);
  if (from && options_.free_space_band > 0) clear_free_space(points, usable, *from, s);
  // z_c: the highest point per cell (5.2), remembered with its range for sigma_z.
  touched_.clear();
  for (size_t i = 0; i < points.size(); ++i) {
    if (!usable[i]) continue;
    const auto& p = points[i];
    const int cx = std::clamp(grid_.column_of(p.x), 0, grid_.width - 1), cy = std::clamp(grid_.row_of(p.y), 0, grid_.height - 1);
    const size_t c = grid_.index(cx, cy);
    if (std::isnan(scratch_[c])) touched_.push_back(c);
    if (std::isnan(scratch_[c]) || p.z > scratch_[c]) {
      scratch_[c] = p.z;
      scratch_range_[c] = ranges[i];
    }
    ++s.used;
  }
  for (size_t c : touched_) {
    const double z = scratch_[c], var_z = std::pow(sigma_z(scratch_range_[c]), 2);
    scratch_[c] = kNone;
    const double since = std::max(0.0, walked - static_cast<double>(walked_at_[c]));
    walked_at_[c] = static_cast<float>(walked);
    if (!grid_.known(c)) {
      grid_.heights[c] = static_cast<float>(z);
      grid_.variances[c] = static_cast<float>(var_z);
      highest_ = std::max(highest_, grid_.heights[c]);
      raise_tile_top(c);
      ++s.cells_new;
      ++known_;
      continue;
    }
    const double h = grid_.heights[c], var_c = grid_.variances[c] + std::pow(options_.drift_per_metre * since, 2);   // prediction
    if (const int side = other_surface(h, var_c, z, var_z); side > 0) {
      grid_.heights[c] = static_cast<float>(z);
      grid_.variances[c] = static_cast<float>(var_z);
      highest_ = std::max(highest_, grid_.heights[c]);
      raise_tile_top(c);
      ++s.cells_raised;
      continue;
    } else if (side < 0) {
      ++s.below_surface;
      continue;
    }
    grid_.heights[c] = static_cast<float>((var_z * h + var_c * z) / (var_c + var_z));   // (5.2)
    grid_.variances[c] = static_cast<float>(var_z * var_c / (var_c + var_z));          // (5.3)
    raise_tile_top(c);
  }
  s.cells_updated = touched_.size();
  s.seconds = thread_cpu_seconds() - t0;
  return s;
}

}  // namespace humanav::heightmap
