#pragma once
// The heightmap the planner works on (thesis 5.2: one height per cell; NaN = unknown) and the
// footprint checks of thesis 5.3.2.

#include <humanav/footstep_planner/actions.hpp>
#include <humanav/grid/height_grid.hpp>

#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace humanav::footstep_planner {

/// The shared heightmap (common/grid HeightGrid: row-major heights in the map frame, cell (0, 0)
/// with its corner at the origin, NaN = unknown) with the planner's accessors. Unknown cells are
/// free (thesis 5.5: the planner plans into unknown areas). The planner reads no variances.
struct TerrainMap : grid::HeightGrid {
  /// The heights of the shared heightmap (built by the heightmap component); variances dropped.
  static TerrainMap from(const grid::HeightGrid& g);
  static TerrainMap flat(double size_x, double size_y, double resolution, double origin_x = 0, double origin_y = 0);
  bool inside(int ix, int iy) const { return ix >= 0 && iy >= 0 && ix < width && iy < height; }
  int cell_x(double x) const { return column_of(x); }
  int cell_y(double y) const { return row_of(y); }
  double centre_x(int ix) const { return center_x(ix); }
  double centre_y(int iy) const { return center_y(iy); }
  float& at(int ix, int iy) { return heights[index(ix, iy)]; }
  float at(int ix, int iy) const { return heights[index(ix, iy)]; }
  /// The height of the cell under (x, y); NaN when unknown or off the map.
  float height_at(double x, double y) const;
  /// Whether the world point (x, y) lies on the map (HeightGrid::contains takes cells).
  bool contains(double x, double y) const { return inside(cell_x(x), cell_y(y)); }
  double max_x() const { return origin_x + width * resolution; }
  double max_y() const { return origin_y + height * resolution; }
  /// Highest known height (-inf when nothing is known).
  float max_known() const;
  /// Fills an axis-aligned rectangle [x0, x1] x [y0, y1] with `z` (for tests and benchmarks).
  void fill_box(double x0, double y0, double x1, double y1, float z);
};

/// Why the map is unusable (empty when fine): sizes, resolution, infinite heights, or negative,
/// NaN or infinite variances of known cells. `variances` may be empty.
std::string validate_terrain(const TerrainMap& map, const std::vector<float>& variances);


/// What the map says about the ground under a foot placed at `sole` (map frame).
struct FootprintSupport {
  double top = 0;          // highest known height under the sole: where the engine sets the foot down
  double bottom = 0;       // lowest known height
  int known = 0;           // known cells under the footprint
  bool flat(double tolerance) const { return known == 0 || top - bottom <= tolerance; }
};

/// Per-map summaries that make the checks cheap on flat ground: integral images of the known
/// heights (an axis-aligned box with no relief is flat without looking at its cells) and the
/// highest known height per tile (a body part above it cannot touch anything in the tile).
class TerrainIndex {
 public:
  explicit TerrainIndex(const TerrainMap& map, int tile = 8);
  /// The index of another map, reusing this one's memory (fresh pages are costly: the planner
  /// keeps one per thread).
  void rebuild(const TerrainMap& map);
  /// Known-cell count, lowest and highest height in the cell box [x0, x1] x [y0, y1] when the box
  /// has no relief (all known cells equal); nullopt when it has (or the box leaves the map).
  std::optional<FootprintSupport> uniform_box(int x0, int y0, int x1, int y1) const;
  /// An upper bound of the highest known height within `radius` of (x, y) (the tile maxima that
  /// the circle touches; one lookup of the dilated tile maxima when the radius fits); -inf when none.
  float top_near(double x, double y, double radius) const;
  /// The tighter bound: the maxima of exactly the tiles the circle's bounding box touches.
  float top_within(double x, double y, double radius) const;
  /// A bound for large circles from the coarse tiles (kCoarse x kCoarse tiles each).
  float top_near_coarse(double x, double y, double radius) const;
  /// Adds the known cells ix0..ix1 of row iy to `out` (top, bottom, known) with per-row block
  /// extrema: a row span costs a few reads instead of one per cell.
  void add_row_span(int iy, int ix0, int ix1, FootprintSupport& out) const;
  const TerrainMap& map() const { return *map_; }

 private:
  static constexpr int kRowBlock = 8;
  static constexpr int kDilation = 2;   // near_top_: maxima over (2 kDilation + 1)^2 tiles
  const TerrainMap* map_;
  int tile_, tiles_x_, tiles_y_, row_blocks_;
  std::vector<double> sum_, sum_sq_;
  std::vector<int> count_;
  static constexpr int kCoarse = 8;
  int coarse_x_ = 0, coarse_y_ = 0;
  std::vector<float> tile_top_, near_top_, coarse_top_;
  std::vector<float> block_top_, block_bottom_;   // per row and block of kRowBlock cells (+-inf: none known)
  std::vector<int> row_known_;                     // per row, prefix counts of known cells
  size_t at(int x, int y) const { return static_cast<size_t>(y) * (map_->width + 1) + x; }
};

/// How far a footprint check looks beyond the sole: at the toe and heel (along) and at the sides.
struct FootprintMargin {
  double along = 0, across = 0;
  FootprintMargin(double both) : along(both), across(both) {}   // NOLINT: a uniform margin reads as a number
  FootprintMargin(double along_sole, double across_sole) : along(along_sole), across(across_sole) {}
  bool operator==(const FootprintMargin& o) const { return along == o.along && across == o.across; }
};

/// Heights under the foot box of `foot` (EngineLimits::foot) at `sole`, grown by `grow`.
FootprintSupport footprint_support(const TerrainMap& map, const Pose2& sole, Foot foot, const EngineLimits& limits,
                                   FootprintMargin grow, const TerrainIndex* index = nullptr);

}  // namespace humanav::footstep_planner
