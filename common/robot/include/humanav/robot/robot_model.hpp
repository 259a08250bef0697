#pragma once
// The kinematic and collision model of a robot loaded from URDF (urdfdom).
// Forward kinematics is templated on the scalar so Ceres can differentiate through it;
// joint offsets enter as q = q_hat + q_off (thesis 2.3); mimic joints follow their master.

#include <humanav/geometry/se3.hpp>

#include <Eigen/Core>

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace humanav::robot {

using geometry::Isometry3;
using geometry::Pose3;

template <class S>
using JointVector = Eigen::Matrix<S, Eigen::Dynamic, 1>;

enum class JointType { revolute, prismatic, fixed };

/// A primitive of a link's collision (and visual) geometry, in the link frame.
struct Shape {
  enum class Kind { box, cylinder, sphere, capsule };
  Kind kind;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();   // box: x y z extents; cylinder/capsule: radius, length (axis z), -; sphere: radius
  Pose3 origin;
  std::string name;
  std::string material;   // visual material name
  Eigen::Vector3d color{0.8, 0.8, 0.8};
};

struct Joint {
  std::string name;
  JointType type = JointType::fixed;
  int parent_link = -1;
  int child_link = -1;
  Pose3 origin = Pose3::Identity();     // child joint frame in the parent link at q = 0
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double lower = 0, upper = 0, velocity = 0;
  int variable = -1;                     // index in the configuration vector (movable joints)
  int mimic_master = -1;                 // joint index whose position this one copies
  double mimic_multiplier = 1.0, mimic_offset = 0.0;
  bool movable() const { return type != JointType::fixed; }
};

struct Link {
  std::string name;
  int parent_joint = -1;
  std::vector<int> child_joints;
  std::vector<Shape> shapes;
};

/// One step of a chain: a joint crossed from parent to child (forward) or back.
struct ChainStep {
  int joint;
  bool forward;
};

class RobotModel;

/// The path between two links of the tree, e.g. Head -> l_wrist (up to torso, down the arm).
class Chain {
 public:
  Chain() = default;
  Chain(const RobotModel& model, int from_link, int to_link);

  /// Pose of to_link in from_link for configuration q (one entry per movable joint).
  template <class S>
  Isometry3<S> transform(const RobotModel& model, const JointVector<S>& q) const;

  const std::vector<ChainStep>& steps() const { return steps_; }
  int from_link() const { return from_; }
  int to_link() const { return to_; }
  /// Configuration variables that move the chain (mimic joints resolved to their master),
  /// in chain order from from_link to to_link, without repetition.
  std::vector<int> variables(const RobotModel& model) const;

 private:
  int from_ = -1, to_ = -1;
  std::vector<ChainStep> steps_;
};

class RobotModel {
 public:
  static RobotModel from_urdf_file(const std::string& path);
  static RobotModel from_urdf_string(const std::string& xml, const std::string& source = "<string>");
  /// The project's Nao model (common/robot/models/nao_h25_v4.urdf).
  static RobotModel nao();
  /// Path of the project's Nao URDF.
  static std::string nao_urdf_path();

  const std::string& name() const { return name_; }
  const std::vector<Link>& links() const { return links_; }
  const std::vector<Joint>& joints() const { return joints_; }
  int root_link() const { return root_; }

  int link_index(const std::string& name) const;   // throws std::out_of_range naming it
  int joint_index(const std::string& name) const;
  std::optional<int> find_link(const std::string& name) const;
  std::optional<int> find_joint(const std::string& name) const;

  /// Movable joints in configuration order (the URDF's order); includes mimic joints.
  size_t num_variables() const { return variables_.size(); }
  const std::vector<int>& variable_joints() const { return variables_; }
  const std::string& variable_name(int variable) const { return joints_[variables_[variable]].name; }
  std::vector<std::string> variable_names() const;
  int variable_index(const std::string& joint_name) const;
  /// Mimic joints copy their master; this makes q consistent with that.
  void apply_mimic(JointVector<double>& q) const;
  /// Limits of a variable; clamp a configuration to them.
  JointVector<double> clamp_to_limits(const JointVector<double>& q) const;
  /// Name of the first variable outside its limits (with `tolerance`), or empty.
  std::string violated_limit(const JointVector<double>& q, double tolerance = 1e-9) const;
  JointVector<double> zero_configuration() const { return JointVector<double>::Zero(num_variables()); }

  Chain chain(const std::string& from_link, const std::string& to_link) const;

  /// Replaces a joint's origin (the simulator's "true" robot moves its camera and marker mounts).
  void set_joint_origin(int joint, const Pose3& origin) { joints_[joint].origin = origin; }

  /// Position of a joint given the configuration (mimic resolved), as scalar S.
  template <class S>
  S joint_position(int joint, const JointVector<S>& q) const;
  /// Transform across one joint (parent link -> child link) at position `value`.
  template <class S>
  Isometry3<S> joint_transform(int joint, const S& value) const;

  /// Poses of every link in the root frame.
  template <class S>
  std::vector<Isometry3<S>> link_poses(const JointVector<S>& q) const;
  /// Pose of one link in the root frame.
  Pose3 link_pose(int link, const JointVector<double>& q) const;

  /// Geometric Jacobian (6 x num_variables: linear rows on top, angular below, both in the
  /// frame of `base_link`) of the point `point_in_link` of `link`.
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian(const JointVector<double>& q, int link,
                                                     const Eigen::Vector3d& point_in_link, int base_link) const;

  /// Links whose joints connect them directly (parent and child), used to skip self-collision
  /// checks between touching neighbours.
  std::vector<std::pair<int, int>> adjacent_links() const;

 private:
  std::string name_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  std::vector<int> variables_;
  std::map<std::string, int> link_by_name_, joint_by_name_;
  int root_ = -1;
};

// ---- templated implementation ----

template <class S>
S RobotModel::joint_position(int joint, const JointVector<S>& q) const {
  const Joint& j = joints_[joint];
  if (!j.movable()) return S(0);
  if (j.mimic_master >= 0)
    return S(j.mimic_multiplier) * q[joints_[j.mimic_master].variable] + S(j.mimic_offset);
  return q[j.variable];
}

template <class S>
Isometry3<S> RobotModel::joint_transform(int joint, const S& value) const {
  const Joint& j = joints_[joint];
  Isometry3<S> t = j.origin.template cast<S>();
  if (j.type == JointType::revolute) {
    Eigen::Matrix<S, 3, 3> R = geometry::axis_angle_rotation<S>(j.axis.template cast<S>(), value);
    t.linear() = t.linear() * R;
  } else if (j.type == JointType::prismatic) {
    t.translation() += t.linear() * (j.axis.template cast<S>() * value);
  }
  return t;
}

template <class S>
std::vector<Isometry3<S>> RobotModel::link_poses(const JointVector<S>& q) const {
  std::vector<Isometry3<S>> poses(links_.size(), Isometry3<S>::Identity());
  // Joints are stored parents-first (see RobotModel::from_urdf_string), so one pass suffices.
  for (size_t ji = 0; ji < joints_.size(); ++ji) {
    const Joint& j = joints_[ji];
    poses[j.child_link] = poses[j.parent_link] * joint_transform<S>(static_cast<int>(ji), joint_position<S>(static_cast<int>(ji), q));
  }
  return poses;
}

template <class S>
Isometry3<S> Chain::transform(const RobotModel& model, const JointVector<S>& q) const {
  Isometry3<S> t = Isometry3<S>::Identity();
  for (const auto& step : steps_) {
    Isometry3<S> jt = model.joint_transform<S>(step.joint, model.joint_position<S>(step.joint, q));
    t = step.forward ? Isometry3<S>(t * jt) : Isometry3<S>(t * jt.inverse());
  }
  return t;
}

}  // namespace humanav::robot
