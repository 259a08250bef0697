#include <humanav/depth_odometry/depth_odometry.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace humanav::depth_odometry {

std::string validate(const DepthOdometryOptions& o) {
  if (auto why = validate(o.views); !why.empty()) return why;
  if (auto why = validate(o.aligner); !why.empty()) return why;
  if (!(o.max_jump_translation > 0) || !(o.max_jump_rotation > 0)) return "max_jump_translation and max_jump_rotation must be positive";
  if (!(o.max_level_angle > 0)) return "max_level_angle must be positive";
  return "";
}

DepthOdometry::DepthOdometry(const robot::RobotModel& nominal, const DepthOdometryOptions& options)
    : options_(options), views_(nominal, options.views), aligner_(options.aligner) {}

DepthCloudOutcome DepthOdometry::add_cloud(int64_t stamp_ns, const std::string& frame, const pcl::PointCloud<pcl::PointXYZ>& cloud) {
  DepthCloudOutcome out;
  auto r = views_.add_cloud(stamp_ns, frame, cloud);
  out.error = std::move(r.error);
  out.not_used = std::move(r.not_used);
  if (r.combined) out.step = process(*r.combined);
  return out;
}

std::string DepthOdometry::jump_too_large(const geometry::Pose3& guess, const geometry::Pose3& result) const {
  const geometry::Pose3 jump = geometry::relative(guess, result);
  const double t = jump.translation().norm(), r = geometry::rotation_angle(guess.linear(), result.linear());
  if (t <= options_.max_jump_translation && r <= options_.max_jump_rotation) return "";
  char text[160];
  std::snprintf(text, sizeof text, "GICP moved the pose by %.1f cm and %.2f deg from odometry (bound %.1f cm, %.2f deg)",
                100 * t, r * 180 / M_PI, 100 * options_.max_jump_translation, options_.max_jump_rotation * 180 / M_PI);
  return text;
}

/// Rotates the correction about the stance sole so that the floor's normal points up.
double DepthOdometry::level(const Eigen::Vector3d& floor_normal_in_odom, const CombinedCloud& cloud) {
  const Eigen::Vector3d n = correction_.linear() * floor_normal_in_odom;
  const double tilt = std::acos(std::clamp(n.z(), -1.0, 1.0));
  if (tilt > options_.max_level_angle) return 0;
  const Eigen::Vector3d pivot = correction_ * cloud.stance_sole_in_odom.translation();
  geometry::Pose3 level = geometry::Pose3::Identity();
  level.linear() = Eigen::Quaterniond::FromTwoVectors(n, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  level.translation() = pivot - level.linear() * pivot;
  correction_ = level * correction_;
  return tilt;
}

OdometryStep DepthOdometry::process(const CombinedCloud& cloud) {
  OdometryStep s;
  s.stamp_ns = cloud.stamp_ns;
  s.odometry = cloud.torso_in_odom;
  s.points = cloud.points->size();
  const double t0 = thread_seconds();
  PreparedCloud prepared = aligner_.prepare(*cloud.points, cloud.stance_sole_in_odom.translation().z());
  s.prepare_seconds = thread_seconds() - t0;
  s.ground_points = prepared.ground_points;
  s.aligned_points = prepared.points->size();
  if (!previous_) {
    s.first = true;   // x_0 = x_hat_0: the first cloud anchors the corrected frame at the odom frame
  } else {
    // Both clouds are in the odom frame of the odometry: R = I is the odometry-propagated guess.
    s.alignment = aligner_.align(prepared, *previous_, geometry::Pose3::Identity(), cloud.torso_in_odom.translation());
    s.fallback = s.alignment.failure;
    const geometry::Pose3 candidate = correction_ * s.alignment.transform;
    if (s.fallback.empty()) s.fallback = jump_too_large(correction_ * cloud.torso_in_odom, candidate * cloud.torso_in_odom);
    if (s.fallback.empty()) {
      correction_ = candidate;
      s.aligned = true;
    }
  }
  if (options_.level_with_floor && prepared.ground_found) s.levelled = level(prepared.ground_normal, cloud);
  s.correction = correction_;
  s.estimate = correction_ * cloud.torso_in_odom;
  s.stance_sole = correction_ * cloud.stance_sole_in_odom;
  previous_ = std::move(prepared);
  return s;
}

}  // namespace humanav::depth_odometry
