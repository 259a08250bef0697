#include <humanav/heightmap/heightmap_builder.hpp>

#include <pcl/common/transforms.h>

#include <cmath>

namespace humanav::heightmap {

std::string validate(const HeightmapOptions& o) {
  if (auto why = validate(o.filter); !why.empty()) return why;
  if (auto why = depth_odometry::validate(o.views); !why.empty()) return why;
  if (!(o.estimate_wait_s >= 0) || o.estimate_wait_s > 60) return "estimate_wait_s must be in [0, 60] s";
  if (!(o.floor_max_range >= 0) || !(o.floor_band >= 0)) return "floor_max_range and floor_band must be >= 0";
  return "";
}

KeptPoints without_far_floor(const pcl::PointCloud<pcl::PointXYZ>& cloud, const std::vector<float>& ranges, size_t split,
                             const Eigen::Vector2d& torso, double sole_z, const HeightmapOptions& o) {
  KeptPoints k;
  k.points.reserve(cloud.size());
  k.ranges.reserve(ranges.size());
  const double r2 = o.floor_max_range * o.floor_max_range;
  for (size_t i = 0; i < cloud.size(); ++i) {
    const auto& p = cloud[i];
    const bool far = o.floor_max_range > 0 && (Eigen::Vector2d(p.x, p.y) - torso).squaredNorm() > r2;
    if (far && std::abs(p.z - sole_z) <= o.floor_band) {
      ++k.far_floor;
      continue;
    }
    if (i < split) ++k.split;
    k.points.push_back(p);
    k.ranges.push_back(ranges[i]);
  }
  return k;
}

HeightmapBuilder::HeightmapBuilder(const robot::RobotModel& nominal, const HeightmapOptions& options)
    : options_(options), views_(nominal, options.views), filter_(options.filter) {}

std::string HeightmapBuilder::add_odometry(int64_t stamp_ns, const geometry::Pose3& torso, const geometry::Pose3& stance) {
  auto why = views_.add_odometry(stamp_ns, torso, stance);
  if (why.empty()) newest_odometry_ns_ = stamp_ns;
  return why;
}

std::string HeightmapBuilder::add_estimate(int64_t stamp_ns, const geometry::Pose3& torso) {
  if (!torso.matrix().allFinite()) return "pose is not finite";
  if (!estimates_.empty() && stamp_ns <= estimates_.back().first) return "estimate stamp not newer than the previous one";
  estimates_.emplace_back(stamp_ns, torso);
  while (estimates_.size() > 16) estimates_.pop_front();
  return "";
}

depth_odometry::CloudResult HeightmapBuilder::add_cloud(int64_t stamp_ns, const std::string& frame,
                                                        const pcl::PointCloud<pcl::PointXYZ>& cloud) {
  auto r = views_.add_cloud(stamp_ns, frame, cloud);
  if (r.combined) {
    pending_.push_back(std::move(*r.combined));
    r.combined.reset();
    while (pending_.size() > 4) pending_.pop_front();
  }
  return r;
}

MapUpdate HeightmapBuilder::insert(const depth_odometry::CombinedCloud& cloud, const geometry::Pose3& correction) {
  MapUpdate u;
  u.stamp_ns = cloud.stamp_ns;
  pcl::PointCloud<pcl::PointXYZ> placed;
  pcl::transformPointCloud(*cloud.points, placed, Eigen::Affine3f(correction.matrix().cast<float>()));
  const Eigen::Vector3d torso = (correction * cloud.torso_in_odom).translation();
  if (last_torso_) walked_ += (torso - *last_torso_).head<2>().norm();
  last_torso_ = torso;
  const double sole_z = (correction * cloud.stance_sole_in_odom).translation().z();
  const KeptPoints kept = without_far_floor(placed, cloud.ranges, cloud.newer_first, torso.head<2>(), sole_z, options_);
  u.far_floor_points = kept.far_floor;
  const Viewpoints from{{(correction * cloud.cameras_in_odom[0]).cast<float>(), (correction * cloud.cameras_in_odom[1]).cast<float>()},
                        kept.split};
  u.insert = filter_.insert(kept.points, kept.ranges, walked_, &from);
  return u;
}

std::vector<MapUpdate> HeightmapBuilder::process() {
  std::vector<MapUpdate> updates;
  const int64_t wait_ns = static_cast<int64_t>(options_.estimate_wait_s * 1e9);
  while (!pending_.empty()) {
    const auto& cloud = pending_.front();
    std::optional<geometry::Pose3> estimate;
    for (const auto& [stamp, pose] : estimates_)
      if (stamp == cloud.stamp_ns) estimate = pose;
    std::string note;
    if (estimate) {
      last_correction_ = *estimate * cloud.torso_in_odom.inverse();   // K = x_t x_hat_t^-1
    } else if (!options_.use_estimates) {
      note = "placed by odometry (use_estimates is off)";
    } else if (newest_odometry_ns_ - cloud.stamp_ns > wait_ns) {
      note = "no depth_odometry pose for this cloud within " + std::to_string(options_.estimate_wait_s) +
             " s: placed with the last correction";
    } else {
      break;   // wait for the estimate
    }
    const geometry::Pose3 correction = options_.use_estimates ? last_correction_ : geometry::Pose3::Identity();
    updates.push_back(insert(cloud, correction));
    updates.back().corrected = estimate.has_value();
    updates.back().note = note;
    pending_.pop_front();
  }
  return updates;
}

}  // namespace humanav::heightmap
