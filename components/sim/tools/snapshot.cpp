// Snapshot PNGs of a scene: top camera, RGB-D depth, labels and a top view with the robot.

#include "snapshot.hpp"

#include <humanav/sim/camera_sensor.hpp>
#include <humanav/sim/depth_sensor.hpp>
#include <humanav/sim/mesh.hpp>
#include <humanav/sim/walking_engine.hpp>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <filesystem>
#include <stdexcept>

namespace humanav::sim {

using geometry::Pose3;

namespace {

uint32_t mix_bits(uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352dU;
  x ^= x >> 15;
  return x;
}

void write_png(const std::string& path, const cv::Mat& rgb) {
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  if (!cv::imwrite(path, bgr, {cv::IMWRITE_PNG_COMPRESSION, 9})) throw std::runtime_error("cannot write " + path);
}

/// Maps world x, y to pixels of a top view (row 0 at max y), see Renderer::render_top_view.
struct TopViewFrame {
  Eigen::Vector2d min_xy;
  double step;
  int rows;
  cv::Point2f pixel(const Eigen::Vector3d& p) const {
    return {static_cast<float>((p.x() - min_xy.x()) / step - 0.5), static_cast<float>(rows - 1 - ((p.y() - min_xy.y()) / step - 0.5))};
  }
};

void draw_robot(cv::Mat& rgb, const TopViewFrame& frame, const robot::RobotModel& robot, const std::vector<Pose3>& world_from_link) {
  const cv::Scalar outline(255, 240, 0), heading(255, 40, 40);
  const int thickness = std::max(1, rgb.cols / 450);
  for (auto [sole, foot] : {std::pair{"l_sole", robot::Foot::left}, {"r_sole", robot::Foot::right}}) {
    auto link = robot.find_link(sole);
    if (!link) continue;
    const Pose3& pose = world_from_link[*link];
    std::vector<cv::Point> corners;
    for (const Eigen::Vector2d& c : robot::footprint_corners(robot::Footprint{}, foot, {}, 0.0))
      corners.push_back(frame.pixel(pose * Eigen::Vector3d(c.x(), c.y(), 0)));
    cv::polylines(rgb, corners, true, outline, thickness, cv::LINE_AA);
  }
  const Pose3& torso = world_from_link[robot.root_link()];
  cv::arrowedLine(rgb, frame.pixel(torso.translation()), frame.pixel(torso * Eigen::Vector3d(0.3, 0, 0)), heading, thickness + 1,
                  cv::LINE_AA, 0, 0.3);
}

cv::Mat top_view(Renderer& renderer, const Scene& scene, const robot::RobotModel& robot, const std::vector<Pose3>& world_from_link,
                 double max_pixels) {
  const Eigen::Vector2d min_xy = scene.bounds_min.head<2>(), max_xy = scene.bounds_max.head<2>();
  const double step = (max_xy - min_xy).maxCoeff() / max_pixels;
  RenderImages view = renderer.render_top_view(min_xy, max_xy, step, scene.bounds_max.z() + 0.1, kColor);
  TopViewFrame frame{min_xy, step, view.rgb.rows};
  draw_robot(view.rgb, frame, robot, world_from_link);
  return view.rgb;
}

}  // namespace

cv::Mat colourise_depth(const cv::Mat& depth, double near, double far) {
  cv::Mat scaled(depth.size(), CV_8UC1), invalid(depth.size(), CV_8UC1);
  for (int y = 0; y < depth.rows; ++y)
    for (int x = 0; x < depth.cols; ++x) {
      const float d = depth.at<float>(y, x);
      invalid.at<uint8_t>(y, x) = std::isfinite(d) ? 0 : 255;
      scaled.at<uint8_t>(y, x) = std::isfinite(d) ? cv::saturate_cast<uint8_t>(255.0 * (d - near) / (far - near)) : 0;
    }
  cv::Mat bgr, rgb;
  cv::applyColorMap(scaled, bgr, cv::COLORMAP_TURBO);
  bgr.setTo(cv::Scalar::all(0), invalid);
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return rgb;
}

cv::Mat colourise_labels(const cv::Mat& labels) {
  cv::Mat rgb(labels.size(), CV_8UC3);
  for (int y = 0; y < labels.rows; ++y)
    for (int x = 0; x < labels.cols; ++x) {
      const uint16_t label = labels.at<uint16_t>(y, x);
      const uint32_t h = mix_bits(static_cast<uint32_t>(label_id(label)) + 1);
      const int a = static_cast<int>(h & 63), b = static_cast<int>((h >> 8) & 63);
      cv::Vec3b c(0, 0, 0);
      switch (label_class(label)) {
        case SurfaceClass::none: break;
        case SurfaceClass::floor: c = cv::Vec3b(20 + a / 2, 150 + a, 40 + b / 2); break;
        case SurfaceClass::obstacle: c = cv::Vec3b(150 + a + b / 2, 40 + 2 * a, 30 + 2 * b); break;
        case SurfaceClass::robot: c = cv::Vec3b(150 + a, 60 + b / 2, 200 + b / 2); break;
      }
      rgb.at<cv::Vec3b>(y, x) = c;
    }
  return rgb;
}

std::vector<Pose3> standing_at_start(const Scene& scene, const robot::RobotModel& robot) {
  // The walking engine's own standing posture (knees bent, arms in the walking pose), exactly as
  // the simulator starts, without calibration errors.
  WalkingEngine engine(TrueRobot::exact(robot), scene);
  return engine.link_poses();
}

std::vector<std::string> write_snapshots(const Scene& scene, const robot::RobotModel& robot, const std::vector<Pose3>& world_from_link,
                                         const SnapshotOptions& options) {
  std::filesystem::create_directories(options.directory);
  const std::string base = options.directory + "/" + (options.prefix.empty() ? scene.name : options.prefix);
  Renderer renderer(scene, robot);
  renderer.set_time(options.time);
  renderer.set_robot(world_from_link);

  const camera::CameraModel top_camera(options.top_camera);
  RenderImages top = renderer.render(CameraRays::of(top_camera), world_from_link[robot.link_index("CameraTop_optical")], kColor | kLabels);
  if (options.camera_noise) top.rgb = CameraSensor(top_camera, {}, 1).capture(top.rgb, Eigen::Vector3d::Zero(), 0.0);

  const camera::CameraModel rgbd(rgbd_intrinsics());
  RenderImages depth = renderer.render(CameraRays::of(rgbd), world_from_link[robot.link_index("RgbdCamera_optical")], kDepth | kIncidence);
  DepthSensor sensor(rgbd, {}, 1);
  const cv::Mat measured = sensor.measure(depth.depth, depth.incidence);

  std::vector<std::string> written{base + "_camera.png", base + "_depth.png", base + "_labels.png", base + "_top.png"};
  write_png(written[0], top.rgb);
  write_png(written[1], colourise_depth(measured, sensor.model().min_range, sensor.model().max_range));
  write_png(written[2], colourise_labels(top.labels));
  write_png(written[3], top_view(renderer, scene, robot, world_from_link, options.top_view_max_pixels));
  return written;
}

}  // namespace humanav::sim
