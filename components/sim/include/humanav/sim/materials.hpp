#pragma once
// Surface materials: deterministic procedural albedo patterns (checker, wood, parquet, carpet,
// tiles, noise) and image textures, all periodic in metres of surface. For speed the renderer
// bakes each into a tileable texture with a mip chain once, then only samples it.

#include <humanav/sim/scene.hpp>

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

namespace humanav::sim {

/// Metres after which the material's pattern repeats in both u and v (solid: any).
double pattern_period(const Material& material);

/// The procedural albedo (linear RGB in [0, 1]) at texture coordinates (u, v) in metres. A pure
/// function of the material and (u, v), periodic in pattern_period; not defined for Kind::image.
Eigen::Vector3d procedural_albedo(const Material& material, double u, double v);

/// A material as a tileable albedo texture with mipmaps, sampled by the renderer.
class Texture {
 public:
  /// Bakes a procedural material or loads an image (cv::imread; sRGB decoded to linear). Throws
  /// SceneError naming the material's file and line when an image cannot be read.
  static Texture bake(const Material& material);
  /// bake() through a process-wide cache: renderers of the same scenes share their textures
  /// (baking a large procedural texture takes ~0.1 s).
  static std::shared_ptr<const Texture> baked(const Material& material);
  /// A single colour (solid materials, robot shapes).
  static Texture constant(const Eigen::Vector3f& albedo);

  bool is_constant() const { return levels_.empty(); }
  /// Linear-RGB albedo at (u, v) metres, filtered for a pixel footprint of `footprint` metres.
  Eigen::Vector3f sample(float u, float v, float footprint) const;
  /// Metres covered by one repeat along u and v.
  Eigen::Vector2f period() const { return period_; }
  int width() const { return levels_.empty() ? 1 : levels_[0].width; }
  int height() const { return levels_.empty() ? 1 : levels_[0].height; }
  int num_levels() const { return static_cast<int>(levels_.size()); }

 private:
  // Texels hold sqrt(albedo) in 8 bits: cheap to decode (a square) and without the banding in
  // the darks that linear 8-bit storage shows.
  using Texel = std::array<uint8_t, 4>;
  struct Level {
    int width = 0, height = 0;             // powers of two
    std::vector<Texel> texels;             // row-major
  };
  static Texture from_linear(const std::vector<Eigen::Vector3f>& texels, int width, int height, Eigen::Vector2f period);

  Eigen::Vector2f period_{1.0f, 1.0f};
  Eigen::Vector2f texels_per_metre_{1.0f, 1.0f};   // at level 0
  Eigen::Vector3f constant_{0.7f, 0.7f, 0.7f};
  std::vector<Level> levels_;
};

}  // namespace humanav::sim
