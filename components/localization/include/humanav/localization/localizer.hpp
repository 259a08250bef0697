#pragma once
// Monte Carlo localization of the humanoid's torso in the static 3D map (thesis 4.2), without DDS:
// the node feeds it the decoded messages; tests and the in-process experiment drive it directly.
//
// Per depth cloud (at the cloud's stamp t):
//   1. odometry x_hat_t, joints and IMU at t from stamped buffers (common/robot/state_buffer.hpp);
//   2. prediction with u_t = x_hat_t (-) x_hat_{t-1} (4.3-4.5);
//   3. camera pose of each particle: x_t^i * FK(torso -> cloud frame) with the calibrated model
//      (robot/calibration when published, nominal otherwise);
//   4. rays: candidates from the cloud, ground / vertical split with the ground plane in the map
//      frame seen from the mean pose, half from each (4.2);
//   5. weights from (4.6): rays by ray casting (4.11, 4.12), torso height over the nearest floor
//      level (4.8), IMU roll and pitch (4.9, 4.10);
//   6. weighted mean and covariance, then resampling.
// Every input method returns an empty string, or the reason the sample is refused (the caller
// logs it and drops the sample); a refused sample leaves the filter as it was.

#include <humanav/localization/observation_model.hpp>
#include <humanav/localization/particle_filter.hpp>
#include <humanav/localization/ray_cast_map.hpp>
#include <humanav/localization/ray_sampler.hpp>
#include <humanav/robot/calibration.hpp>
#include <humanav/robot/state_buffer.hpp>

#include <octomap/OcTree.h>

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace humanav::localization {

struct GlobalInitOptions {
  /// Region (x_min, y_min, x_max, y_max) in the map frame; empty: the whole map.
  std::vector<double> region;
  int particles = 5000;        // drawn uniformly over the region's free floor; resampling returns to `particles`
  double headroom = 0.35;      // m not occupied above a floor level for the robot to stand there
  double clearance = 0.08;     // m from the torso to the nearest occupied voxel
};

struct LocalizerOptions {
  int particles = 500;                            // thesis 4.5
  uint64_t seed = 1;
  MotionNoise motion;
  ObservationParams observation;
  RaySamplingParams sampling;
  ResamplingPolicy resampling = ResamplingPolicy::every_update;   // thesis 4.2: resampling after each correction
  double ess_ratio = 0.5;                         // policy effective_sample_size: resample below ess_ratio * M
  /// Initial pose [x, y, yaw] (z, roll and pitch measured) or [x, y, z, roll, pitch, yaw]; empty:
  /// wait for localization/initial_pose (or global initialisation).
  std::vector<double> initial_pose;
  Vector6d initial_sigma = (Vector6d() << 0.05, 0.05, 0.01, 0.01, 0.01, 0.05).finished();
  /// Initial poses (parameter and topic) take the torso height from the floor level plus the FK
  /// height, and roll and pitch from the IMU, instead of their own z, roll, pitch.
  bool measured_height_and_attitude = true;
  bool global_init = false;
  GlobalInitOptions global;
  double min_update_interval_s = 0.0;             // clouds sooner after the last update are skipped (0: none)
  int64_t buffer_span_ns = 5'000'000'000;         // odometry, joint and IMU history
  int64_t buffer_tolerance_ns = 50'000'000;       // a query this far past the newest sample uses it
  std::string torso_link = "torso";
};

/// Why the options are unusable, or empty.
std::string validate(const LocalizerOptions& options);

class Localizer {
 public:
  Localizer(const robot::RobotModel& nominal, LocalizerOptions options);

  // ---- inputs (empty string: accepted; otherwise why not) ----
  std::string set_map(const octomap::OcTree& tree);
  void set_map(std::shared_ptr<const RayCastMap> map);
  std::string set_calibration(const robot::RobotCalibration& calibration);
  std::string add_odometry(int64_t stamp_ns, const Pose3& torso_in_odom, const Pose3& stance_sole_in_odom);
  std::string add_imu(int64_t stamp_ns, double roll, double pitch);
  /// Encoder readings in the nominal model's variable order.
  std::string add_joints(int64_t stamp_ns, const Eigen::VectorXd& encoder_positions);
  /// A Gaussian initial pose (covariance over x, y, z, roll, pitch, yaw), applied at the next cloud.
  std::string set_initial_pose(int64_t stamp_ns, const Pose3& pose, const Matrix6d& covariance);
  /// Uniform initialisation over the free floor of options().global.region at the next cloud.
  void request_global_initialization();
  /// Benchmark reference: weight the rays with octomap::OcTree::castRay per particle and ray
  /// (add_ray_log_likelihoods_naive) instead of the dense grid; nullptr switches back.
  void set_reference_caster(std::shared_ptr<const octomap::OcTree> tree) { reference_tree_ = std::move(tree); }

  struct Update {
    int64_t stamp_ns = 0;
    Estimate estimate;                 // weighted mean and covariance after the correction
    size_t rays = 0, ground_rays = 0, vertical_rays = 0, candidates = 0;
    bool plane_found = false, resampled = false, initialized = false;
    double effective_sample_size = 0;
    double sampling_ms = 0, weighting_ms = 0, total_ms = 0;   // steady-clock durations (instrumentation)
  };
  struct Result {
    std::string error;                 // refused: log and drop
    std::string waiting;               // not refused but not used either (no map, no initial pose, throttled)
    std::optional<Update> update;
  };
  /// One depth cloud: xyz interleaved (width * height points, NaN = no reading) in `frame_id`.
  Result process_cloud(int64_t stamp_ns, std::string_view frame_id, std::span<const float> xyz, uint32_t width,
                       uint32_t height);

  bool has_map() const { return map_ != nullptr; }
  bool initialized() const { return initialized_; }
  const ParticleFilter& filter() const { return filter_; }
  const RayCastMap* map() const { return map_.get(); }
  std::shared_ptr<const RayCastMap> shared_map() const { return map_; }
  const LocalizerOptions& options() const { return options_; }
  const robot::CalibratedRobot& robot() const { return robot_; }
  /// Camera poses of the last update's particles (before resampling) and its ray batch.
  const std::vector<Pose3>& last_cameras() const { return cameras_; }
  const RayBatch& last_rays() const { return rays_; }

 private:
  struct Measurements {
    Pose3 odometry;
    Eigen::VectorXd joints;
    PoseMeasurements pose;
  };
  std::string measure(int64_t stamp, Measurements& m) const;
  void initialize(int64_t stamp, const Measurements& m);
  std::vector<Particle> global_particles(const Measurements& m);
  const robot::Chain& chain_to(int link);

  robot::RobotModel nominal_;
  LocalizerOptions options_;
  robot::CalibratedRobot robot_;
  std::shared_ptr<const RayCastMap> map_;
  std::shared_ptr<const octomap::OcTree> reference_tree_;
  ParticleFilter filter_;
  robot::PoseBuffer odometry_, soles_;
  robot::JointBuffer joints_, imu_;
  int torso_link_;
  std::map<int, robot::Chain> chains_;

  struct Pending {
    enum class Kind { gaussian, global } kind = Kind::gaussian;
    int64_t stamp_ns = 0;
    Pose3 pose = Pose3::Identity();
    Matrix6d covariance = Matrix6d::Zero();
    bool height_given = true;          // false: [x, y, yaw] parameter
  };
  std::optional<Pending> pending_;
  bool initialized_ = false;
  int64_t last_stamp_ns_ = 0;          // of the last cloud used
  Pose3 last_odometry_ = Pose3::Identity();
  std::vector<Pose3> cameras_;
  RayBatch rays_;
  std::vector<double> log_likelihoods_;
};

}  // namespace humanav::localization
