#pragma once
// Snapshots of a scene with the robot in it, as PNG files for documentation and quick checks:
// <prefix>_camera.png   top-camera RGB (640 x 480)
// <prefix>_depth.png    RGB-D depth (320 x 240) after the sensor model, colourised 0.5 .. 5 m, black = none
// <prefix>_labels.png   top-camera labels colourised: floor green, obstacles warm, robot violet
// <prefix>_top.png      the world from above with the robot's feet and heading

#include <humanav/camera/camera_model.hpp>
#include <humanav/robot/robot_model.hpp>
#include <humanav/sim/renderer.hpp>
#include <humanav/sim/scene.hpp>

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace humanav::sim {

struct SnapshotOptions {
  std::string directory = ".";
  std::string prefix;                       // default: the scene's name
  camera::Intrinsics top_camera = camera::Intrinsics::from_fov(640, 480, 60.9 * M_PI / 180, 47.6 * M_PI / 180);
  double time = 0.0;                        // sim time for the scripted objects
  double top_view_max_pixels = 720;         // longer side of the top view
  bool camera_noise = false;                // top camera through CameraSensor (noise, exposure)
};

/// Renders the four snapshots of `scene` with `robot` at `world_from_link` (one pose per link);
/// returns the paths written. Throws std::runtime_error when a file cannot be written.
std::vector<std::string> write_snapshots(const Scene& scene, const robot::RobotModel& robot,
                                         const std::vector<geometry::Pose3>& world_from_link, const SnapshotOptions& options = {});

/// The robot standing at the scene's start as the simulator starts it (walking engine posture,
/// soles on the floor below, or held at the fixed-base height).
std::vector<geometry::Pose3> standing_at_start(const Scene& scene, const robot::RobotModel& robot);

/// Colourisations used by the snapshots (CV_8UC3, RGB order).
cv::Mat colourise_depth(const cv::Mat& depth, double near = 0.5, double far = 5.0);
cv::Mat colourise_labels(const cv::Mat& labels);

}  // namespace humanav::sim
