#include <humanav/calibration/evaluation.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace humanav::calibration {
namespace {

double percent(double estimate, double truth) { return 100.0 * std::abs(estimate - truth) / std::abs(truth); }

}  // namespace

ParameterErrors parameter_errors(const CalibrationModel& model, const CalibrationParameters& estimate,
                                 const CalibrationParameters& truth) {
  ParameterErrors e;
  double sum = 0;
  for (size_t j = 0; j < model.joints().size(); ++j) {
    const double deg = (estimate.joint_offsets.at(j) - truth.joint_offsets.at(j)) * 180.0 / M_PI;
    e.joint_offsets_deg.push_back({model.joints()[j].name, deg});
    sum += deg * deg;
    e.joint_offset_max_deg = std::max(e.joint_offset_max_deg, std::abs(deg));
  }
  e.joint_offset_rms_deg = model.joints().empty() ? 0 : std::sqrt(sum / static_cast<double>(model.joints().size()));
  const auto& k = estimate.intrinsics;
  const auto& t = truth.intrinsics;
  e.fx_px.value = k.fx - t.fx;
  e.fy_px.value = k.fy - t.fy;
  e.cx_px.value = k.cx - t.cx;
  e.cy_px.value = k.cy - t.cy;
  e.kappa = k.kappa - t.kappa;
  e.fx_percent = percent(k.fx, t.fx);
  e.fy_percent = percent(k.fy, t.fy);
  e.cx_percent = percent(k.cx, t.cx);
  e.cy_percent = percent(k.cy, t.cy);
  e.kappa_percent = percent(k.kappa, t.kappa);
  e.intrinsics_max_percent = std::max({e.fx_percent, e.fy_percent, e.cx_percent, e.cy_percent});
  e.camera_translation_mm =
      1e3 * (estimate.camera_in_reference.translation() - truth.camera_in_reference.translation()).norm();
  const Eigen::AngleAxisd rotation(truth.camera_in_reference.linear().transpose() * estimate.camera_in_reference.linear());
  e.camera_rotation_deg = std::abs(rotation.angle()) * 180.0 / M_PI;
  for (size_t m = 0; m < model.end_effectors().size(); ++m)
    e.markers_mm.push_back({model.end_effectors()[m].name, 1e3 * (estimate.markers.at(m) - truth.markers.at(m)).norm()});
  return e;
}

}  // namespace humanav::calibration
