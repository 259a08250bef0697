#include <humanav/mapping/local_map.hpp>
#include <humanav/process/cpu_time.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <ctime>
#include <limits>
#include <string>
#include <unordered_map>

namespace humanav::mapping {

namespace {

double probability(double log_odds) { return 1.0 / (1.0 + std::exp(-log_odds)); }

using process::thread_cpu_ms;

uint64_t pack(const octomap::OcTreeKey& k) {
  return (static_cast<uint64_t>(k[0]) << 32) | (static_cast<uint64_t>(k[1]) << 16) | k[2];
}
octomap::OcTreeKey unpack(uint64_t p) {
  return octomap::OcTreeKey(static_cast<octomap::key_type>(p >> 32), static_cast<octomap::key_type>(p >> 16),
                            static_cast<octomap::key_type>(p));
}

/// Bits 0..3 of v moved to bits 0, 3, 6, 9 (one axis of a 12-bit Morton code).
constexpr unsigned spread(unsigned v) { return (v & 1) | (v & 2) << 2 | (v & 4) << 4 | (v & 8) << 6; }

}  // namespace

/// The local OcTree with OctoMap's updateNode(key, log_odds, lazy_eval = true) split in two:
/// find_leaf descends from the deepest node the key shares with the previous key's path (the
/// keys come in Z-order, so siblings share all but the last level) instead of from the root,
/// twice (search, then updateNodeRecurs), creating and expanding nodes as updateNodeRecurs does
/// but without reading the leaf; update_leaf then applies the clamped log odds. Done for a batch
/// of keys with the leaves prefetched in between, the leaves' cache misses overlap instead of
/// adding up (a leaf is a separate allocation, far from its neighbours in memory). Same result:
/// the early return at the clamp (also at a pruned node), expansion of pruned nodes, creation of
/// missing children; inner nodes are left for updateInnerOccupancy.
class LocalMap::Tree : public octomap::OcTree {
 public:
  using octomap::OcTree::OcTree;

  /// Call before a series of find_leaf calls (pruning may have deleted the remembered path).
  void forget_path() { path_depth_ = -1; }

  /// The leaf of `key` (created if missing), or the pruned node above it when that one already
  /// sits at the clamp for this update (then `unchanged`: OctoMap returns early there).
  octomap::OcTreeNode* find_leaf(const octomap::OcTreeKey& key, float log_odds_update, bool& unchanged) {
    int depth = std::min(shared_depth(key), path_depth_);
    bool created = false;
    unchanged = false;
    if (depth < 0) {
      if (!root) {
        root = new octomap::OcTreeNode();
        ++tree_size;
        created = true;
      }
      path_[0] = root;
      depth = 0;
    }
    octomap::OcTreeNode* node = path_[depth];
    last_key_ = key;
    for (; depth < kDepth; ++depth) {
      const unsigned pos = octomap::computeChildIdx(key, kDepth - 1 - depth);
      if (!nodeChildExists(node, pos)) {
        if (!nodeHasChildren(node) && !created) {   // a pruned node: OctoMap's search() ends here
          if (at_clamp(node, log_odds_update)) {
            path_depth_ = depth;
            unchanged = true;
            return node;
          }
          expandNode(node);
          created = false;
        } else {
          createNodeChild(node, pos);
          created = true;
        }
      } else {
        created = false;
      }
      node = getNodeChild(node, pos);
      path_[depth + 1] = node;
    }
    path_depth_ = kDepth;
    return node;
  }

  /// The leaf's part of updateNode: unchanged at the clamp, else the clamped sum (a new leaf,
  /// at log odds 0, is never at the clamp).
  void update_leaf(octomap::OcTreeNode* leaf, float log_odds_update) const {
    if (!at_clamp(leaf, log_odds_update)) updateNodeLogOdds(leaf, log_odds_update);
  }

 private:
  static constexpr int kDepth = 16;
  /// Depth of the deepest node on both the previous key's path and `key`'s (16: same leaf).
  int shared_depth(const octomap::OcTreeKey& key) const {
    const unsigned diff = (key[0] ^ last_key_[0]) | (key[1] ^ last_key_[1]) | (key[2] ^ last_key_[2]);
    if (!diff) return kDepth;
    return kDepth - 1 - (31 - __builtin_clz(diff));
  }
  bool at_clamp(const octomap::OcTreeNode* n, float update) const {
    return (update >= 0 && n->getLogOdds() >= getClampingThresMaxLog()) ||
           (update <= 0 && n->getLogOdds() <= getClampingThresMinLog());
  }
  std::array<octomap::OcTreeNode*, kDepth + 1> path_{};
  int path_depth_ = -1;   // path_[0 .. path_depth_] are valid
  octomap::OcTreeKey last_key_;
};

/// One bit per voxel of the key box an insertion touches: marks beams' voxels without a hash set
/// (OctoMap's KeySet costs an allocation per key). Rays walk it in row order (a step is an index
/// increment); the voxels are handed out block by block (16^3, aligned to the octree) in Z-order
/// (Morton) inside a block, so the 8 children of a node come one after another and the tree's
/// path stays in the cache while they are updated (row order revisits every node in 4 separate
/// rows, a cache miss each time).
class LocalMap::KeyBitmap {
 public:
  /// The box [lo, hi] grown by two voxels on every side (room for a ray's rounding steps) and
  /// out to whole blocks.
  void reset(const octomap::OcTreeKey& lo, const octomap::OcTreeKey& hi) {
    for (int a = 0; a < 3; ++a) {
      lo_[a] = (static_cast<int>(lo[a]) - 2) & ~15;
      n_[a] = static_cast<size_t>(((static_cast<int>(hi[a]) + 2) | 15) - lo_[a] + 1);
    }
    stride_ = {1, static_cast<int64_t>(n_[0]), static_cast<int64_t>(n_[0] * n_[1])};
    const size_t words = n_[0] * n_[1] * n_[2] / 64;
    free_.assign(words, 0);
    occupied_.assign(words, 0);
    ground_.assign(words, 0);
  }
  size_t index(int x, int y, int z) const {
    return (static_cast<size_t>(z - lo_[2]) * n_[1] + static_cast<size_t>(y - lo_[1])) * n_[0] +
           static_cast<size_t>(x - lo_[0]);
  }
  size_t index(const octomap::OcTreeKey& k) const { return index(k[0], k[1], k[2]); }
  static void set(std::vector<uint64_t>& bits, size_t i) { bits[i >> 6] |= uint64_t{1} << (i & 63); }
  static bool test(const std::vector<uint64_t>& bits, size_t i) { return (bits[i >> 6] >> (i & 63)) & 1; }

  /// One ray of OctoMap's computeRayKeys(origin, end): the same 3D DDA (Amanatides & Woo) with
  /// the same floating point steps, walking bit indices instead of filling a KeyRay.
  struct Ray {
    double tx, ty, tz, dx, dy, dz;
    double length;
    int64_t sx, sy, sz;   // index steps
    size_t idx, end;
    int steps_left;       // the exact walk takes the keys' L1 distance; a rounding step or two more at most
  };
  /// Sets up `ray` and marks the origin voxel; false when the ray has no voxel to mark.
  bool start_ray(const octomap::OcTree& tree, const octomap::point3d& origin, const octomap::OcTreeKey& origin_key,
                 const octomap::point3d& end, Ray& ray) {
    octomap::OcTreeKey end_key;
    if (!tree.coordToKeyChecked(end, end_key) || origin_key == end_key) return false;
    ray.idx = index(origin_key);
    ray.end = index(end_key);
    set(free_, ray.idx);
    octomap::point3d direction = end - origin;
    ray.length = static_cast<float>(direction.norm());
    direction /= static_cast<float>(ray.length);
    double t_max[3], t_delta[3];
    int64_t idx_step[3];
    ray.steps_left = 2;
    for (int i = 0; i < 3; ++i) {
      const int step = direction(i) > 0.0 ? 1 : (direction(i) < 0.0 ? -1 : 0);
      idx_step[i] = step * stride_[i];
      ray.steps_left += std::abs(static_cast<int>(end_key[i]) - static_cast<int>(origin_key[i]));
      if (step != 0) {
        double border = tree.keyToCoord(origin_key[i]);
        border += static_cast<float>(step * tree.getResolution() * 0.5);
        t_max[i] = (border - origin(i)) / direction(i);
        t_delta[i] = tree.getResolution() / std::fabs(direction(i));
      } else {
        t_max[i] = std::numeric_limits<double>::max();
        t_delta[i] = 0;   // never added (OctoMap: DBL_MAX; the axis is never chosen)
      }
    }
    ray.tx = t_max[0], ray.ty = t_max[1], ray.tz = t_max[2];
    ray.dx = t_delta[0], ray.dy = t_delta[1], ray.dz = t_delta[2];
    ray.sx = idx_step[0], ray.sy = idx_step[1], ray.sz = idx_step[2];
    return true;
  }
  /// Walks `r` to its end: the axis with the smallest t advances (OctoMap's tie rule). The state
  /// is in locals (a copy) so that the bit stores cannot alias it and it stays in registers.
  void walk(Ray r) {
    uint64_t* bits = free_.data();
    double tx = r.tx, ty = r.ty, tz = r.tz;
    size_t idx = r.idx;
    for (int left = r.steps_left; left > 0; --left) {
      const bool x_lt_y = tx < ty;
      const bool cx = x_lt_y && tx < tz;
      const bool cy = !x_lt_y && ty < tz;
      if (cx) idx += static_cast<size_t>(r.sx), tx += r.dx;
      else if (cy) idx += static_cast<size_t>(r.sy), ty += r.dy;
      else idx += static_cast<size_t>(r.sz), tz += r.dz;
      if (idx == r.end || std::min(std::min(tx, ty), tz) > r.length) return;
      bits[idx >> 6] |= uint64_t{1} << (idx & 63);
    }
  }

  /// Calls fn(key, occupied) for every voxel to update: occupied endpoints, and beam voxels that
  /// are neither an occupied nor a ground endpoint (occupied wins, as in OctoMap's computeUpdate).
  /// `block_done()` after each block.
  template <class Fn, class BlockDone>
  void for_each_update(Fn&& fn, BlockDone&& block_done) const {
    for (size_t bz = 0; bz < n_[2] / 16; ++bz)
      for (size_t by = 0; by < n_[1] / 16; ++by)
        for (size_t bx = 0; bx < n_[0] / 16; ++bx) {
          std::array<uint64_t, 64> any{}, occ{};
          if (!to_morton(bx, by, bz, any, occ)) continue;
          const int x0 = lo_[0] + 16 * static_cast<int>(bx), y0 = lo_[1] + 16 * static_cast<int>(by),
                    z0 = lo_[2] + 16 * static_cast<int>(bz);
          for (unsigned w = 0; w < 64; ++w)
            for (uint64_t bits = any[w]; bits; bits &= bits - 1) {
              const unsigned b = static_cast<unsigned>(__builtin_ctzll(bits));
              const uint16_t xyz = kUnspread[w * 64 + b];
              fn(octomap::OcTreeKey(static_cast<octomap::key_type>(x0 + (xyz & 15)),
                                    static_cast<octomap::key_type>(y0 + ((xyz >> 4) & 15)),
                                    static_cast<octomap::key_type>(z0 + (xyz >> 8))),
                 (occ[w] >> b) & 1);
            }
          block_done();
        }
  }
  std::vector<uint64_t> free_, occupied_, ground_;

 private:
  /// Morton code -> x | y << 4 | z << 8 inside a block.
  static constexpr std::array<uint16_t, 4096> kUnspread = [] {
    std::array<uint16_t, 4096> t{};
    for (unsigned z = 0; z < 16; ++z)
      for (unsigned y = 0; y < 16; ++y)
        for (unsigned x = 0; x < 16; ++x) t[spread(x) | spread(y) << 1 | spread(z) << 2] = static_cast<uint16_t>(x | y << 4 | z << 8);
    return t;
  }();
  /// Block (bx, by, bz)'s voxels to update (any) and occupied ones in Morton order; false when none.
  bool to_morton(size_t bx, size_t by, size_t bz, std::array<uint64_t, 64>& any, std::array<uint64_t, 64>& occ) const {
    bool some = false;
    for (unsigned z = 0; z < 16; ++z)
      for (unsigned y = 0; y < 16; ++y) {
        // 16 voxels of a row: one aligned 16-bit piece of a word (rows and blocks start at multiples of 16).
        const size_t i = ((bz * 16 + z) * n_[1] + by * 16 + y) * n_[0] + bx * 16;
        const unsigned shift = static_cast<unsigned>(i & 63);
        const uint64_t o = occupied_[i >> 6], f = free_[i >> 6] & ~ground_[i >> 6];
        const unsigned row_occ = static_cast<unsigned>(o >> shift) & 0xFFFF;
        const unsigned row_any = row_occ | (static_cast<unsigned>(f >> shift) & 0xFFFF);
        if (!row_any) continue;
        some = true;
        const unsigned yz = spread(y) << 1 | spread(z) << 2;
        for (unsigned x = 0; x < 16; ++x) {
          if (!((row_any >> x) & 1)) continue;
          const unsigned m = spread(x) | yz;
          any[m >> 6] |= uint64_t{1} << (m & 63);
          occ[m >> 6] |= static_cast<uint64_t>((row_occ >> x) & 1) << (m & 63);
        }
      }
    return some;
  }
  int lo_[3] = {0, 0, 0};   // multiples of 16; the box may reach past the key range (never indexed there)
  size_t n_[3] = {0, 0, 0};  // multiples of 16
  std::array<int64_t, 3> stride_{};
};

/// The voxels whose log odds sit at the lower clamping bound. A free update cannot change them
/// (OctoMap's updateNode returns early for them too, after a lookup), so they are skipped without
/// touching the tree: most beam voxels of a walking robot are free space it has cleared before.
/// Bits in blocks of 16^3 voxels (512 bytes) in a hash map; the block of the previous key is
/// tried first (updates come in raster order). Exact: the map is the same with or without it.
class LocalMap::ClampedFree {
 public:
  bool test(const octomap::OcTreeKey& k) {
    const Block* b = find(k);
    return b && ((b->bits[bit(k) >> 6] >> (bit(k) & 63)) & 1);
  }
  void set(const octomap::OcTreeKey& k, bool clamped) {
    Block* b = find(k);
    if (!b) {
      if (!clamped) return;
      b = &blocks_[id(k)];
      last_id_ = id(k), last_ = b;
    }
    const uint64_t mask = uint64_t{1} << (bit(k) & 63);
    if (clamped) b->bits[bit(k) >> 6] |= mask;
    else b->bits[bit(k) >> 6] &= ~mask;
  }

 private:
  struct Block {
    std::array<uint64_t, 64> bits{};
  };
  static uint64_t id(const octomap::OcTreeKey& k) {
    return (static_cast<uint64_t>(k[0] >> 4) << 24) | (static_cast<uint64_t>(k[1] >> 4) << 12) | static_cast<uint64_t>(k[2] >> 4);
  }
  static unsigned bit(const octomap::OcTreeKey& k) { return ((k[2] & 15u) << 8) | ((k[1] & 15u) << 4) | (k[0] & 15u); }
  Block* find(const octomap::OcTreeKey& k) {
    const uint64_t i = id(k);
    if (last_ && i == last_id_) return last_;
    auto it = blocks_.find(i);
    if (it == blocks_.end()) return nullptr;
    last_id_ = i, last_ = &it->second;
    return last_;
  }
  std::unordered_map<uint64_t, Block> blocks_;   // node-based: block addresses stay valid
  uint64_t last_id_ = 0;
  Block* last_ = nullptr;
};

std::string validate(const LocalMapOptions& o) {
  if (!(o.resolution > 0)) return "resolution must be positive";
  if (!(o.l_occ > 0) || !(o.l_free < 0)) return "need l_occ > 0 > l_free (4.15)";
  if (!(o.clamp_min > 0 && o.clamp_min < 0.5 && o.clamp_max > 0.5 && o.clamp_max < 1))
    return "clamping thresholds must satisfy 0 < clamp_min < 0.5 < clamp_max < 1";
  if (!(o.max_range > 0)) return "max_range must be positive";
  if (o.pixel_stride < 1) return "pixel_stride must be >= 1";
  if (o.ground_fit_stride < 1) return "ground_fit_stride must be >= 1";
  return "";
}

LocalMap::LocalMap(const LocalMapOptions& options)
    : options_(options), tree_(std::make_unique<Tree>(options.resolution)),
      bitmap_(std::make_unique<KeyBitmap>()), clamped_free_(std::make_unique<ClampedFree>()) {
  tree_->setProbHit(probability(options.l_occ));
  tree_->setProbMiss(probability(options.l_free));
  tree_->setClampingThresMin(options.clamp_min);
  tree_->setClampingThresMax(options.clamp_max);
}

LocalMap::~LocalMap() = default;

const octomap::OcTree& LocalMap::tree() const { return *tree_; }

InsertStats LocalMap::insert(const pcl::PointCloud<pcl::PointXYZ>& cloud, const geometry::Pose3& map_from_camera,
                             double floor_z) {
  // Subsample an organized cloud by pixel_stride and move it into the map frame.
  const int stride = options_.pixel_stride;
  const Eigen::Matrix3f R = map_from_camera.linear().cast<float>();
  const Eigen::Vector3f t = map_from_camera.translation().cast<float>();
  in_map_.clear();
  in_map_.reserve(cloud.size() / static_cast<size_t>(stride * stride) + 1);
  auto add = [&](const pcl::PointXYZ& p) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return;
    const Eigen::Vector3f q = R * p.getVector3fMap() + t;
    in_map_.emplace_back(q.x(), q.y(), q.z());
  };
  if (cloud.height > 1) {
    for (uint32_t v = 0; v < cloud.height; v += stride)
      for (uint32_t u = 0; u < cloud.width; u += stride) add(cloud.points[v * cloud.width + u]);
  } else {
    for (size_t i = 0; i < cloud.size(); i += static_cast<size_t>(stride)) add(cloud.points[i]);
  }
  in_map_.width = static_cast<uint32_t>(in_map_.size());
  in_map_.height = 1;
  return insert_in_map(in_map_, map_from_camera.translation(), floor_z);
}

InsertStats LocalMap::insert_in_map(const pcl::PointCloud<pcl::PointXYZ>& cloud, const Eigen::Vector3d& origin,
                                    double floor_z) {
  InsertStats stats;
  stats.points = cloud.size();
  if (cloud.empty()) return stats;
  const octomap::point3d sensor(static_cast<float>(origin.x()), static_cast<float>(origin.y()),
                                static_cast<float>(origin.z()));
  octomap::OcTreeKey sensor_key;
  if (!tree_->coordToKeyChecked(sensor, sensor_key)) return stats;

  // The ground plane (4.2, 4.3) fitted on every ground_fit_stride-th point (RANSAC's cost grows
  // with the candidates; a few thousand determine the plane as well), then every point within
  // the inlier distance of it and the height window is ground.
  double t0 = thread_cpu_ms();
  pointcloud::GroundPlaneOptions g = options_.ground;
  g.expected_height = floor_z;
  const pcl::PointCloud<pcl::PointXYZ>* fit = &cloud;
  if (options_.ground_fit_stride > 1) {
    ground_sample_.clear();
    ground_sample_.reserve(cloud.size() / static_cast<size_t>(options_.ground_fit_stride) + 1);
    for (size_t i = 0; i < cloud.size(); i += static_cast<size_t>(options_.ground_fit_stride))
      ground_sample_.push_back(cloud[i]);
    fit = &ground_sample_;
  }
  const pointcloud::GroundPlane ground = pointcloud::find_ground_plane(*fit, g);
  stats.ground_found = ground.found;
  double t1 = thread_cpu_ms();
  stats.ground_ms = t1 - t0;

  collect_beams(cloud, sensor, ground, floor_z, stats);
  trace_beams(sensor, sensor_key, stats);
  t0 = thread_cpu_ms();
  stats.rays_ms = t0 - t1;
  update_voxels(stats);
  stats.update_ms = thread_cpu_ms() - t0;
  inner_stale_ = true;
  return stats;
}

/// The beams as OctoMap's insertPointCloud forms them (computeDiscreteUpdate, computeUpdate):
/// with discretize one per endpoint voxel, ending at its centre; a beam longer than max_range
/// ends there and only clears (its last voxel not included). Hits on the ground plane are marked
/// so their endpoint is not made occupied. Far beams are deduplicated by key here (sorted).
void LocalMap::collect_beams(const pcl::PointCloud<pcl::PointXYZ>& cloud, const octomap::point3d& sensor,
                             const pointcloud::GroundPlane& ground, double floor_z, InsertStats& stats) {
  const Tree& tree = *tree_;
  const double max_range = options_.max_range;
  const double window = options_.ground.height_window, inlier = options_.ground.distance_threshold;
  auto add_far = [&](const octomap::point3d& p) {
    const octomap::point3d end = sensor + (p - sensor).normalized() * static_cast<float>(max_range);
    octomap::OcTreeKey k;
    if (tree.coordToKeyChecked(end, k)) beams_.push_back({k, end, false, false});
  };
  beams_.clear();
  far_keys_.clear();
  for (const auto& p : cloud.points) {
    const octomap::point3d q(p.x, p.y, p.z);
    octomap::OcTreeKey k;
    if (!tree.coordToKeyChecked(q, k)) continue;
    const octomap::point3d end = options_.discretize ? octomap::point3d(tree.keyToCoord(k)) : q;
    if ((end - sensor).norm() > max_range) {
      if (options_.discretize) far_keys_.push_back(pack(k));
      else add_far(q);
      continue;
    }
    const bool is_ground =
        ground.found && std::abs(p.z - floor_z) < window && std::abs(ground.height_above(p)) < inlier;
    stats.ground_points += is_ground;
    beams_.push_back({k, end, true, is_ground});
  }
  std::sort(far_keys_.begin(), far_keys_.end());
  far_keys_.erase(std::unique(far_keys_.begin(), far_keys_.end()), far_keys_.end());
  for (uint64_t packed : far_keys_) add_far(tree.keyToCoord(unpack(packed)));
}

void LocalMap::trace_beams(const octomap::point3d& sensor, const octomap::OcTreeKey& sensor_key, InsertStats& stats) {
  octomap::OcTreeKey lo = sensor_key, hi = sensor_key;
  for (const auto& b : beams_)
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], b.end[a]), hi[a] = std::max(hi[a], b.end[a]);
  KeyBitmap& bits = *bitmap_;
  bits.reset(lo, hi);
  for (const auto& b : beams_) {
    if (b.hit) {
      const size_t end = bits.index(b.end);
      if (options_.discretize && (KeyBitmap::test(bits.occupied_, end) || KeyBitmap::test(bits.ground_, end))) continue;
      KeyBitmap::set(b.ground ? bits.ground_ : bits.occupied_, end);
    }
    ++stats.beams;
    KeyBitmap::Ray ray;
    if (bits.start_ray(*tree_, sensor, sensor_key, b.end_point, ray)) bits.walk(ray);
  }
}

/// (4.14) l(n | o_1:t) = l(n | o_1:t-1) + l(n | o_t) with l_occ / l_free of (4.15), clamped
/// (OctoMap's updateNode); each voxel once per cloud, a block of the bitmap at a time (find the
/// leaves, prefetch them, update them). Inner nodes are brought up to date before the tree is
/// serialised (finish_updates).
void LocalMap::update_voxels(InsertStats& stats) {
  const float clamp_min_log = tree_->getClampingThresMinLog();
  const float l_occ = tree_->getProbHitLog(), l_free = tree_->getProbMissLog();
  tree_->forget_path();
  auto flush = [&] {
    for (auto& u : batch_) {
      u.node = tree_->find_leaf(u.key, u.update, u.unchanged);
      __builtin_prefetch(u.node, 1);
    }
    for (const auto& u : batch_) {
      if (!u.unchanged) tree_->update_leaf(u.node, u.update);
      const float l = u.node->getLogOdds();
      clamped_free_->set(u.key, l <= clamp_min_log);
      if (observer_) observer_(u.key, l);
    }
    batch_.clear();
  };
  bitmap_->for_each_update(
      [&](const octomap::OcTreeKey& key, bool occupied) {
        ++(occupied ? stats.occupied_voxels : stats.free_voxels);
        if (!occupied && options_.skip_clamped_free && clamped_free_->test(key)) {
          ++stats.clamped_free_skipped;
          return;
        }
        batch_.push_back({key, occupied ? l_occ : l_free, nullptr, false});
      },
      flush);
}

void LocalMap::finish_updates() {
  if (!inner_stale_) return;
  tree_->updateInnerOccupancy();
  tree_->prune();
  inner_stale_ = false;
}

}  // namespace humanav::mapping
