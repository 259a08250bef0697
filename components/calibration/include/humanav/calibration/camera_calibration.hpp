#pragma once
// Camera-only mode: fx, fy, cx, cy and the single radial coefficient kappa of (A.10/A.11)
// from ordinary photos of a checkerboard (Zhang 1999, as the thesis did with OpenCV before the
// whole-body calibration). OpenCV's calibrateCamera (k1 only; its k1 is kappa, as both use the
// normalised radius) gives the start; the same Ceres machinery as the whole-body calibration
// (LM, Huber or quadratic, covariance) refines intrinsics plus one board pose per image.

#include <humanav/calibration/marker_detector.hpp>
#include <humanav/calibration/optimizer.hpp>
#include <humanav/camera/camera_model.hpp>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace humanav::calibration {

struct CheckerboardSpec {
  BoardSize board{9, 6};
  double square_m = 0.025;
};

/// The inner corners found in one image, OpenCV order (row by row).
struct BoardView {
  std::string name;
  std::vector<Eigen::Vector2d> corners;
};

struct CameraCalibrationOptions {
  Loss loss = Loss::huber;
  /// cornerSubPix corners are good to ~0.1 px; one 2 px off is a mis-detection.
  double huber_scale_px = 2.0;
  int max_iterations = 100;
  int min_views = 3;
  DetectorOptions detector{BoardSize{9, 6}, 40.0, 0.75, 0.02, true};   // distortion bends big boards
};

struct SkippedImage {
  std::string name;
  std::string reason;
};

struct CameraCalibrationResult {
  camera::Intrinsics intrinsics;
  double initial_rmse_px = 0;              // after OpenCV's initialisation, per corner
  double rmse_px = 0;                      // sqrt(mean ||e||^2) over all corners
  Eigen::Matrix<double, 5, 5> covariance = Eigen::Matrix<double, 5, 5>::Zero();   // fx fy cx cy kappa
  bool covariance_valid = false;
  std::vector<geometry::Pose3> board_in_camera;   // per used view, optical frame
  std::vector<std::string> used_views;
  std::vector<SkippedImage> skipped;
  int iterations = 0;
  double seconds = 0;
};

/// Calibrates from detected corners (views with the wrong corner count are skipped). Throws
/// std::runtime_error saying how many views are missing with fewer than options.min_views.
CameraCalibrationResult calibrate_camera(const std::vector<BoardView>& views, const CheckerboardSpec& spec, int width,
                                         int height, const CameraCalibrationOptions& options = {});

/// Detects the board in each image (skipping, with a logged reason, images without a usable
/// board or of another size) and calibrates.
CameraCalibrationResult calibrate_camera_from_images(const std::vector<std::string>& paths, const CheckerboardSpec& spec,
                                                     const CameraCalibrationOptions& options = {});

/// Image files (png, jpg, jpeg, bmp, tif, tiff, pgm, ppm) of a folder, sorted by name.
std::vector<std::string> list_images(const std::string& folder);

}  // namespace humanav::calibration
