#pragma once
// The heightmap component without DDS: the same combined clouds as depth_odometry (two head
// views per stop, depth_odometry/view_collector.hpp, formed from the same inputs with the same
// reference stamp), placed with the drift-corrected pose and integrated into the Kalman
// heightmap (height_filter.hpp, thesis 5.2).
//
// A combined cloud is in the odom frame of the FK odometry. depth_odometry publishes x_t for
// the same reference stamp; K = x_t x_hat_t^-1 carries the cloud into the corrected frame. The
// cloud waits for that estimate until the odometry is estimate_wait_s past its stamp; then it is
// inserted with the newest correction known (and says so).

#include <humanav/depth_odometry/view_collector.hpp>
#include <humanav/heightmap/height_filter.hpp>

#include <deque>
#include <optional>
#include <string>
#include <vector>

namespace humanav::heightmap {

struct HeightmapOptions {
  HeightFilterOptions filter;
  depth_odometry::ViewOptions views;
  double estimate_wait_s = 3.0;   // sim seconds a combined cloud waits for its depth_odometry pose
  bool use_estimates = true;      // false: odometry alone places the clouds (no depth_odometry running)
  // Far floor: each view's torso tilt is the IMU's at its own instant (~0.3 deg noise), so the two
  // views of a stop are tilted apart and levelling can remove only their common tilt. The floor
  // of the raised views 1.3-2 m away lay 0.5-2 cm above the robot's (clutter_course seed 1,
  // 24 Dec), and a 3 cm step in the mapped floor beyond the passage blocked its plans. Points
  // farther than floor_max_range (horizontally, from the torso) and within floor_band of the
  // stance sole's height are not integrated: that floor is mapped once the low views (which reach
  // ~1.3 m) see it. Obstacles that stand out of the band are mapped at any range. 0: off.
  double floor_max_range = 1.3;   // m
  double floor_band = 0.04;       // m about the stance sole's height
};

/// `cloud` (map frame) without the far floor (HeightmapOptions::floor_max_range): its points and
/// ranges, and `split` (the index of the newer view's first point) counted over the kept points.
struct KeptPoints {
  pcl::PointCloud<pcl::PointXYZ> points;
  std::vector<float> ranges;
  size_t split = 0;
  size_t far_floor = 0;           // points left out
};
KeptPoints without_far_floor(const pcl::PointCloud<pcl::PointXYZ>& cloud, const std::vector<float>& ranges, size_t split,
                             const Eigen::Vector2d& torso, double sole_z, const HeightmapOptions& options);

std::string validate(const HeightmapOptions& options);

struct MapUpdate {
  int64_t stamp_ns = 0;           // the combined cloud's reference stamp
  InsertStats insert;
  size_t far_floor_points = 0;    // left out (HeightmapOptions::floor_max_range)
  bool corrected = false;         // placed with the depth_odometry estimate of its own stamp
  std::string note;               // why not (waited too long, estimates disabled)
};

class HeightmapBuilder {
 public:
  HeightmapBuilder(const robot::RobotModel& nominal, const HeightmapOptions& options = {});

  void set_robot(const robot::CalibratedRobot& robot) { views_.set_robot(robot); }
  std::string add_joints(int64_t stamp_ns, const Eigen::VectorXd& q) { return views_.add_joints(stamp_ns, q); }
  std::string add_odometry(int64_t stamp_ns, const geometry::Pose3& torso, const geometry::Pose3& stance_sole);
  void add_walk_status(int64_t stamp_ns, bool walking) { views_.add_walk_status(stamp_ns, walking); }
  /// depth_odometry/pose: the corrected torso pose at a combined cloud's stamp.
  std::string add_estimate(int64_t stamp_ns, const geometry::Pose3& torso);
  /// A depth cloud; returns the collector's verdict (error / not used / kept).
  depth_odometry::CloudResult add_cloud(int64_t stamp_ns, const std::string& frame, const pcl::PointCloud<pcl::PointXYZ>& cloud);
  /// Integrates the combined clouds whose pose is settled.
  std::vector<MapUpdate> process();
  /// Integrates a combined cloud with correction K (the benchmark drives this directly).
  MapUpdate insert(const depth_odometry::CombinedCloud& cloud, const geometry::Pose3& correction);

  const HeightFilter& filter() const { return filter_; }
  size_t pending() const { return pending_.size(); }

 private:
  HeightmapOptions options_;
  depth_odometry::ViewCollector views_;
  HeightFilter filter_;
  std::deque<depth_odometry::CombinedCloud> pending_;
  std::deque<std::pair<int64_t, geometry::Pose3>> estimates_;   // recent, by stamp
  geometry::Pose3 last_correction_ = geometry::Pose3::Identity();
  int64_t newest_odometry_ns_ = 0;
  std::optional<Eigen::Vector3d> last_torso_;   // for the path length (the filter's prediction step)
  double walked_ = 0;
};

}  // namespace humanav::heightmap
