// Dense bricked distance grid of a static OctoMap and its ray caster (layout and semantics in
// ray_cast_map.hpp).
//
// Why hand-written: octomap's castRay searches the tree for every voxel it crosses (about 16
// pointer hops each) and cannot skip empty space; octomap's DynamicEDT3D is not packaged for
// Debian 12 (and keeps ~30 bytes per voxel for incremental updates we do not need on a static
// map). The exact separable EDT is a few lines.

#include <humanav/localization/ray_cast_map.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace humanav::localization {
namespace {

constexpr float kSqrt3 = 1.7320508f;
constexpr float kHalfSqrt3 = 0.8660254f;

/// 1D squared Euclidean distance transform (Felzenszwalb and Huttenlocher 2012, "Distance
/// Transforms of Sampled Functions", Alg. 1): d[q] = min_p (q - p)^2 + f[p].
void squared_edt_1d(const float* f, int n, float* d, int* v, float* z) {
  int k = 0;
  v[0] = 0;
  z[0] = -std::numeric_limits<float>::infinity();
  z[1] = std::numeric_limits<float>::infinity();
  for (int q = 1; q < n; ++q) {
    float s;
    for (;;) {
      const int p = v[k];
      s = ((f[q] + static_cast<float>(q) * q) - (f[p] + static_cast<float>(p) * p)) / (2.0f * static_cast<float>(q - p));
      if (s > z[k]) break;
      --k;
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = std::numeric_limits<float>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < static_cast<float>(q)) ++k;
    const float dq = static_cast<float>(q - v[k]);
    d[q] = dq * dq + f[v[k]];
  }
}

}  // namespace

void RayCastMap::Free::operator()(uint8_t* p) const { std::free(p); }

RayCastMap::RayCastMap(const octomap::OcTree& tree, size_t max_voxels) : resolution_(tree.getResolution()) {
  // Bounding box of the occupied leaves in finest-level keys: nothing outside it is occupied, so
  // rays leaving it miss (castRay with ignoreUnknown walks on through free or unknown space).
  const int max_depth = static_cast<int>(tree.getTreeDepth());
  int lo[3] = {INT32_MAX, INT32_MAX, INT32_MAX}, hi[3] = {INT32_MIN, INT32_MIN, INT32_MIN};
  struct Leaf {
    int key[3];
    int size;
  };
  std::vector<Leaf> leaves;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const int size = 1 << (max_depth - static_cast<int>(it.getDepth()));
    const double half = 0.5 * it.getSize();
    octomap::OcTreeKey first;
    const octomap::point3d c = it.getCoordinate();
    // the corner voxel's centre: half a finest voxel inside the node's lower corner
    if (!tree.coordToKeyChecked(c.x() - half + 0.5 * resolution_, c.y() - half + 0.5 * resolution_,
                                c.z() - half + 0.5 * resolution_, first))
      continue;
    Leaf leaf{{first[0], first[1], first[2]}, size};
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], leaf.key[a]);
      hi[a] = std::max(hi[a], leaf.key[a] + size - 1);
    }
    leaves.push_back(leaf);
  }
  if (leaves.empty()) throw std::invalid_argument("the OctoMap has no occupied voxels");
  nx_ = hi[0] - lo[0] + 1;
  ny_ = hi[1] - lo[1] + 1;
  nz_ = hi[2] - lo[2] + 1;
  nbx_ = (static_cast<size_t>(nx_) + 3) / 4;
  nby_ = (static_cast<size_t>(ny_) + 3) / 4;
  nbz_ = (static_cast<size_t>(nz_) + 3) / 4;
  cell_count_ = nbx_ * nby_ * nbz_ * 64;
  if (cell_count_ > max_voxels)
    throw std::invalid_argument("the OctoMap's occupied extent needs " + std::to_string(cell_count_) +
                                " voxels for the ray-casting grid, more than the limit of " + std::to_string(max_voxels));
  const octomap::point3d first_centre = tree.keyToCoord(octomap::OcTreeKey(lo[0], lo[1], lo[2]));
  origin_ = Eigen::Vector3d(first_centre.x(), first_centre.y(), first_centre.z()) - Eigen::Vector3d::Constant(0.5 * resolution_);
  inv_resolution_ = static_cast<float>(1.0 / resolution_);
  for (int a = 0; a < 3; ++a) origin_f_[a] = static_cast<float>(origin_[a]);

  // Occupancy in x-fastest order, as squared-distance seeds: 0 occupied, "far" elsewhere. "Far"
  // is finite and above 255^2 so that floats stay exact integers (clamped to 255 voxels below).
  const size_t n = static_cast<size_t>(nx_) * ny_ * nz_;
  constexpr float kFar = 1.0e6f;
  std::vector<float> sq(n, kFar);
  auto linear = [&](int x, int y, int z) { return (static_cast<size_t>(z) * ny_ + y) * nx_ + x; };
  for (const auto& leaf : leaves) {
    const int x0 = leaf.key[0] - lo[0], y0 = leaf.key[1] - lo[1], z0 = leaf.key[2] - lo[2];
    for (int z = z0; z < z0 + leaf.size; ++z)
      for (int y = y0; y < y0 + leaf.size; ++y)
        for (int x = x0; x < x0 + leaf.size; ++x) sq[linear(x, y, z)] = 0.0f;
  }
  occupied_count_ = static_cast<size_t>(std::count(sq.begin(), sq.end(), 0.0f));

  // Separable exact EDT: x rows, then y columns, then z columns.
  const int longest = std::max({nx_, ny_, nz_});
  std::vector<float> f(longest), d(longest), zbuf(longest + 1);
  std::vector<int> v(longest);
  auto pass = [&](int len, size_t stride, auto&& starts) {
    for (size_t s : starts) {
      for (int i = 0; i < len; ++i) f[i] = sq[s + i * stride];
      squared_edt_1d(f.data(), len, d.data(), v.data(), zbuf.data());
      for (int i = 0; i < len; ++i) sq[s + i * stride] = d[i];
    }
  };
  std::vector<size_t> starts;
  starts.reserve(n / std::max(1, std::min({nx_, ny_, nz_})));
  for (int z = 0; z < nz_; ++z)
    for (int y = 0; y < ny_; ++y) starts.push_back(linear(0, y, z));
  pass(nx_, 1, starts);
  starts.clear();
  for (int z = 0; z < nz_; ++z)
    for (int x = 0; x < nx_; ++x) starts.push_back(linear(x, 0, z));
  pass(ny_, static_cast<size_t>(nx_), starts);
  starts.clear();
  for (int y = 0; y < ny_; ++y)
    for (int x = 0; x < nx_; ++x) starts.push_back(linear(x, y, 0));
  pass(nz_, static_cast<size_t>(nx_) * ny_, starts);

  // Bricked bytes. Padding voxels of partial bricks are never read (inside() guards every read).
  cells_.reset(static_cast<uint8_t*>(std::aligned_alloc(64, cell_count_)));
  if (!cells_) throw std::bad_alloc();
  std::fill_n(cells_.get(), cell_count_, uint8_t{255});
  for (int z = 0; z < nz_; ++z)
    for (int y = 0; y < ny_; ++y)
      for (int x = 0; x < nx_; ++x) {
        const float s = sq[linear(x, y, z)];
        const int dist = s >= 65025.0f ? 255 : static_cast<int>(std::sqrt(static_cast<double>(s)));
        cells_.get()[index(x, y, z)] = static_cast<uint8_t>(dist);
      }
}

bool RayCastMap::voxel_of(const Eigen::Vector3d& p, int& ix, int& iy, int& iz) const {
  const Eigen::Vector3d g = (p - origin_) / resolution_;
  if (!g.allFinite()) return false;
  ix = static_cast<int>(std::floor(g.x()));
  iy = static_cast<int>(std::floor(g.y()));
  iz = static_cast<int>(std::floor(g.z()));
  return inside(ix, iy, iz);
}

bool RayCastMap::occupied(const Eigen::Vector3d& p) const {
  int ix, iy, iz;
  return voxel_of(p, ix, iy, iz) && cell(ix, iy, iz) == 0;
}

std::optional<double> RayCastMap::clearance(const Eigen::Vector3d& p) const {
  int ix, iy, iz;
  if (!voxel_of(p, ix, iy, iz)) return std::nullopt;
  return cell(ix, iy, iz) * resolution_;
}

std::optional<double> RayCastMap::floor_below(const Eigen::Vector3d& p, double min_depth) const {
  const Eigen::Vector3d q(p.x(), p.y(), p.z() - min_depth);
  const Eigen::Vector3d g = (q - origin_) / resolution_;
  if (!g.allFinite()) return std::nullopt;
  const int ix = static_cast<int>(std::floor(g.x())), iy = static_cast<int>(std::floor(g.y()));
  int iz = std::min(static_cast<int>(std::floor(g.z())), nz_ - 1);
  if (static_cast<unsigned>(ix) >= static_cast<unsigned>(nx_) || static_cast<unsigned>(iy) >= static_cast<unsigned>(ny_))
    return std::nullopt;
  for (; iz >= 0; --iz) {
    if (cell(ix, iy, iz) != 0) continue;
    const bool free_above = iz + 1 >= nz_ || cell(ix, iy, iz + 1) != 0;
    if (free_above) return origin_.z() + (iz + 0.5) * resolution_;
  }
  return std::nullopt;
}

std::vector<double> RayCastMap::floor_levels(double x, double y, double headroom) const {
  std::vector<double> out;
  const int ix = static_cast<int>(std::floor((x - origin_.x()) / resolution_));
  const int iy = static_cast<int>(std::floor((y - origin_.y()) / resolution_));
  if (!(std::isfinite(x) && std::isfinite(y)) || !inside(ix, iy, 0)) return out;
  const int need = static_cast<int>(std::ceil(headroom / resolution_));
  for (int iz = 0; iz < nz_; ++iz) {
    if (cell(ix, iy, iz) != 0) continue;
    int free = 0;
    while (free < need && iz + 1 + free < nz_ && cell(ix, iy, iz + 1 + free) != 0) ++free;
    if (free >= need || iz + 1 + free >= nz_) out.push_back(origin_.z() + (iz + 0.5) * resolution_);
  }
  return out;
}

void RayCastMap::free_space(const float origin[3], const float direction[3], float max_range, FreeSpace& out) const {
  out.n = 0;
  const float ox = (origin[0] - origin_f_[0]) * inv_resolution_, oy = (origin[1] - origin_f_[1]) * inv_resolution_,
              oz = (origin[2] - origin_f_[2]) * inv_resolution_;
  const float tmax = max_range * inv_resolution_;
  if (!(tmax > 0) || !(std::isfinite(ox) && std::isfinite(oy) && std::isfinite(oz))) return;
  float t = 0;
  int ix = static_cast<int>(std::floor(ox)), iy = static_cast<int>(std::floor(oy)), iz = static_cast<int>(std::floor(oz));
  while (out.n < FreeSpace::kMax && inside(ix, iy, iz) && t - kHalfSqrt3 <= tmax) {
    const float r = static_cast<float>(cell(ix, iy, iz)) - kSqrt3;   // as in cast(): free ball around the point
    if (r <= 0) return;
    out.t[out.n] = t;
    out.r[out.n] = r;
    ++out.n;
    t += r;
    ix = static_cast<int>(std::floor(ox + t * direction[0]));
    iy = static_cast<int>(std::floor(oy + t * direction[1]));
    iz = static_cast<int>(std::floor(oz + t * direction[2]));
  }
}

float RayCastMap::known_free(const FreeSpace& f, float offset, float spread) const {
  const float a = offset * inv_resolution_;
  float covered = 0;
  for (int j = 0; j < f.n; ++j) {
    const float r = f.r[j] - (a + spread * f.t[j]);   // the ball shrunk by the distance bound
    if (r <= 0 || f.t[j] - r > covered) break;         // a gap: nothing known beyond
    covered = std::max(covered, f.t[j] + r);
  }
  return covered > 0 ? 0.999f * covered * static_cast<float>(resolution_) : 0.0f;
}

float RayCastMap::cast(const float origin[3], const float direction[3], float max_range) const {
  return cast_from(origin, direction, max_range, 0.0f);
}

float RayCastMap::cast_from(const float origin[3], const float direction[3], float max_range, float free_until) const {
  // Grid coordinates: voxel units, voxel (i, j, k) spans [i, i + 1) x [j, j + 1) x [k, k + 1).
  const float ox = (origin[0] - origin_f_[0]) * inv_resolution_;
  const float oy = (origin[1] - origin_f_[1]) * inv_resolution_;
  const float oz = (origin[2] - origin_f_[2]) * inv_resolution_;
  const float dx = direction[0], dy = direction[1], dz = direction[2];
  const float tmax = max_range * inv_resolution_;
  const float tmax_sq = tmax * tmax;
  if (!(tmax > 0) || !(std::isfinite(ox) && std::isfinite(oy) && std::isfinite(oz))) return kMiss;

  float t = 0;
  bool at_origin = true;   // castRay tests the origin's voxel without the range test
  int ix = static_cast<int>(std::floor(ox)), iy = static_cast<int>(std::floor(oy)), iz = static_cast<int>(std::floor(oz));
  if (free_until > 0 && inside(ix, iy, iz)) {
    // nothing occupied up to free_until (known_free): continue from there
    t = free_until * inv_resolution_;
    if (t - kHalfSqrt3 > tmax) return kMiss;
    ix = static_cast<int>(std::floor(ox + t * dx));
    iy = static_cast<int>(std::floor(oy + t * dy));
    iz = static_cast<int>(std::floor(oz + t * dz));
    if (!inside(ix, iy, iz)) return kMiss;
    at_origin = false;
  } else if (!inside(ix, iy, iz)) {
    // Outside the occupied extent: castRay walks through the free or unknown space out there; we
    // jump to where the ray enters the grid's box (slab test), if it does within range.
    float t0 = 0, t1 = tmax + kHalfSqrt3;
    const float o[3] = {ox, oy, oz}, dir[3] = {dx, dy, dz};
    const int n[3] = {nx_, ny_, nz_};
    for (int a = 0; a < 3; ++a) {
      if (dir[a] == 0.0f) {
        if (o[a] < 0 || o[a] >= static_cast<float>(n[a])) return kMiss;
        continue;
      }
      float ta = (0.0f - o[a]) / dir[a], tb = (static_cast<float>(n[a]) - o[a]) / dir[a];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
    }
    if (t0 >= t1) return kMiss;
    t = t0 + 1e-4f;
    at_origin = false;
    ix = std::clamp(static_cast<int>(std::floor(ox + t * dx)), 0, nx_ - 1);
    iy = std::clamp(static_cast<int>(std::floor(oy + t * dy)), 0, ny_ - 1);
    iz = std::clamp(static_cast<int>(std::floor(oz + t * dz)), 0, nz_ - 1);
  }

  // 1. Empty-space skipping: a step of D - sqrt(3) cannot touch an occupied voxel's box.
  for (uint8_t D = cell(ix, iy, iz); D >= 3; D = cell(ix, iy, iz)) {
    t += static_cast<float>(D) - kSqrt3;
    if (t - kHalfSqrt3 > tmax) return kMiss;   // every voxel from here on has its centre beyond range
    ix = static_cast<int>(std::floor(ox + t * dx));
    iy = static_cast<int>(std::floor(oy + t * dy));
    iz = static_cast<int>(std::floor(oz + t * dz));
    if (!inside(ix, iy, iz)) return kMiss;     // left the box, which is convex: nothing more to hit
    at_origin = false;
  }

  // 2. Amanatides-Woo voxel walk (as castRay), boundaries measured from the true origin.
  const int sx = dx > 0 ? 1 : (dx < 0 ? -1 : 0), sy = dy > 0 ? 1 : (dy < 0 ? -1 : 0), sz = dz > 0 ? 1 : (dz < 0 ? -1 : 0);
  constexpr float kInf = std::numeric_limits<float>::infinity();
  const float tdx = sx ? static_cast<float>(sx) / dx : kInf, tdy = sy ? static_cast<float>(sy) / dy : kInf,
              tdz = sz ? static_cast<float>(sz) / dz : kInf;
  float tmx = sx ? (static_cast<float>(ix + (sx > 0)) - ox) / dx : kInf;
  float tmy = sy ? (static_cast<float>(iy + (sy > 0)) - oy) / dy : kInf;
  float tmz = sz ? (static_cast<float>(iz + (sz > 0)) - oz) / dz : kInf;
  auto centre_sq = [&] {
    const float cx = static_cast<float>(ix) + 0.5f - ox, cy = static_cast<float>(iy) + 0.5f - oy, cz = static_cast<float>(iz) + 0.5f - oz;
    return cx * cx + cy * cy + cz * cz;
  };
  if (at_origin) {
    if (cell(ix, iy, iz) == 0) return std::sqrt(centre_sq()) * static_cast<float>(resolution_);
  } else {
    const float c2 = centre_sq();
    if (c2 > tmax_sq) return kMiss;
    if (cell(ix, iy, iz) == 0) return std::sqrt(c2) * static_cast<float>(resolution_);
  }
  for (;;) {
    float t_entry;   // ray parameter where it enters the next voxel
    if (tmx < tmy) {
      if (tmx < tmz) {
        t_entry = tmx;
        ix += sx;
        tmx += tdx;
      } else {
        t_entry = tmz;
        iz += sz;
        tmz += tdz;
      }
    } else {
      if (tmy < tmz) {
        t_entry = tmy;
        iy += sy;
        tmy += tdy;
      } else {
        t_entry = tmz;
        iz += sz;
        tmz += tdz;
      }
    }
    if (!inside(ix, iy, iz)) return kMiss;
    // The centre is within sqrt(3) of the entry point: the exact range test only near the limit.
    const bool near_limit = t_entry + kSqrt3 >= tmax;
    if (near_limit && centre_sq() > tmax_sq) return kMiss;
    if (cell(ix, iy, iz) == 0) return std::sqrt(centre_sq()) * static_cast<float>(resolution_);
  }
}

}  // namespace humanav::localization
