// calibration: the one-click whole-body self-calibration of thesis chapter 2. Generates the
// posture pool (2.2.1), selects postures with O_D-select (Algorithm 1, or another index),
// moves the robot to each one on control/joint_trajectory, waits until control/walk_status
// reports it done and joints/state stays still, takes the next camera/top/image and the joint
// readings at rest, detects the marker, optimises (2.5-2.21, Huber) and publishes
// robot/calibration (latched) plus the YAML file. Progress on the console and on
// calibration/status.
//
// The selection (library, blocking) runs on a worker thread; every DDS input and output stays
// on the component's loop. A posture request crosses between the two in PostureExchange.
#include <humanav/calibration/calibration_io.hpp>
#include <humanav/calibration/posture_measurement.hpp>
#include <humanav/calibration/robot_calibration.hpp>
#include <humanav/calibration/selection.hpp>
#include <humanav/msg/calibration.hpp>
#include <humanav/msg/joints.hpp>
#include <humanav/msg/opencv.hpp>
#include <humanav/runtime/component.hpp>
#include <humanav/topics.hpp>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

namespace {

using humanav::runtime::Component;
using humanav::runtime::ParamError;
using humanav::runtime::Params;
namespace cal = humanav::calibration;
namespace dds = humanav::dds;
namespace msg = humanav::msg;
namespace robot = humanav::robot;
namespace topics = humanav::topics;
using Clock = std::chrono::steady_clock;

// ------------------------------------------------------------------------------ parameters

struct NodeConfig {
  std::string robot_model;
  cal::CalibrationSetup setup = cal::CalibrationSetup::nao();
  humanav::camera::Intrinsics intrinsics;
  std::string camera_intrinsics_file, initial_calibration;
  cal::PoolConfig pool;
  cal::SelectionConfig selection;
  cal::MotionConfig motion;
  cal::SettleConfig settle;
  cal::ObservationCheck check;
  std::string output;
  bool exit_when_done = false;
  double silence_timeout_s = 10.0;
};

NodeConfig read_config(Params& p) {
  NodeConfig c;
  c.robot_model = p.get<std::string>("robot_model", "nao", "nao (the shipped URDF) or a URDF file");
  auto& s = c.setup;
  s.camera_link = p.get<std::string>("camera.link", s.camera_link, "link of the calibrated camera");
  s.optical_link = p.get<std::string>("camera.optical_link", s.optical_link, "its optical frame (z forward, x right)");
  std::vector<std::string> names, links;
  for (const auto& e : s.end_effectors) names.push_back(e.name), links.push_back(e.marker_link);
  names = p.get("markers.end_effectors", names, "names of the observed end effectors");
  links = p.get("markers.links", links, "the link at each one's marker centre (+z the plate normal)");
  if (names.size() != links.size() || names.empty())
    throw ParamError("markers.links", "needs one marker link per end effector (" + std::to_string(names.size()) + ")");
  s.end_effectors.clear();
  for (size_t i = 0; i < names.size(); ++i) s.end_effectors.push_back({names[i], links[i]});

  // Nominal intrinsics of the Nao V4 top camera (nao.md: 640x480, f = 544 px, centred); the
  // thesis started from a quick OpenCV calibration instead: camera.intrinsics_file.
  auto& k = c.intrinsics;
  k.width = p.get_in_range("camera.width", 640, 16, 8192, "image width (px)");
  k.height = p.get_in_range("camera.height", 480, 16, 8192, "image height (px)");
  k.fx = p.get_in_range("camera.fx", 544.0, 1.0, 1e5, "nominal focal length x (px)");
  k.fy = p.get_in_range("camera.fy", 544.0, 1.0, 1e5, "nominal focal length y (px)");
  k.cx = p.get_in_range("camera.cx", 320.0, 0.0, 8192.0, "nominal principal point x (px)");
  k.cy = p.get_in_range("camera.cy", 240.0, 0.0, 8192.0, "nominal principal point y (px)");
  k.kappa = p.get_in_range("camera.kappa", 0.0, -2.0, 2.0, "nominal radial distortion (A.11)");
  c.camera_intrinsics_file = p.get<std::string>("camera.intrinsics_file", "", "start from a camera-only calibration (humanav calibrate-camera)");
  c.initial_calibration = p.get<std::string>("initial_calibration", "", "start from a previous calibration YAML");

  auto& pool = c.pool;
  pool.postures_per_end_effector = p.get_in_range("pool.postures_per_end_effector", 750, 1, 100000,
                                                  "pool Q per end effector (2.3: 4 x 750 = 3000)");
  pool.image_margin_px = p.get_in_range("pool.image_margin_px", pool.image_margin_px, 0.0, 300.0,
                                        "margin for the initial error (2.2.1)");
  pool.sight_radius_m = p.get_in_range("pool.sight_radius_m", pool.sight_radius_m, 0.0, 0.2, "camera-marker cylinder (2.2.1)");
  pool.max_view_angle_rad = p.get_in_range("pool.max_view_angle_deg", pool.max_view_angle_rad * 180 / M_PI, 1.0, 90.0,
                                           "plate at most this far from facing the camera") * M_PI / 180;
  pool.seed = static_cast<uint64_t>(p.get_in_range<int64_t>("pool.seed", 1, 0, INT64_MAX, "seed of the pool"));

  auto& sel = c.selection;
  const std::string index = p.get_choice("selection.index", "D", {"D", "A", "NAI", "E"}, "observability index (2.24-2.27)");
  sel.index = *cal::parse_observability_index(index);
  sel.target_postures = p.get_in_range("selection.postures", 25, 1, 10000, "N*: 25 gave 7.2 px in 2.3.1");
  sel.restarts = p.get_in_range("selection.restarts", 10, 1, 1000, "T of Algorithm 1");
  sel.reoptimize = p.get("selection.reoptimize", true, "re-solve theta after every added posture (Alg. 1 line 11)");
  sel.seed = static_cast<uint64_t>(p.get_in_range<int64_t>("selection.seed", 1, 0, INT64_MAX, "seed of the restarts"));
  sel.search.shortlist = p.get_in_range("selection.shortlist", 0, 0, 100000, "A/NAI/E: exact index on the k best by O_D (0: all)");
  const std::string loss = p.get_choice("solve.loss", "huber", {"huber", "quadratic"}, "kernel (2.20/2.21 or 2.6)");
  sel.solve.loss = loss == "huber" ? cal::Loss::huber : cal::Loss::quadratic;
  sel.solve.huber_scale_px = p.get_in_range("solve.huber_scale_px", sel.solve.huber_scale_px, 0.01, 1000.0, "b of (2.21)");
  sel.solve.adapt_huber_scale = p.get("solve.adapt_huber_scale", true, "b follows the inliers' noise (docs/calibration.md)");
  sel.solve.max_iterations = p.get_in_range("solve.max_iterations", 100, 1, 10000, "LM iterations per solve");
  sel.solve.noise.enabled = p.get("noise.weighted", true, "weighted least squares and whitened indices (noise_model.hpp)");
  sel.solve.noise.detector_sigma_px =
      p.get_in_range("noise.detector_sigma_px", sel.solve.noise.detector_sigma_px, 1e-4, 100.0, "board centre, px per axis");
  sel.solve.noise.encoder_sigma_rad =
      p.get_in_range("noise.encoder_sigma_deg", sel.solve.noise.encoder_sigma_rad * 180.0 / M_PI, 1e-5, 10.0,
                     "one encoder reading (Nao: 0.1 deg resolution / sqrt(12))") * M_PI / 180.0;
  const auto chains = p.get("solve.end_effectors", std::vector<std::string>{}, "calibrate only these chains (empty: all)");
  sel.solve.parameters = cal::ParameterSelection::only(chains);
  pool.end_effectors = chains;

  auto& m = c.motion;
  m.max_speed_rad_s = p.get_in_range("motion.max_speed_rad_s", m.max_speed_rad_s, 0.05, 10.0, "peak joint speed");
  m.min_duration_s = p.get_in_range("motion.min_duration_s", m.min_duration_s, 0.05, 30.0, "shortest move");
  m.via_neutral_between_chains = p.get("motion.via_neutral", true, "pass the neutral posture when the end effector changes");

  auto& st = c.settle;
  st.window_s = p.get_in_range("settle.window_s", st.window_s, 0.0, 10.0, "joints/state still for this long");
  st.tolerance_rad = p.get_in_range("settle.tolerance_deg", st.tolerance_rad * 180 / M_PI, 0.0, 10.0, "max - min while still") * M_PI / 180;
  st.average_joint_readings = p.get("settle.average_joint_readings", true, "q_hat = mean of the readings at rest");
  st.ack_timeout_s = p.get_in_range("settle.ack_timeout_s", st.ack_timeout_s, 0.1, 60.0, "sim time");
  st.motion_margin_s = p.get_in_range("settle.motion_margin_s", st.motion_margin_s, 0.1, 60.0, "sim time");
  st.settle_timeout_s = p.get_in_range("settle.timeout_s", st.settle_timeout_s, 0.1, 60.0, "sim time");
  st.image_timeout_s = p.get_in_range("settle.image_timeout_s", st.image_timeout_s, 0.1, 60.0, "sim time");
  c.silence_timeout_s = p.get_in_range("silence_timeout_s", c.silence_timeout_s, 0.5, 600.0,
                                       "wall seconds without joints/state before a posture is given up");

  auto& d = c.check.detector;
  d.board.columns = p.get_in_range("detector.board_columns", d.board.columns, 2, 50, "inner corners");
  d.board.rows = p.get_in_range("detector.board_rows", d.board.rows, 2, 50, "inner corners");
  d.min_contrast = p.get_in_range("detector.min_contrast", d.min_contrast, 0.0, 255.0, "grey levels dark vs light");
  c.check.max_prediction_error_px = p.get_in_range("detector.max_prediction_error_px", c.check.max_prediction_error_px,
                                                   1.0, 10000.0, "board this far from the initial prediction: not ours");

  c.output = p.get<std::string>("output", "calibration.yaml", "calibration YAML written at the end (empty: none)");
  c.exit_when_done = p.get("exit_when_done", false, "stop after publishing (exit 1 when refused); else keep serving robot/calibration");
  return c;
}

robot::RobotModel load_robot(const std::string& name) {
  try {
    return name == "nao" ? robot::RobotModel::nao() : robot::RobotModel::from_urdf_file(name);
  } catch (const std::exception& e) {
    throw ParamError("robot_model", e.what());
  }
}

// ------------------------------------------------------------------------------ worker <-> loop

struct Cancelled {};

/// The outcome of one posture on the robot.
struct PostureResult {
  std::optional<cal::Capture> capture;
  std::string failure;
};

/// One posture request at a time from the worker (which blocks) to the loop (which serves it).
class PostureExchange {
 public:
  PostureResult measure(int pool_index) {
    std::unique_lock lock(mutex_);
    if (cancelled_) throw Cancelled{};
    request_ = pool_index;
    result_.reset();
    changed_.wait(lock, [&] { return result_.has_value() || cancelled_; });
    if (cancelled_) throw Cancelled{};
    PostureResult r = std::move(*result_);
    result_.reset();
    return r;
  }
  std::optional<int> take_request() {
    std::lock_guard lock(mutex_);
    auto r = request_;
    request_.reset();
    return r;
  }
  void complete(PostureResult r) {
    {
      std::lock_guard lock(mutex_);
      result_ = std::move(r);
    }
    changed_.notify_all();
  }
  void cancel() {
    {
      std::lock_guard lock(mutex_);
      cancelled_ = true;
    }
    changed_.notify_all();
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  std::optional<int> request_;
  std::optional<PostureResult> result_;
  bool cancelled_ = false;
};

/// What calibration/status says; written by the worker, published by the loop.
struct Progress {
  humanav_msg_CalibrationState state = humanav_msg_CALIBRATION_NOMINAL;
  uint32_t done = 0, total = 0, skipped = 0;
  double rmse_px = 0;
  std::string message;
  uint64_t version = 0;
};

// ------------------------------------------------------------------------------ the node

struct CalibrationNode {
  explicit CalibrationNode(Component& c)
      : component(c),
        config(read_config(c.params())),
        nominal(load_robot(config.robot_model)),
        model(make_model()),
        initial(initial_parameters()),
        variable_names(variable_names_of(nominal)),
        trajectories(c.participant(), topics::control_joint_trajectory),
        calibration_writer(c.participant(), topics::robot_calibration),
        status_writer(c.participant(), topics::calibration_status),
        walk_status(c.participant(), topics::control_walk_status),
        joints(c.participant(), topics::joints_state, dds::reader_qos(msg::QosProfile::sensor, 64)),
        images(c.participant(), topics::camera_top_image) {
    parameters = static_cast<int>(cal::active_parameters(model, config.selection.solve.parameters).size());
    required = cal::required_observations(parameters);
    if (config.selection.target_postures < required)
      throw ParamError("selection.postures", "must be at least " + std::to_string(required) + " (ceil(L/2) for " +
                                                 std::to_string(parameters) + " parameters, 2.1.2)");
    c.loop().on_data(walk_status, [this](const humanav_msg_WalkStatus& m, const dds_sample_info_t&) { on_walk_status(m); });
    c.loop().on_data(joints, [this](const humanav_msg_JointState& m, const dds_sample_info_t&) { on_joints(m); });
    c.loop().on_data(images, [this](const humanav_msg_Image& m, const dds_sample_info_t&) { on_image(m); });
    c.loop().every(std::chrono::milliseconds(10), [this] { tick(); });
    c.log().info("{} parameters ({} joint offsets; left out: {}), >= {} observations needed; selecting {} postures "
                 "with O_{} (T = {})",
                 parameters, model.joints().size(), excluded_summary(), required, config.selection.target_postures,
                 cal::to_string(config.selection.index), config.selection.restarts);
  }

  ~CalibrationNode() {
    exchange.cancel();
    if (worker.joinable()) worker.join();
  }

  cal::CalibrationModel make_model() {
    try {
      return cal::CalibrationModel(nominal, config.setup);
    } catch (const std::exception& e) {
      throw ParamError("markers.links", e.what());
    }
  }

  cal::CalibrationParameters initial_parameters() {
    humanav::camera::Intrinsics k = config.intrinsics;
    if (!config.camera_intrinsics_file.empty()) {
      try {
        k = cal::read_intrinsics_yaml(config.camera_intrinsics_file);
      } catch (const std::exception& e) {
        throw ParamError("camera.intrinsics_file", e.what());
      }
    }
    if (config.initial_calibration.empty()) return cal::nominal_parameters(model, k);
    try {
      return cal::read_calibration_yaml(config.initial_calibration, model).parameters;
    } catch (const std::exception& e) {
      throw ParamError("initial_calibration", config.initial_calibration + ": " + e.what());
    }
  }

  static std::vector<std::string> variable_names_of(const robot::RobotModel& r) {
    std::vector<std::string> names;
    for (size_t v = 0; v < r.num_variables(); ++v) names.push_back(r.variable_name(static_cast<int>(v)));
    return names;
  }

  std::string excluded_summary() const {
    std::string out;
    for (const auto& x : model.excluded_joints()) out += (out.empty() ? "" : ", ") + x.name;
    return out;
  }

  // ---- worker thread: pool, Algorithm 1, result ----

  void run_selection() {
    try {
      pool = cal::generate_pool(model, initial, config.pool);
      for (const auto& s : pool.statistics)
        component.log().info("pool: {} postures of {} from {} draws", s.accepted, s.end_effector, s.draws);
      if (static_cast<int>(pool.postures.size()) < required)
        throw cal::InsufficientObservations(parameters, required, static_cast<int>(pool.postures.size()));
      set_progress(humanav_msg_CALIBRATION_COLLECTING,
                   "pool of " + std::to_string(pool.postures.size()) + " postures; selecting with O_" +
                       cal::to_string(config.selection.index));
      cal::SelectionResult result = cal::select_postures(model, pool.postures, initial, config.selection,
                                                         [this](int q) { return measure(q); });
      finish(std::move(result));
    } catch (const Cancelled&) {
    } catch (const cal::InsufficientObservations& e) {
      refuse(std::string("refusing to optimise: ") + e.what());
    } catch (const std::exception& e) {
      refuse(std::string("calibration failed: ") + e.what());
    }
  }

  cal::MeasureOutcome measure(int q) {
    const cal::Posture& posture = pool.postures[q];
    const std::string eef = model.end_effectors()[posture.end_effector].name;
    uint32_t attempt;
    {
      std::lock_guard lock(progress_mutex);
      attempt = progress.done + progress.skipped + 1;
    }
    set_progress(humanav_msg_CALIBRATION_COLLECTING,
                 "posture " + std::to_string(attempt) + " (pool " + std::to_string(q) + ", " + eef + "): moving");
    PostureResult r = exchange.measure(q);
    cal::MeasureOutcome outcome = r.capture ? cal::observation_from_capture(posture, *r.capture, config.check)
                                            : cal::MeasureOutcome::failed(r.failure);
    if (outcome.observation) {
      if (auto problem = cal::observation_problem(model, *outcome.observation); !problem.empty())
        outcome = cal::MeasureOutcome::failed(problem);
    }
    std::lock_guard lock(progress_mutex);
    if (outcome.observation) {
      ++progress.done;
      const Eigen::Vector2d& z = outcome.observation->pixel;
      progress.message = fmt::format("posture {} ({}): marker at ({:.1f}, {:.1f}), {:.1f} px from the initial model",
                                     progress.done, eef, z.x(), z.y(), (z - posture.predicted).norm());
      component.log().info("[{}/{}] {}", progress.done, progress.total, progress.message);
    } else {
      ++progress.skipped;
      progress.message = fmt::format("posture of {} (pool {}) skipped: {}", eef, q, outcome.failure);
      component.log().warn("{}", progress.message);
    }
    ++progress.version;
    return outcome;
  }

  void finish(cal::SelectionResult result) {
    const cal::CalibrationResult& fit = result.calibration;
    set_progress(humanav_msg_CALIBRATION_OPTIMIZING, "optimised");
    std::string written;
    if (!config.output.empty()) {
      try {
        cal::write_calibration_yaml(config.output, model, cal::record_of(fit));
        written = "; wrote " + config.output;
      } catch (const std::exception& e) {
        component.log().error("{}", e.what());
        written = "; could not write " + config.output;
      }
    }
    const auto& k = fit.parameters.intrinsics;
    component.log().info("intrinsics fx {:.2f} fy {:.2f} cx {:.2f} cy {:.2f} kappa {:.4f}; RMSE {:.2f} px (initial {:.2f} px), "
                         "{} solves, {:.1f} s selection",
                         k.fx, k.fy, k.cx, k.cy, k.kappa, fit.rmse_px, fit.initial_rmse_px, result.solves, result.seconds);
    std::lock_guard lock(progress_mutex);
    final_result = std::move(result);
    progress.state = humanav_msg_CALIBRATION_CALIBRATED;
    progress.rmse_px = fit.rmse_px;
    progress.message = fmt::format("calibrated: RMSE {:.2f} px from {} observations ({} postures skipped){}", fit.rmse_px,
                                   fit.used.size(), progress.skipped, written);
    ++progress.version;
    worker_finished = true;
  }

  void refuse(const std::string& why) {
    component.log().error("{}", why);
    std::lock_guard lock(progress_mutex);
    progress.state = humanav_msg_CALIBRATION_FAILED;
    progress.message = why;
    ++progress.version;
    worker_finished = true;
  }

  void set_progress(humanav_msg_CalibrationState state, std::string message) {
    std::lock_guard lock(progress_mutex);
    progress.state = state;
    progress.total = static_cast<uint32_t>(config.selection.target_postures);
    progress.message = std::move(message);
    ++progress.version;
    component.log().info("{}", progress.message);
  }

  // ---- loop thread: the robot ----

  void on_walk_status(const humanav_msg_WalkStatus& m) {
    component.count_in();
    if (!session) return;
    cal::MotionStatus s;
    s.command_id = m.command_id;
    s.reason = std::string(msg::view(m.reason));
    switch (m.state) {
      case humanav_msg_WALK_MOVING_JOINTS: s.state = cal::MotionState::moving; break;
      case humanav_msg_WALK_DONE: s.state = cal::MotionState::done; break;
      case humanav_msg_WALK_REJECTED: s.state = cal::MotionState::rejected; break;
      case humanav_msg_WALK_FALLEN: s.state = cal::MotionState::fallen; break;
      default: s.state = cal::MotionState::other; break;
    }
    session->on_status(s, std::max(m.header.stamp_ns, latest_stamp));
  }

  void on_joints(const humanav_msg_JointState& m) {
    component.count_in();
    if (m.header.stamp_ns <= 0) return component.reject(topics::joints_state.name, "unstamped joint state");
    if (m.header.stamp_ns <= latest_joint_stamp) return;   // out of order: keep the newest
    Eigen::VectorXd q;
    std::vector<std::string> missing;
    if (auto error = msg::read_joint_positions_or_nan(m, variable_names, q, &missing); !error.empty())
      return component.reject(topics::joints_state.name, error);
    if (missing != reported_missing) {
      if (!missing.empty())
        component.log().warn("joints/state has no usable reading of {} joint(s), first {}: postures needing them are skipped",
                             missing.size(), missing.front());
      reported_missing = missing;
    }
    latest_joint_stamp = m.header.stamp_ns;
    latest_stamp = std::max(latest_stamp, m.header.stamp_ns);
    latest_joints = q;
    latest_joints_wall = Clock::now();
    if (session) session->on_joints(m.header.stamp_ns, q);
  }

  void on_image(const humanav_msg_Image& m) {
    component.count_in();
    if (!session || !session->wants_image(m.header.stamp_ns)) return;
    if (auto error = msg::validate_image(m); !error.empty()) return component.reject(topics::camera_top_image.name, error);
    const std::string_view encoding = msg::view(m.encoding);
    if (encoding != "rgb8" && encoding != "rgba8" && encoding != "mono8")
      return component.reject(topics::camera_top_image.name, "encoding " + std::string(encoding) + " (need rgb8, rgba8 or mono8)");
    const auto& k = initial.intrinsics;
    if (static_cast<int>(m.width) != k.width || static_cast<int>(m.height) != k.height)
      return component.reject(topics::camera_top_image.name, fmt::format("{}x{} image, the camera model is {}x{}", m.width,
                                                                         m.height, k.width, k.height));
    session->on_image(m.header.stamp_ns, msg::view_image(m));
  }

  void tick() {
    if (!worker.joinable()) {   // after run_component has checked every parameter
      set_progress(humanav_msg_CALIBRATION_NOMINAL, "generating the posture pool");
      worker = std::thread([this] { run_selection(); });
    }
    if (!session) start_next_posture();
    if (session) {
      session->advance(latest_stamp);
      if (!session->finished() && Clock::now() - latest_joints_wall > std::chrono::duration<double>(config.silence_timeout_s))
        end_session({std::nullopt, fmt::format("no joints/state from the robot for {:.0f} s", config.silence_timeout_s)});
      else if (session->finished())
        end_session({session->capture(), session->failure()});
    }
    publish_progress();
  }

  void start_next_posture() {
    if (!pending) pending = exchange.take_request();
    if (!pending) return;
    if (!latest_joints || Clock::now() - latest_joints_wall > std::chrono::seconds(1)) {
      if (!waiting_logged) component.log().info("waiting for joints/state from the robot");
      waiting_logged = true;
      return;
    }
    waiting_logged = false;
    const int q = *pending;
    pending.reset();
    const cal::Posture& posture = pool.postures[q];
    std::optional<robot::JointVector<double>> via;
    if (config.motion.via_neutral_between_chains && posture.end_effector != last_end_effector)
      via = model.neutral_configuration();
    const cal::TrajectoryPlan plan = cal::plan_posture_trajectory(nominal, *latest_joints, posture.joints, via, config.motion);
    msg::Owned<humanav_msg_JointTrajectory> t;
    t->header.stamp_ns = latest_stamp;
    msg::assign(t->header.frame_id, "");
    t->header.seq = next_command_id;
    t->id = next_command_id;
    auto names = msg::resize(t->joint_names, plan.joint_names.size());
    for (size_t i = 0; i < names.size(); ++i) msg::assign(names[i], plan.joint_names[i]);
    auto points = msg::resize(t->points, plan.points.size());
    for (size_t p = 0; p < points.size(); ++p) {
      msg::assign(points[p].positions, std::span<const double>(plan.points[p].positions));
      points[p].time_from_start_ns = plan.points[p].time_from_start_ns;
    }
    trajectories.write(*t, latest_stamp);
    component.count_out();
    session.emplace(next_command_id, plan.duration_ns(), latest_stamp, config.settle);
    session_end_effector = posture.end_effector;
    ++next_command_id;
  }

  void end_session(PostureResult result) {
    // After a failure the robot may be anywhere: the next posture starts from the neutral one.
    last_end_effector = result.capture ? session_end_effector : -1;
    session.reset();
    exchange.complete(std::move(result));
  }

  void publish_progress() {
    Progress p;
    std::optional<cal::SelectionResult> result;
    bool finished;
    {
      std::lock_guard lock(progress_mutex);
      p = progress;
      finished = worker_finished;
      if (finished && !published && final_result) result = final_result;
    }
    const auto now = Clock::now();
    if (p.version != published_version || now - last_status_wall > std::chrono::seconds(1)) {
      msg::Owned<humanav_msg_CalibrationStatus> s;
      s->header.stamp_ns = latest_stamp;
      msg::assign(s->header.frame_id, "");
      s->header.seq = status_seq++;
      s->state = p.state;
      s->postures_done = p.done;
      s->postures_total = p.total;
      s->postures_skipped = p.skipped;
      s->rmse_px = p.rmse_px;
      msg::assign(s->message, p.message);
      status_writer.write(*s, latest_stamp);
      component.count_out();
      published_version = p.version;
      last_status_wall = now;
    }
    if (!finished || published) return;
    published = true;
    if (result) publish_calibration(result->calibration);
    if (p.state == humanav_msg_CALIBRATION_FAILED) component.set_health(humanav_msg_HEALTH_ERROR, p.message);
    if (config.exit_when_done) {
      if (p.state == humanav_msg_CALIBRATION_FAILED) throw std::runtime_error(p.message);
      component.stop();
    }
  }

  void publish_calibration(const cal::CalibrationResult& fit) {
    msg::CalibrationSummary summary;
    summary.rmse_px = fit.rmse_px;
    summary.num_observations = static_cast<uint32_t>(fit.used.size());
    summary.state = humanav_msg_CALIBRATION_CALIBRATED;
    if (fit.covariance_valid) {
      summary.covariance_names = fit.parameter_names;
      for (Eigen::Index r = 0; r < fit.covariance.rows(); ++r)
        for (Eigen::Index c = 0; c < fit.covariance.cols(); ++c) summary.covariance.push_back(fit.covariance(r, c));
    }
    msg::Owned<humanav_msg_Calibration> m;
    m->header.stamp_ns = latest_stamp;
    msg::assign(m->header.frame_id, model.reference_link_name());
    msg::to_calibration_msg(cal::to_robot_calibration(model, fit.parameters), nominal, summary, *m);
    calibration_writer.write(*m, latest_stamp);
    component.count_out();
    component.log().info("published robot/calibration");
  }

  Component& component;
  NodeConfig config;
  robot::RobotModel nominal;
  cal::CalibrationModel model;
  cal::CalibrationParameters initial;
  std::vector<std::string> variable_names;
  int parameters = 0, required = 0;
  cal::Pool pool;   // written by the worker before its first request, then read-only

  dds::Writer<humanav_msg_JointTrajectory> trajectories;
  dds::Writer<humanav_msg_Calibration> calibration_writer;
  dds::Writer<humanav_msg_CalibrationStatus> status_writer;
  dds::Reader<humanav_msg_WalkStatus> walk_status;
  dds::Reader<humanav_msg_JointState> joints;
  dds::Reader<humanav_msg_Image> images;

  // loop thread
  std::optional<cal::PostureSession> session;
  std::optional<int> pending;
  int session_end_effector = -1, last_end_effector = -1;
  uint32_t next_command_id = 1;
  int64_t latest_stamp = 0, latest_joint_stamp = 0;
  std::optional<robot::JointVector<double>> latest_joints;
  Clock::time_point latest_joints_wall{};
  std::vector<std::string> reported_missing;
  bool waiting_logged = false, published = false;
  uint64_t published_version = ~0ull;
  uint32_t status_seq = 0;
  Clock::time_point last_status_wall{};

  // shared
  PostureExchange exchange;
  std::mutex progress_mutex;
  Progress progress;
  std::optional<cal::SelectionResult> final_result;
  bool worker_finished = false;
  std::thread worker;
};

}  // namespace

int main(int argc, char** argv) {
  return humanav::runtime::run_component(argc, argv, "calibration", [](Component& c) { c.emplace<CalibrationNode>(c); });
}
