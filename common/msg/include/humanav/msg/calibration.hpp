#pragma once
// Calibration messages <-> robot::RobotCalibration.

#include <humanav/msg/message.hpp>
#include <humanav/msg/types.hpp>
#include <humanav/robot/calibration.hpp>

#include <string>

namespace humanav::msg {

struct CalibrationSummary {
  double rmse_px = 0;
  uint32_t num_observations = 0;
  humanav_msg_CalibrationState state = humanav_msg_CALIBRATION_CALIBRATED;
  std::vector<std::string> covariance_names;
  std::vector<double> covariance;   // row-major, names x names
};

/// The calibration in a message. Throws std::invalid_argument naming the field that is
/// malformed (non-finite numbers, a non-unit rotation); whether its joints and links exist is
/// robot::validate()'s job.
robot::RobotCalibration from_calibration_msg(const humanav_msg_Calibration& m);

/// The calibration in a message checked against the robot it is applied to: from_calibration_msg()
/// plus the message's robot_model must be `model`'s name, robot::validate() (joints, camera and
/// marker links exist) and each marker's `link` must be its parent link in `model`. Throws
/// std::invalid_argument naming the field, joint or link that does not fit.
robot::RobotCalibration calibration_for_model(const humanav_msg_Calibration& m, const robot::RobotModel& model);

/// The summary fields of a message (rmse, observations, state, covariance).
CalibrationSummary calibration_summary(const humanav_msg_Calibration& m);

/// Fills a Calibration message; each marker's `link` is its parent link in `model`.
void to_calibration_msg(const robot::RobotCalibration& c, const robot::RobotModel& model, const CalibrationSummary& summary,
                        humanav_msg_Calibration& out);

}  // namespace humanav::msg
