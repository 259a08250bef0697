#include <humanav/mapping/projection.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace humanav::mapping {

namespace {
constexpr int kKeyOrigin = 32768;   // OctoMap's key of the voxel whose lower corner is 0 (tree_max_val)
int key_of(double coordinate, double res) { return static_cast<int>(std::floor(coordinate / res)) + kKeyOrigin; }
}  // namespace

std::optional<double> floor_top_below(const octomap::OcTree& map, double x, double y, double z_from, double z_to) {
  const double res = map.getResolution();
  for (double z = z_from; z >= z_to; z -= res) {
    octomap::OcTreeKey key;
    if (!map.coordToKeyChecked(x, y, z, key)) continue;
    const octomap::OcTreeNode* node = map.search(key);
    if (node && map.isNodeOccupied(node)) return map.keyToCoord(key).z() + 0.5 * res;
  }
  return std::nullopt;
}

ProjectedMap::ProjectedMap(const grid::Grid2D& extent, double voxel_resolution, const ProjectionOptions& options)
    : grid_(extent), res_(voxel_resolution), options_(options) {
  if (std::abs(extent.resolution - voxel_resolution) > 1e-9)
    throw std::invalid_argument("the grid's resolution must be the local map's");
  if (!(options.robot_height > options.floor_clearance) || options.floor_clearance < 0)
    throw std::invalid_argument("need robot_height > floor_clearance >= 0");
  first_x_key_ = key_of(extent.origin_x + 0.5 * res_, res_);
  first_y_key_ = key_of(extent.origin_y + 0.5 * res_, res_);
  std::fill(grid_.cells.begin(), grid_.cells.end(), grid::kUnknown);
  dirty_flag_.assign(grid_.cells.size(), 0);
}

void ProjectedMap::set_static_map(std::shared_ptr<const octomap::OcTree> static_map) { static_map_ = std::move(static_map); }

uint8_t ProjectedMap::encode(float log_odds) {
  const double p = 1.0 / (1.0 + std::exp(-static_cast<double>(log_odds)));
  return static_cast<uint8_t>(1 + std::lround(100.0 * p));
}

double ProjectedMap::band_bottom() const { return (first_z_key_ - kKeyOrigin + 0.5) * res_; }
double ProjectedMap::band_top() const { return (first_z_key_ + layers_ - 1 - kKeyOrigin + 0.5) * res_; }

bool ProjectedMap::set_floor(double floor_top, const octomap::OcTree& local, bool force) {
  // Layers: voxels whose centres lie in (floor + clearance, floor + robot_height] (4.4).
  const double lo = floor_top + options_.floor_clearance, hi = floor_top + options_.robot_height;
  const int first = static_cast<int>(std::floor(lo / res_ - 0.5 + 1e-6)) + 1 + kKeyOrigin;
  const int last = static_cast<int>(std::floor(hi / res_ - 0.5 + 1e-6)) + kKeyOrigin;
  const int layers = std::max(1, last - first + 1);
  if (!force && band_floor_ && first == first_z_key_ && layers == layers_) return false;
  band_floor_ = floor_top;
  first_z_key_ = first;
  layers_ = layers;
  const size_t n = grid_.cells.size() * static_cast<size_t>(layers_);
  local_.assign(n, 0);
  static_.assign(n, 0);
  fill_from_tree(local, local_);
  if (static_map_) fill_from_tree(*static_map_, static_);
  dirty_.clear();
  for (size_t c = 0; c < grid_.cells.size(); ++c) {
    dirty_flag_[c] = 1;
    dirty_.push_back(static_cast<uint32_t>(c));
  }
  return true;
}

void ProjectedMap::fill_from_tree(const octomap::OcTree& tree, std::vector<uint8_t>& band) const {
  // A voxel of `tree` counts when its centre lies in (floor + clearance, floor + robot_height]
  // (4.4; the floor filter of 4.1): those voxels span [A, B). Every leaf overlapping that slab is
  // rasterised onto the band voxels it overlaps, keeping the maximum occupancy (4.4). Works for
  // pruned leaves and for a tree of another resolution than the band's (the static map's).
  const double r = tree.getResolution(), eps = 1e-3;
  const double lo = *band_floor_ + options_.floor_clearance, hi = *band_floor_ + options_.robot_height;
  const double A = (std::floor(lo / r - 0.5 + 1e-6) + 1) * r, B = (std::floor(hi / r - 0.5 + 1e-6) + 1) * r;
  if (!(B > A)) return;
  const double x0 = grid_.origin_x, y0 = grid_.origin_y, z0 = band_bottom() - 0.5 * res_;
  const double x1 = x0 + grid_.width * res_, y1 = y0 + grid_.height * res_;
  const double m = eps * std::min(r, res_);
  const octomap::point3d bmin(static_cast<float>(x0 + m), static_cast<float>(y0 + m), static_cast<float>(A + m));
  const octomap::point3d bmax(static_cast<float>(x1 - m), static_cast<float>(y1 - m), static_cast<float>(B - m));
  // Band indices whose voxels overlap [a, b) along an axis starting at `origin`.
  auto range = [&](double a, double b, double origin, int count, int& from, int& to) {
    from = std::max(0, static_cast<int>(std::floor((a - origin) / res_ + eps)));
    to = std::min(count - 1, static_cast<int>(std::ceil((b - origin) / res_ - eps)) - 1);
  };
  for (auto it = tree.begin_leafs_bbx(bmin, bmax), end = tree.end_leafs_bbx(); it != end; ++it) {
    const double half = 0.5 * it.getSize();
    const octomap::point3d c = it.getCoordinate();
    const double za = std::max(c.z() - half, A), zb = std::min(c.z() + half, B);
    if (!(zb - za > m)) continue;
    int ix0, ix1, iy0, iy1, iz0, iz1;
    range(c.x() - half, c.x() + half, x0, grid_.width, ix0, ix1);
    range(c.y() - half, c.y() + half, y0, grid_.height, iy0, iy1);
    range(za, zb, z0, layers_, iz0, iz1);
    if (ix0 > ix1 || iy0 > iy1 || iz0 > iz1) continue;
    const uint8_t value = encode(it->getLogOdds());
    for (int iy = iy0; iy <= iy1; ++iy)
      for (int ix = ix0; ix <= ix1; ++ix) {
        uint8_t* column = band.data() + (static_cast<size_t>(iy) * grid_.width + ix) * layers_;
        for (int iz = iz0; iz <= iz1; ++iz) column[iz] = std::max(column[iz], value);
      }
  }
}

void ProjectedMap::on_local_voxel(const octomap::OcTreeKey& key, float log_odds) {
  if (!band_floor_) return;
  const int iz = static_cast<int>(key[2]) - first_z_key_;
  if (iz < 0 || iz >= layers_) return;
  const int ix = static_cast<int>(key[0]) - first_x_key_, iy = static_cast<int>(key[1]) - first_y_key_;
  if (ix < 0 || iy < 0 || ix >= grid_.width || iy >= grid_.height) return;
  const size_t cell = static_cast<size_t>(iy) * grid_.width + ix;
  local_[cell * layers_ + iz] = encode(log_odds);
  if (!dirty_flag_[cell]) {
    dirty_flag_[cell] = 1;
    dirty_.push_back(static_cast<uint32_t>(cell));
  }
}

void ProjectedMap::recompute(size_t cell) {
  // (4.4) the maximum occupancy over the column; local knowledge first, the static map elsewhere.
  const uint8_t* local = local_.data() + cell * layers_;
  const uint8_t* fixed = static_.data() + cell * layers_;
  uint8_t best = 0;
  for (int l = 0; l < layers_; ++l) best = std::max(best, local[l] ? local[l] : fixed[l]);
  grid_.cells[cell] = best == 0 ? grid::kUnknown : static_cast<int8_t>(best - 1);
}

const grid::Grid2D& ProjectedMap::update() {
  for (uint32_t cell : dirty_) {
    recompute(cell);
    dirty_flag_[cell] = 0;
  }
  dirty_.clear();
  return grid_;
}

}  // namespace humanav::mapping
