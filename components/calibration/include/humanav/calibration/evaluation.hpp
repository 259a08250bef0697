#pragma once
// What the thesis could not measure on a real Nao: the error of every estimated parameter
// against the true robot (the simulator's sim/true_calibration, folded into theta's
// parameterisation by from_robot_calibration()).

#include <humanav/calibration/calibration_model.hpp>

#include <string>
#include <vector>

namespace humanav::calibration {

struct NamedError {
  std::string name;
  double value;   // estimate - truth, in the unit the field names
};

struct ParameterErrors {
  std::vector<NamedError> joint_offsets_deg;   // per calibrated joint
  double joint_offset_rms_deg = 0, joint_offset_max_deg = 0;
  NamedError fx_px{"fx", 0}, fy_px{"fy", 0}, cx_px{"cx", 0}, cy_px{"cy", 0};
  double kappa = 0;                            // estimate - truth (unitless)
  /// |estimate - truth| / |truth| in percent.
  double fx_percent = 0, fy_percent = 0, cx_percent = 0, cy_percent = 0, kappa_percent = 0;
  double intrinsics_max_percent = 0;           // of fx, fy, cx, cy
  double camera_translation_mm = 0;            // |c_est - c_true|
  double camera_rotation_deg = 0;              // angle of R_true^T R_est
  std::vector<NamedError> markers_mm;          // |m_est - m_true| per end effector
};

ParameterErrors parameter_errors(const CalibrationModel& model, const CalibrationParameters& estimate,
                                 const CalibrationParameters& truth);

}  // namespace humanav::calibration
