#pragma once
// Rigid-body helpers on Eigen: poses as Isometry3, the compounding operators of thesis
// (4.3) (x_t ⊖ x_{t-1}, ⊕), roll-pitch-yaw as in chapter 4, interpolation, and 2D poses.
// Templated on the scalar where algorithms differentiate through them (Ceres Jets).

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>

namespace humanav::geometry {

template <class S>
using Isometry3 = Eigen::Transform<S, 3, Eigen::Isometry>;
using Pose3 = Isometry3<double>;
using Vector3 = Eigen::Vector3d;

/// Rotation about a unit axis by angle (Rodrigues), usable with Ceres Jets.
template <class S>
Eigen::Matrix<S, 3, 3> axis_angle_rotation(const Eigen::Matrix<S, 3, 1>& unit_axis, const S& angle) {
  using std::cos;
  using std::sin;
  const S c = cos(angle), s = sin(angle), t = S(1) - c;
  const S x = unit_axis.x(), y = unit_axis.y(), z = unit_axis.z();
  Eigen::Matrix<S, 3, 3> R;
  R << t * x * x + c, t * x * y - s * z, t * x * z + s * y,  //
      t * x * y + s * z, t * y * y + c, t * y * z - s * x,   //
      t * x * z - s * y, t * y * z + s * x, t * z * z + c;
  return R;
}

/// R = Rz(yaw) * Ry(pitch) * Rx(roll): rotations about the fixed x, y, z axes (thesis 4.2).
template <class S>
Eigen::Matrix<S, 3, 3> rotation_from_rpy(const S& roll, const S& pitch, const S& yaw) {
  using std::cos;
  using std::sin;
  const S cr = cos(roll), sr = sin(roll), cp = cos(pitch), sp = sin(pitch), cy = cos(yaw), sy = sin(yaw);
  Eigen::Matrix<S, 3, 3> R;
  R << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
      sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,   //
      -sp, cp * sr, cp * cr;
  return R;
}

/// Roll, pitch, yaw of R = Rz(yaw) Ry(pitch) Rx(roll); pitch in [-pi/2, pi/2].
Eigen::Vector3d rpy_from_rotation(const Eigen::Matrix3d& R);

/// Pose from position and roll, pitch, yaw.
Pose3 pose_from_xyz_rpy(double x, double y, double z, double roll, double pitch, double yaw);
Pose3 pose_from_xyz_rpy(const Eigen::Matrix<double, 6, 1>& xyz_rpy);
/// [x y z roll pitch yaw] of a pose.
Eigen::Matrix<double, 6, 1> xyz_rpy(const Pose3& pose);

/// Relative motion from `from` to `to` expressed in `from`'s frame: to ⊖ from (thesis 4.3).
Pose3 relative(const Pose3& from, const Pose3& to);
/// Applies a relative motion: pose ⊕ delta.
inline Pose3 compose(const Pose3& pose, const Pose3& delta) { return pose * delta; }

/// Interpolates translation linearly and rotation by slerp, t in [0, 1].
Pose3 interpolate(const Pose3& a, const Pose3& b, double t);

/// Angle wrapped to (-pi, pi].
double normalize_angle(double angle);
/// Yaw of a pose (heading of its x axis in the xy plane).
double yaw_of(const Pose3& pose);

/// A planar pose (x, y, theta).
struct Pose2 {
  double x = 0, y = 0, theta = 0;
};

/// Pose2 as a 3D pose at height z.
Pose3 to_pose3(const Pose2& p, double z = 0.0);
/// Projection of a 3D pose onto the floor: x, y and yaw.
Pose2 to_pose2(const Pose3& p);
/// a ⊕ b for planar poses.
Pose2 compose(const Pose2& a, const Pose2& b);
/// b ⊖ a for planar poses (b relative to a).
Pose2 relative(const Pose2& a, const Pose2& b);

/// Rotation angle (rad) of the relative rotation between two orientations.
double rotation_angle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);

}  // namespace humanav::geometry
