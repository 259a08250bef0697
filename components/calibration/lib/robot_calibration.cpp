#include <humanav/calibration/robot_calibration.hpp>

#include <algorithm>
#include <stdexcept>

namespace humanav::calibration {
namespace {

/// The fixed joint mounting `link` on its parent, or -1 when a movable joint moves the link.
int mount_joint(const robot::RobotModel& robot, int link) {
  const int j = robot.links()[link].parent_joint;
  return j >= 0 && !robot.joints()[j].movable() ? j : -1;
}

int required_mount(const robot::RobotModel& robot, int link, const std::string& what) {
  const int j = mount_joint(robot, link);
  if (j < 0)
    throw std::invalid_argument(what + " link '" + robot.links()[link].name +
                                "' has no fixed mount joint: a robot calibration cannot place it");
  return j;
}

/// The motion a joint adds for `value` (its transform without the origin): R(axis, value).
Pose3 joint_motion(const robot::RobotModel& robot, int joint, double value) {
  return robot.joints()[joint].origin.inverse() * robot.joint_transform<double>(joint, value);
}

}  // namespace

robot::RobotCalibration to_robot_calibration(const CalibrationModel& model, const CalibrationParameters& p) {
  const auto& robot = model.robot();
  robot::RobotCalibration c;
  c.camera_link = model.camera_link_name();
  c.intrinsics = p.intrinsics;
  const int camera_mount = required_mount(robot, model.camera_link(), "camera");
  const Pose3 reference_from_parent =
      rigid_transform(robot, model.reference_link(), robot.joints()[camera_mount].parent_link, "camera mount");
  c.camera_in_parent = reference_from_parent.inverse() * p.camera_in_reference;
  for (size_t e = 0; e < model.end_effectors().size(); ++e) {
    const EndEffector& eef = model.end_effectors()[e];
    const int mount = required_mount(robot, eef.marker_link, "marker");
    const Pose3 eef_from_parent = rigid_transform(robot, eef.eef_link, robot.joints()[mount].parent_link, "marker mount");
    c.markers[robot.links()[eef.marker_link].name] = eef_from_parent.inverse() * p.markers.at(e);
  }
  for (size_t j = 0; j < model.joints().size(); ++j) c.joint_offsets[model.joints()[j].name] = p.joint_offsets.at(j);
  return c;
}

CalibrationParameters from_robot_calibration(const CalibrationModel& model, const robot::RobotCalibration& c,
                                             const camera::Intrinsics& fallback_intrinsics) {
  const auto& robot = model.robot();
  if (auto reason = robot::validate(robot, c); !reason.empty()) throw std::invalid_argument(reason);
  if (c.camera_link != model.camera_link_name())
    throw std::invalid_argument("calibration of camera '" + c.camera_link + "', the calibration model has '" +
                                model.camera_link_name() + "'");
  CalibrationParameters p = nominal_parameters(model, c.intrinsics.value_or(fallback_intrinsics));
  if (c.camera_in_parent) {
    const int mount = required_mount(robot, model.camera_link(), "camera");
    p.camera_in_reference =
        rigid_transform(robot, model.reference_link(), robot.joints()[mount].parent_link, "camera mount") *
        *c.camera_in_parent;
  }
  for (const auto& [marker_link, position] : c.markers) {
    const auto& eefs = model.end_effectors();
    auto it = std::find_if(eefs.begin(), eefs.end(),
                           [&](const EndEffector& e) { return robot.links()[e.marker_link].name == marker_link; });
    if (it == eefs.end()) throw std::invalid_argument("marker '" + marker_link + "' is on no end effector of the calibration setup");
    const int mount = required_mount(robot, it->marker_link, "marker");
    p.markers[it - eefs.begin()] =
        rigid_transform(robot, it->eef_link, robot.joints()[mount].parent_link, "marker mount") * position;
  }

  const robot::JointVector<double> offsets = robot::offsets_per_variable(robot, c);
  for (size_t j = 0; j < model.joints().size(); ++j) p.joint_offsets[j] = offsets[model.joints()[j].variable];
  // Offsets without a parameter (thesis 2.3). For a joint J with q = q_hat + off the child
  // frame is parent_from_child = T R(q_hat) R(off): the extra R(off) sits right after the
  // child link's frame. For the first joint after the camera the child is the camera's
  // reference link (the chains go up from it), so the camera really sits at R(off) * camera;
  // for the last joint before a marker the child is the end-effector link, so the marker is
  // at R(off) * m.
  for (size_t v = 0; v < robot.num_variables(); ++v) {
    if (model.calibrated_joint_of_variable(static_cast<int>(v)) || offsets[v] == 0.0) continue;
    const int joint = robot.variable_joints()[v];
    const auto& J = robot.joints()[joint];
    if (J.mimic_master >= 0) continue;   // follows its master in the FK
    const auto& eefs = model.end_effectors();
    const bool on_chain = std::any_of(eefs.begin(), eefs.end(), [&](const EndEffector& e) {
      return std::find(e.chain_variables.begin(), e.chain_variables.end(), static_cast<int>(v)) != e.chain_variables.end();
    });
    if (!on_chain) continue;   // moves no marker
    bool absorbed = false;
    if (J.child_link == model.reference_link() &&
        std::all_of(eefs.begin(), eefs.end(), [&](const EndEffector& e) { return e.chain_variables.front() == static_cast<int>(v); })) {
      p.camera_in_reference = joint_motion(robot, joint, offsets[v]) * p.camera_in_reference;
      absorbed = true;
    }
    for (size_t e = 0; e < eefs.size(); ++e) {
      if (eefs[e].chain_variables.back() != static_cast<int>(v) || J.child_link != eefs[e].eef_link) continue;
      p.markers[e] = joint_motion(robot, joint, offsets[v]) * p.markers[e];
      absorbed = true;
    }
    if (!absorbed)
      throw std::invalid_argument("offset of joint '" + J.name + "' has no equivalent in the calibration parameters");
  }
  return p;
}

}  // namespace humanav::calibration
