#include <humanav/mapping/mapper.hpp>
#include <humanav/process/cpu_time.hpp>

#include <cmath>
#include <ctime>

namespace humanav::mapping {

namespace {

using process::thread_cpu_ms;

bool finite(const geometry::Pose3& p) { return p.matrix().allFinite(); }

}  // namespace

std::string validate(const MapperOptions& o) {
  if (auto why = validate(o.local); !why.empty()) return why;
  if (!(o.projection.robot_height > o.projection.floor_clearance) || o.projection.floor_clearance < 0)
    return "need robot_height > floor_clearance >= 0";
  if (!o.extent.empty() && (o.extent.size() != 4 || !(o.extent[2] > o.extent[0]) || !(o.extent[3] > o.extent[1])))
    return "extent must be [xmin, ymin, xmax, ymax] with max > min";
  if (o.max_pending < 1) return "max_pending must be >= 1";
  return "";
}

Mapper::Mapper(const robot::RobotModel& nominal, const MapperOptions& options)
    : nominal_(nominal), options_(options), robot_(nominal), local_(options.local) {
  set_robot(robot_);
  if (!options_.extent.empty())
    make_projection(grid::Grid2D::covering({options_.extent[0], options_.extent[1]},
                                           {options_.extent[2], options_.extent[3]}, options_.local.resolution));
}

void Mapper::set_robot(const robot::CalibratedRobot& robot) {
  robot_ = robot;
  chains_.clear();
  torso_to_left_sole_ = robot_.model().chain("torso", "l_sole");
  torso_to_right_sole_ = robot_.model().chain("torso", "r_sole");
}

void Mapper::make_projection(const grid::Grid2D& extent) {
  projection_ = std::make_unique<ProjectedMap>(extent, options_.local.resolution, options_.projection);
  projection_->set_static_map(static_map_);
  local_.set_observer([p = projection_.get()](const octomap::OcTreeKey& k, float l) { p->on_local_voxel(k, l); });
}

void Mapper::set_static_map(std::shared_ptr<const octomap::OcTree> static_map) {
  static_map_ = std::move(static_map);
  if (options_.extent.empty() && static_map_) {
    double x0, y0, z0, x1, y1, z1;
    static_map_->getMetricMin(x0, y0, z0);
    static_map_->getMetricMax(x1, y1, z1);
    make_projection(grid::Grid2D::covering({x0, y0}, {x1, y1}, options_.local.resolution));
  } else if (projection_) {
    projection_->set_static_map(static_map_);
    if (auto floor = projection_->floor_level()) projection_->set_floor(*floor, local_.tree(), true);
  }
}

std::string Mapper::add_joints(int64_t stamp_ns, const Eigen::VectorXd& positions) {
  if (positions.size() != static_cast<Eigen::Index>(nominal_.num_variables())) return "wrong number of joints";
  if (!positions.allFinite()) return "joint positions are not finite";
  if (!joints_.add(stamp_ns, positions)) return "joint stamp not newer than the previous one";
  return "";
}

std::string Mapper::add_odometry(int64_t stamp_ns, const geometry::Pose3& torso_in_odom) {
  if (!finite(torso_in_odom)) return "odometry pose is not finite";
  if (!poses_.add_odometry(stamp_ns, torso_in_odom)) return "odometry stamp not newer than the previous one";
  return "";
}

std::string Mapper::add_estimate(int64_t stamp_ns, const geometry::Pose3& torso_in_map) {
  if (!finite(torso_in_map)) return "pose estimate is not finite";
  if (!poses_.add_estimate(stamp_ns, torso_in_map)) return "pose estimate stamp not newer than the previous one";
  return "";
}

const robot::Chain& Mapper::chain_to(const std::string& frame) {
  auto it = chains_.find(frame);
  if (it == chains_.end()) it = chains_.emplace(frame, robot_.model().chain("torso", frame)).first;
  return it->second;
}

std::string Mapper::add_cloud(int64_t stamp_ns, const std::string& frame, pcl::PointCloud<pcl::PointXYZ>::ConstPtr cloud) {
  if (!nominal_.find_link(frame)) return "cloud frame '" + frame + "' is not a link of the robot";
  if (!cloud || cloud->empty()) return "cloud is empty";
  bool any = false;
  for (const auto& p : cloud->points)
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) {
      any = true;
      break;
    }
  if (!any) return "cloud has no finite point";
  if (stamp_ns <= last_cloud_stamp_) return "cloud stamp not newer than the previous cloud's";
  last_cloud_stamp_ = stamp_ns;
  pending_.push_back({stamp_ns, frame, std::move(cloud)});
  return "";
}

std::vector<CloudUpdate> Mapper::process(std::vector<std::string>* dropped) {
  std::vector<CloudUpdate> out;
  auto drop = [&](const PendingCloud& c, const std::string& why) {
    if (dropped) dropped->push_back("cloud at " + std::to_string(c.stamp_ns) + " ns: " + why);
  };
  while (pending_.size() > options_.max_pending) {
    // Before the first estimate this is waiting, not falling behind: not reported.
    if (poses_.newest_estimate_stamp()) drop(pending_.front(), "superseded (mapping fell behind)");
    pending_.pop_front();
  }
  while (!pending_.empty()) {
    const PendingCloud& c = pending_.front();
    const auto estimate = poses_.newest_estimate_stamp();
    const auto odometry = poses_.newest_odometry_stamp();
    // Wait for the estimate at the cloud's stamp (localization corrects with this very cloud),
    // at most pose_wait_ns of sim time; then odometry carries the newest estimate forward.
    const bool estimate_covers = estimate && *estimate >= c.stamp_ns;
    const bool waited = estimate && odometry && *odometry >= c.stamp_ns + options_.pose_wait_ns;
    if (!estimate_covers && !waited) {
      if (!estimate && odometry && *odometry > c.stamp_ns + 4 * options_.pose_wait_ns) {
        pending_.pop_front();   // no estimate at all yet: nothing to map with
        continue;
      }
      break;
    }
    std::string why;
    if (auto update = insert(c, why))
      out.push_back(*update);
    else
      drop(c, why);
    pending_.pop_front();
  }
  return out;
}

std::optional<CloudUpdate> Mapper::insert(const PendingCloud& c, std::string& why) {
  const auto torso = poses_.at(c.stamp_ns);
  if (!torso) {
    why = "no pose at its stamp";
    return std::nullopt;
  }
  const auto encoders = joints_.at(c.stamp_ns);
  if (!encoders) {
    why = "no joint readings at its stamp";
    return std::nullopt;
  }
  const robot::JointVector<double> q = robot_.joint_angles(*encoders);
  const geometry::Pose3 camera = *torso * chain_to(c.frame).transform(robot_.model(), q);

  // Floor level under the robot (4.4): below the lower sole, from the static map when there is one.
  const double sole_z = std::min((*torso * torso_to_left_sole_.transform(robot_.model(), q)).translation().z(),
                                 (*torso * torso_to_right_sole_.transform(robot_.model(), q)).translation().z());
  double floor = sole_z;
  if (static_map_)
    if (auto top = floor_top_below(*static_map_, torso->translation().x(), torso->translation().y(),
                                   sole_z + options_.floor_search_up, sole_z - options_.floor_search_down))
      floor = *top;

  CloudUpdate u;
  u.stamp_ns = c.stamp_ns;
  u.floor_level = floor;
  if (projection_) u.band_rebuilt = projection_->set_floor(floor, local_.tree());
  const double t0 = thread_cpu_ms();
  u.insert = local_.insert(*c.cloud, camera, floor);
  const double t1 = thread_cpu_ms();
  if (projection_) projection_->update();
  u.insert_ms = t1 - t0;
  u.projection_ms = thread_cpu_ms() - t1;
  return u;
}

}  // namespace humanav::mapping
