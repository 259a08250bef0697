#include <humanav/grid/distance_field.hpp>

#include <opencv2/imgproc.hpp>

namespace humanav::grid {

DistanceField::DistanceField(const Grid2D& grid, const DistanceFieldOptions& options) : grid_(grid) {
  // Free cells non-zero, obstacles zero: distanceTransform gives each cell's distance (in cells,
  // centre to centre) to the nearest obstacle.
  cv::Mat1b free(grid.height, grid.width);
  for (int y = 0; y < grid.height; ++y) {
    const int8_t* row = grid.cells.data() + static_cast<size_t>(y) * grid.width;
    uint8_t* out = free.ptr<uint8_t>(y);
    for (int x = 0; x < grid.width; ++x) {
      const int8_t v = row[x];
      const bool obstacle = v == kUnknown ? options.unknown_is_obstacle : v >= options.occupied_threshold;
      out[x] = obstacle ? 0 : 255;
    }
  }
  cv::distanceTransform(free, clearance_, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  // To the obstacle cell's near side: minus half a cell (and never negative).
  const float res = static_cast<float>(grid.resolution);
  clearance_.forEach([res](float& d, const int*) { d = d > 0.f ? (d - 0.5f) * res : 0.f; });
}

float DistanceField::clearance(Cell c) const {
  if (!grid_.contains(c)) return 0.f;
  return clearance_(c.y, c.x);
}

float DistanceField::clearance_at(double x, double y) const {
  auto c = grid_.cell_of(x, y);
  return c ? clearance_(c->y, c->x) : 0.f;
}

}  // namespace humanav::grid
