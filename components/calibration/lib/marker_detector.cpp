#include <humanav/calibration/marker_detector.hpp>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace humanav::calibration {
namespace {

std::optional<cv::Mat> to_grey(const cv::Mat& image) {
  if (image.empty() || image.depth() != CV_8U) return std::nullopt;
  cv::Mat grey;
  switch (image.channels()) {
    case 1: grey = image.clone(); break;
    case 3: cv::cvtColor(image, grey, cv::COLOR_RGB2GRAY); break;
    case 4: cv::cvtColor(image, grey, cv::COLOR_RGBA2GRAY); break;
    default: return std::nullopt;
  }
  return grey;
}

bool find_corners(const cv::Mat& grey, const BoardSize& board, std::vector<cv::Point2f>& corners, bool fast) {
  int flags = cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE;
  if (fast) flags |= cv::CALIB_CB_FAST_CHECK;
  return cv::findChessboardCorners(grey, cv::Size(board.columns, board.rows), corners, flags);
}

double smallest_corner_spacing(const std::vector<cv::Point2f>& corners, const BoardSize& board) {
  double spacing = std::numeric_limits<double>::infinity();
  for (int r = 0; r < board.rows; ++r)
    for (int c = 0; c < board.columns; ++c) {
      const cv::Point2f p = corners[r * board.columns + c];
      if (c + 1 < board.columns) spacing = std::min(spacing, cv::norm(corners[r * board.columns + c + 1] - p));
      if (r + 1 < board.rows) spacing = std::min(spacing, cv::norm(corners[(r + 1) * board.columns + c] - p));
    }
  return spacing;
}

/// Sub-pixel refinement; the window stays inside one square so neighbours cannot pull.
void refine(const cv::Mat& grey, std::vector<cv::Point2f>& corners, const BoardSize& board) {
  const int half = std::clamp(static_cast<int>(0.4 * smallest_corner_spacing(corners, board)), 2, 10);
  cv::cornerSubPix(grey, corners, cv::Size(half, half), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 40, 0.001));
}

/// Board coordinates in squares: inner corner (c, r) at (c, r).
std::vector<cv::Point2f> board_grid(const BoardSize& board) {
  std::vector<cv::Point2f> grid;
  for (int r = 0; r < board.rows; ++r)
    for (int c = 0; c < board.columns; ++c) grid.emplace_back(static_cast<float>(c), static_cast<float>(r));
  return grid;
}

cv::Point2d apply(const cv::Mat& H, double x, double y) {
  const double w = H.at<double>(2, 0) * x + H.at<double>(2, 1) * y + H.at<double>(2, 2);
  return {(H.at<double>(0, 0) * x + H.at<double>(0, 1) * y + H.at<double>(0, 2)) / w,
          (H.at<double>(1, 0) * x + H.at<double>(1, 1) * y + H.at<double>(1, 2)) / w};
}

double grid_error(const cv::Mat& H, const std::vector<cv::Point2f>& grid, const std::vector<cv::Point2f>& corners) {
  double sum = 0;
  for (size_t i = 0; i < grid.size(); ++i) {
    const cv::Point2d p = apply(H, grid[i].x, grid[i].y);
    sum += std::pow(p.x - corners[i].x, 2) + std::pow(p.y - corners[i].y, 2);
  }
  return std::sqrt(sum / static_cast<double>(grid.size()));
}

/// Mean grey level of the light minus the dark squares, sampled at the squares' centres
/// (including the outer ring of squares around the inner corners).
double square_contrast(const cv::Mat& grey, const cv::Mat& H, const BoardSize& board) {
  double sum[2] = {0, 0};
  int count[2] = {0, 0};
  for (int r = -1; r < board.rows; ++r)
    for (int c = -1; c < board.columns; ++c) {
      const cv::Point2d p = apply(H, c + 0.5, r + 0.5);
      cv::Mat patch;
      cv::getRectSubPix(grey, cv::Size(3, 3), cv::Point2f(static_cast<float>(p.x), static_cast<float>(p.y)), patch);
      const int parity = ((r + c) % 2 + 2) % 2;
      sum[parity] += cv::mean(patch)[0];
      ++count[parity];
    }
  return std::abs(sum[0] / count[0] - sum[1] / count[1]);
}

/// Paints over the detected board (its squares plus half a square of margin) so that a second
/// search can only find another board.
cv::Mat mask_board(const cv::Mat& grey, const cv::Mat& H, const BoardSize& board) {
  const double lo = -1.5, hi_c = board.columns + 0.5, hi_r = board.rows + 0.5;
  std::vector<cv::Point> outline;
  for (auto [x, y] : {std::pair{lo, lo}, std::pair{hi_c, lo}, std::pair{hi_c, hi_r}, std::pair{lo, hi_r}}) {
    const cv::Point2d p = apply(H, x, y);
    outline.emplace_back(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y)));
  }
  cv::Mat masked = grey.clone();
  cv::fillConvexPoly(masked, outline, cv::Scalar(cv::mean(grey)[0]));
  return masked;
}

DetectionResult rejected(std::string why) { return {std::nullopt, std::move(why)}; }

}  // namespace

DetectionResult detect_checkerboard(const cv::Mat& image, const DetectorOptions& options) {
  const BoardSize& board = options.board;
  auto grey = to_grey(image);
  if (!grey) return rejected("unsupported image (need 8-bit mono, rgb or rgba)");
  std::vector<cv::Point2f> corners;
  if (!find_corners(*grey, board, corners, false)) return rejected("no checkerboard found");
  refine(*grey, corners, board);

  const std::vector<cv::Point2f> grid = board_grid(board);
  const cv::Mat H = cv::findHomography(grid, corners, 0);   // least squares over all corners
  if (H.empty()) return rejected("ambiguous: corners do not determine a board plane");
  BoardDetection d;
  d.grid_error_px = grid_error(H, grid, corners);
  const double diagonal = cv::norm(corners.front() - corners.back());
  const double tolerance = std::max(options.max_grid_error_px, options.max_grid_error_fraction * diagonal);
  if (d.grid_error_px > tolerance)
    return rejected("ambiguous: corners do not form a consistent grid (" + std::to_string(d.grid_error_px) + " px RMS)");
  d.contrast = square_contrast(*grey, H, board);
  if (d.contrast < options.min_contrast)
    return rejected("low contrast (" + std::to_string(static_cast<int>(d.contrast)) + " grey levels)");
  if (options.reject_second_board) {
    std::vector<cv::Point2f> other;
    if (find_corners(mask_board(*grey, H, board), board, other, true))
      return rejected("ambiguous: a second checkerboard is in view");
  }
  // The board's centre: corner (columns-1)/2, (rows-1)/2 of the grid. Point symmetric, so it
  // does not depend on which corner OpenCV reports first.
  const cv::Point2d centre = apply(H, 0.5 * (board.columns - 1), 0.5 * (board.rows - 1));
  d.centre = {centre.x, centre.y};
  d.corners = std::move(corners);
  return {std::move(d), {}};
}

}  // namespace humanav::calibration
