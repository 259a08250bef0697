#include <humanav/footstep_planner/ihm.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <limits>

namespace humanav::footstep_planner {
namespace {

constexpr uint32_t kMagic = 0x4d484946;   // "FIHM"
constexpr uint32_t kVersion = 3;   // 3: the motion fingerprint after the version

template <typename T>
void put(std::ofstream& out, const T& v) {
  out.write(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <typename T>
bool get(std::ifstream& in, T& v) {
  return static_cast<bool>(in.read(reinterpret_cast<char*>(&v), sizeof(T)));
}

void put_ihm(std::ofstream& out, const InverseHeightmap& m) {
  put(out, m.resolution);
  put(out, static_cast<uint64_t>(m.cells.size()));
  out.write(reinterpret_cast<const char*>(m.cells.data()), static_cast<std::streamsize>(m.cells.size() * sizeof(InverseHeightmap::Cell)));
}

bool get_ihm(std::ifstream& in, InverseHeightmap& m) {
  uint64_t n = 0;
  if (!get(in, m.resolution) || !get(in, n) || n > 10'000'000) return false;
  m.cells.resize(n);
  return static_cast<bool>(in.read(reinterpret_cast<char*>(m.cells.data()), static_cast<std::streamsize>(n * sizeof(InverseHeightmap::Cell))));
}

}  // namespace

void InverseHeightmap::update_bounds() {
  if (cells.empty()) return;
  double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
  for (const auto& c : cells) x0 = std::min<double>(x0, c.x), x1 = std::max<double>(x1, c.x), y0 = std::min<double>(y0, c.y), y1 = std::max<double>(y1, c.y);
  centre_x = 0.5 * (x0 + x1), centre_y = 0.5 * (y0 + y1);
  radius = 0.5 * std::hypot(x1 - x0, y1 - y0) + resolution;
  // blocks of 6 cm, cells ascending within each
  const double block = 0.06;
  auto block_of = [&](const Cell& c) {
    return std::make_pair(static_cast<int>(std::floor((c.x - x0) / block)), static_cast<int>(std::floor((c.y - y0) / block)));
  };
  std::sort(cells.begin(), cells.end(), [&](const Cell& a, const Cell& b) {
    const auto ka = block_of(a), kb = block_of(b);
    return ka != kb ? ka < kb : a.min_z < b.min_z;
  });
  min_z = std::numeric_limits<float>::infinity();
  for (const auto& c : cells) min_z = std::min(min_z, c.min_z);
  groups.clear();
  for (uint32_t i = 0; i < cells.size();) {
    uint32_t j = i;
    const auto k = block_of(cells[i]);
    while (j < cells.size() && block_of(cells[j]) == k) ++j;
    Group g;
    g.centre_x = static_cast<float>(x0 + (k.first + 0.5) * block);
    g.centre_y = static_cast<float>(y0 + (k.second + 0.5) * block);
    g.radius = static_cast<float>(block * M_SQRT1_2 + resolution);
    g.min_z = cells[i].min_z;
    g.begin = i, g.end = j;
    groups.push_back(g);
    i = j;
  }
}

bool InverseHeightmap::collides(const TerrainMap& map, const TerrainIndex& index, const Pose2& stance, double stance_z,
                                bool left_stance) const {
  return collides(map, index, stance, std::cos(stance.theta), std::sin(stance.theta), stance_z, left_stance);
}

bool InverseHeightmap::collides(const TerrainMap& map, const TerrainIndex& index, const Pose2& stance, double c,
                                double s, double stance_z, bool left_stance) const {
  const double mirror = left_stance ? -1.0 : 1.0;
  const double inv = 1.0 / map.resolution;
  {  // the whole IHM above everything near it (coarse tiles): nothing to read
    const double cy = mirror * centre_y;
    if (min_z + stance_z > index.top_near_coarse(stance.x + c * centre_x - s * cy, stance.y + s * centre_x + c * cy, radius))
      return false;
  }
  for (const Group& g : groups) {
    const double gy = mirror * g.centre_y;
    const double gx = stance.x + c * g.centre_x - s * gy, gyy = stance.y + s * g.centre_x + c * gy;
    // the whole block is above the terrain near it: first the one-lookup bound, then the tight one
    if (g.min_z + stance_z > index.top_near(gx, gyy, g.radius)) continue;
    const float top = index.top_within(gx, gyy, g.radius);
    if (g.min_z + stance_z > top) continue;
    for (uint32_t i = g.begin; i < g.end; ++i) {
      const Cell& cell = cells[i];
      const double body = cell.min_z + stance_z;
      if (body > top) break;
      const double ly = mirror * cell.y;
      const double x = stance.x + c * cell.x - s * ly, y = stance.y + s * cell.x + c * ly;
      const int ix = static_cast<int>(std::floor((x - map.origin_x) * inv)), iy = static_cast<int>(std::floor((y - map.origin_y) * inv));
      if (!map.inside(ix, iy)) continue;
      if (map.at(ix, iy) >= body) return true;   // (5.5) violated; NaN (unknown) compares false: free
    }
  }
  return false;
}

Eigen::Vector2d InverseHeightmap::centre_at(const Pose2& stance, bool left_stance) const {
  const double y = left_stance ? -centre_y : centre_y, c = std::cos(stance.theta), s = std::sin(stance.theta);
  return {stance.x + c * centre_x - s * y, stance.y + s * centre_x + c * y};
}

bool InverseHeightmap::collides(const TerrainMap& map, const Pose2& stance, double stance_z, bool left_stance,
                                float map_top) const {
  const double c = std::cos(stance.theta), s = std::sin(stance.theta), mirror = left_stance ? -1.0 : 1.0;
  const double inv = 1.0 / map.resolution;
  for (const Cell& cell : cells) {
    const double top = cell.min_z + stance_z;
    if (top > map_top) continue;   // higher than any terrain
    const double ly = mirror * cell.y;
    const double x = stance.x + c * cell.x - s * ly, y = stance.y + s * cell.x + c * ly;
    const int ix = static_cast<int>(std::floor((x - map.origin_x) * inv)), iy = static_cast<int>(std::floor((y - map.origin_y) * inv));
    if (!map.inside(ix, iy)) continue;
    const float h = map.at(ix, iy);
    if (h >= top) return true;   // (5.5) violated; NaN (unknown) compares false: free
  }
  return false;
}

std::optional<Eigen::Vector3d> InverseHeightmap::first_collision(const TerrainMap& map, const Pose2& stance,
                                                                 double stance_z, bool left_stance) const {
  const double c = std::cos(stance.theta), s = std::sin(stance.theta), mirror = left_stance ? -1.0 : 1.0;
  for (const Cell& cell : cells) {
    const double ly = mirror * cell.y;
    const double x = stance.x + c * cell.x - s * ly, y = stance.y + s * cell.x + c * ly;
    const float h = map.height_at(x, y);
    if (h >= cell.min_z + stance_z) return Eigen::Vector3d(x, y, h);
  }
  return std::nullopt;
}

double InverseHeightmap::lowest_near(double x, double y, double radius) const {
  double best = std::numeric_limits<double>::infinity();
  for (const Cell& c : cells)
    if (std::hypot(c.x - x, c.y - y) <= radius) best = std::min(best, static_cast<double>(c.min_z));
  return best;
}

int height_bin(ActionKind kind, double dz) {
  if (kind == ActionKind::onto) return std::clamp(static_cast<int>(std::floor(dz * 100 + 1e-9)), 0, kHeightBins - 1);
  if (kind == ActionKind::down) return std::clamp(static_cast<int>(std::ceil(-dz * 100 - 1e-9)), 1, kHeightBins - 1);
  return 0;
}

double bin_height(ActionKind kind, int bin, double level_tolerance) {
  if (kind == ActionKind::onto) return bin == 0 ? level_tolerance : 0.01 * bin;
  if (kind == ActionKind::down) return -0.01 * bin;
  return 0.0;
}

const InverseHeightmap* IhmSet::find(const IhmKey& key) const {
  auto it = maps_.find(key);
  return it == maps_.end() ? nullptr : &it->second;
}

bool IhmSet::save(const std::string& path) const {
  // written beside and renamed: concurrent readers never see half a file
  const std::string tmp = path + ".tmp" + std::to_string(reinterpret_cast<uintptr_t>(this));
  if (!write(tmp)) return std::remove(tmp.c_str()), false;
  return std::rename(tmp.c_str(), path.c_str()) == 0;
}

bool IhmSet::write(const std::string& path) const {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return false;
  put(out, kMagic);
  put(out, kVersion);
  put(out, motion_);
  put_ihm(out, standing_);
  put(out, static_cast<uint64_t>(maps_.size()));
  for (const auto& [key, ihm] : maps_) {
    put(out, static_cast<int32_t>(key.action));
    put(out, static_cast<int32_t>(key.context));
    put(out, static_cast<int32_t>(key.height_bin));
    put_ihm(out, ihm);
  }
  return static_cast<bool>(out);
}

bool IhmSet::load(const std::string& path, std::string& why) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return why = "cannot open " + path, false;
  uint32_t magic = 0, version = 0;
  uint64_t n = 0;
  if (!get(in, magic) || magic != kMagic) return why = path + " is not an IHM file", false;
  if (!get(in, version) || version != kVersion) return why = path + " has IHM format " + std::to_string(version), false;
  IhmSet loaded;
  if (!get(in, loaded.motion_) || !get_ihm(in, loaded.standing_) || !get(in, n)) return why = path + " is truncated", false;
  loaded.standing_.update_bounds();
  for (uint64_t i = 0; i < n; ++i) {
    int32_t a = 0, c = 0, b = 0;
    InverseHeightmap m;
    if (!get(in, a) || !get(in, c) || !get(in, b) || !get_ihm(in, m)) return why = path + " is truncated", false;
    loaded.insert({a, static_cast<Context>(c), b}, std::move(m));
  }
  *this = std::move(loaded);
  return true;
}

}  // namespace humanav::footstep_planner
