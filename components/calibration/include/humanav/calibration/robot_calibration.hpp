#pragma once
// The one place where the estimator's parameter vector (CalibrationParameters, theta of 2.1.1)
// meets the calibration every component applies (robot::RobotCalibration, common/robot): the
// camera mount, the marker positions, the intrinsics and the joint offsets by name.

#include <humanav/calibration/calibration_model.hpp>
#include <humanav/robot/calibration.hpp>

namespace humanav::calibration {

/// theta as a robot calibration: offsets of the calibrated joints (q = q_hat + q_off, 2.3; the
/// joints left out of theta get none, mimic joints follow their master when applied), the camera
/// link in its mount's parent link, each marker link's origin in its parent link (the plate keeps
/// its URDF orientation) and the intrinsics. robot::CalibratedRobot(model.robot(), result)
/// then predicts exactly what predict() does.
robot::RobotCalibration to_robot_calibration(const CalibrationModel& model, const CalibrationParameters& p);

/// The inverse, for a calibration of the same robot (validated: throws std::invalid_argument
/// with robot::validate()'s reason, or naming a marker link or camera the model lacks).
/// Intrinsics missing from `c` are taken from `fallback_intrinsics`, a missing camera pose or
/// marker from the nominal model. Offsets theta has no parameter for are folded in exactly
/// (thesis 2.3: they are redundant): the first joint after the camera (HeadPitch) rotates the
/// camera pose, the last joint before a marker (WristYaw, AnkleRoll) its position; mimic joints
/// and joints on no chain (the hands) do not move the prediction. The result predicts every
/// marker exactly as the full calibration `c` does, so that it can be compared with an estimate
/// parameter by parameter (e.g. the simulator's sim/true_calibration).
CalibrationParameters from_robot_calibration(const CalibrationModel& model, const robot::RobotCalibration& c,
                                             const camera::Intrinsics& fallback_intrinsics);

}  // namespace humanav::calibration
