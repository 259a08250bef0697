#pragma once
// The pool Q of candidate postures (thesis 2.2.1): joint values drawn uniformly within the
// limits for the joints of one chain (the rest of the body in its neutral posture), kept only
// if the predicted marker lies inside the image minus a margin, its plate faces the camera,
// the robot is free of self-collision and a cylinder from the camera to the marker hits no
// body part (FCL on the URDF collision model).

#include <humanav/calibration/calibration_model.hpp>
#include <humanav/camera/camera_model.hpp>
#include <humanav/robot/collision.hpp>

#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace humanav::calibration {

/// A candidate configuration q_i observing one marker.
struct Posture {
  int end_effector = -1;
  robot::JointVector<double> joints;   // every robot variable
  Eigen::Vector2d predicted{0, 0};     // marker pixel under the initial parameters
};

struct PoolConfig {
  int postures_per_end_effector = 750;   // the thesis' database: 4 x 750 = 3000
  std::vector<std::string> end_effectors;   // empty: all
  /// Safety margin against the initial calibration error (~40 px on an uncalibrated Nao)
  /// plus half the board's size in the image.
  double image_margin_px = 40.0;
  double min_depth_m = 0.05;
  /// The checkerboard is only detectable when seen at most this far from its normal.
  double max_view_angle_rad = 60.0 * M_PI / 180.0;
  /// Radius of the camera -> marker cylinder: the board's half size plus the initial error.
  double sight_radius_m = 0.02;
  double collision_padding_m = 0.0;
  /// A chain gives up after this many draws (a foot needs ~250000 to find its first ten).
  long max_draws_per_end_effector = 5'000'000;
  /// Efficiency device: after `box_pilot_postures` acceptances from the full joint limits, a
  /// chain draws uniformly from the bounding box of its accepted postures widened by
  /// `box_margin` of each joint's range (the box keeps growing with new acceptances). Only
  /// ~0.004 % of uniform draws of a leg and the head show the foot; inside the box ~10x more
  /// do. The pool stays uniform over the feasible set as long as the box covers it. A share
  /// `box_exploration` of the draws still uses the full limits so that feasible regions outside
  /// the box are found and grow it. 0 pilot postures: every draw uses the full limits.
  int box_pilot_postures = 10;
  double box_margin = 0.15;
  double box_exploration = 0.2;
  uint64_t seed = 1;
};

enum class PostureCheck { ok, behind_camera, outside_image, facing_away, self_collision, occluded };
const char* to_string(PostureCheck check);

/// Per end effector: how many draws ended where.
struct PoolStatistics {
  std::string end_effector;
  long draws = 0;
  long accepted = 0;
  long outcomes[6] = {0, 0, 0, 0, 0, 0};   // draws per PostureCheck result
};

struct Pool {
  std::vector<Posture> postures;
  std::vector<PoolStatistics> statistics;
};

/// The acceptance test of 2.2.1 for one posture.
class PostureValidator {
 public:
  PostureValidator(const CalibrationModel& model, const CalibrationParameters& initial, const PoolConfig& config);
  PostureCheck check(int end_effector, const robot::JointVector<double>& joints, Eigen::Vector2d* predicted = nullptr);

 private:
  PostureCheck check_view(int end_effector, const robot::JointVector<double>& joints, Eigen::Vector2d* predicted) const;
  bool sight_blocked(int end_effector, const std::vector<Pose3>& link_poses) const;

  const CalibrationModel& model_;
  CalibrationParameters initial_;
  PoolConfig config_;
  camera::CameraModel camera_;
  Pose3 optical_from_reference_;
  robot::RobotCollisionModel collision_;
};

/// Draws the pool (seeded: the same config gives the same pool).
Pool generate_pool(const CalibrationModel& model, const CalibrationParameters& initial, const PoolConfig& config = {});

}  // namespace humanav::calibration
