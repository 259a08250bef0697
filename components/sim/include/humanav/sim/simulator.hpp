#pragma once
// The simulated Nao in its world, stepped on the sim clock: the walking engine moves the true
// robot; cameras, depth camera, encoders, IMU and FK odometry measure it as the real sensors
// would; ground truth is kept apart for evaluation. Pure C++ (the node publishes it over DDS).

#include <humanav/robot/calibration.hpp>
#include <humanav/robot/odometry.hpp>
#include <humanav/sim/camera_sensor.hpp>
#include <humanav/sim/depth_sensor.hpp>
#include <humanav/sim/joint_sensors.hpp>
#include <humanav/sim/renderer.hpp>
#include <humanav/sim/scene.hpp>
#include <humanav/sim/true_robot.hpp>
#include <humanav/sim/walking_engine.hpp>

#include <opencv2/core.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

namespace humanav::sim {

struct SensorRates {
  double top_camera_hz = 30.0;    // Nao top camera (Appendix B)
  double rgbd_hz = 15.0;          // Xtion frames rendered; the thesis updated maps at ~6 Hz (4.5)
  double joints_hz = 100.0;       // DCM cycle
  double imu_hz = 100.0;
  double odometry_hz = 50.0;
  double ground_truth_hz = 50.0;
  double status_hz = 10.0;
};

struct SimulatorOptions {
  std::string scene = "two_level";        // world name or path
  uint64_t seed = 1;                      // everything random derives from it
  bool exact_robot = false;               // no calibration errors (tests needing exact geometry)
  RobotErrorModel errors;                 // its seed is replaced by one derived from `seed`
  WalkingParams walking;
  CameraSensorModel top_camera_sensor;
  DepthSensorModel depth_sensor;
  EncoderModel encoders;
  ImuModel imu;
  SensorRates rates;
  bool render_top_camera = true;
  bool render_rgbd = true;
  bool render_labels = true;              // ground-truth label images (sim/*)
  int rgbd_width = 320, rgbd_height = 240;
  int64_t start_time_ns = 1'000'000'000;  // stamps start at 1 s: 0 means "unstamped" to consumers
  int64_t step_ns = 10'000'000;           // 10 ms ticks
};

struct CameraFrame {
  int64_t stamp_ns = 0;
  cv::Mat rgb;              // CV_8UC3 RGB
  cv::Mat labels;           // CV_16UC1 ground truth (empty unless render_labels)
  geometry::Pose3 world_from_optical;
};

struct RgbdFrame {
  int64_t stamp_ns = 0;
  cv::Mat rgb;              // CV_8UC3 RGB of the RGB-D camera
  cv::Mat depth;            // CV_32FC1 metres, NaN = no reading
  cv::Mat points;           // CV_32FC3 organized cloud in the optical frame
  cv::Mat labels;
  geometry::Pose3 world_from_optical;
};

struct JointReading {
  int64_t stamp_ns = 0;
  robot::JointVector<double> positions;   // encoder values
};

struct ImuSample {
  int64_t stamp_ns = 0;
  ImuReading reading;
};

struct OdometrySample {
  int64_t stamp_ns = 0;
  geometry::Pose3 torso;                  // in the odom frame
  robot::Foot stance = robot::Foot::right;
  geometry::Pose3 stance_sole;
};

struct GroundTruthSample {
  int64_t stamp_ns = 0;
  geometry::Pose3 torso;                  // in the world (map) frame
  robot::JointVector<double> joints;      // true angles
  std::vector<Contact> contacts;
  std::vector<SelfContact> self_contacts;
  CollisionCounters counters;
  bool fallen = false;
  std::string last_event;
};

/// Everything due after a step; the node publishes what is set.
struct SimulatorOutputs {
  std::optional<CameraFrame> top_camera;
  std::optional<RgbdFrame> rgbd;
  std::optional<JointReading> joints;
  std::optional<ImuSample> imu;
  std::optional<OdometrySample> odometry;
  std::optional<GroundTruthSample> ground_truth;
  std::optional<WalkStatus> status;
  std::vector<MotionEvent> events;
};

class Simulator {
 public:
  explicit Simulator(SimulatorOptions options);
  ~Simulator();

  /// Advances the world by one tick and produces the sensor outputs that fell due.
  const SimulatorOutputs& step();
  int64_t now_ns() const;

  CommandResult command(const FootstepCommand& c) { return walking_->command(c); }
  CommandResult command(const WalkCommand& c) { return walking_->command(c); }
  CommandResult command(const JointTrajectory& t) { return walking_->command(t); }
  void reset_robot() { walking_->reset(); }

  const Scene& scene() const { return scene_; }
  const robot::RobotModel& nominal_model() const { return nominal_; }
  const TrueRobot& true_robot() const { return true_robot_; }
  /// The true calibration parameters (for evaluation: sim/true_calibration): every joint's
  /// offset, the top camera's true intrinsics and mount in the Head, the true marker positions.
  robot::RobotCalibration true_calibration() const;
  WalkingEngine& walking() { return *walking_; }
  Renderer& renderer() { return *renderer_; }
  const SimulatorOptions& options() const { return options_; }
  const camera::CameraModel& top_camera_model() const { return top_camera_model_; }
  const camera::CameraModel& rgbd_camera_model() const { return rgbd_camera_model_; }

 private:
  struct Schedule {
    int64_t period_ns;
    int64_t next_ns;
    bool due(int64_t now);
  };
  void render_top_camera(int64_t stamp);
  void render_rgbd(int64_t stamp);

  SimulatorOptions options_;
  Scene scene_;
  robot::RobotModel nominal_;
  TrueRobot true_robot_;
  std::unique_ptr<WalkingEngine> walking_;
  std::unique_ptr<Renderer> renderer_;
  camera::CameraModel top_camera_model_, rgbd_camera_model_;
  CameraRays top_rays_, rgbd_rays_;
  CameraSensor top_sensor_, rgbd_color_sensor_;
  DepthSensor depth_sensor_;
  JointEncoders encoders_;
  Imu imu_;
  robot::FkOdometry odometry_;
  int top_camera_link_, rgbd_camera_link_;
  Schedule top_schedule_, rgbd_schedule_, joints_schedule_, imu_schedule_, odometry_schedule_, truth_schedule_,
      status_schedule_;
  struct Motion {
    std::optional<Eigen::Matrix3d> orientation;
    int64_t stamp = 0;
    /// Angular velocity in the optical frame since the last frame, and the time since then.
    std::pair<Eigen::Vector3d, double> update(const Eigen::Matrix3d& now, int64_t stamp_ns);
  } top_motion_, rgbd_motion_;
  std::optional<WalkStatus> last_status_;
  RenderImages top_images_, rgbd_images_;
  robot::JointVector<double> last_encoders_;
  SimulatorOutputs outputs_;
};

/// Seed of a sub-generator derived from the simulation seed (same seed, same run).
uint64_t derive_seed(uint64_t seed, uint64_t stream);

}  // namespace humanav::sim
