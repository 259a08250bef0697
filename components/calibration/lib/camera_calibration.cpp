#include <humanav/calibration/camera_calibration.hpp>

#include <ceres/ceres.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <spdlog/spdlog.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <chrono>
#include <filesystem>
#include <stdexcept>

namespace humanav::calibration {
namespace {

/// One corner: observed - proj(K, kappa; R X + t) (A.11), board pose as camera_from_board.
struct BoardCornerCost {
  Eigen::Vector3d point;      // on the board, z = 0
  Eigen::Vector2d observed;

  template <class T>
  bool operator()(const T* intrinsics, const T* rotation, const T* translation, T* residual) const {
    Eigen::Map<const Eigen::Quaternion<T>> camera_from_board(rotation);
    const Eigen::Matrix<T, 3, 1> p =
        camera_from_board * point.cast<T>() + Eigen::Matrix<T, 3, 1>(translation[0], translation[1], translation[2]);
    const Eigen::Matrix<T, 2, 1> pixel = camera::project<T>(intrinsics, p);
    residual[0] = T(observed.x()) - pixel.x();
    residual[1] = T(observed.y()) - pixel.y();
    return true;
  }
};

std::vector<Eigen::Vector3d> board_points(const CheckerboardSpec& spec) {
  std::vector<Eigen::Vector3d> points;
  for (int r = 0; r < spec.board.rows; ++r)
    for (int c = 0; c < spec.board.columns; ++c) points.emplace_back(c * spec.square_m, r * spec.square_m, 0.0);
  return points;
}

struct ViewPose {
  std::array<double, 4> rotation;   // Eigen quaternion storage x y z w
  std::array<double, 3> translation;
};

/// Zhang's closed form and OpenCV's refinement with k1 only (= kappa), no tangential terms.
std::array<double, 5> opencv_initialisation(const std::vector<BoardView>& views, const CheckerboardSpec& spec, int width,
                                            int height, std::vector<ViewPose>& poses) {
  std::vector<std::vector<cv::Point3f>> object(views.size());
  std::vector<std::vector<cv::Point2f>> image(views.size());
  for (size_t v = 0; v < views.size(); ++v) {
    for (const auto& p : board_points(spec)) object[v].emplace_back(p.x(), p.y(), p.z());
    for (const auto& c : views[v].corners) image[v].emplace_back(c.x(), c.y());
  }
  cv::Mat K, distortion;
  std::vector<cv::Mat> rvecs, tvecs;
  cv::calibrateCamera(object, image, cv::Size(width, height), K, distortion, rvecs, tvecs,
                      cv::CALIB_FIX_K2 | cv::CALIB_FIX_K3 | cv::CALIB_ZERO_TANGENT_DIST);
  poses.clear();
  for (size_t v = 0; v < views.size(); ++v) {
    cv::Mat R;
    cv::Rodrigues(rvecs[v], R);
    Eigen::Matrix3d rotation;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) rotation(i, j) = R.at<double>(i, j);
    const Eigen::Quaterniond q(rotation);
    poses.push_back({{q.x(), q.y(), q.z(), q.w()},
                     {tvecs[v].at<double>(0), tvecs[v].at<double>(1), tvecs[v].at<double>(2)}});
  }
  return {K.at<double>(0, 0), K.at<double>(1, 1), K.at<double>(0, 2), K.at<double>(1, 2), distortion.at<double>(0)};
}

double corner_rmse(const std::vector<BoardView>& views, const CheckerboardSpec& spec, const std::array<double, 5>& k,
                   const std::vector<ViewPose>& poses) {
  double sum = 0;
  long n = 0;
  const auto points = board_points(spec);
  for (size_t v = 0; v < views.size(); ++v)
    for (size_t i = 0; i < points.size(); ++i) {
      double r[2];
      BoardCornerCost{points[i], views[v].corners[i]}(k.data(), poses[v].rotation.data(), poses[v].translation.data(), r);
      sum += r[0] * r[0] + r[1] * r[1];
      ++n;
    }
  return std::sqrt(sum / static_cast<double>(n));
}

bool intrinsics_covariance(ceres::Problem& problem, double* intrinsics, double sigma2, Eigen::Matrix<double, 5, 5>& out) {
  ceres::Covariance::Options options;
  options.algorithm_type = ceres::DENSE_SVD;
  options.num_threads = 1;
  ceres::Covariance covariance(options);
  const std::vector<std::pair<const double*, const double*>> blocks{{intrinsics, intrinsics}};
  if (!covariance.Compute(blocks, &problem)) return false;
  Eigen::Matrix<double, 5, 5, Eigen::RowMajor> m;
  if (!covariance.GetCovarianceBlock(intrinsics, intrinsics, m.data())) return false;
  out = sigma2 * m;
  return true;
}

}  // namespace

CameraCalibrationResult calibrate_camera(const std::vector<BoardView>& all_views, const CheckerboardSpec& spec, int width,
                                         int height, const CameraCalibrationOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  CameraCalibrationResult result;
  const size_t corners_per_view = static_cast<size_t>(spec.board.columns * spec.board.rows);
  std::vector<BoardView> views;
  for (const auto& v : all_views) {
    if (v.corners.size() == corners_per_view) views.push_back(v);
    else result.skipped.push_back({v.name, "has " + std::to_string(v.corners.size()) + " corners, the board " +
                                               std::to_string(corners_per_view)});
  }
  if (static_cast<int>(views.size()) < options.min_views)
    throw std::runtime_error("camera calibration needs at least " + std::to_string(options.min_views) +
                             " checkerboard views, got " + std::to_string(views.size()) + ": " +
                             std::to_string(options.min_views - static_cast<int>(views.size())) + " missing");

  std::vector<ViewPose> poses;
  std::array<double, 5> k = opencv_initialisation(views, spec, width, height, poses);
  result.initial_rmse_px = corner_rmse(views, spec, k, poses);

  ceres::Problem problem;
  ceres::LossFunction* loss = options.loss == Loss::huber ? new ceres::HuberLoss(options.huber_scale_px) : nullptr;
  const auto points = board_points(spec);
  for (size_t v = 0; v < views.size(); ++v) {
    for (size_t i = 0; i < points.size(); ++i)
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<BoardCornerCost, 2, 5, 4, 3>(
                                   new BoardCornerCost{points[i], views[v].corners[i]}),
                               loss, k.data(), poses[v].rotation.data(), poses[v].translation.data());
    problem.SetManifold(poses[v].rotation.data(), new ceres::EigenQuaternionManifold);
  }
  ceres::Solver::Options solver;
  solver.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  solver.linear_solver_type = ceres::DENSE_SCHUR;   // board poses eliminated: one 5 x 5 system
  solver.max_num_iterations = options.max_iterations;
  solver.function_tolerance = 1e-12;
  solver.parameter_tolerance = 1e-12;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);

  result.intrinsics = camera::Intrinsics{width, height, k[0], k[1], k[2], k[3], k[4]};
  result.rmse_px = corner_rmse(views, spec, k, poses);
  result.iterations = summary.num_successful_steps + summary.num_unsuccessful_steps;
  const double residuals = 2.0 * static_cast<double>(views.size() * points.size());
  const double parameters = 5.0 + 6.0 * static_cast<double>(views.size());
  if (residuals > parameters)
    result.covariance_valid =
        intrinsics_covariance(problem, k.data(), 2.0 * summary.final_cost / (residuals - parameters), result.covariance);
  for (size_t v = 0; v < views.size(); ++v) {
    geometry::Pose3 pose = geometry::Pose3::Identity();
    const auto& r = poses[v].rotation;
    pose.linear() = Eigen::Quaterniond(r[3], r[0], r[1], r[2]).normalized().toRotationMatrix();
    pose.translation() = Eigen::Vector3d(poses[v].translation[0], poses[v].translation[1], poses[v].translation[2]);
    result.board_in_camera.push_back(pose);
    result.used_views.push_back(views[v].name);
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

CameraCalibrationResult calibrate_camera_from_images(const std::vector<std::string>& paths, const CheckerboardSpec& spec,
                                                     const CameraCalibrationOptions& options) {
  DetectorOptions detector = options.detector;
  detector.board = spec.board;
  std::vector<BoardView> views;
  std::vector<SkippedImage> skipped;
  int width = 0, height = 0;
  for (const auto& path : paths) {
    cv::Mat bgr = cv::imread(path, cv::IMREAD_COLOR);
    std::string reason;
    if (bgr.empty()) reason = "cannot read the image";
    else if (width && (bgr.cols != width || bgr.rows != height)) reason = "image size differs from the first image";
    DetectionResult detection;
    if (reason.empty()) {
      cv::Mat rgb;
      cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
      detection = detect_checkerboard(rgb, detector);
      if (!detection) reason = detection.rejection;
    }
    if (!reason.empty()) {
      spdlog::warn("calibrate-camera: skipping {}: {}", path, reason);
      skipped.push_back({path, reason});
      continue;
    }
    width = bgr.cols;
    height = bgr.rows;
    BoardView view{path, {}};
    for (const auto& c : detection.board->corners) view.corners.emplace_back(c.x, c.y);
    views.push_back(std::move(view));
  }
  CameraCalibrationResult result = calibrate_camera(views, spec, width, height, options);
  result.skipped.insert(result.skipped.begin(), skipped.begin(), skipped.end());
  return result;
}

std::vector<std::string> list_images(const std::string& folder) {
  static const std::vector<std::string> extensions{".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".pgm", ".ppm"};
  std::vector<std::string> paths;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (!entry.is_regular_file()) continue;
    std::string ext = entry.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (std::find(extensions.begin(), extensions.end(), ext) != extensions.end()) paths.push_back(entry.path().string());
  }
  std::sort(paths.begin(), paths.end());
  return paths;
}

}  // namespace humanav::calibration
