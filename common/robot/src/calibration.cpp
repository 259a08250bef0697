#include <humanav/robot/calibration.hpp>

#include <cmath>
#include <stdexcept>

namespace humanav::robot {
namespace {

// The fixed joint that mounts `link` on its parent.
std::optional<int> mount_joint(const RobotModel& model, const std::string& link) {
  auto l = model.find_link(link);
  if (!l) return std::nullopt;
  int j = model.links()[*l].parent_joint;
  if (j < 0 || model.joints()[j].movable()) return std::nullopt;
  return j;
}

}  // namespace

std::string validate(const RobotModel& model, const RobotCalibration& c) {
  if (c.camera_in_parent && !mount_joint(model, c.camera_link))
    return "camera link '" + c.camera_link + "' is not a fixed-mounted link of " + model.name();
  for (const auto& [joint, offset] : c.joint_offsets) {
    auto j = model.find_joint(joint);
    if (!j || !model.joints()[*j].movable()) return "joint '" + joint + "' is not a movable joint of " + model.name();
    if (!std::isfinite(offset)) return "offset of joint '" + joint + "' is not finite";
  }
  for (const auto& [marker, position] : c.markers) {
    if (!mount_joint(model, marker)) return "marker '" + marker + "' is not a fixed-mounted link of " + model.name();
    if (!position.allFinite()) return "position of marker '" + marker + "' is not finite";
  }
  if (c.intrinsics && !(c.intrinsics->fx > 0 && c.intrinsics->fy > 0 && c.intrinsics->width > 0 && c.intrinsics->height > 0))
    return "intrinsics: focal lengths and image size must be positive";
  return "";
}

RobotModel apply_mounts(const RobotModel& nominal, const RobotCalibration& c) {
  if (auto reason = validate(nominal, c); !reason.empty()) throw std::invalid_argument(reason);
  RobotModel model = nominal;
  if (c.camera_in_parent) model.set_joint_origin(*mount_joint(model, c.camera_link), *c.camera_in_parent);
  for (const auto& [marker, position] : c.markers) {
    int j = *mount_joint(model, marker);
    Pose3 origin = model.joints()[j].origin;
    origin.translation() = position;
    model.set_joint_origin(j, origin);
  }
  return model;
}

JointVector<double> offsets_per_variable(const RobotModel& model, const RobotCalibration& c) {
  JointVector<double> offsets = JointVector<double>::Zero(model.num_variables());
  for (const auto& [joint, offset] : c.joint_offsets) {
    int v = model.joints()[model.joint_index(joint)].variable;
    if (v >= 0) offsets[v] = offset;
  }
  model.apply_mimic(offsets);
  return offsets;
}

CalibratedRobot::CalibratedRobot(const RobotModel& nominal, const RobotCalibration& calibration)
    : model_(apply_mounts(nominal, calibration)),
      calibration_(calibration),
      offsets_(offsets_per_variable(nominal, calibration)) {}

}  // namespace humanav::robot
