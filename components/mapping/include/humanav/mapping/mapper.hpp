#pragma once
// The mapping pipeline of thesis 4.3/4.4 without DDS: depth clouds are inserted into the local
// OctoMap at the camera's pose in the map when the cloud was taken (the torso's estimated pose
// from localization, carried to the cloud's stamp by odometry, times FK from the torso to the
// camera with the joint readings at that stamp and the calibrated model), then the 2D projection
// over the floor level under the robot is brought up to date.

#include <humanav/mapping/local_map.hpp>
#include <humanav/mapping/projection.hpp>
#include <humanav/robot/calibration.hpp>
#include <humanav/robot/map_pose.hpp>
#include <humanav/robot/state_buffer.hpp>

#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>

namespace humanav::mapping {

struct MapperOptions {
  LocalMapOptions local;
  ProjectionOptions projection;
  double floor_search_up = 0.10;     // m above the lower sole where the floor may be (static map)
  double floor_search_down = 0.30;   // m below it
  int64_t pose_wait_ns = 500'000'000;   // sim time a cloud waits for an estimate at its stamp
  size_t max_pending = 4;            // clouds waiting for their pose (older ones are dropped)
  /// The grid's extent when there is no static map (xmin, ymin, xmax, ymax); empty: the static map's.
  std::vector<double> extent;
};

/// Why the options are unusable (empty when fine).
std::string validate(const MapperOptions& options);

struct CloudUpdate {
  int64_t stamp_ns = 0;
  InsertStats insert;
  double floor_level = 0;
  bool band_rebuilt = false;
  double insert_ms = 0, projection_ms = 0;   // thread CPU time of the two steps
};

class Mapper {
 public:
  Mapper(const robot::RobotModel& nominal, const MapperOptions& options);

  /// The calibrated robot (chapter 2: the nominal model plus robot/calibration) from now on.
  void set_robot(const robot::CalibratedRobot& robot);
  /// The static map (thesis 4.1); the grid covers its horizontal extent unless `extent` is set.
  void set_static_map(std::shared_ptr<const octomap::OcTree> static_map);
  /// Encoder readings in the nominal model's variable order; returns why they are refused.
  std::string add_joints(int64_t stamp_ns, const Eigen::VectorXd& positions);
  std::string add_odometry(int64_t stamp_ns, const geometry::Pose3& torso_in_odom);
  std::string add_estimate(int64_t stamp_ns, const geometry::Pose3& torso_in_map);
  /// Queues a cloud (organized or not) in the camera frame `frame` (a link of the model);
  /// returns why it is refused (unknown frame, no finite point, stamp not newer), or empty.
  std::string add_cloud(int64_t stamp_ns, const std::string& frame, pcl::PointCloud<pcl::PointXYZ>::ConstPtr cloud);

  /// Inserts the queued clouds whose pose is known; `dropped` gets the reasons of clouds that
  /// waited too long.
  std::vector<CloudUpdate> process(std::vector<std::string>* dropped = nullptr);

  /// The projected grid once there is an extent and a floor level.
  const grid::Grid2D* grid() const { return projection_ && projection_->has_band() ? &projection_->grid() : nullptr; }
  const LocalMap& local_map() const { return local_; }
  LocalMap& local_map() { return local_; }
  const ProjectedMap* projection() const { return projection_.get(); }
  /// True when clouds wait for an estimate (none has arrived yet).
  bool waiting_for_pose() const { return !pending_.empty() && !poses_.newest_estimate_stamp(); }

 private:
  struct PendingCloud {
    int64_t stamp_ns;
    std::string frame;
    pcl::PointCloud<pcl::PointXYZ>::ConstPtr cloud;
  };
  std::optional<CloudUpdate> insert(const PendingCloud& cloud, std::string& why_not);
  const robot::Chain& chain_to(const std::string& frame);
  void make_projection(const grid::Grid2D& extent);

  robot::RobotModel nominal_;
  MapperOptions options_;
  robot::CalibratedRobot robot_;
  std::map<std::string, robot::Chain> chains_;   // torso -> frame, of robot_.model()
  robot::Chain torso_to_left_sole_, torso_to_right_sole_;
  robot::JointBuffer joints_;
  robot::MapPoseTracker poses_;
  LocalMap local_;
  std::shared_ptr<const octomap::OcTree> static_map_;
  std::unique_ptr<ProjectedMap> projection_;
  std::deque<PendingCloud> pending_;
  int64_t last_cloud_stamp_ = 0;
};

}  // namespace humanav::mapping
