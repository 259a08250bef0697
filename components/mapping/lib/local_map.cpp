#include <humanav/mapping/local_map.hpp>

#include <algorithm>
#include <cmath>
#include <array>
#include <string>
#include <unordered_map>

namespace humanav::mapping {

namespace {

double probability(double log_odds) { return 1.0 / (1.0 + std::exp(-log_odds)); }

}  // namespace

/// One bit per voxel of the key box an insertion touches: marks beams' voxels without a hash set
/// (OctoMap's KeySet costs an allocation per key) and yields them in raster order, which keeps the
/// tree's nodes hot in the cache while they are updated.
class LocalMap::KeyBitmap {
 public:
  void reset(const octomap::OcTreeKey& lo, const octomap::OcTreeKey& hi) {
    lo_ = lo;
    for (int a = 0; a < 3; ++a) n_[a] = static_cast<size_t>(hi[a] - lo[a] + 1);
    const size_t bits = n_[0] * n_[1] * n_[2];
    free_.assign((bits + 63) / 64, 0);
    occupied_.assign(free_.size(), 0);
    ground_.assign(free_.size(), 0);
  }
  size_t index(const octomap::OcTreeKey& k) const {
    return (static_cast<size_t>(k[2] - lo_[2]) * n_[1] + static_cast<size_t>(k[1] - lo_[1])) * n_[0] +
           static_cast<size_t>(k[0] - lo_[0]);
  }
  static void set(std::vector<uint64_t>& bits, size_t i) { bits[i >> 6] |= uint64_t{1} << (i & 63); }
  static bool test(const std::vector<uint64_t>& bits, size_t i) { return (bits[i >> 6] >> (i & 63)) & 1; }
  octomap::OcTreeKey key(size_t i) const {
    const size_t x = i % n_[0], y = (i / n_[0]) % n_[1], z = i / (n_[0] * n_[1]);
    return octomap::OcTreeKey(static_cast<octomap::key_type>(lo_[0] + x), static_cast<octomap::key_type>(lo_[1] + y),
                              static_cast<octomap::key_type>(lo_[2] + z));
  }
  /// Calls fn(key, occupied) for every voxel to update: occupied endpoints, and beam voxels that
  /// are neither an occupied nor a ground endpoint (occupied wins, as in OctoMap's computeUpdate).
  template <class Fn>
  void for_each_update(Fn&& fn) const {
    for (size_t w = 0; w < free_.size(); ++w) {
      const uint64_t occ = occupied_[w];
      uint64_t any = occ | (free_[w] & ~ground_[w]);
      while (any) {
        const int b = __builtin_ctzll(any);
        any &= any - 1;
        fn(key(w * 64 + static_cast<size_t>(b)), (occ >> b) & 1);
      }
    }
  }
  std::vector<uint64_t> free_, occupied_, ground_;

 private:
  octomap::OcTreeKey lo_;
  size_t n_[3] = {0, 0, 0};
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
    : options_(options), tree_(std::make_unique<octomap::OcTree>(options.resolution)),
      bitmap_(std::make_unique<KeyBitmap>()), clamped_free_(std::make_unique<ClampedFree>()) {
  tree_->setProbHit(probability(options.l_occ));
  tree_->setProbMiss(probability(options.l_free));
  tree_->setClampingThresMin(options.clamp_min);
  tree_->setClampingThresMax(options.clamp_max);
}

LocalMap::~LocalMap() = default;

InsertStats LocalMap::insert(const pcl::PointCloud<pcl::PointXYZ>& cloud, const geometry::Pose3& map_from_camera,
                             double floor_z) {
  // Subsample an organized cloud by pixel_stride and move it into the map frame.
  const int stride = options_.pixel_stride;
  const Eigen::Matrix3f R = map_from_camera.linear().cast<float>();
  const Eigen::Vector3f t = map_from_camera.translation().cast<float>();
  pcl::PointCloud<pcl::PointXYZ> in_map;
  in_map.reserve(cloud.size() / static_cast<size_t>(stride * stride) + 1);
  auto add = [&](const pcl::PointXYZ& p) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return;
    const Eigen::Vector3f q = R * p.getVector3fMap() + t;
    in_map.emplace_back(q.x(), q.y(), q.z());
  };
  if (cloud.height > 1) {
    for (uint32_t v = 0; v < cloud.height; v += stride)
      for (uint32_t u = 0; u < cloud.width; u += stride) add(cloud.points[v * cloud.width + u]);
  } else {
    for (size_t i = 0; i < cloud.size(); i += static_cast<size_t>(stride)) add(cloud.points[i]);
  }
  in_map.width = static_cast<uint32_t>(in_map.size());
  in_map.height = 1;
  return insert_in_map(in_map, map_from_camera.translation(), floor_z);
}

InsertStats LocalMap::insert_in_map(const pcl::PointCloud<pcl::PointXYZ>& cloud, const Eigen::Vector3d& origin,
                                    double floor_z) {
  InsertStats stats;
  stats.points = cloud.size();
  if (cloud.empty()) return stats;

  // The ground plane (4.2, 4.3) fitted on every ground_fit_stride-th point (RANSAC's cost grows
  // with the candidates; a few thousand determine the plane as well), then every point within
  // the inlier distance of it and the height window is ground.
  pointcloud::GroundPlaneOptions g = options_.ground;
  g.expected_height = floor_z;
  pcl::PointCloud<pcl::PointXYZ> sample;
  const pcl::PointCloud<pcl::PointXYZ>* fit = &cloud;
  if (options_.ground_fit_stride > 1) {
    sample.reserve(cloud.size() / static_cast<size_t>(options_.ground_fit_stride) + 1);
    for (size_t i = 0; i < cloud.size(); i += static_cast<size_t>(options_.ground_fit_stride)) sample.push_back(cloud[i]);
    fit = &sample;
  }
  const pointcloud::GroundPlane ground = pointcloud::find_ground_plane(*fit, g);
  stats.ground_found = ground.found;
  auto on_ground = [&](const pcl::PointXYZ& p) {
    return ground.found && std::abs(p.z - g.expected_height) < g.height_window &&
           std::abs(ground.height_above(p)) < g.distance_threshold;
  };

  // Endpoint keys (beyond max_range: the beam's end at max_range, which is only cleared).
  const octomap::OcTree& tree = *tree_;
  const octomap::point3d sensor(static_cast<float>(origin.x()), static_cast<float>(origin.y()),
                                static_cast<float>(origin.z()));
  octomap::OcTreeKey origin_key;
  if (!tree.coordToKeyChecked(sensor, origin_key)) return stats;
  beams_.clear();
  beams_.reserve(cloud.size());
  octomap::OcTreeKey lo = origin_key, hi = origin_key;
  const float max_range = static_cast<float>(options_.max_range);
  for (const auto& p : cloud.points) {
    octomap::point3d e(p.x, p.y, p.z);
    const octomap::point3d d = e - sensor;
    const float range = static_cast<float>(d.norm());
    const bool hit = range <= max_range;
    if (!hit) e = sensor + d * (max_range / range);
    octomap::OcTreeKey k;
    if (!tree.coordToKeyChecked(e, k)) continue;
    const bool is_ground = hit && on_ground(p);
    stats.ground_points += is_ground;
    beams_.push_back({k, hit, is_ground});
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], k[a]), hi[a] = std::max(hi[a], k[a]);
  }

  // Beams through OctoMap's ray keys (computeRayKeys), one per endpoint voxel when discretize.
  KeyBitmap& bits = *bitmap_;
  bits.reset(lo, hi);
  for (const auto& b : beams_) {
    const size_t end = bits.index(b.end);
    if (options_.discretize && (KeyBitmap::test(bits.occupied_, end) || KeyBitmap::test(bits.ground_, end))) continue;
    if (b.hit) KeyBitmap::set(b.ground ? bits.ground_ : bits.occupied_, end);
    if (!tree.computeRayKeys(sensor, tree.keyToCoord(b.end), ray_)) continue;
    for (const auto& k : ray_) KeyBitmap::set(bits.free_, bits.index(k));
    if (!b.hit) KeyBitmap::set(bits.free_, end);
  }

  // (4.14) l(n | o_1:t) = l(n | o_1:t-1) + l(n | o_t) with l_occ / l_free of (4.15), clamped
  // (OctoMap's updateNode). Inner nodes are brought up to date before the tree is serialised.
  const float clamp_min_log = tree_->getClampingThresMinLog();
  bits.for_each_update([&](const octomap::OcTreeKey& key, bool occupied) {
    ++(occupied ? stats.occupied_voxels : stats.free_voxels);
    if (!occupied && options_.skip_clamped_free && clamped_free_->test(key)) {
      ++stats.clamped_free_skipped;
      return;
    }
    const octomap::OcTreeNode* n = tree_->updateNode(key, occupied, true);
    if (!n) return;
    clamped_free_->set(key, n->getLogOdds() <= clamp_min_log);
    if (observer_) observer_(key, n->getLogOdds());
  });
  inner_stale_ = true;
  return stats;
}

void LocalMap::finish_updates() {
  if (!inner_stale_) return;
  tree_->updateInnerOccupancy();
  tree_->prune();
  inner_stale_ = false;
}

}  // namespace humanav::mapping
