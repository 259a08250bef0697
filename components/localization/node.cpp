// localization: 6D Monte Carlo localization of the torso in the static OctoMap (thesis 4.2).
// In:  map/static_octomap, rgbd/points, odometry, joints/state, imu, robot/calibration,
//      localization/initial_pose.
// Out: localization/pose (PoseEstimate, 6x6 covariance, one per used cloud, stamped with the
//      cloud's stamp), localization/particles.
// Parameters: components/localization/config/localization.yaml; models: docs/localization.md.
#include <humanav/localization/localizer.hpp>
#include <humanav/localization/params.hpp>
#include <humanav/msg/calibration.hpp>
#include <humanav/msg/cloud.hpp>
#include <humanav/msg/eigen.hpp>
#include <humanav/msg/joints.hpp>
#include <humanav/msg/octomap.hpp>
#include <humanav/runtime/component.hpp>
#include <humanav/topics.hpp>

#include <chrono>

namespace {

using humanav::runtime::Component;
namespace dds = humanav::dds;
namespace loc = humanav::localization;
namespace msg = humanav::msg;
namespace topics = humanav::topics;

struct LocalizationNode {
  explicit LocalizationNode(Component& c)
      : component(c),
        nominal(humanav::robot::RobotModel::nao()),
        localizer(nominal, loc::read_options(c.params())),
        publish_particles(c.params().get("publish_particles", true, "publish localization/particles")),
        log_period_ns(static_cast<int64_t>(c.params().get_in_range("log_period_s", 5.0, 0.0, 3600.0,
                                                                    "sim seconds between status lines (0: none)") * 1e9)),
        names(nominal.variable_names()),
        map(c.participant(), topics::map_static_octomap),
        calibration(c.participant(), topics::robot_calibration),
        cloud(c.participant(), topics::rgbd_points),
        odometry(c.participant(), topics::odometry, dds::reader_qos(msg::QosProfile::sensor, 64)),
        joints(c.participant(), topics::joints_state, dds::reader_qos(msg::QosProfile::sensor, 64)),
        imu(c.participant(), topics::imu, dds::reader_qos(msg::QosProfile::sensor, 64)),
        initial_pose(c.participant(), topics::localization_initial_pose),
        pose_out(c.participant(), topics::localization_pose),
        particles_out(c.participant(), topics::localization_particles) {
    auto& loop = c.loop();
    // State first: the loop serves readers in this order when several have data.
    loop.on_data(map, [this](const humanav_msg_OctoMap& m, const dds_sample_info_t&) { on_map(m); });
    loop.on_data(calibration, [this](const humanav_msg_Calibration& m, const dds_sample_info_t&) { on_calibration(m); });
    loop.on_data(odometry, [this](const humanav_msg_Odometry& m, const dds_sample_info_t&) { on_odometry(m); });
    loop.on_data(joints, [this](const humanav_msg_JointState& m, const dds_sample_info_t&) { on_joints(m); });
    loop.on_data(imu, [this](const humanav_msg_Imu& m, const dds_sample_info_t&) { on_imu(m); });
    loop.on_data(initial_pose, [this](const humanav_msg_PoseEstimate& m, const dds_sample_info_t&) { on_initial_pose(m); });
    loop.on_data(cloud, [this](const humanav_msg_PointCloud& m, const dds_sample_info_t&) { on_cloud(m); });
    const auto& o = localizer.options();
    c.log().info("{} particles, {} rays per cloud, initial pose: {}", o.particles, o.sampling.rays,
                 o.global_init ? "global" : (o.initial_pose.empty() ? "from localization/initial_pose" : "parameter"));
  }

  void on_map(const humanav_msg_OctoMap& m) {
    component.count_in();
    std::unique_ptr<octomap::OcTree> tree;
    try {
      tree = msg::to_octree(m);
    } catch (const std::exception& e) {
      return component.reject(topics::map_static_octomap.name, e.what());
    }
    const auto t0 = std::chrono::steady_clock::now();
    if (auto reason = localizer.set_map(*tree); !reason.empty()) return component.reject(topics::map_static_octomap.name, reason);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const auto* grid = localizer.map();
    const auto size = grid->size();
    component.log().info("static map: {} occupied voxels at {} m; ray-casting grid {} x {} x {} ({:.1f} MB) built in {:.0f} ms",
                         grid->occupied_voxels(), grid->resolution(), size.x(), size.y(), size.z(), 1e-6 * grid->bytes(), ms);
    component.set_health(humanav_msg_HEALTH_OK, localizer.initialized() ? "tracking" : "waiting for an initial pose");
  }

  void on_calibration(const humanav_msg_Calibration& m) {
    component.count_in();
    std::string reason;
    try {
      reason = localizer.set_calibration(msg::from_calibration_msg(m));
    } catch (const std::exception& e) {
      reason = e.what();
    }
    if (!reason.empty()) return component.reject(topics::robot_calibration.name, reason);
    component.log().info("applying robot/calibration");
  }

  void on_odometry(const humanav_msg_Odometry& m) {
    if (!msg::is_valid(m.pose) || !msg::is_valid(m.stance_foot_pose))
      return component.reject(topics::odometry.name, "pose is not finite or its quaternion not unit");
    if (auto reason = localizer.add_odometry(m.header.stamp_ns, msg::to_pose3(m.pose), msg::to_pose3(m.stance_foot_pose));
        !reason.empty())
      return component.reject(topics::odometry.name, reason);
    component.count_in();
  }

  void on_joints(const humanav_msg_JointState& m) {
    if (auto reason = msg::read_joint_positions(m, names, q); !reason.empty()) return component.reject(topics::joints_state.name, reason);
    if (auto reason = localizer.add_joints(m.header.stamp_ns, q); !reason.empty()) return component.reject(topics::joints_state.name, reason);
    component.count_in();
  }

  void on_imu(const humanav_msg_Imu& m) {
    if (auto reason = localizer.add_imu(m.header.stamp_ns, m.roll, m.pitch); !reason.empty()) return component.reject(topics::imu.name, reason);
    component.count_in();
  }

  void on_initial_pose(const humanav_msg_PoseEstimate& m) {
    const auto frame = msg::view(m.header.frame_id);
    if (frame != "map") return component.reject(topics::localization_initial_pose.name, "frame_id '" + std::string(frame) + "' is not 'map'");
    if (!msg::is_valid(m.pose)) return component.reject(topics::localization_initial_pose.name, "pose is not finite or its quaternion not unit");
    const loc::Matrix6d covariance = Eigen::Map<const Eigen::Matrix<double, 6, 6, Eigen::RowMajor>>(m.covariance);
    if (auto reason = localizer.set_initial_pose(m.header.stamp_ns, msg::to_pose3(m.pose), covariance); !reason.empty())
      return component.reject(topics::localization_initial_pose.name, reason);
    component.count_in();
    const auto& p = m.pose.position;
    component.log().info("initial pose ({:.3f}, {:.3f}, {:.3f}) accepted, applied at the next cloud", p.x, p.y, p.z);
  }

  void on_cloud(const humanav_msg_PointCloud& m) {
    if (auto reason = msg::validate_cloud(m); !reason.empty()) return component.reject(topics::rgbd_points.name, reason);
    const auto result = localizer.process_cloud(m.header.stamp_ns, msg::view(m.header.frame_id), msg::view(m.xyz), m.width, m.height);
    if (!result.error.empty()) return component.reject(topics::rgbd_points.name, result.error);
    component.count_in();
    if (!result.waiting.empty()) {
      if (result.waiting != last_waiting) component.log().info("cloud not used: {}", result.waiting);
      last_waiting = result.waiting;
      return;
    }
    last_waiting.clear();
    const auto& u = *result.update;
    if (u.initialized) {
      component.log().info("initialised {} particles", localizer.filter().size());
      component.set_health(humanav_msg_HEALTH_OK, "tracking");
    }
    publish(u, m.header.stamp_ns);
    if (log_period_ns > 0 && u.stamp_ns - last_log_ns >= log_period_ns) {
      last_log_ns = u.stamp_ns;
      const auto& e = u.estimate;
      const auto v = humanav::geometry::xyz_rpy(e.mean);
      component.log().info("pose ({:.3f}, {:.3f}, {:.3f}) yaw {:.1f} deg, sigma xy {:.3f} m, {} rays ({} ground), ESS {:.0f}, update {:.1f} ms",
                           v[0], v[1], v[2], v[5] * 180 / M_PI, std::sqrt(e.covariance(0, 0) + e.covariance(1, 1)), u.rays,
                           u.ground_rays, u.effective_sample_size, u.total_ms);
    }
  }

  void publish(const loc::Localizer::Update& u, int64_t stamp) {
    msg::Owned<humanav_msg_PoseEstimate> pose;
    pose->header.stamp_ns = stamp;
    pose->header.seq = pose_seq++;
    msg::assign(pose->header.frame_id, "map");
    pose->pose = msg::to_pose_msg(u.estimate.mean);
    Eigen::Map<Eigen::Matrix<double, 6, 6, Eigen::RowMajor>>(pose->covariance) = u.estimate.covariance;
    pose_out.write(*pose, stamp);
    component.count_out();
    if (!publish_particles) return;
    particles->header.stamp_ns = stamp;
    particles->header.seq = particles_seq++;
    msg::assign(particles->header.frame_id, "map");
    const auto& set = localizer.filter().particles();
    auto out = msg::resize(particles->particles, set.size());
    for (size_t i = 0; i < set.size(); ++i) {
      out[i].pose = msg::to_pose_msg(set[i].pose);
      out[i].weight = set[i].weight;
    }
    particles_out.write(*particles, stamp);
    component.count_out();
  }

  Component& component;
  humanav::robot::RobotModel nominal;
  loc::Localizer localizer;
  bool publish_particles;
  int64_t log_period_ns;
  int64_t last_log_ns = 0;
  std::vector<std::string> names;
  Eigen::VectorXd q;
  std::string last_waiting;
  uint32_t pose_seq = 0, particles_seq = 0;
  msg::Owned<humanav_msg_ParticleCloud> particles;
  dds::Reader<humanav_msg_OctoMap> map;
  dds::Reader<humanav_msg_Calibration> calibration;
  dds::Reader<humanav_msg_PointCloud> cloud;
  dds::Reader<humanav_msg_Odometry> odometry;
  dds::Reader<humanav_msg_JointState> joints;
  dds::Reader<humanav_msg_Imu> imu;
  dds::Reader<humanav_msg_PoseEstimate> initial_pose;
  dds::Writer<humanav_msg_PoseEstimate> pose_out;
  dds::Writer<humanav_msg_ParticleCloud> particles_out;
};

}  // namespace

int main(int argc, char** argv) {
  return humanav::runtime::run_component(argc, argv, "localization", [](Component& c) { c.emplace<LocalizationNode>(c); });
}
