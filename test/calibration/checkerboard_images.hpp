#pragma once
// Synthetic checkerboard images for the detector and camera-only tests: a board texture
// warped by a homography, or seen by a distorted camera (A.10) from a pose.

#include <humanav/calibration/marker_detector.hpp>
#include <humanav/camera/camera_model.hpp>

#include <opencv2/imgproc.hpp>

#include <cmath>

namespace humanav::calibration::test {

/// A board with (columns + 1) x (rows + 1) squares of `square_px` texture pixels and a white
/// quiet zone of one square. Inner corner (c, r) sits at texture pixel origin + square * (c, r).
struct BoardTexture {
  cv::Mat image;           // mono8
  double square_px;
  cv::Point2d origin;      // texture pixel of inner corner (0, 0)

  BoardTexture(BoardSize board, double square = 40.0, int dark = 20, int light = 235) : square_px(square) {
    const int w = static_cast<int>((board.columns + 3) * square), h = static_cast<int>((board.rows + 3) * square);
    image = cv::Mat(h, w, CV_8UC1, cv::Scalar(light));
    origin = {2 * square, 2 * square};
    for (int r = -1; r < board.rows; ++r)
      for (int c = -1; c < board.columns; ++c)
        if ((r + c) % 2 == 0)
          cv::rectangle(image, cv::Rect(cv::Point(static_cast<int>(origin.x + c * square), static_cast<int>(origin.y + r * square)),
                                        cv::Size(static_cast<int>(square), static_cast<int>(square))),
                        cv::Scalar(dark), cv::FILLED);
  }

  /// Texture pixel of board coordinates in squares (inner corner grid). Pixel centres are at
  /// integers (OpenCV's convention), so the edge after pixel x0 + square - 1 lies at + square - 0.5.
  cv::Point2d pixel(double c, double r) const {
    return {origin.x + c * square_px - 0.5, origin.y + r * square_px - 0.5};
  }
};

inline cv::Point2d apply_homography(const cv::Matx33d& H, cv::Point2d p) {
  const cv::Vec3d q = H * cv::Vec3d(p.x, p.y, 1.0);
  return {q[0] / q[2], q[1] / q[2]};
}

/// Warps the texture into a background image (mono8) with H (texture -> image).
inline void draw_warped(cv::Mat& image, const BoardTexture& board, const cv::Matx33d& H) {
  cv::Mat warped, mask;
  cv::warpPerspective(board.image, warped, cv::Mat(H), image.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::warpPerspective(cv::Mat(board.image.size(), CV_8UC1, cv::Scalar(255)), mask, cv::Mat(H), image.size(),
                      cv::INTER_NEAREST, cv::BORDER_CONSTANT, cv::Scalar(0));
  warped.copyTo(image, mask);
}

/// H mapping texture pixels to the image: the board centre lands on `centre`, scaled, rotated
/// in the image plane, and tilted by a projective term.
inline cv::Matx33d board_homography(const BoardTexture& board, BoardSize size, cv::Point2d centre, double scale,
                                    double angle, double tilt_x, double tilt_y) {
  const cv::Point2d c = board.pixel(0.5 * (size.columns - 1), 0.5 * (size.rows - 1));
  const cv::Matx33d to_origin(1, 0, -c.x, 0, 1, -c.y, 0, 0, 1);
  const cv::Matx33d projective(1, 0, 0, 0, 1, 0, tilt_x, tilt_y, 1);
  const double co = std::cos(angle) * scale, si = std::sin(angle) * scale;
  const cv::Matx33d similarity(co, -si, centre.x, si, co, centre.y, 0, 0, 1);
  return similarity * projective * to_origin;
}

/// The board (square_m metres per square) seen from camera_from_board through the distorted
/// camera: each pixel is undistorted, intersected with the board plane and looked up.
inline cv::Mat render_view(const BoardTexture& board, double square_m, const camera::CameraModel& camera,
                           const geometry::Pose3& camera_from_board, int background = 128) {
  cv::Mat map_x(camera.height(), camera.width(), CV_32FC1), map_y(camera.height(), camera.width(), CV_32FC1);
  const Eigen::Matrix3d R = camera_from_board.linear();
  const Eigen::Vector3d t = camera_from_board.translation();
  for (int v = 0; v < camera.height(); ++v)
    for (int u = 0; u < camera.width(); ++u) {
      const Eigen::Vector2d xy = camera.undistort_to_normalized({u, v});
      const Eigen::Vector3d ray = R.transpose() * Eigen::Vector3d(xy.x(), xy.y(), 1.0);
      const Eigen::Vector3d origin = -R.transpose() * t;
      const double lambda = -origin.z() / ray.z();
      const Eigen::Vector3d p = origin + lambda * ray;   // on the board plane z = 0
      const cv::Point2d texel = board.pixel(p.x() / square_m, p.y() / square_m);
      map_x.at<float>(v, u) = lambda > 0 ? static_cast<float>(texel.x) : -1.f;
      map_y.at<float>(v, u) = lambda > 0 ? static_cast<float>(texel.y) : -1.f;
    }
  cv::Mat image;
  cv::remap(board.image, image, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(background));
  return image;
}

}  // namespace humanav::calibration::test
