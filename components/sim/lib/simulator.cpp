#include <humanav/sim/simulator.hpp>

#include <cmath>

namespace humanav::sim {
namespace {

int64_t period_of(double hz) { return hz > 0 ? static_cast<int64_t>(std::llround(1e9 / hz)) : 0; }

bool same_status(const WalkStatus& a, const WalkStatus& b) {
  return a.command_id == b.command_id && a.state == b.state && a.steps_done == b.steps_done &&
         a.steps_queued == b.steps_queued && a.stance_foot == b.stance_foot && a.reason == b.reason;
}

enum class SeedStream : uint64_t { errors = 1, walking, top_camera, rgbd_color, depth, encoders, imu };

}  // namespace

uint64_t derive_seed(uint64_t seed, uint64_t stream) {
  uint64_t state = seed * 0x9E3779B97F4A7C15ULL + stream;
  return splitmix64(state);
}

static uint64_t derive(uint64_t seed, SeedStream s) { return derive_seed(seed, static_cast<uint64_t>(s)); }

bool Simulator::Schedule::due(int64_t now) {
  if (period_ns <= 0 || now < next_ns) return false;
  next_ns += period_ns;
  if (next_ns <= now) next_ns = now + period_ns;  // a rate above the tick rate runs at the tick rate
  return true;
}

std::pair<Eigen::Vector3d, double> Simulator::Motion::update(const Eigen::Matrix3d& now, int64_t stamp_ns) {
  std::pair<Eigen::Vector3d, double> result{Eigen::Vector3d::Zero(), 0.0};
  if (orientation && stamp_ns > stamp) {
    double dt = 1e-9 * static_cast<double>(stamp_ns - stamp);
    Eigen::AngleAxisd delta(orientation->transpose() * now);  // rotation in the camera frame
    result = {delta.axis() * delta.angle() / dt, dt};
  }
  orientation = now;
  stamp = stamp_ns;
  return result;
}

static TrueRobot make_true_robot(const robot::RobotModel& nominal, const SimulatorOptions& o) {
  if (o.exact_robot) return TrueRobot::exact(nominal);
  RobotErrorModel errors = o.errors;
  errors.seed = derive(o.seed, SeedStream::errors);
  return TrueRobot::draw(nominal, errors);
}

Simulator::Simulator(SimulatorOptions options)
    : options_(std::move(options)),
      scene_(load_scene(world_path(options_.scene))),
      nominal_(robot::RobotModel::nao()),
      true_robot_(make_true_robot(nominal_, options_)),
      walking_(std::make_unique<WalkingEngine>(true_robot_, scene_, options_.walking, derive(options_.seed, SeedStream::walking))),
      renderer_(std::make_unique<Renderer>(scene_, true_robot_.model)),
      top_camera_model_(true_robot_.top_camera),
      rgbd_camera_model_(rgbd_intrinsics(options_.rgbd_width, options_.rgbd_height)),
      top_rays_(CameraRays::of(top_camera_model_)),
      rgbd_rays_(CameraRays::of(rgbd_camera_model_)),
      top_sensor_(top_camera_model_, options_.top_camera_sensor, derive(options_.seed, SeedStream::top_camera)),
      rgbd_color_sensor_(rgbd_camera_model_, options_.top_camera_sensor, derive(options_.seed, SeedStream::rgbd_color)),
      depth_sensor_(rgbd_camera_model_, options_.depth_sensor, derive(options_.seed, SeedStream::depth)),
      encoders_(nominal_, true_robot_.joint_offsets, options_.encoders, derive(options_.seed, SeedStream::encoders)),
      imu_(options_.imu, derive(options_.seed, SeedStream::imu)),
      odometry_(nominal_),
      top_camera_link_(true_robot_.model.link_index("CameraTop_optical")),
      rgbd_camera_link_(true_robot_.model.link_index("RgbdCamera_optical")) {
  const auto& r = options_.rates;
  auto schedule = [&](double hz, bool enabled) { return Schedule{enabled ? period_of(hz) : 0, options_.start_time_ns}; };
  top_schedule_ = schedule(r.top_camera_hz, options_.render_top_camera);
  rgbd_schedule_ = schedule(r.rgbd_hz, options_.render_rgbd);
  joints_schedule_ = schedule(r.joints_hz, true);
  imu_schedule_ = schedule(r.imu_hz, true);
  odometry_schedule_ = schedule(r.odometry_hz, true);
  truth_schedule_ = schedule(r.ground_truth_hz, true);
  status_schedule_ = schedule(r.status_hz, true);
  last_encoders_ = encoders_.read(walking_->joint_positions());
}

Simulator::~Simulator() = default;

int64_t Simulator::now_ns() const { return options_.start_time_ns + walking_->time_ns(); }

const SimulatorOutputs& Simulator::step() {
  outputs_ = SimulatorOutputs{};
  walking_->step(options_.step_ns);
  const int64_t now = now_ns();
  outputs_.events = walking_->take_events();
  for (auto& e : outputs_.events) e.stamp_ns += options_.start_time_ns;

  if (joints_schedule_.due(now)) {
    last_encoders_ = encoders_.read(walking_->joint_positions());
    outputs_.joints = JointReading{now, last_encoders_};
  }
  ImuReading attitude = imu_.read(walking_->torso_pose().linear(), walking_->torso_angular_velocity());
  if (imu_schedule_.due(now)) outputs_.imu = ImuSample{now, attitude};
  if (odometry_schedule_.due(now)) {
    odometry_.update(last_encoders_, walking_->stance_foot(), robot::ImuAttitude{attitude.roll, attitude.pitch});
    outputs_.odometry = OdometrySample{now, odometry_.torso(), odometry_.stance(), odometry_.stance_sole()};
  }
  if (truth_schedule_.due(now)) {
    GroundTruthSample t;
    t.stamp_ns = now;
    t.torso = walking_->torso_pose();
    t.joints = walking_->joint_positions();
    t.contacts = walking_->contacts();
    t.self_contacts = walking_->self_contacts();
    t.counters = walking_->counters();
    t.fallen = walking_->fallen();
    if (const auto& e = walking_->last_event()) t.last_event = e->text;
    outputs_.ground_truth = std::move(t);
  }
  const WalkStatus& status = walking_->status();
  bool changed = !last_status_ || !same_status(*last_status_, status);
  if (status_schedule_.due(now) || changed) {
    outputs_.status = status;
    last_status_ = status;
  }

  bool top = top_schedule_.due(now), rgbd = rgbd_schedule_.due(now);
  if (top || rgbd) {
    renderer_->set_time(1e-9 * static_cast<double>(walking_->time_ns()));
    renderer_->set_robot(walking_->link_poses());
  }
  if (top) render_top_camera(now);
  if (rgbd) render_rgbd(now);
  return outputs_;
}

void Simulator::render_top_camera(int64_t stamp) {
  auto links = walking_->link_poses();
  const geometry::Pose3& pose = links[top_camera_link_];
  unsigned channels = kColor | (options_.render_labels ? kLabels : 0u);
  renderer_->render(top_rays_, pose, channels, top_images_);
  auto [angular_velocity, dt] = top_motion_.update(pose.linear(), stamp);
  CameraFrame f;
  f.stamp_ns = stamp;
  f.world_from_optical = pose;
  top_sensor_.capture(top_images_.rgb, angular_velocity, dt, f.rgb);
  if (options_.render_labels) f.labels = top_images_.labels.clone();
  outputs_.top_camera = std::move(f);
}

void Simulator::render_rgbd(int64_t stamp) {
  auto links = walking_->link_poses();
  const geometry::Pose3& pose = links[rgbd_camera_link_];
  unsigned channels = kColor | kDepth | kIncidence | (options_.render_labels ? kLabels : 0u);
  renderer_->render(rgbd_rays_, pose, channels, rgbd_images_);
  auto [angular_velocity, dt] = rgbd_motion_.update(pose.linear(), stamp);
  RgbdFrame f;
  f.stamp_ns = stamp;
  f.world_from_optical = pose;
  rgbd_color_sensor_.capture(rgbd_images_.rgb, angular_velocity, dt, f.rgb);
  depth_sensor_.measure(rgbd_images_.depth, rgbd_images_.incidence, f.depth);
  f.points = depth_sensor_.point_cloud(f.depth);
  if (options_.render_labels) f.labels = rgbd_images_.labels.clone();
  outputs_.rgbd = std::move(f);
}

robot::RobotCalibration Simulator::true_calibration() const {
  robot::RobotCalibration c;
  c.camera_link = "CameraTop";
  c.intrinsics = true_robot_.top_camera;
  const auto& model = true_robot_.model;
  c.camera_in_parent = model.joints()[model.joint_index("CameraTop_joint")].origin;
  for (size_t v = 0; v < model.num_variables(); ++v)
    c.joint_offsets[model.variable_name(static_cast<int>(v))] = true_robot_.joint_offsets[v];
  for (const auto& joint_name : marker_mount_joints()) {
    const auto& joint = model.joints()[model.joint_index(joint_name)];
    c.markers[model.links()[joint.child_link].name] = joint.origin.translation();
  }
  return c;
}

}  // namespace humanav::sim
