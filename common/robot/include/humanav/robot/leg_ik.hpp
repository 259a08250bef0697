#pragma once
// Numerical inverse kinematics of both legs of a biped whose hips share one yaw joint (the
// Nao's mimic HipYawPitch pair): damped least squares on RobotModel::jacobian, no separate FK.
//
// The two legs have 2 x 6 = 12 pose constraints but only 11 degrees of freedom, because both
// HipYawPitch joints follow one servo (thesis Appendix B). The 12th unknown is the torso's yaw
// about its own z axis: the solver may turn the torso slightly so that both sole targets become
// reachable with one shared hip joint, which is what a Nao's walking engine does as well.
// Optionally the torso may also tilt (roll, pitch), at a cost, for whole-body motions that reach
// far (leaning forward to reach a foot far behind).

#include <humanav/robot/robot_model.hpp>

#include <string>
#include <vector>

namespace humanav::robot {

struct LegIkOptions {
  std::string torso_link = "torso";
  std::string left_sole_link = "l_sole";
  std::string right_sole_link = "r_sole";
  int max_iterations = 60;
  double position_tolerance = 2e-5;   // m
  double rotation_tolerance = 2e-4;   // rad
  double damping = 2e-3;              // lambda of damped least squares
  double max_joint_step = 0.25;       // rad per iteration, keeps far-off starts stable
  bool allow_torso_yaw = true;        // see the header comment
};

/// How much each sole's orientation counts relative to its position (1: both exact). A foot in
/// the air may tip a little where the flat posture would leave the joint range. torso_tilt > 0
/// lets the torso roll and pitch, the more readily the larger (0: it keeps its roll and pitch).
struct LegIkWeights {
  double left_rotation = 1.0, right_rotation = 1.0;
  double torso_tilt = 0.0;
};

struct LegIkResult {
  bool converged = false;
  double position_error = 0;   // worst sole position error (m)
  double rotation_error = 0;   // worst sole orientation error (rad), weighted by LegIkWeights
  double torso_yaw = 0;        // turn of the torso about its z axis that the solution needs (rad)
  Eigen::Matrix3d torso_correction = Eigen::Matrix3d::Identity();   // actual torso = desired * this
  int iterations = 0;
};

class LegIk {
 public:
  explicit LegIk(const RobotModel& model, LegIkOptions options = {});

  /// Solves the leg variables of `q` (other variables untouched, warm start from `q`) so that
  /// the soles reach `left_in_torso` and `right_in_torso`, given in the frame of the desired torso.
  /// The solution holds for the torso turned by result.torso_correction (about its origin): the
  /// sole targets are reached in the frame torso * torso_correction. Joint limits hold.
  /// `initial_correction` warm-starts that turn (the previous solution's, when tracking a motion).
  LegIkResult solve(const Pose3& left_in_torso, const Pose3& right_in_torso, JointVector<double>& q,
                    const Eigen::Matrix3d& initial_correction = Eigen::Matrix3d::Identity(),
                    const LegIkWeights& weights = {}) const;

  /// Configuration variables moved by the solver (left leg incl. the shared hip, then right leg).
  const std::vector<int>& leg_variables() const { return variables_; }
  int left_sole() const { return left_sole_; }
  int right_sole() const { return right_sole_; }
  int torso() const { return torso_; }

 private:
  Eigen::VectorXd limited_step(Eigen::MatrixXd A, const Eigen::VectorXd& error, const JointVector<double>& q) const;

  const RobotModel& model_;
  LegIkOptions options_;
  int torso_ = -1, left_sole_ = -1, right_sole_ = -1;
  std::vector<int> variables_;
};

}  // namespace humanav::robot
