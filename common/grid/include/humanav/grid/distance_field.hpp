#pragma once
// Distance transform of a projected 2D obstacle map (thesis 4.4): with it, whether a disc-shaped
// robot collides at a position is one lookup. Computed with OpenCV's exact Euclidean transform.

#include <humanav/grid/grid2d.hpp>

#include <opencv2/core.hpp>

namespace humanav::grid {

struct DistanceFieldOptions {
  int occupied_threshold = 50;       // cells with a value >= this are obstacles (percent)
  bool unknown_is_obstacle = true;   // nothing is known there, not even from the static map
};

class DistanceField {
 public:
  DistanceField() = default;
  explicit DistanceField(const Grid2D& grid, const DistanceFieldOptions& options = {});

  /// Distance (m) from the centre of `c` to the nearest obstacle cell (centre to centre minus half
  /// a cell, i.e. to that cell's near side); 0 in an obstacle and outside the grid.
  float clearance(Cell c) const;
  /// clearance() of the cell containing a world point.
  float clearance_at(double x, double y) const;
  /// The disc of `radius` around (x, y) touches no obstacle cell (constant time, 4.4).
  bool disc_free(double x, double y, double radius) const { return clearance_at(x, y) >= radius; }
  bool is_obstacle(Cell c) const { return clearance(c) <= 0.f; }

  const Grid2D& grid() const { return grid_; }
  /// Clearances in metres, CV_32F, rows = y.
  const cv::Mat1f& clearances() const { return clearance_; }
  bool empty() const { return clearance_.empty(); }

 private:
  Grid2D grid_;
  cv::Mat1f clearance_;
};

}  // namespace humanav::grid
