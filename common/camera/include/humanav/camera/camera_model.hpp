#pragma once
// Pinhole camera with the single-coefficient radial distortion of thesis (A.10)/(A.11),
// the one model used by the simulator's renderer and by every algorithm.
//   u = fx (1 + kappa r^2) x/z + cx,  v = fy (1 + kappa r^2) y/z + cy,  r^2 = (x/z)^2 + (y/z)^2
// (A.10 prints r^2 = x^2/z + y^2/z; the normalised form is the dimensionally consistent one.)
// Points are in the optical frame: z forward, x right, y down.

#include <humanav/geometry/se3.hpp>

#include <Eigen/Core>

#include <optional>

namespace humanav::camera {

struct Intrinsics {
  int width = 640;
  int height = 480;
  double fx = 544.0;
  double fy = 544.0;
  double cx = 320.0;
  double cy = 240.0;
  double kappa = 0.0;

  /// Focal lengths for a field of view (rad) at this resolution.
  static Intrinsics from_fov(int width, int height, double hfov, double vfov, double kappa = 0.0);
  Eigen::Matrix3d K() const;
};

/// (A.11) with parameters [fx, fy, cx, cy, kappa]: templated for Ceres autodiff.
template <class S>
Eigen::Matrix<S, 2, 1> project(const S* params, const Eigen::Matrix<S, 3, 1>& p) {
  const S x = p.x() / p.z(), y = p.y() / p.z();
  const S d = S(1) + params[4] * (x * x + y * y);
  return {params[0] * d * x + params[2], params[1] * d * y + params[3]};
}

class CameraModel {
 public:
  CameraModel() = default;
  explicit CameraModel(const Intrinsics& intrinsics) : k_(intrinsics) {}

  const Intrinsics& intrinsics() const { return k_; }
  int width() const { return k_.width; }
  int height() const { return k_.height; }

  /// Pixel of a point in the optical frame; nullopt behind the camera (z <= min_depth).
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p, double min_depth = 1e-6) const;
  /// Normalised image point (x/z, y/z) of a pixel: inverse of (A.11) by Newton iteration.
  Eigen::Vector2d undistort_to_normalized(const Eigen::Vector2d& pixel) const;
  /// Unit viewing ray of a pixel in the optical frame.
  Eigen::Vector3d unproject(const Eigen::Vector2d& pixel) const;
  /// Pixel from a normalised point (x/z, y/z), with distortion.
  Eigen::Vector2d distort_from_normalized(const Eigen::Vector2d& xy) const;
  bool in_image(const Eigen::Vector2d& pixel, double margin = 0.0) const;

 private:
  Intrinsics k_;
};

/// Homography induced by a plane between two views (thesis 3.7): maps undistorted pixels of
/// view j to view j+1. camera_from_plane_* map plane coordinates (plane = its frame's z = 0)
/// into each camera's optical frame, i.e. the extrinsic matrices [R | t] of the views.
Eigen::Matrix3d plane_homography(const Eigen::Matrix3d& K, const geometry::Pose3& camera_from_plane_j,
                                 const geometry::Pose3& camera_from_plane_j1);

/// Optical frame (z forward, x right, y down) relative to a camera link frame (x forward, z up):
/// rpy (-pi/2, 0, -pi/2).
geometry::Pose3 optical_from_link();

}  // namespace humanav::camera
