#pragma once
// Checkerboard marker detection (thesis 2.3: "one checkerboard marker per end-effector, which
// we detect in the image using the corresponding OpenCV function; we only consider the centre
// point"): findChessboardCorners + cornerSubPix, then checks that reject ambiguous detections.

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <optional>
#include <string>
#include <vector>

namespace humanav::calibration {

/// Inner corners of a checkerboard (a 4 x 3 board has 5 x 4 squares).
struct BoardSize {
  int columns = 4;
  int rows = 3;
};

struct DetectorOptions {
  BoardSize board;
  /// Difference of the mean grey level of the dark and the light squares below which the
  /// detection is refused (glare, shadow, a board seen edge-on).
  double min_contrast = 40.0;
  /// The refined corners must fit a homography of the board plane to within
  /// max(max_grid_error_px, max_grid_error_fraction * board diagonal) RMS: otherwise the
  /// corners were mis-associated (a fold, a partial board, a second board).
  double max_grid_error_px = 0.75;
  double max_grid_error_fraction = 0.01;
  /// Refuse when a second board is found after masking the first one: its centre would be
  /// ambiguous.
  bool reject_second_board = true;
};

struct BoardDetection {
  std::vector<cv::Point2f> corners;   // OpenCV order: row by row
  Eigen::Vector2d centre{0, 0};       // image of the board centre (see detect_marker)
  double contrast = 0;                // grey levels
  double grid_error_px = 0;           // RMS distance of the corners to the fitted homography
};

struct DetectionResult {
  std::optional<BoardDetection> board;
  std::string rejection;   // why there is no detection
  explicit operator bool() const { return board.has_value(); }
};

/// Finds the board in an 8-bit image (rgb8, rgba8 or mono8) and reports its inner corners.
/// The centre is the homography image of the board's centre: exact under perspective for a
/// plane (the mean of the corners is not), and equal to the mean of the corners for a
/// fronto-parallel board.
DetectionResult detect_checkerboard(const cv::Mat& image, const DetectorOptions& options = {});

/// The marker measurement z_hat of (2.7): detect_checkerboard with the marker's board size.
inline DetectionResult detect_marker(const cv::Mat& image, const DetectorOptions& options = {}) {
  return detect_checkerboard(image, options);
}

}  // namespace humanav::calibration
