#pragma once
// The calibration's view of the robot (thesis 2.1.1): which links carry the camera and the
// end-effector markers, the kinematic chains between them, and the parameter vector theta
// derived from those chains rather than from a hard-coded list.
//
// theta (tangent coordinates, in this order):
//   fx fy cx cy kappa                      camera intrinsics and radial distortion (A.11)
//   camera.x .y .z  camera.rx .ry .rz      camera link pose in the reference link (rotation
//                                          on SO(3): a left perturbation exp([r]x) R)
//   marker.<eef>.x .y .z                   one marker centre per end effector (2.4)
//   offset.<joint>                         joint offsets q = q_hat + q_off (2.3)
// For the Nao: 5 + 6 + 4 x 3 + 18 = 41 (2.3).

#include <humanav/camera/camera_model.hpp>
#include <humanav/robot/robot_model.hpp>

#include <Eigen/Core>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace humanav::calibration {

using geometry::Pose3;

/// A marker the camera observes, e.g. {"l_hand", "l_hand_marker"}.
struct EndEffectorSpec {
  std::string name;
  std::string marker_link;   // fixed link at the marker centre; +z is the plate normal
};

/// Robot-specific configuration: which camera, which markers, and the posture of the joints
/// that are not being sampled while one chain is (2.2.1).
struct CalibrationSetup {
  std::string camera_link = "CameraTop";
  std::string optical_link = "CameraTop_optical";   // empty: camera::optical_from_link()
  std::vector<EndEffectorSpec> end_effectors;
  std::map<std::string, double> neutral_posture;    // joint -> position; others at 0 (clamped)

  /// The Nao with one checkerboard per hand and foot; arms hang down while another chain moves.
  static CalibrationSetup nao();
};

/// A joint whose offset is estimated.
struct CalibratedJoint {
  std::string name;
  int variable;   // configuration index in the robot model (mimic joints resolved to the master)
};

/// A joint of some chain that gets no offset parameter, and why.
struct ExcludedJoint {
  std::string name;
  std::string reason;
};

/// One observed end effector: the chain from the camera's reference link to the link that
/// carries the marker (F^N_EEF of 2.8).
struct EndEffector {
  std::string name;
  int marker_link = -1;
  int eef_link = -1;                      // nearest ancestor of the marker moved by a joint
  robot::Chain chain;                     // reference link -> eef link
  std::vector<int> chain_variables;       // every variable moving the chain (sampled in 2.2.1)
  std::vector<int> calibrated_joints;     // indices into CalibrationModel::joints(), chain order
  Eigen::Vector3d nominal_marker;         // marker centre in the eef link (from the URDF)
  Eigen::Vector3d plate_normal;           // marker link's +z in the eef link
};

/// Indices of the parameter groups in theta.
struct ParameterLayout {
  static constexpr int kIntrinsics = 0;          // 5
  static constexpr int kCameraTranslation = 5;   // 3
  static constexpr int kCameraRotation = 8;      // 3 (tangent)
  static constexpr int kMarkers = 11;            // 3 per end effector
  int num_end_effectors = 0;
  int num_joints = 0;

  int marker(int end_effector) const { return kMarkers + 3 * end_effector; }
  int joint(int calibrated_joint) const { return kMarkers + 3 * num_end_effectors + calibrated_joint; }
  int size() const { return joint(num_joints); }
};

class CalibrationModel {
 public:
  /// Derives chains and the parameter set; throws std::invalid_argument naming a missing link.
  CalibrationModel(robot::RobotModel robot, CalibrationSetup setup);

  const robot::RobotModel& robot() const { return robot_; }
  const CalibrationSetup& setup() const { return setup_; }
  int camera_link() const { return camera_link_; }
  /// The link the camera is rigidly mounted on (Head for the Nao).
  int reference_link() const { return reference_link_; }
  const std::string& reference_link_name() const { return robot_.links()[reference_link_].name; }
  const std::string& camera_link_name() const { return setup_.camera_link; }
  /// Camera link in the reference link, as designed.
  const Pose3& nominal_camera_in_reference() const { return nominal_camera_; }
  /// Optical frame (z forward, x right, y down) in the camera link.
  const Pose3& optical_in_camera() const { return optical_in_camera_; }
  /// Its inverse: maps camera-link coordinates to optical coordinates.
  const Pose3& optical_from_camera() const { return optical_from_camera_; }

  const std::vector<EndEffector>& end_effectors() const { return end_effectors_; }
  int end_effector_index(const std::string& name) const;   // throws std::out_of_range naming it
  const std::vector<CalibratedJoint>& joints() const { return joints_; }
  const std::vector<ExcludedJoint>& excluded_joints() const { return excluded_; }
  std::optional<int> calibrated_joint_of_variable(int variable) const;
  std::optional<int> calibrated_joint_index(const std::string& name) const;

  const ParameterLayout& layout() const { return layout_; }
  int num_parameters() const { return layout_.size(); }
  /// Names of theta's entries (see the file comment).
  std::vector<std::string> parameter_names() const;

  /// Neutral configuration: setup().neutral_posture over zeros, clamped to the limits.
  robot::JointVector<double> neutral_configuration() const;

 private:
  void derive_chains();
  void derive_calibrated_joints();

  robot::RobotModel robot_;
  CalibrationSetup setup_;
  int camera_link_ = -1, reference_link_ = -1;
  Pose3 nominal_camera_ = Pose3::Identity();
  Pose3 optical_in_camera_ = Pose3::Identity();
  Pose3 optical_from_camera_ = Pose3::Identity();
  std::vector<EndEffector> end_effectors_;
  std::vector<CalibratedJoint> joints_;
  std::vector<ExcludedJoint> excluded_;
  ParameterLayout layout_;
};

/// A value of theta in its natural form.
struct CalibrationParameters {
  camera::Intrinsics intrinsics;
  Pose3 camera_in_reference = Pose3::Identity();   // camera link in the reference link
  std::vector<Eigen::Vector3d> markers;            // per end effector, in its eef link
  std::vector<double> joint_offsets;               // per calibrated joint (rad)
};

/// The manufacturer's model: zero offsets, URDF camera mount and marker positions.
CalibrationParameters nominal_parameters(const CalibrationModel& model, const camera::Intrinsics& intrinsics);

/// Pose of link `to` in link `from` when only fixed joints lie between them (a camera or marker
/// mount); throws std::invalid_argument naming `what` when a movable joint does.
Pose3 rigid_transform(const robot::RobotModel& robot, int from, int to, const std::string& what);

// The robot as every component applies a calibration (camera and marker mounts, offsets per
// variable) is robot::CalibratedRobot of to_robot_calibration() (robot_calibration.hpp).

/// Which parts of theta are estimated; the rest is held at its initial value. Chains not
/// listed contribute no parameters (their markers and their joints are excluded).
struct ParameterSelection {
  std::vector<std::string> end_effectors;   // empty: all
  bool intrinsics = true;
  bool camera_pose = true;
  bool markers = true;
  bool joint_offsets = true;

  static ParameterSelection only(std::vector<std::string> end_effectors);
  bool uses(const CalibrationModel& model, int end_effector) const;
};

/// Indices into theta of the estimated parameters, ascending.
std::vector<int> active_parameters(const CalibrationModel& model, const ParameterSelection& selection);

}  // namespace humanav::calibration
