// mapping: the local OctoMap and its 2D projection (thesis 4.1, 4.3, 4.4).
// In:  rgbd/points, localization/pose, odometry, joints/state, map/static_octomap, robot/calibration.
// Out: map/grid (OccupancyGrid over the floor level under the robot, after every inserted cloud,
//      at most grid_rate_hz), map/local_octomap (the local tree, every octomap_period_s).
// Each cloud waits for the pose estimate at its stamp (localization corrects with the same cloud).
#include <humanav/mapping/mapper.hpp>
#include <humanav/msg/cloud.hpp>
#include <humanav/msg/eigen.hpp>
#include <humanav/msg/grid.hpp>
#include <humanav/msg/joints.hpp>
#include <humanav/msg/octomap.hpp>
#include <humanav/msg/pcl.hpp>
#include <humanav/runtime/calibration_listener.hpp>
#include <humanav/runtime/component.hpp>
#include <humanav/topics.hpp>

namespace {

using humanav::runtime::Component;
namespace dds = humanav::dds;
namespace mapping = humanav::mapping;
namespace msg = humanav::msg;
namespace topics = humanav::topics;

mapping::MapperOptions read_options(humanav::runtime::Params& p) {
  mapping::MapperOptions o;
  auto& l = o.local;
  l.resolution = p.get_in_range("resolution", l.resolution, 0.005, 0.5, "m, voxel and grid cell size (the static map's)");
  l.l_occ = p.get_in_range("l_occ", l.l_occ, 0.01, 10.0, "log odds of a beam's endpoint (4.15)");
  l.l_free = p.get_in_range("l_free", l.l_free, -10.0, -0.01, "log odds of a voxel a beam passes (4.15)");
  l.clamp_min = p.get_in_range("clamp_min", l.clamp_min, 0.001, 0.499, "clamping threshold (probability)");
  l.clamp_max = p.get_in_range("clamp_max", l.clamp_max, 0.501, 0.999, "clamping threshold (probability)");
  l.max_range = p.get_in_range("max_range", l.max_range, 0.1, 20.0, "m: farther readings only clear space");
  l.pixel_stride = p.get_in_range("pixel_stride", l.pixel_stride, 1, 32, "use every n-th pixel in both directions");
  auto& g = l.ground;
  g.height_window = p.get_in_range("ground.height_window", g.height_window, 0.001, 1.0, "m around the floor level");
  g.distance_threshold = p.get_in_range("ground.distance_threshold", g.distance_threshold, 0.001, 0.2, "m, RANSAC inliers");
  o.projection.robot_height = p.get_in_range("robot_height", o.projection.robot_height, 0.05, 3.0,
                                             "m, the robot's vertical extent above the floor (4.4)");
  o.projection.floor_clearance = p.get_in_range("floor_clearance", o.projection.floor_clearance, 0.0, 0.3,
                                                "m above the floor level that is still floor (4.1)");
  o.extent = p.get<std::vector<double>>("extent", {}, "[xmin, ymin, xmax, ymax] of the grid; empty: the static map's");
  o.pose_wait_ns = static_cast<int64_t>(p.get_in_range("pose_wait_s", 0.5, 0.0, 10.0, "s a cloud waits for its estimate") * 1e9);
  if (auto why = mapping::validate(o); !why.empty()) throw humanav::runtime::ParamError("mapping", why);
  return o;
}

struct MappingNode {
  explicit MappingNode(Component& c)
      : component(c),
        nominal(humanav::robot::RobotModel::nao()),
        mapper(nominal, read_options(c.params())),
        grid_period_ns(static_cast<int64_t>(1e9 / c.params().get_in_range("grid_rate_hz", 5.0, 0.1, 100.0, "map/grid at most"))),
        octomap_period_ns(static_cast<int64_t>(
            c.params().get_in_range("octomap_period_s", 5.0, 0.0, 3600.0, "map/local_octomap every (0: never)") * 1e9)),
        names(nominal.variable_names()),
        calibration(c, nominal, [this](const humanav::robot::CalibratedRobot& r, const msg::CalibrationSummary&) {
          mapper.set_robot(r);
        }),
        static_map(c.participant(), topics::map_static_octomap),
        cloud(c.participant(), topics::rgbd_points),
        estimate(c.participant(), topics::localization_pose),
        odometry(c.participant(), topics::odometry, dds::reader_qos(msg::QosProfile::sensor, 64)),
        joints(c.participant(), topics::joints_state, dds::reader_qos(msg::QosProfile::sensor, 64)),
        grid_out(c.participant(), topics::map_grid),
        octomap_out(c.participant(), topics::map_local_octomap) {
    auto& loop = c.loop();
    loop.on_data(static_map, [this](const humanav_msg_OctoMap& m, const dds_sample_info_t&) { on_static_map(m); });
    loop.on_data(odometry, [this](const humanav_msg_Odometry& m, const dds_sample_info_t&) { on_odometry(m); });
    loop.on_data(joints, [this](const humanav_msg_JointState& m, const dds_sample_info_t&) { on_joints(m); });
    loop.on_data(estimate, [this](const humanav_msg_PoseEstimate& m, const dds_sample_info_t&) { on_estimate(m); });
    loop.on_data(cloud, [this](const humanav_msg_PointCloud& m, const dds_sample_info_t&) { on_cloud(m); });
    c.set_health(humanav_msg_HEALTH_OK, "waiting for clouds and pose estimates");
  }

  void on_static_map(const humanav_msg_OctoMap& m) {
    std::shared_ptr<const octomap::OcTree> tree;
    try {
      tree = msg::to_octree(m);
    } catch (const std::exception& e) {
      return component.reject(topics::map_static_octomap.name, e.what());
    }
    component.count_in();
    mapper.set_static_map(tree);
    if (const auto* g = mapper.grid())
      component.log().info("static map: grid {} x {} cells of {} m", g->width, g->height, g->resolution);
    else
      component.log().info("static map received ({} m voxels)", tree->getResolution());
  }

  void on_odometry(const humanav_msg_Odometry& m) {
    if (!msg::is_valid(m.pose)) return component.reject(topics::odometry.name, "pose is not finite or its quaternion not unit");
    if (auto why = mapper.add_odometry(m.header.stamp_ns, msg::to_pose3(m.pose)); !why.empty())
      return component.reject(topics::odometry.name, why);
    component.count_in();
    process();
  }

  void on_joints(const humanav_msg_JointState& m) {
    if (auto why = msg::read_joint_positions(m, names, q); !why.empty()) return component.reject(topics::joints_state.name, why);
    if (auto why = mapper.add_joints(m.header.stamp_ns, q); !why.empty()) return component.reject(topics::joints_state.name, why);
    component.count_in();
  }

  void on_estimate(const humanav_msg_PoseEstimate& m) {
    if (msg::view(m.header.frame_id) != "map")
      return component.reject(topics::localization_pose.name, "frame_id '" + std::string(msg::view(m.header.frame_id)) + "' is not 'map'");
    if (!msg::is_valid(m.pose)) return component.reject(topics::localization_pose.name, "pose is not finite or its quaternion not unit");
    if (auto why = mapper.add_estimate(m.header.stamp_ns, msg::to_pose3(m.pose)); !why.empty())
      return component.reject(topics::localization_pose.name, why);
    component.count_in();
    process();
  }

  void on_cloud(const humanav_msg_PointCloud& m) {
    if (auto why = msg::validate_cloud(m); !why.empty()) return component.reject(topics::rgbd_points.name, why);
    if (auto why = mapper.add_cloud(m.header.stamp_ns, std::string(msg::view(m.header.frame_id)), msg::to_pcl(m, true));
        !why.empty())
      return component.reject(topics::rgbd_points.name, why);
    component.count_in();
    process();
  }

  void process() {
    std::vector<std::string> dropped;
    const auto updates = mapper.process(&dropped);
    if (mapper.waiting_for_pose() && !said_waiting) {
      said_waiting = true;
      component.log().info("waiting for the first localization/pose: clouds are not mapped before it");
    }
    for (const auto& why : dropped) component.reject(topics::rgbd_points.name, why);
    for (const auto& u : updates) {
      if (u.band_rebuilt)
        component.log().info("floor level {:.3f} m: band of {} layers rebuilt", u.floor_level,
                             mapper.projection() ? mapper.projection()->layers() : 0);
      if (!u.insert.ground_found && u.insert.points > 0 && ++no_ground_count % 25 == 1)
        component.log().debug("no ground plane in the cloud at {} ns", u.stamp_ns);
      publish(u.stamp_ns);
    }
  }

  void publish(int64_t stamp) {
    const auto* g = mapper.grid();
    if (!g) return;
    if (last_grid_ns < 0 || stamp - last_grid_ns >= grid_period_ns) {
      last_grid_ns = stamp;
      grid_msg->header.stamp_ns = stamp;
      grid_msg->header.seq = grid_seq++;
      msg::assign(grid_msg->header.frame_id, "map");
      msg::to_grid_msg(*g, *grid_msg);
      grid_out.write(*grid_msg, stamp);
      component.count_out();
    }
    if (octomap_period_ns > 0 && (last_octomap_ns < 0 || stamp - last_octomap_ns >= octomap_period_ns)) {
      last_octomap_ns = stamp;
      mapper.local_map().finish_updates();
      msg::Owned<humanav_msg_OctoMap> tree;
      msg::to_octomap_msg(mapper.local_map().tree(), false, *tree);
      tree->header.stamp_ns = stamp;
      tree->header.seq = octomap_seq++;
      msg::assign(tree->header.frame_id, "map");
      octomap_out.write(*tree, stamp);
      component.count_out();
    }
  }

  Component& component;
  humanav::robot::RobotModel nominal;
  mapping::Mapper mapper;
  int64_t grid_period_ns, octomap_period_ns;
  int64_t last_grid_ns = -1, last_octomap_ns = -1;
  uint32_t grid_seq = 0, octomap_seq = 0;
  size_t no_ground_count = 0;
  bool said_waiting = false;
  std::vector<std::string> names;
  Eigen::VectorXd q;
  msg::Owned<humanav_msg_OccupancyGrid> grid_msg;
  humanav::runtime::CalibrationListener calibration;
  dds::Reader<humanav_msg_OctoMap> static_map;
  dds::Reader<humanav_msg_PointCloud> cloud;
  dds::Reader<humanav_msg_PoseEstimate> estimate;
  dds::Reader<humanav_msg_Odometry> odometry;
  dds::Reader<humanav_msg_JointState> joints;
  dds::Writer<humanav_msg_OccupancyGrid> grid_out;
  dds::Writer<humanav_msg_OctoMap> octomap_out;
};

}  // namespace

int main(int argc, char** argv) {
  return humanav::runtime::run_component(argc, argv, "mapping", [](Component& c) { c.emplace<MappingNode>(c); });
}
