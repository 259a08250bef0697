#pragma once
// Measuring one posture on the robot (thesis 2.3, the "one-click" routine): command it as a
// smooth joint trajectory, wait until the robot reports the trajectory done and its encoders
// have stayed still, take the next camera image after that and the joint readings at rest,
// detect the marker. Pure C++ on plain values, clocked by the message stamps (sim time on the
// simulator): the node feeds it control/walk_status, joints/state and camera/top/image; the
// benchmark feeds it the in-process simulator.

#include <humanav/calibration/calibration_model.hpp>
#include <humanav/calibration/marker_detector.hpp>
#include <humanav/calibration/pool.hpp>
#include <humanav/calibration/selection.hpp>

#include <opencv2/core.hpp>

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

namespace humanav::calibration {

/// How the robot moves between postures.
struct MotionConfig {
  /// Peak joint speed. The robot interpolates every segment with a smoothstep (at rest at
  /// each point), whose peak speed is 1.5x the mean: a segment moving a joint by d takes
  /// 1.5 d / max_speed. 1 rad/s is a fifth of the Nao's servo limits: gentle on the gears and
  /// it keeps the cables and the markers still.
  double max_speed_rad_s = 1.0;
  double min_duration_s = 0.5;
  /// Targets stay this far inside the joint limits (the robot refuses targets outside them).
  double limit_margin_rad = 1e-3;
  /// When the next posture shows another end effector, pass through the neutral posture first
  /// (e.g. a raised foot goes back down before an arm comes up in front of the camera).
  bool via_neutral_between_chains = true;
};

struct TrajectoryPoint {
  std::vector<double> positions;   // one per joint name (servo commands = encoder values, rad)
  int64_t time_from_start_ns = 0;
};

/// What control/joint_trajectory carries.
struct TrajectoryPlan {
  std::vector<std::string> joint_names;   // every movable, non-mimic joint
  std::vector<TrajectoryPoint> points;
  int64_t duration_ns() const { return points.empty() ? 0 : points.back().time_from_start_ns; }
};

/// A trajectory from `from` (the current readings; NaN entries are taken as already there) to
/// `to`, through `via` when given, with every target clamped into the joint limits.
TrajectoryPlan plan_posture_trajectory(const robot::RobotModel& robot, const robot::JointVector<double>& from,
                                       const robot::JointVector<double>& to,
                                       const std::optional<robot::JointVector<double>>& via, const MotionConfig& config);

/// When a posture counts as reached and measured.
struct SettleConfig {
  /// Settled: every joint reading stayed within `tolerance_rad` (max - min) for `window_s`.
  /// 0.3 s: the servos' overshoot and the cables' swing have died out on a Nao; 0.3 deg is
  /// three steps of its 0.1 deg encoders, so quantisation flicker does not count as motion.
  double window_s = 0.3;
  double tolerance_rad = 0.3 * M_PI / 180.0;
  /// The observation's q_hat: the mean of the readings at rest (removes encoder noise, the
  /// robot does not move) instead of the single reading at the image's stamp.
  bool average_joint_readings = true;
  /// Limits in sim time (message stamps): acknowledgement of the trajectory on
  /// control/walk_status, its execution beyond the planned duration, settling, the image.
  double ack_timeout_s = 2.0;
  double motion_margin_s = 3.0;
  double settle_timeout_s = 3.0;
  double image_timeout_s = 2.0;
};

/// control/walk_status as far as a joint trajectory is concerned.
enum class MotionState { moving, done, rejected, fallen, other };
struct MotionStatus {
  uint32_t command_id = 0;
  MotionState state = MotionState::other;
  std::string reason;
};

/// The raw measurement of one posture.
struct Capture {
  int64_t settled_ns = 0;
  int64_t image_stamp_ns = 0;
  cv::Mat image;                        // owned copy (rgb8, rgba8 or mono8)
  robot::JointVector<double> joints;    // encoder readings of every variable, NaN = missing
  int joint_samples = 0;                // readings averaged
};

/// The state machine of one posture: created when its trajectory is sent.
class PostureSession {
 public:
  enum class Phase { waiting_ack, moving, settling, waiting_image, captured, failed };

  PostureSession(uint32_t command_id, int64_t planned_duration_ns, int64_t now_ns, SettleConfig config);

  void on_status(const MotionStatus& status, int64_t stamp_ns);
  void on_joints(int64_t stamp_ns, const robot::JointVector<double>& readings);
  /// True when an image of this stamp would be taken (so that only that one is copied).
  bool wants_image(int64_t stamp_ns) const;
  /// `image` is copied when wanted.
  void on_image(int64_t stamp_ns, const cv::Mat& image);
  /// Checks the timeouts at sim time `now_ns` (the newest stamp seen; also done by every input).
  void advance(int64_t now_ns);

  Phase phase() const { return phase_; }
  bool finished() const { return phase_ == Phase::captured || phase_ == Phase::failed; }
  const std::string& failure() const { return failure_; }
  const std::optional<Capture>& capture() const { return capture_; }
  uint32_t command_id() const { return command_id_; }
  static const char* phase_name(Phase phase);

 private:
  void fail(std::string reason);
  bool still() const;
  robot::JointVector<double> mean_reading() const;

  uint32_t command_id_;
  int64_t planned_ns_;
  SettleConfig config_;
  Phase phase_ = Phase::waiting_ack;
  int64_t phase_start_ns_;
  int64_t now_ns_;
  int64_t settled_ns_ = 0;
  std::deque<std::pair<int64_t, robot::JointVector<double>>> rest_;   // readings since motion ended
  std::deque<std::pair<int64_t, robot::JointVector<double>>> recent_; // for the reading at the image stamp
  std::optional<Capture> capture_;
  std::string failure_;
};

/// The observation of a capture (2.7): the detected marker centre with the joint readings, or
/// why there is none (no or an ambiguous board, a board too far from where the initial model
/// puts this posture's marker: another end effector's).
struct ObservationCheck {
  DetectorOptions detector;
  double max_prediction_error_px = 150.0;   // initial error ~40 px plus a safety factor
};
MeasureOutcome observation_from_capture(const Posture& posture, const Capture& capture, const ObservationCheck& check);

}  // namespace humanav::calibration
