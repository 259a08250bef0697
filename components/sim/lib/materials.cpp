// Procedural materials and their baked, mip-mapped textures.
// Every pattern is built from hashed lattice values whose lattice wraps at the pattern period, so
// the functions are periodic and the same for every run (the seed is the material's name).

#include <humanav/sim/materials.hpp>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <mutex>
#include <sstream>

namespace humanav::sim {

using Eigen::Vector3d;
using Eigen::Vector3f;

namespace {

constexpr double kTargetTexel = 0.002;    // m: a top-camera pixel on a surface 1 m away
constexpr int kMinTextureSize = 64, kMaxTextureSize = 1024;

uint32_t hash(uint32_t x) {   // lowbias32 (Chris Wellons): good avalanche, cheap
  x ^= x >> 16;
  x *= 0x7feb352dU;
  x ^= x >> 15;
  x *= 0x846ca68bU;
  x ^= x >> 16;
  return x;
}
uint32_t hash(int a, int b, uint32_t seed) { return hash(static_cast<uint32_t>(a) * 0x9E3779B1U ^ hash(static_cast<uint32_t>(b) + seed)); }
double unit_hash(int a, int b, uint32_t seed) { return (hash(a, b, seed) >> 8) * (1.0 / 16777216.0); }

uint32_t name_seed(const std::string& name) {   // FNV-1a
  uint32_t h = 2166136261U;
  for (char c : name) h = (h ^ static_cast<uint8_t>(c)) * 16777619U;
  return h;
}

int wrap(int i, int n) { return ((i % n) + n) % n; }
/// floor() as an int without the library call that baseline x86-64 (no SSE4.1) makes of std::floor.
template <class T>
int floor_int(T x) {
  const int i = static_cast<int>(x);
  return i - (x < static_cast<T>(i));
}
double smooth(double t) { return t * t * (3 - 2 * t); }
double fract(double x) { return x - std::floor(x); }

/// Value noise in [0, 1] on a lattice of nu x nv cells over one period (x, y in periods).
double lattice_noise(double x, double y, int nu, int nv, uint32_t seed) {
  const double fx = x * nu, fy = y * nv;
  const int cell_x = floor_int(fx), cell_y = floor_int(fy);
  const double tx = smooth(fx - cell_x), ty = smooth(fy - cell_y);
  const int x0 = wrap(cell_x, nu), y0 = wrap(cell_y, nv);
  const int x1 = x0 + 1 == nu ? 0 : x0 + 1, y1 = y0 + 1 == nv ? 0 : y0 + 1;
  const uint32_t row0 = hash(static_cast<uint32_t>(y0) + seed), row1 = hash(static_cast<uint32_t>(y1) + seed);
  auto value = [](int column, uint32_t row) { return (hash(static_cast<uint32_t>(column) * 0x9E3779B1U ^ row) >> 8) * (1.0 / 16777216.0); };
  const double bottom = value(x0, row0) + tx * (value(x1, row0) - value(x0, row0));
  const double top = value(x0, row1) + tx * (value(x1, row1) - value(x0, row1));
  return bottom + ty * (top - bottom);
}

/// Fractal sum of octaves of lattice noise, normalised to [0, 1] (mean 0.5).
double fbm(double x, double y, int nu, int nv, int octaves, uint32_t seed) {
  double sum = 0, amplitude = 1, total = 0;
  for (int k = 0; k < octaves; ++k) {
    sum += amplitude * lattice_noise(x, y, nu << k, nv << k, seed + 7919U * k);
    total += amplitude;
    amplitude *= 0.5;
  }
  return sum / total;
}

/// fbm values cluster around 0.5; this spreads them over [0, 1] for colour mixing.
double spread(double noise, double gain = 2.5) { return std::clamp(0.5 + (noise - 0.5) * gain, 0.0, 1.0); }

Vector3d mix(const Vector3d& a, const Vector3d& b, double t) { return a + t * (b - a); }

int cells(double period, double cell) { return std::max(1, static_cast<int>(std::lround(period / cell))); }

/// Multiple of `unit` of at least `minimum` metres.
double period_of_at_least(double unit, double minimum) { return unit * std::max(1.0, std::ceil(minimum / unit - 1e-9)); }

Vector3d checker(const Material& m, double u, double v) {
  const long iu = static_cast<long>(std::floor(u / m.scale)), iv = static_cast<long>(std::floor(v / m.scale));
  return ((iu + iv) & 1) ? m.color2 : m.color;
}

Vector3d tiles(const Material& m, double u, double v, uint32_t seed, double period) {
  constexpr double grout = 0.035;   // of the tile size
  const double fu = u / m.scale, fv = v / m.scale;
  const int iu = static_cast<int>(std::floor(fu)), iv = static_cast<int>(std::floor(fv));
  const double lu = fu - iu, lv = fv - iv;
  if (std::min({lu, lv, 1 - lu, 1 - lv}) < 0.5 * grout) return m.color2;
  const int n = cells(period, m.scale);
  const double tone = 1 + m.contrast * 2 * (unit_hash(wrap(iu, n), wrap(iv, n), seed) - 0.5);
  const double speckle = fbm(u / period, v / period, 16 * n, 16 * n, 2, seed + 1);
  return m.color * tone * (1 + m.contrast * (speckle - 0.5));
}

/// Planks `scale` wide and 6 x scale long in staggered rows, each with its own tone and grain.
Vector3d parquet(const Material& m, double u, double v, uint32_t seed, double period) {
  const double plank_length = 6 * m.scale;
  const int rows = cells(period, m.scale), planks_per_row = cells(period, plank_length);
  const int row = static_cast<int>(std::floor(v / m.scale));
  const double offset = plank_length * unit_hash(wrap(row, rows), 0, seed);
  const double along = (u + offset) / plank_length;
  const int plank = static_cast<int>(std::floor(along));
  const double tone = unit_hash(wrap(row, rows), wrap(plank, planks_per_row) + 1, seed);
  Vector3d base = mix(m.color, m.color2, 0.8 * tone);
  // Grain: noise stretched along the plank, fine across it.
  const double grain = fbm(u / period, v / period, 3 * planks_per_row, 14 * rows, 3, seed + 2);
  base *= 1 + 1.6 * m.contrast * (grain - 0.5);
  const double joint_u = std::min(fract(along), 1 - fract(along)) * plank_length;
  const double joint_v = std::min(fract(v / m.scale), 1 - fract(v / m.scale)) * m.scale;
  if (joint_u < 0.0012 || joint_v < 0.0008) base *= 0.45;   // the dark gaps between planks
  return base;
}

/// Growth rings across v (spacing `scale`) warped by noise, with streaks along u.
Vector3d wood(const Material& m, double u, double v, uint32_t seed, double period) {
  const int n = cells(period, m.scale);
  const double warp = fbm(u / period, v / period, std::max(1, n / 4), n, 3, seed);
  const double ring = 0.5 + 0.5 * std::sin(2 * M_PI * (v / m.scale + 2.0 * warp));
  const double streak = fbm(u / period, v / period, 2 * n, 24 * n, 2, seed + 3);
  return mix(m.color, m.color2, ring * ring * ring) * (1 + m.contrast * (streak - 0.5));
}

/// Fibre noise at the texel scale over a mottle of patches `scale` in size.
Vector3d carpet(const Material& m, double u, double v, uint32_t seed, double period) {
  const double x = u / period, y = v / period;
  const int fibres = cells(period, 0.0015);
  const double mottle = spread(fbm(x, y, cells(period, m.scale), cells(period, m.scale), 3, seed), 1.5);
  const double fibre = lattice_noise(x, y, fibres, fibres, seed + 4);
  return mix(m.color, m.color2, mottle) * (1 + 2 * m.contrast * (fibre - 0.5));
}

Vector3d noise(const Material& m, double u, double v, uint32_t seed, double period) {
  const double x = u / period, y = v / period;
  const int n = cells(period, m.scale);
  const double grain = lattice_noise(x, y, 8 * n, 8 * n, seed + 5);
  return mix(m.color, m.color2, spread(fbm(x, y, n, n, 5, seed))) * (1 + m.contrast * (grain - 0.5));
}

/// The power of two nearest to `texels` (in ratio), within the texture size limits.
int power_of_two_near(double texels) {
  int size = kMinTextureSize;
  while (size < kMaxTextureSize && 1.5 * size < texels) size *= 2;
  return size;
}

/// floor(log2(x)) for x >= 1 from the float's exponent bits (std::ilogb is a library call).
int floor_log2(float x) {
  uint32_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  return static_cast<int>((bits >> 23) & 0xFF) - 127;
}

float srgb_to_linear(float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); }

}  // namespace

double pattern_period(const Material& m) {
  using K = Material::Kind;
  switch (m.kind) {
    case K::solid: return 1.0;
    case K::checker: return 2 * m.scale;
    case K::tiles: return 8 * m.scale;
    case K::parquet: return 12 * m.scale;   // 12 rows, 2 planks of 6 x scale per row
    case K::wood:
    case K::carpet: return period_of_at_least(m.scale, 1.0);
    case K::noise: return period_of_at_least(m.scale, 2.0);
    case K::image: return m.image_size;
  }
  return 1.0;
}

Vector3d procedural_albedo(const Material& m, double u, double v) {
  using K = Material::Kind;
  const uint32_t seed = name_seed(m.name);
  const double period = pattern_period(m);
  Vector3d albedo = m.color;
  switch (m.kind) {
    case K::solid: break;
    case K::checker: albedo = checker(m, u, v); break;
    case K::tiles: albedo = tiles(m, u, v, seed, period); break;
    case K::parquet: albedo = parquet(m, u, v, seed, period); break;
    case K::wood: albedo = wood(m, u, v, seed, period); break;
    case K::carpet: albedo = carpet(m, u, v, seed, period); break;
    case K::noise: albedo = noise(m, u, v, seed, period); break;
    case K::image: break;   // sampled from the baked image only
  }
  return albedo.cwiseMax(0.0).cwiseMin(1.0);
}

std::shared_ptr<const Texture> Texture::baked(const Material& m) {
  // Everything the texture depends on (the name seeds the patterns).
  std::ostringstream key;
  key.precision(17);
  key << static_cast<int>(m.kind) << '|' << m.name << '|' << m.color.transpose() << '|' << m.color2.transpose() << '|' << m.scale
      << '|' << m.contrast << '|' << m.image_path << '|' << m.image_size;
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const Texture>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto& entry = cache[key.str()];
  if (!entry) entry = std::make_shared<const Texture>(bake(m));
  return entry;
}

Texture Texture::constant(const Vector3f& albedo) {
  Texture t;
  t.constant_ = albedo;
  return t;
}

Texture Texture::bake(const Material& m) {
  if (m.kind == Material::Kind::solid) return constant(m.color.cast<float>());
  if (m.kind == Material::Kind::image) {
    cv::Mat bgr = cv::imread(m.image_path, cv::IMREAD_COLOR);
    if (bgr.empty()) throw SceneError(m.file, m.line, "cannot read texture image '" + m.image_path + "' of material '" + m.name + "'");
    // Power-of-two sides keep the wrap-around a bit mask; the image keeps its aspect in metres.
    const int width = power_of_two_near(bgr.cols), height = power_of_two_near(bgr.rows);
    cv::Mat resized;
    cv::resize(bgr, resized, {width, height}, 0, 0, cv::INTER_AREA);
    std::vector<Vector3f> texels(static_cast<size_t>(width) * height);
    for (int y = 0; y < height; ++y) {
      // Row 0 of the image is its top; v grows upwards on walls (see solid_mesh).
      const cv::Vec3b* row = resized.ptr<cv::Vec3b>(height - 1 - y);
      for (int x = 0; x < width; ++x)
        texels[static_cast<size_t>(y) * width + x] = {srgb_to_linear(row[x][2] / 255.0f), srgb_to_linear(row[x][1] / 255.0f),
                                                      srgb_to_linear(row[x][0] / 255.0f)};
    }
    const float size_u = static_cast<float>(m.image_size);
    return from_linear(texels, width, height, {size_u, size_u * bgr.rows / bgr.cols});
  }
  const double period = pattern_period(m);
  const int size = power_of_two_near(period / kTargetTexel);
  std::vector<Vector3f> texels(static_cast<size_t>(size) * size);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x)
      texels[static_cast<size_t>(y) * size + x] = procedural_albedo(m, (x + 0.5) * period / size, (y + 0.5) * period / size).cast<float>();
  return from_linear(texels, size, size, Eigen::Vector2f::Constant(static_cast<float>(period)));
}

Texture Texture::from_linear(const std::vector<Vector3f>& linear, int width, int height, Eigen::Vector2f period) {
  Texture t;
  t.period_ = period;
  t.texels_per_metre_ = {width / period.x(), height / period.y()};
  auto encode = [](const Vector3f& c) {
    std::array<uint8_t, 4> e{};
    for (int k = 0; k < 3; ++k) e[k] = static_cast<uint8_t>(std::lround(255.0f * std::sqrt(std::clamp(c[k], 0.0f, 1.0f))));
    return e;
  };
  std::vector<Vector3f> current = linear;
  int w = width, h = height;
  while (true) {
    Level level{w, h, {}};
    level.texels.reserve(current.size());
    for (const auto& c : current) level.texels.push_back(encode(c));
    t.levels_.push_back(std::move(level));
    if (w == 1 && h == 1) break;
    // Next level: average 2 x 2 texels in linear light (sides are powers of two, so it tiles).
    const int nw = std::max(1, w / 2), nh = std::max(1, h / 2);
    const int sx = w / nw, sy = h / nh;   // 2, or 1 once a side is down to one texel
    std::vector<Vector3f> next(static_cast<size_t>(nw) * nh);
    for (int y = 0; y < nh; ++y)
      for (int x = 0; x < nw; ++x) {
        Vector3f sum = Vector3f::Zero();
        for (int dy = 0; dy < sy; ++dy)
          for (int dx = 0; dx < sx; ++dx) sum += current[static_cast<size_t>(y * sy + dy) * w + x * sx + dx];
        next[static_cast<size_t>(y) * nw + x] = sum / static_cast<float>(sx * sy);
      }
    current = std::move(next);
    w = nw, h = nh;
  }
  return t;
}

Vector3f Texture::sample(float u, float v, float footprint) const {
  if (levels_.empty()) return constant_;
  // Level whose texels are about the size of the pixel's footprint.
  const float footprint_texels = footprint * texels_per_metre_.x();
  const int level_index =
      footprint_texels > 1.0f ? std::min(floor_log2(footprint_texels), static_cast<int>(levels_.size()) - 1) : 0;
  const Level& level = levels_[level_index];
  const float x = u * (level.width / period_.x()) - 0.5f, y = v * (level.height / period_.y()) - 0.5f;
  const int fx = floor_int(x), fy = floor_int(y);
  const float tx = x - fx, ty = y - fy;
  const int mask_x = level.width - 1, mask_y = level.height - 1;
  const int x0 = fx & mask_x, x1 = (x0 + 1) & mask_x;
  const int y0 = fy & mask_y, y1 = (y0 + 1) & mask_y;
  const Texel* row0 = level.texels.data() + static_cast<size_t>(y0) * level.width;
  const Texel* row1 = level.texels.data() + static_cast<size_t>(y1) * level.width;
  const Texel &a = row0[x0], &b = row0[x1], &c = row1[x0], &d = row1[x1];
  Vector3f out;
  for (int k = 0; k < 3; ++k) {
    const float bottom = a[k] + tx * (b[k] - a[k]), top = c[k] + tx * (d[k] - c[k]);
    const float encoded = (bottom + ty * (top - bottom)) * (1.0f / 255.0f);
    out[k] = encoded * encoded;
  }
  return out;
}

}  // namespace humanav::sim
