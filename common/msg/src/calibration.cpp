#include <humanav/msg/calibration.hpp>
#include <humanav/msg/eigen.hpp>

#include <cmath>
#include <stdexcept>

namespace humanav::msg {

robot::RobotCalibration from_calibration_msg(const humanav_msg_Calibration& m) {
  robot::RobotCalibration c;
  c.camera_link = std::string(view(m.camera));
  const auto& k = m.intrinsics;
  for (double v : {k.fx, k.fy, k.cx, k.cy, k.kappa})
    if (!std::isfinite(v)) throw std::invalid_argument("intrinsics are not finite");
  if (k.width > 0) c.intrinsics = camera::Intrinsics{static_cast<int>(k.width), static_cast<int>(k.height), k.fx, k.fy, k.cx, k.cy, k.kappa};
  const auto& t = m.camera_in_head;
  humanav_msg_Pose as_pose{t.translation, t.rotation};
  if (!is_valid(as_pose)) throw std::invalid_argument("camera_in_head is not a finite pose with a unit quaternion");
  c.camera_in_parent = to_pose3(t);
  for (const auto& o : view(m.joint_offsets)) c.joint_offsets[std::string(view(o.joint))] = o.offset;
  for (const auto& mk : view(m.markers)) c.markers[std::string(view(mk.end_effector))] = to_eigen(mk.position);
  return c;
}

robot::RobotCalibration calibration_for_model(const humanav_msg_Calibration& m, const robot::RobotModel& model) {
  const std::string_view robot_model = view(m.robot_model);
  if (robot_model != model.name())
    throw std::invalid_argument("robot_model is '" + std::string(robot_model) + "', this robot is '" + model.name() + "'");
  robot::RobotCalibration c = from_calibration_msg(m);
  if (auto reason = robot::validate(model, c); !reason.empty()) throw std::invalid_argument(reason);
  for (const auto& mk : view(m.markers)) {
    const std::string marker(view(mk.end_effector));
    const auto link = model.find_link(marker);
    const int joint = link ? model.links()[*link].parent_joint : -1;
    const std::string parent = joint >= 0 ? model.links()[model.joints()[joint].parent_link].name : "";
    if (view(mk.link) != parent)
      throw std::invalid_argument("marker '" + marker + "' is given in link '" + std::string(view(mk.link)) + "', " +
                                  model.name() + " mounts it on '" + parent + "'");
  }
  return c;
}

CalibrationSummary calibration_summary(const humanav_msg_Calibration& m) {
  CalibrationSummary s;
  s.rmse_px = m.rmse_px;
  s.num_observations = m.num_observations;
  s.state = m.state;
  for (const auto& name : view(m.covariance.parameter_names)) s.covariance_names.emplace_back(view(name));
  const auto values = view(m.covariance.values);
  s.covariance.assign(values.begin(), values.end());
  return s;
}

void to_calibration_msg(const robot::RobotCalibration& c, const robot::RobotModel& model, const CalibrationSummary& s,
                        humanav_msg_Calibration& out) {
  assign(out.robot_model, model.name());
  assign(out.camera, c.camera_link);
  if (c.intrinsics) {
    const auto& k = *c.intrinsics;
    out.intrinsics = {static_cast<uint32_t>(k.width), static_cast<uint32_t>(k.height), k.fx, k.fy, k.cx, k.cy, k.kappa};
  }
  out.camera_in_head = to_transform_msg(c.camera_in_parent.value_or(geometry::Pose3::Identity()));
  auto offsets = resize(out.joint_offsets, c.joint_offsets.size());
  size_t i = 0;
  for (const auto& [joint, offset] : c.joint_offsets) {
    assign(offsets[i].joint, joint);
    offsets[i++].offset = offset;
  }
  auto markers = resize(out.markers, c.markers.size());
  i = 0;
  for (const auto& [marker, position] : c.markers) {
    assign(markers[i].end_effector, marker);
    auto link = model.find_link(marker);
    int parent_joint = link ? model.links()[*link].parent_joint : -1;
    assign(markers[i].link, parent_joint >= 0 ? model.links()[model.joints()[parent_joint].parent_link].name : "");
    markers[i++].position = to_msg(position);
  }
  out.rmse_px = s.rmse_px;
  out.num_observations = s.num_observations;
  out.state = s.state;
  auto names = resize(out.covariance.parameter_names, s.covariance_names.size());
  for (size_t n = 0; n < names.size(); ++n) assign(names[n], s.covariance_names[n]);
  assign(out.covariance.values, std::span<const double>(s.covariance));
}

}  // namespace humanav::msg
