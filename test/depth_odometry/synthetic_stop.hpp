#pragma once
// A small synthetic world for the depth-odometry and heightmap tests: a floor and boxes, seen
// by the head-mounted depth camera of the nominal Nao (ray-cast analytically, no renderer), and
// a "stop" of the robot: constant odometry, the head looking left then right (thesis 5.5).

#include <humanav/depth_odometry/view_collector.hpp>
#include <humanav/robot/robot_model.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <functional>
#include <vector>

namespace humanav::test {

struct Box {
  Eigen::Vector3d min, max;
};

struct SyntheticWorld {
  std::vector<Box> boxes;
  double floor_z = 0.0;

  /// Distance along a ray to the nearest surface (floor or box), or NaN.
  double cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const {
    double best = INFINITY;
    if (d.z() < -1e-9) best = (floor_z - o.z()) / d.z();
    for (const auto& b : boxes) {   // slab test
      double t0 = 0, t1 = INFINITY;
      for (int i = 0; i < 3; ++i) {
        if (std::abs(d[i]) < 1e-12) {
          if (o[i] < b.min[i] || o[i] > b.max[i]) t0 = INFINITY;
          continue;
        }
        double a = (b.min[i] - o[i]) / d[i], c = (b.max[i] - o[i]) / d[i];
        if (a > c) std::swap(a, c);
        t0 = std::max(t0, a), t1 = std::min(t1, c);
      }
      if (t0 <= t1 && t0 > 0) best = std::min(best, t0);
    }
    return std::isfinite(best) ? best : NAN;
  }
};

/// The depth camera's organized cloud (optical frame: z forward, x right, y down), 58 x 45 deg.
inline pcl::PointCloud<pcl::PointXYZ> depth_cloud(const SyntheticWorld& world, const geometry::Pose3& camera_in_world,
                                                 int width = 96, int height = 72) {
  pcl::PointCloud<pcl::PointXYZ> cloud(width, height);
  const double fx = 0.5 * width / std::tan(0.5 * 58 * M_PI / 180), fy = 0.5 * height / std::tan(0.5 * 45 * M_PI / 180);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      const Eigen::Vector3d ray_optical = Eigen::Vector3d((u + 0.5 - 0.5 * width) / fx, (v + 0.5 - 0.5 * height) / fy, 1).normalized();
      const Eigen::Vector3d d = camera_in_world.linear() * ray_optical;
      const double t = world.cast(camera_in_world.translation(), d);
      auto& p = cloud.at(u, v);
      if (std::isnan(t) || t > 5) {
        p.x = p.y = p.z = NAN;
      } else {
        p.getVector3fMap() = (t * ray_optical).cast<float>();
      }
    }
  return cloud;
}

/// The robot standing: feeds odometry (`torso_odom`), joints (head at the views) and the two
/// clouds (rendered from `torso_true`) into `sink`, starting at `t0`.
struct StopFeeder {
  const robot::RobotModel& model;
  double head_pitch = 20 * M_PI / 180;
  double view_yaw = 17 * M_PI / 180;
  double centre_yaw = 0;   // the navigator turns the views' centre toward unknown terrain

  geometry::Pose3 camera(const geometry::Pose3& torso, double yaw) const {
    robot::JointVector<double> q = model.zero_configuration();
    q[model.variable_index("HeadYaw")] = yaw;
    q[model.variable_index("HeadPitch")] = head_pitch;
    return torso * model.chain("torso", "RgbdCamera_optical").transform<double>(model, q);
  }

  Eigen::VectorXd joints(double yaw) const {
    Eigen::VectorXd q = model.zero_configuration();
    q[model.variable_index("HeadYaw")] = yaw;
    q[model.variable_index("HeadPitch")] = head_pitch;
    return q;
  }

  /// Calls `odometry(stamp, torso, sole)`, `joints(stamp, q)` and `cloud(stamp, cloud)` in stamp order.
  template <class Odometry, class Joints, class Cloud>
  void stand(int64_t t0, const SyntheticWorld& world, const geometry::Pose3& torso_odom, const geometry::Pose3& torso_true,
             Odometry odometry, Joints joint_sink, Cloud cloud_sink) const {
    geometry::Pose3 sole = torso_odom;
    sole.translation().z() -= 0.31;
    const int64_t ms = 1'000'000;
    for (int64_t t = 0; t <= 1600; t += 10) {
      const int64_t stamp = t0 + t * ms;
      const double yaw = centre_yaw + (t < 900 ? view_yaw : -view_yaw);
      if (t % 20 == 0) odometry(stamp, torso_odom, sole);
      joint_sink(stamp, joints(yaw));
      if (t == 800 || t == 1500) cloud_sink(stamp, depth_cloud(world, camera(torso_true, yaw)));
    }
  }
};

/// A cluttered floor: boxes of different sizes around (2, 0).
inline SyntheticWorld cluttered_world() {
  SyntheticWorld w;
  w.boxes = {{{1.0, -0.6, 0}, {1.1, 0.6, 0.06}},    // a bar
             {{1.4, -0.5, 0}, {1.7, -0.2, 0.12}},   // blocks
             {{1.3, 0.25, 0}, {1.5, 0.45, 0.2}},
             {{0.7, 0.5, 0}, {0.9, 0.9, 0.1}},
             {{0.7, -0.9, 0}, {1.0, -0.55, 0.08}},
             {{1.8, -0.1, 0}, {2.0, 0.3, 0.3}}};
  return w;
}

}  // namespace humanav::test
