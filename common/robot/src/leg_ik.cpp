#include <humanav/robot/leg_ik.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace humanav::robot {
namespace {

/// Rotation vector of R (axis * angle), stable near identity.
Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& R) {
  Eigen::AngleAxisd aa(R);
  return aa.axis() * aa.angle();
}

}  // namespace

LegIk::LegIk(const RobotModel& model, LegIkOptions options) : model_(model), options_(std::move(options)) {
  torso_ = model.link_index(options_.torso_link);
  left_sole_ = model.link_index(options_.left_sole_link);
  right_sole_ = model.link_index(options_.right_sole_link);
  // Mimic joints resolve to their master, so the shared HipYawPitch appears once.
  for (int sole : {left_sole_, right_sole_})
    for (int v : Chain(model, torso_, sole).variables(model))
      if (std::find(variables_.begin(), variables_.end(), v) == variables_.end()) variables_.push_back(v);
}

LegIkResult LegIk::solve(const Pose3& left_in_torso, const Pose3& right_in_torso, JointVector<double>& q,
                         const Eigen::Matrix3d& initial_correction, const LegIkWeights& weights) const {
  // Unknowns: the leg variables, then turns of the torso about its own z (yaw), x and y (tilt).
  const int legs = static_cast<int>(variables_.size());
  const bool yaw = options_.allow_torso_yaw, tilt = weights.torso_tilt > 0;
  const int n = legs + (yaw ? 1 : 0) + (tilt ? 2 : 0);
  const int soles[2] = {left_sole_, right_sole_};
  const Pose3* targets[2] = {&left_in_torso, &right_in_torso};
  const double rotation_weight[2] = {weights.left_rotation, weights.right_rotation};
  // Torso turn axes (in the actual torso frame) and how cheap each is.
  std::vector<std::pair<Eigen::Vector3d, double>> torso_axes;
  if (yaw) torso_axes.push_back({Eigen::Vector3d::UnitZ(), 1.0});
  if (tilt) {
    torso_axes.push_back({Eigen::Vector3d::UnitX(), weights.torso_tilt});
    torso_axes.push_back({Eigen::Vector3d::UnitY(), weights.torso_tilt});
  }
  LegIkResult result;
  result.torso_correction = (yaw || tilt) ? initial_correction : Eigen::Matrix3d::Identity();
  model_.apply_mimic(q);
  for (int iteration = 0;; ++iteration) {
    auto poses = model_.link_poses<double>(q);
    const Pose3 torso_inverse = poses[torso_].inverse();
    // The actual torso is the desired one turned by the correction: targets seen from it turn back.
    Pose3 to_actual_torso = Pose3::Identity();
    to_actual_torso.linear() = result.torso_correction.transpose();
    Eigen::Matrix<double, 12, 1> error;
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(12, n);
    result.position_error = result.rotation_error = 0;
    for (int leg = 0; leg < 2; ++leg) {
      const Pose3 target = to_actual_torso * *targets[leg];
      const Pose3 current = torso_inverse * poses[soles[leg]];
      Eigen::Vector3d dp = target.translation() - current.translation();
      Eigen::Vector3d dr = rotation_weight[leg] * rotation_vector(target.linear() * current.linear().transpose());
      error.segment<3>(6 * leg) = dp;
      error.segment<3>(6 * leg + 3) = dr;
      result.position_error = std::max(result.position_error, dp.norm());
      result.rotation_error = std::max(result.rotation_error, dr.norm());
      auto J = model_.jacobian(q, soles[leg], Eigen::Vector3d::Zero(), torso_);
      for (int k = 0; k < legs; ++k) A.block<6, 1>(6 * leg, k) = J.col(variables_[k]);
      // Turning the torso by a about axis u moves the targets by -(u x p, u): the Jacobian opposes.
      for (size_t a = 0; a < torso_axes.size(); ++a) {
        const auto& [axis, cost] = torso_axes[a];
        A.block<3, 1>(6 * leg, legs + a) = cost * axis.cross(target.translation());
        A.block<3, 1>(6 * leg + 3, legs + a) = cost * axis;
      }
      A.block(6 * leg + 3, 0, 3, n) *= rotation_weight[leg];
    }
    result.iterations = iteration;
    result.converged =
        result.position_error < options_.position_tolerance && result.rotation_error < options_.rotation_tolerance;
    if (result.converged || iteration >= options_.max_iterations) break;

    const Eigen::VectorXd step = limited_step(A, error, q);
    for (int k = 0; k < legs; ++k) {
      const int v = variables_[k];
      const Joint& joint = model_.joints()[model_.variable_joints()[v]];
      q[v] = std::clamp(q[v] + step[k], joint.lower, joint.upper);
    }
    for (size_t a = 0; a < torso_axes.size(); ++a) {
      const auto& [axis, cost] = torso_axes[a];
      result.torso_correction = result.torso_correction * Eigen::AngleAxisd(cost * step[legs + a], axis).toRotationMatrix();
    }
    model_.apply_mimic(q);
  }
  const Eigen::Vector3d x = result.torso_correction.col(0);
  result.torso_yaw = std::atan2(x.y(), x.x());
  return result;
}

Eigen::VectorXd LegIk::limited_step(Eigen::MatrixXd A, const Eigen::VectorXd& error, const JointVector<double>& q) const {
  // Damped least squares; a joint at its limit that the step would push further out is frozen
  // and the step solved again with the others (a small active set), else the solver stalls there.
  const double lambda2 = options_.damping * options_.damping;
  Eigen::VectorXd step;
  for (int pass = 0; pass <= static_cast<int>(variables_.size()); ++pass) {
    Eigen::MatrixXd AAt = A * A.transpose();
    AAt.diagonal().array() += lambda2;
    step = A.transpose() * AAt.ldlt().solve(error);
    bool froze = false;
    for (size_t k = 0; k < variables_.size(); ++k) {
      const Joint& joint = model_.joints()[model_.variable_joints()[variables_[k]]];
      const double value = q[variables_[k]];
      const bool pushes_out = (value <= joint.lower + 1e-9 && step[k] < 0) || (value >= joint.upper - 1e-9 && step[k] > 0);
      if (pushes_out && A.col(k).squaredNorm() > 0) {
        A.col(k).setZero();
        froze = true;
      }
    }
    if (!froze) break;
  }
  const double largest = step.cwiseAbs().maxCoeff();
  if (largest > options_.max_joint_step) step *= options_.max_joint_step / largest;
  return step;
}

}  // namespace humanav::robot
