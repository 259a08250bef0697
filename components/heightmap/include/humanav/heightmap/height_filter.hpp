#pragma once
// The heightmap of thesis 5.2: each cell keeps the belief N(h_c, sigma_c^2) about its height in
// the (corrected) odometry frame. The points of a cloud are binned into the cells; z_c is the
// maximum z of the points in cell c, and the belief is updated by a Kalman filter with no
// dynamics (Pfaff et al. 2007):
//   h_c(t+1)       = (sigma_z^2 h_c(t) + sigma_c^2(t) z_c) / (sigma_c^2(t) + sigma_z^2)   (5.2)
//   sigma_c^2(t+1) =  sigma_z^2 sigma_c^2(t)             / (sigma_c^2(t) + sigma_z^2)   (5.3)
// with sigma_z = k d^2 for the point's distance d from the sensor (Khoshelham and Oude Elberink
// 2012). A cell seen for the first time takes z_c and sigma_z^2.
//
// Memory: 8 bytes per cell plus 4 of scratch; at the thesis' 4 mm that is 0.75 MB per square
// metre. The grid grows (in growth_step pieces) to cover what was observed, never beyond
// `limit` (points outside are counted and dropped), so a far outlier cannot allocate gigabytes.

#include <humanav/grid/height_grid.hpp>

#include <Eigen/Core>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <array>
#include <limits>
#include <string>
#include <optional>
#include <vector>

namespace humanav::heightmap {

struct HeightFilterOptions {
  double resolution = 0.004;                 // m (thesis 5.5.1 planner evaluation: 4 mm)
  double sigma_per_square_metre = 1.425e-3;  // sigma_z = k d^2 (Khoshelham and Oude Elberink: 1.425e-3 / m)
  double min_sigma = 1e-4;                   // m: sigma_z never below this
  Eigen::Vector4d limit{-6, -6, 6, 6};       // xmin, ymin, xmax, ymax (m) the map may cover
  double growth_step = 0.5;                  // m: the grid grows by whole pieces of this
  // Prediction step: a cell last measured from a pose the robot has since walked away from is
  // placed with the pose drift accumulated since (depth odometry drifts ~3 cm/m, 5.5.2); its
  // variance grows by (drift_per_metre x metres walked since)^2 before the update (5.2), so a
  // new close measurement outweighs an old one that the drift has displaced. 0: off (thesis
  // eq. 5.2 as printed; on the bar scenario 0.01 made the map behind the bar noisier, since the
  // newest cloud's per-cell maxima then go in nearly unaveraged).
  double drift_per_metre = 0.0;
  // Two surfaces in one cell: a measurement more than surface_gap (and 3 sigma) away from the
  // belief is not the same surface seen again but another one in the same column - the top of
  // an overhang above floor seen beneath it, or floor seen under a known top. The cell keeps the
  // higher surface (a heightmap is the top of what is there, 5.2: z_c is the maximum z): a higher
  // one replaces the belief, a lower one is not fused. Without this the Kalman rule averages a
  // 0.40 m box top with the floor under its overhang into a height the arms pass over. 0: off.
  double surface_gap = 0.03;
  // Free space clears stale surfaces (an extension of 5.2, like an occupancy map's free cells): a
  // ray from the camera to a point that passes through a known cell more than free_space_margin
  // (and 3 sigma) but less than free_space_band below its height shows that nothing stands there
  // - an obstacle on the floor is solid down to it, so the ray would have ended on it. Such cells
  // are left by a cloud placed a centimetre or two off, since the higher of two surfaces stays
  // (surface_gap): the clutter course's 4 cm bar read 6-8 cm wide. A cleared cell is unknown
  // until measured (by the same cloud, usually). A ray passes under an overhang's top by more
  // than the band (the passage's arm boxes: 0.28 m thick), so overhangs stay; a thinner one
  // (a shelf under 10 cm thick) would be cleared. Needs the viewpoints (insert); 0: off.
  double free_space_band = 0.10;
  double free_space_margin = 0.03;
  // The last stretch of a ray before its point clears nothing: a vertical face's points fall into
  // the cells of its top edge.
  double free_space_skip = 0.01;
  int free_space_stride = 4;   // every n-th point's ray clears (the rays of a cloud overlap densely)
};

/// Why the options are unusable (empty when fine).
std::string validate(const HeightFilterOptions& options);

struct InsertStats {
  size_t points = 0, used = 0, outside_limit = 0, not_finite = 0;
  size_t cells_updated = 0, cells_new = 0;
  size_t cells_raised = 0, below_surface = 0;   // surface_gap: a higher surface replaced the belief / a lower one not fused
  size_t cells_cleared = 0;                     // free space: a ray passed under the cell's surface
  double seconds = 0;                        // thread CPU time of the update
};

/// Where a cloud's points were seen from: points [0, split) from origins[0], the rest from
/// origins[1] (a combined cloud's two views; map frame).
struct Viewpoints {
  std::array<Eigen::Vector3f, 2> origins;
  size_t split = 0;
  const Eigen::Vector3f& of(size_t point) const { return origins[point < split ? 0 : 1]; }
};

class HeightFilter {
 public:
  explicit HeightFilter(const HeightFilterOptions& options = {});

  /// Integrates one cloud (map frame, z up) whose points were measured at `ranges` (m) from
  /// the sensor (same size as the cloud).
  /// `walked`: the robot's path length so far (m), for the prediction step.
  /// `from`: the viewpoints, for clearing cells by free space (free_space_band); none: no clearing.
  InsertStats insert(const pcl::PointCloud<pcl::PointXYZ>& points, const std::vector<float>& ranges, double walked = 0,
                     const Viewpoints* from = nullptr);

  const grid::HeightGrid& grid() const { return grid_; }
  const HeightFilterOptions& options() const { return options_; }
  size_t known_cells() const { return known_; }

 private:
  void grow_to(double xmin, double ymin, double xmax, double ymax);
  double sigma_z(float range) const;
  int other_surface(double h, double var_h, double z, double var_z) const;
  void clear_free_space(const pcl::PointCloud<pcl::PointXYZ>& points, const std::vector<char>& usable, const Viewpoints& from,
                        InsertStats& s);
  void rebuild_tile_tops();
  void raise_tile_top(size_t cell);
  /// Per size x size cells, an upper bound of their known heights (raised on every write, not lowered).
  struct TileTops {
    int size = 16, nx = 0, ny = 0;
    std::vector<float> top;
    void reset(int width, int height);
    void raise(int x, int y, float h) { float& t = top[static_cast<size_t>(y / size) * nx + x / size]; t = std::max(t, h); }
    /// The highest bound of the tiles that the cells (x0, y0) and (x1, y1) span (at most 2 x 2
    /// tiles when they are less than a tile apart).
    float between(int x0, int y0, int x1, int y1) const;
  };
  /// An upper bound of the known heights of the cells between (x0, y0) and (x1, y1) from `tiles`;
  /// nullopt when one is off the grid.
  std::optional<float> tile_top_between(const TileTops& tiles, float x0, float y0, float x1, float y1) const;
  /// A ray walked back from its point toward its camera: at horizontal distance t from the point.
  struct Ray {
    Eigen::Vector3f point;
    Eigen::Vector2f along;   // unit, toward the camera
    float rise = 0, length = 0;
    float z_at(float t) const { return point.z() + rise * t; }
    float x_at(float t) const { return point.x() + along.x() * t; }
    float y_at(float t) const { return point.y() + along.y() * t; }
  };
  /// Whether the ray between t0 and t1 passes free_space_margin above every tile's bound.
  bool passes_over(const TileTops& tiles, const Ray& ray, float t0, float t1) const;
  /// Clears the known cells the ray passes under in `cells` steps from t; false when it left the grid there.
  bool clear_cells_under(const Ray& ray, float t, int cells, InsertStats& s);

  HeightFilterOptions options_;
  grid::HeightGrid grid_;
  std::vector<float> scratch_;        // per cell: the max z of the cloud being inserted (NaN: none)
  std::vector<float> scratch_range_;  // ... and the range of that point
  std::vector<size_t> touched_;
  std::vector<float> walked_at_;      // per cell: the path length when it was last updated
  size_t known_ = 0;
  float highest_ = -std::numeric_limits<float>::infinity();   // the highest height ever set: rays above it clear nothing
  // A ray walked back toward its camera skips the tiles it passes over in one test instead of
  // reading each cell (raised views see 2-3 m far, rays of 500+ cells): first in runs of half a
  // coarse tile, where those hold something near the ray in runs of half a fine one, and only
  // there cell by cell. The coarse level halved the raised clouds' insert time on the drift bench.
  static constexpr int kTile = 16, kCoarseTile = 64;
  TileTops fine_{kTile}, coarse_{kCoarseTile};
};

}  // namespace humanav::heightmap
