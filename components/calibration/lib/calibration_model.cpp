#include <humanav/calibration/calibration_model.hpp>

#include <algorithm>
#include <stdexcept>

namespace humanav::calibration {
namespace {

using robot::JointVector;

bool has_movable_joint(const robot::RobotModel& robot, const robot::Chain& chain) {
  for (const auto& step : chain.steps())
    if (robot.joints()[step.joint].movable()) return true;
  return false;
}

/// Walks up fixed joints to the nearest link that a joint moves (or the root): the link a
/// camera or marker is rigidly attached to.
int rigid_parent_link(const robot::RobotModel& robot, int link) {
  int l = link;
  while (true) {
    int pj = robot.links()[l].parent_joint;
    if (pj < 0 || robot.joints()[pj].movable()) return l;
    l = robot.joints()[pj].parent_link;
  }
}

int required_link(const robot::RobotModel& robot, const std::string& name, const std::string& what) {
  auto l = robot.find_link(name);
  if (!l) throw std::invalid_argument(what + " link '" + name + "' is not in robot model " + robot.name());
  return *l;
}

}  // namespace

Pose3 rigid_transform(const robot::RobotModel& robot, int from, int to, const std::string& what) {
  robot::Chain chain(robot, from, to);
  if (has_movable_joint(robot, chain))
    throw std::invalid_argument(what + ": the path from " + robot.links()[from].name + " to " +
                                robot.links()[to].name + " crosses a movable joint");
  return chain.transform<double>(robot, robot.zero_configuration());
}

CalibrationSetup CalibrationSetup::nao() {
  CalibrationSetup s;
  s.end_effectors = {{"l_hand", "l_hand_marker"},
                     {"r_hand", "r_hand_marker"},
                     {"l_foot", "l_foot_marker"},
                     {"r_foot", "r_foot_marker"}};
  // Arms hanging slightly away from the torso keep them out of the view of the other chains.
  s.neutral_posture = {{"LShoulderPitch", 1.5}, {"RShoulderPitch", 1.5}, {"LShoulderRoll", 0.15},
                       {"RShoulderRoll", -0.15}, {"LElbowRoll", -0.05}, {"RElbowRoll", 0.05}};
  return s;
}

CalibrationModel::CalibrationModel(robot::RobotModel robot, CalibrationSetup setup)
    : robot_(std::move(robot)), setup_(std::move(setup)) {
  if (setup_.end_effectors.empty()) throw std::invalid_argument("calibration setup has no end-effector markers");
  camera_link_ = required_link(robot_, setup_.camera_link, "camera");
  reference_link_ = rigid_parent_link(robot_, camera_link_);
  nominal_camera_ = rigid_transform(robot_, reference_link_, camera_link_, "camera mount");
  optical_in_camera_ = setup_.optical_link.empty()
                           ? camera::optical_from_link()
                           : rigid_transform(robot_, camera_link_, required_link(robot_, setup_.optical_link, "optical"),
                                             "optical frame");
  optical_from_camera_ = optical_in_camera_.inverse();
  derive_chains();
  derive_calibrated_joints();
  layout_.num_end_effectors = static_cast<int>(end_effectors_.size());
  layout_.num_joints = static_cast<int>(joints_.size());
}

void CalibrationModel::derive_chains() {
  for (const auto& spec : setup_.end_effectors) {
    EndEffector e;
    e.name = spec.name;
    e.marker_link = required_link(robot_, spec.marker_link, "marker");
    e.eef_link = rigid_parent_link(robot_, e.marker_link);
    e.chain = robot::Chain(robot_, reference_link_, e.eef_link);
    e.chain_variables = e.chain.variables(robot_);
    if (e.chain_variables.empty())
      throw std::invalid_argument("marker " + spec.marker_link + " does not move relative to the camera");
    Pose3 marker_in_eef = rigid_transform(robot_, e.eef_link, e.marker_link, "marker mount");
    e.nominal_marker = marker_in_eef.translation();
    e.plate_normal = marker_in_eef.linear().col(2);
    end_effectors_.push_back(std::move(e));
  }
}

// Thesis 2.3: an offset is left out when another parameter absorbs it exactly.
//  - The first joint from the camera's reference link (HeadPitch): child_from_parent =
//    R(-off) R(-q) T^-1, and R(-off) merges into the camera pose. This holds only if the joint
//    is the first one of *every* chain, since the camera pose is shared by all chains.
//  - The last joint before a marker (WristYaw, AnkleRoll): parent_from_eef = T R(q) R(off), and
//    R(off) m is just another marker position. This holds only if no other chain uses it.
// Joints on no chain (the hands) do not move any marker; mimic joints follow their master.
void CalibrationModel::derive_calibrated_joints() {
  const int n = static_cast<int>(robot_.num_variables());
  std::vector<int> chains_using(n, 0);
  for (const auto& e : end_effectors_)
    for (int v : e.chain_variables) ++chains_using[v];
  const int first = end_effectors_.front().chain_variables.front();
  const bool first_is_shared = std::all_of(end_effectors_.begin(), end_effectors_.end(),
                                           [&](const EndEffector& e) { return e.chain_variables.front() == first; });
  std::vector<std::string> reason(n);
  for (int v = 0; v < n; ++v) {
    const auto& joint = robot_.joints()[robot_.variable_joints()[v]];
    if (joint.mimic_master >= 0) reason[v] = "mimics " + robot_.joints()[joint.mimic_master].name + " (one servo)";
    else if (chains_using[v] == 0) reason[v] = "moves no observed marker";
  }
  if (first_is_shared) reason[first] = "first joint after the camera: redundant with the camera pose";
  for (const auto& e : end_effectors_) {
    int last = e.chain_variables.back();
    if (chains_using[last] == 1 && reason[last].empty())
      reason[last] = "last joint before marker " + e.name + ": redundant with the marker position";
  }
  for (int v = 0; v < n; ++v) {
    if (reason[v].empty()) joints_.push_back({robot_.variable_name(v), v});
    else excluded_.push_back({robot_.variable_name(v), reason[v]});
  }
  for (auto& e : end_effectors_)
    for (int v : e.chain_variables)
      if (auto j = calibrated_joint_of_variable(v)) e.calibrated_joints.push_back(*j);
}

int CalibrationModel::end_effector_index(const std::string& name) const {
  for (size_t i = 0; i < end_effectors_.size(); ++i)
    if (end_effectors_[i].name == name) return static_cast<int>(i);
  throw std::out_of_range("unknown end effector '" + name + "'");
}

std::optional<int> CalibrationModel::calibrated_joint_of_variable(int variable) const {
  for (size_t j = 0; j < joints_.size(); ++j)
    if (joints_[j].variable == variable) return static_cast<int>(j);
  return std::nullopt;
}

std::optional<int> CalibrationModel::calibrated_joint_index(const std::string& name) const {
  for (size_t j = 0; j < joints_.size(); ++j)
    if (joints_[j].name == name) return static_cast<int>(j);
  return std::nullopt;
}

std::vector<std::string> CalibrationModel::parameter_names() const {
  std::vector<std::string> names{"fx",       "fy",       "cx",        "cy",        "kappa",    "camera.x",
                                 "camera.y", "camera.z", "camera.rx", "camera.ry", "camera.rz"};
  for (const auto& e : end_effectors_)
    for (const char* axis : {".x", ".y", ".z"}) names.push_back("marker." + e.name + axis);
  for (const auto& j : joints_) names.push_back("offset." + j.name);
  return names;
}

JointVector<double> CalibrationModel::neutral_configuration() const {
  JointVector<double> q = robot_.zero_configuration();
  for (const auto& [joint, value] : setup_.neutral_posture) q[robot_.variable_index(joint)] = value;
  robot_.apply_mimic(q);
  return robot_.clamp_to_limits(q);
}

CalibrationParameters nominal_parameters(const CalibrationModel& model, const camera::Intrinsics& intrinsics) {
  CalibrationParameters p;
  p.intrinsics = intrinsics;
  p.camera_in_reference = model.nominal_camera_in_reference();
  for (const auto& e : model.end_effectors()) p.markers.push_back(e.nominal_marker);
  p.joint_offsets.assign(model.joints().size(), 0.0);
  return p;
}

ParameterSelection ParameterSelection::only(std::vector<std::string> end_effectors) {
  ParameterSelection s;
  s.end_effectors = std::move(end_effectors);
  return s;
}

bool ParameterSelection::uses(const CalibrationModel& model, int end_effector) const {
  if (end_effectors.empty()) return true;
  return std::find(end_effectors.begin(), end_effectors.end(), model.end_effectors()[end_effector].name) !=
         end_effectors.end();
}

std::vector<int> active_parameters(const CalibrationModel& model, const ParameterSelection& s) {
  for (const auto& name : s.end_effectors) model.end_effector_index(name);   // throws naming an unknown one
  const auto& layout = model.layout();
  std::vector<int> active;
  auto add_range = [&](int begin, int count) {
    for (int i = 0; i < count; ++i) active.push_back(begin + i);
  };
  if (s.intrinsics) add_range(ParameterLayout::kIntrinsics, 5);
  if (s.camera_pose) add_range(ParameterLayout::kCameraTranslation, 6);
  std::vector<bool> joint_used(model.joints().size(), false);
  for (int e = 0; e < static_cast<int>(model.end_effectors().size()); ++e) {
    if (!s.uses(model, e)) continue;
    if (s.markers) add_range(layout.marker(e), 3);
    for (int j : model.end_effectors()[e].calibrated_joints) joint_used[j] = true;
  }
  if (s.joint_offsets)
    for (size_t j = 0; j < joint_used.size(); ++j)
      if (joint_used[j]) active.push_back(layout.joint(static_cast<int>(j)));
  std::sort(active.begin(), active.end());
  return active;
}

}  // namespace humanav::calibration
