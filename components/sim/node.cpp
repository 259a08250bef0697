// sim: the simulated Nao and its world. Speaks the topics a real robot driver would (images,
// depth, joints, IMU, odometry, walk status; takes joint trajectories, footsteps and walk
// commands) plus ground truth under sim/* for evaluation only. Stamps are sim time.
#include <humanav/msg/calibration.hpp>
#include <humanav/msg/cloud.hpp>
#include <humanav/msg/eigen.hpp>
#include <humanav/msg/opencv.hpp>
#include <humanav/runtime/component.hpp>
#include <humanav/sim/simulator.hpp>
#include <humanav/sim/sim_messages.hpp>
#include <humanav/topics.hpp>

#include <chrono>

namespace {

using humanav::runtime::Component;
namespace msg = humanav::msg;
namespace sim = humanav::sim;
namespace topics = humanav::topics;
using namespace humanav::sim::messages;

sim::SimulatorOptions read_options(humanav::runtime::Params& p) {
  sim::SimulatorOptions o;
  o.scene = p.get<std::string>("scene", o.scene, "world name (components/sim/worlds) or scene file");
  o.seed = static_cast<uint64_t>(p.get_in_range<int64_t>("seed", 1, 0, INT64_MAX, "seed of every random process"));
  o.exact_robot = p.get("exact_robot", false, "no calibration errors in the true robot");
  auto& e = o.errors;
  e.joint_offset_sigma = p.get_in_range("errors.joint_offset_deg", e.joint_offset_sigma * 180 / M_PI, 0.0, 20.0,
                                        "sigma of the true joint offsets") * M_PI / 180;
  e.focal_sigma = p.get_in_range("errors.focal_px", e.focal_sigma, 0.0, 200.0, "sigma of the true focal length");
  e.principal_point_sigma = p.get_in_range("errors.principal_point_px", e.principal_point_sigma, 0.0, 200.0, "");
  e.camera_rotation_sigma = p.get_in_range("errors.camera_rotation_deg", e.camera_rotation_sigma * 180 / M_PI, 0.0,
                                           20.0, "sigma of the camera mount rotation") * M_PI / 180;
  e.camera_translation_sigma = p.get_in_range("errors.camera_translation_m", e.camera_translation_sigma, 0.0, 0.05, "");
  e.marker_translation_sigma = p.get_in_range("errors.marker_translation_m", e.marker_translation_sigma, 0.0, 0.05, "");
  auto& r = o.rates;
  r.top_camera_hz = p.get_in_range("rates.top_camera_hz", r.top_camera_hz, 0.0, 100.0, "0 disables");
  r.rgbd_hz = p.get_in_range("rates.rgbd_hz", r.rgbd_hz, 0.0, 60.0, "0 disables");
  r.joints_hz = p.get_in_range("rates.joints_hz", r.joints_hz, 1.0, 1000.0, "");
  r.imu_hz = p.get_in_range("rates.imu_hz", r.imu_hz, 1.0, 1000.0, "");
  r.odometry_hz = p.get_in_range("rates.odometry_hz", r.odometry_hz, 1.0, 1000.0, "");
  r.ground_truth_hz = p.get_in_range("rates.ground_truth_hz", r.ground_truth_hz, 1.0, 1000.0, "");
  o.render_top_camera = r.top_camera_hz > 0;
  o.render_rgbd = r.rgbd_hz > 0;
  o.render_labels = p.get("render_labels", true, "ground-truth label images on sim/*");
  o.step_ns = static_cast<int64_t>(p.get_in_range("step_s", 0.01, 0.001, 0.05, "simulation tick") * 1e9);
  return o;
}

struct SimNode {
  explicit SimNode(Component& c)
      : component(c),
        simulator(read_options(c.params())),
        real_time_factor(c.params().get_in_range("real_time_factor", 1.0, 0.0, 100.0,
                                                 "sim seconds per wall second; 0: as fast as possible")),
        duration_ns(static_cast<int64_t>(c.params().get_in_range("duration_s", 0.0, 0.0, 1e6, "stop after (0: never)") * 1e9)),
        top_image(c.participant(), topics::camera_top_image),
        rgbd_image(c.participant(), topics::rgbd_image),
        rgbd_depth(c.participant(), topics::rgbd_depth),
        rgbd_points(c.participant(), topics::rgbd_points),
        joints(c.participant(), topics::joints_state),
        imu(c.participant(), topics::imu),
        odometry(c.participant(), topics::odometry),
        clock(c.participant(), topics::clock),
        walk_status(c.participant(), topics::control_walk_status),
        truth(c.participant(), topics::sim_ground_truth),
        true_calibration(c.participant(), topics::sim_true_calibration),
        top_labels(c.participant(), topics::sim_camera_top_labels),
        rgbd_labels(c.participant(), topics::sim_rgbd_labels),
        trajectories(c.participant(), topics::control_joint_trajectory),
        footsteps(c.participant(), topics::control_footsteps),
        walk(c.participant(), topics::control_walk) {
    publish_true_calibration();
    c.loop().on_data(trajectories, [this](const humanav_msg_JointTrajectory& m, const dds_sample_info_t&) { on_trajectory(m); });
    c.loop().on_data(footsteps, [this](const humanav_msg_FootstepCommand& m, const dds_sample_info_t&) { on_footsteps(m); });
    c.loop().on_data(walk, [this](const humanav_msg_WalkCommand& m, const dds_sample_info_t&) { on_walk(m); });
    auto tick = real_time_factor > 0 ? std::chrono::nanoseconds(static_cast<int64_t>(
                                           static_cast<double>(simulator.options().step_ns) / real_time_factor))
                                     : std::chrono::nanoseconds(0);
    c.loop().every(tick, [this] { step(); });
    c.log().info("scene {} ({} objects), seed {}, real-time factor {}", simulator.scene().name,
                 simulator.scene().objects.size(), simulator.options().seed, real_time_factor);
  }

  // ---- commands ----
  void on_trajectory(const humanav_msg_JointTrajectory& m) {
    component.count_in();
    auto converted = to_joint_trajectory(m, simulator.nominal_model());
    if (!converted.error.empty()) return refuse(topics::control_joint_trajectory.name, m.id, converted.error);
    report(m.id, simulator.command(converted.value));
  }
  void on_footsteps(const humanav_msg_FootstepCommand& m) {
    component.count_in();
    auto converted = to_footstep_command(m);
    if (!converted.error.empty()) return refuse(topics::control_footsteps.name, m.id, converted.error);
    report(m.id, simulator.command(converted.value));
  }
  void on_walk(const humanav_msg_WalkCommand& m) {
    component.count_in();
    auto converted = to_walk_command(m);
    if (!converted.error.empty()) return refuse(topics::control_walk.name, m.id, converted.error);
    report(m.id, simulator.command(converted.value));
  }
  void refuse(std::string_view topic, uint32_t id, const std::string& reason) {
    component.reject(topic, reason);
    sim::WalkStatus s = simulator.walking().status();
    s.command_id = id;
    s.state = sim::WalkState::rejected;
    s.reason = reason;
    publish_status(s);
  }
  void report(uint32_t id, const sim::CommandResult& result) {
    if (!result.accepted) component.log().warn("command {} rejected: {}", id, result.reason);
  }

  // ---- the tick ----
  void step() {
    const auto& out = simulator.step();
    const int64_t now = simulator.now_ns();
    publish_clock(now);
    if (out.joints) publish(joints, to_joint_state_msg(*out.joints, simulator.nominal_model()), now);
    if (out.imu) publish(imu, to_imu_msg(*out.imu), now);
    if (out.odometry) publish(odometry, to_odometry_msg(*out.odometry), now);
    if (out.ground_truth) publish(truth, to_ground_truth_msg(*out.ground_truth, simulator.true_robot().model), now);
    if (out.status) publish_status(*out.status);
    if (out.top_camera) publish_top_camera(*out.top_camera);
    if (out.rgbd) publish_rgbd(*out.rgbd);
    for (const auto& e : out.events) component.log().info("{}: {}", sim::event_kind_name(e.kind), e.text);
    if (duration_ns > 0 && now - simulator.options().start_time_ns >= duration_ns) component.stop();
  }

  template <class W, class M>
  void publish(W& writer, const M& message, int64_t stamp) {
    writer.write(*message, stamp);
    component.count_out();
  }

  void publish_clock(int64_t now) {
    humanav_msg_Clock c{now, real_time_factor};
    clock.write(c, now);
  }

  void publish_status(const sim::WalkStatus& s) { publish(walk_status, to_walk_status_msg(s, simulator.now_ns()), simulator.now_ns()); }

  void publish_image(humanav::dds::Writer<humanav_msg_Image>& writer, const cv::Mat& mat, int64_t stamp,
                     const char* frame, uint32_t& seq, const std::string& encoding = "") {
    msg::Owned<humanav_msg_Image> image;
    stamp_header(image->header, stamp, frame, seq++);
    msg::to_image_msg(mat, *image, encoding);
    publish(writer, image, stamp);
  }

  void publish_top_camera(const sim::CameraFrame& f) {
    publish_image(top_image, f.rgb, f.stamp_ns, "CameraTop_optical", top_seq);
    if (!f.labels.empty()) publish_image(top_labels, f.labels, f.stamp_ns, "CameraTop_optical", top_label_seq, "mono16");
  }

  void publish_rgbd(const sim::RgbdFrame& f) {
    publish_image(rgbd_image, f.rgb, f.stamp_ns, "RgbdCamera_optical", rgbd_seq);
    publish_image(rgbd_depth, f.depth, f.stamp_ns, "RgbdCamera_optical", depth_seq);
    msg::Owned<humanav_msg_PointCloud> cloud;
    stamp_header(cloud->header, f.stamp_ns, "RgbdCamera_optical", cloud_seq++);
    msg::to_cloud_msg(f.points, cv::Mat(), *cloud);
    publish(rgbd_points, cloud, f.stamp_ns);
    if (!f.labels.empty()) publish_image(rgbd_labels, f.labels, f.stamp_ns, "RgbdCamera_optical", rgbd_label_seq, "mono16");
  }

  void publish_true_calibration() {
    msg::Owned<humanav_msg_Calibration> m;
    stamp_header(m->header, simulator.now_ns(), "Head", 0);
    msg::to_calibration_msg(simulator.true_calibration(), simulator.nominal_model(), {}, *m);
    true_calibration.write(*m, simulator.now_ns());
  }

  Component& component;
  sim::Simulator simulator;
  double real_time_factor;
  int64_t duration_ns;
  uint32_t top_seq = 0, top_label_seq = 0, rgbd_seq = 0, depth_seq = 0, cloud_seq = 0, rgbd_label_seq = 0;
  humanav::dds::Writer<humanav_msg_Image> top_image, rgbd_image, rgbd_depth;
  humanav::dds::Writer<humanav_msg_PointCloud> rgbd_points;
  humanav::dds::Writer<humanav_msg_JointState> joints;
  humanav::dds::Writer<humanav_msg_Imu> imu;
  humanav::dds::Writer<humanav_msg_Odometry> odometry;
  humanav::dds::Writer<humanav_msg_Clock> clock;
  humanav::dds::Writer<humanav_msg_WalkStatus> walk_status;
  humanav::dds::Writer<humanav_msg_GroundTruth> truth;
  humanav::dds::Writer<humanav_msg_Calibration> true_calibration;
  humanav::dds::Writer<humanav_msg_Image> top_labels, rgbd_labels;
  humanav::dds::Reader<humanav_msg_JointTrajectory> trajectories;
  humanav::dds::Reader<humanav_msg_FootstepCommand> footsteps;
  humanav::dds::Reader<humanav_msg_WalkCommand> walk;
};

}  // namespace

int main(int argc, char** argv) {
  return humanav::runtime::run_component(argc, argv, "sim", [](Component& c) { c.emplace<SimNode>(c); });
}
