#pragma once
// The simulator's "true" robot: the nominal model with seeded, configurable errors in joint
// offsets, top-camera intrinsics, the camera's mount in the head and the marker placements.
// Everything the sim renders or measures uses the true robot; algorithms only ever get the
// nominal model and measurements. Defaults give about 40 px marker reprojection error with the
// nominal model, like the thesis' uncalibrated 43.4 px (2.3.3).

#include <humanav/camera/camera_model.hpp>
#include <humanav/robot/robot_model.hpp>

#include <cstdint>
#include <map>
#include <string>

namespace humanav::sim {

using geometry::Pose3;

struct RobotErrorModel {
  double joint_offset_sigma = 1.2 * M_PI / 180;        // per calibrated joint (rad)
  double focal_sigma = 10.0;                           // px
  double principal_point_sigma = 8.0;                  // px
  double kappa_mean = -0.05;                           // like a real V4 top camera (nao.md: k1 = -0.0545)
  double kappa_sigma = 0.01;
  double camera_translation_sigma = 0.003;             // m, mount in the head
  double camera_rotation_sigma = 1.5 * M_PI / 180;     // rad per axis
  double marker_translation_sigma = 0.004;             // m, hand-measured placement in the plate's plane
  double marker_height_sigma = 0.0005;                 // m, off the surface it is stuck on
  uint64_t seed = 1;
};

struct TrueRobot {
  robot::RobotModel model;                      // nominal joints, true camera and marker mounts
  robot::JointVector<double> joint_offsets;     // q_true = q_hat + offset (thesis 2.3), per variable
  camera::Intrinsics top_camera;                // true intrinsics of CameraTop
  camera::Intrinsics nominal_top_camera;        // what a user starts from (nao.md nominal)
  std::map<std::string, Pose3> true_mounts;     // fixed joint name -> true origin (camera, markers)

  /// Draws a true robot around `nominal` with the error model (same seed, same robot).
  static TrueRobot draw(const robot::RobotModel& nominal, const RobotErrorModel& errors);
  /// The nominal robot itself (no errors): for tests that need exact geometry.
  static TrueRobot exact(const robot::RobotModel& nominal);
};

/// Nominal top-camera intrinsics of the Nao (640x480, fx = fy = 544, centred, no distortion).
camera::Intrinsics nominal_top_camera_intrinsics();
/// Names of the end-effector marker mounts (fixed joints) of the Nao model.
const std::vector<std::string>& marker_mount_joints();

}  // namespace humanav::sim
