#include <humanav/camera/camera_model.hpp>

#include <cmath>

namespace humanav::camera {

Intrinsics Intrinsics::from_fov(int width, int height, double hfov, double vfov, double kappa) {
  Intrinsics k;
  k.width = width;
  k.height = height;
  k.fx = 0.5 * width / std::tan(0.5 * hfov);
  k.fy = 0.5 * height / std::tan(0.5 * vfov);
  k.cx = 0.5 * width;
  k.cy = 0.5 * height;
  k.kappa = kappa;
  return k;
}

Eigen::Matrix3d Intrinsics::K() const {
  Eigen::Matrix3d K;
  K << fx, 0, cx, 0, fy, cy, 0, 0, 1;
  return K;
}

std::optional<Eigen::Vector2d> CameraModel::project(const Eigen::Vector3d& p, double min_depth) const {
  if (p.z() <= min_depth) return std::nullopt;
  return distort_from_normalized({p.x() / p.z(), p.y() / p.z()});
}

Eigen::Vector2d CameraModel::distort_from_normalized(const Eigen::Vector2d& xy) const {
  double d = 1.0 + k_.kappa * xy.squaredNorm();
  return {k_.fx * d * xy.x() + k_.cx, k_.fy * d * xy.y() + k_.cy};
}

Eigen::Vector2d CameraModel::undistort_to_normalized(const Eigen::Vector2d& pixel) const {
  // Distorted normalised point m = (1 + kappa |x|^2) x: solve for the radius along m's direction.
  Eigen::Vector2d m((pixel.x() - k_.cx) / k_.fx, (pixel.y() - k_.cy) / k_.fy);
  double rd = m.norm();
  if (rd < 1e-12 || k_.kappa == 0.0) return m;
  double r = rd;  // Newton on f(r) = r + kappa r^3 - rd
  for (int i = 0; i < 20; ++i) {
    double f = r + k_.kappa * r * r * r - rd;
    double df = 1.0 + 3.0 * k_.kappa * r * r;
    double step = f / df;
    r -= step;
    if (std::abs(step) < 1e-14) break;
  }
  return m * (r / rd);
}

Eigen::Vector3d CameraModel::unproject(const Eigen::Vector2d& pixel) const {
  Eigen::Vector2d xy = undistort_to_normalized(pixel);
  return Eigen::Vector3d(xy.x(), xy.y(), 1.0).normalized();
}

bool CameraModel::in_image(const Eigen::Vector2d& pixel, double margin) const {
  return pixel.x() >= margin && pixel.y() >= margin && pixel.x() <= k_.width - 1 - margin &&
         pixel.y() <= k_.height - 1 - margin;
}

Eigen::Matrix3d plane_homography(const Eigen::Matrix3d& K, const geometry::Pose3& camera_from_plane_j,
                                 const geometry::Pose3& camera_from_plane_j1) {
  // (3.7): H = K [e1 e2 e4]_{j+1} [e1 e2 e4]_j^{-1} K^{-1}
  auto columns_124 = [](const geometry::Pose3& e) {
    Eigen::Matrix3d m;
    m.col(0) = e.linear().col(0);
    m.col(1) = e.linear().col(1);
    m.col(2) = e.translation();
    return m;
  };
  Eigen::Matrix3d H = K * columns_124(camera_from_plane_j1) * columns_124(camera_from_plane_j).inverse() * K.inverse();
  return H / H(2, 2);
}

geometry::Pose3 optical_from_link() { return geometry::pose_from_xyz_rpy(0, 0, 0, -M_PI / 2, 0, -M_PI / 2); }

}  // namespace humanav::camera
