#include <humanav/runtime/calibration_listener.hpp>
#include <humanav/topics.hpp>

#include <stdexcept>

namespace humanav::runtime {

CalibrationUpdate calibration_update(const humanav_msg_Calibration& m, const robot::RobotModel& nominal) {
  CalibrationUpdate u;
  u.summary = msg::calibration_summary(m);
  if (m.state == humanav_msg_CALIBRATION_NOMINAL) {
    u.robot.emplace(nominal);
    return u;
  }
  if (m.state != humanav_msg_CALIBRATION_CALIBRATED) {
    u.error = "state is not CALIBRATED (" + std::to_string(static_cast<int>(m.state)) + ")";
    return u;
  }
  try {
    u.robot.emplace(nominal, msg::calibration_for_model(m, nominal));
  } catch (const std::invalid_argument& e) {
    u.error = e.what();
  }
  return u;
}

CalibrationListener::CalibrationListener(Component& component, robot::RobotModel nominal, Callback on_update)
    : component_(component),
      nominal_(std::move(nominal)),
      robot_(nominal_),
      on_update_(std::move(on_update)),
      reader_(component.participant(), topics::robot_calibration) {
  component_.loop().on_data(reader_, [this](const humanav_msg_Calibration& m, const dds_sample_info_t&) { on_sample(m); });
}

void CalibrationListener::on_sample(const humanav_msg_Calibration& m) {
  component_.count_in();
  CalibrationUpdate u = calibration_update(m, nominal_);
  if (!u.error.empty()) return component_.reject(topics::robot_calibration.name, u.error);
  robot_ = std::move(*u.robot);
  calibrated_ = m.state == humanav_msg_CALIBRATION_CALIBRATED;
  summary_ = u.summary;
  component_.log().info("robot/calibration: {} ({} joint offsets, RMSE {:.2f} px from {} observations)",
                        calibrated_ ? "using the calibration" : "back to the nominal model",
                        robot_.calibration().joint_offsets.size(), summary_.rmse_px, summary_.num_observations);
  if (on_update_) on_update_(robot_, summary_);
}

camera::Intrinsics CalibrationListener::intrinsics(const camera::Intrinsics& nominal) const {
  return robot_.calibration().intrinsics.value_or(nominal);
}

}  // namespace humanav::runtime
