// humanav_bench_sim: rendering speed of the simulator on one core (./humanav bench sim).
// Per frame pair: the top camera's 640x480 RGB and the RGB-D camera's 320x240 depth, with the
// robot walking its head around a scene (default two_level_cluttered, person and ball moving),
// timed without and with the sensor models (noise, motion blur, exposure; depth noise, dropouts).

#include <humanav/robot/robot_model.hpp>
#include <humanav/sim/camera_sensor.hpp>
#include <humanav/sim/depth_sensor.hpp>
#include <humanav/sim/renderer.hpp>
#include <humanav/sim/scene.hpp>
#include <humanav/sim/true_robot.hpp>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdlib>
#include <ctime>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <vector>

namespace {

using namespace humanav;
// Every stage is timed twice: thread CPU time (other processes on a busy machine do not count;
// the headline numbers) and wall time (what an idle core would show as well).
double now_ms(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

struct Stopwatch {
  double cpu = now_ms(CLOCK_THREAD_CPUTIME_ID), wall = now_ms(CLOCK_MONOTONIC);
  std::pair<double, double> lap() {
    const double c = now_ms(CLOCK_THREAD_CPUTIME_ID), w = now_ms(CLOCK_MONOTONIC);
    std::pair<double, double> elapsed{c - cpu, w - wall};
    cpu = c, wall = w;
    return elapsed;
  }
};

struct Stats {
  double median, p90, mean;
};

Stats stats(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  double mean = 0;
  for (double x : v) mean += x;
  return {v[v.size() / 2], v[std::min(v.size() - 1, v.size() * 9 / 10)], mean / v.size()};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Simulator rendering benchmark"};
  std::string scene_name = "two_level_cluttered", json_path;
  int frames = 300;
  app.add_option("--scene", scene_name, "scene name or file");
  app.add_option("--frames", frames, "frame pairs to time")->check(CLI::PositiveNumber);
  app.add_option("--json", json_path, "write the results here");
  CLI11_PARSE(app, argc, argv);

  const sim::Scene scene = sim::load_scene(sim::world_path(scene_name));
  const robot::RobotModel robot = robot::RobotModel::nao();
  const sim::TrueRobot true_robot = sim::TrueRobot::draw(robot, {});
  Stopwatch setup;
  sim::Renderer renderer(scene, true_robot.model);
  const double setup_ms = setup.lap().second;

  const camera::CameraModel top_camera(true_robot.top_camera), rgbd(sim::rgbd_intrinsics());
  const sim::CameraRays top_rays = sim::CameraRays::of(top_camera), rgbd_rays = sim::CameraRays::of(rgbd);
  sim::CameraSensor camera_sensor(top_camera, {}, 1);
  sim::DepthSensor depth_sensor(rgbd, {}, 2);
  const int top_link = true_robot.model.link_index("CameraTop_optical"), rgbd_link = true_robot.model.link_index("RgbdCamera_optical");
  const int head_yaw = true_robot.model.variable_index("HeadYaw"), head_pitch = true_robot.model.variable_index("HeadPitch");
  const geometry::Pose3 world_from_torso = geometry::to_pose3(scene.robot.pose, 0.333);

  const std::vector<std::string> stages{"rgb_640x480", "depth_320x240", "camera_sensor", "depth_sensor_and_cloud", "frame_pair",
                                         "frame_pair_with_sensors"};
  std::map<std::string, std::vector<double>> cpu, wall;
  sim::RenderImages top, depth;
  cv::Mat captured, measured, cloud;
  const double dt = 1.0 / 30;
  for (int f = -10; f < frames; ++f) {   // 10 frames of warm-up
    const double t = std::max(f, 0) * dt;
    robot::JointVector<double> q = true_robot.model.zero_configuration();
    q[head_yaw] = 0.6 * std::sin(0.8 * t);      // look around: the views change every frame
    q[head_pitch] = 0.25 + 0.15 * std::sin(0.5 * t);
    std::vector<geometry::Pose3> poses;
    for (const auto& p : true_robot.model.link_poses<double>(q)) poses.push_back(world_from_torso * p);

    Stopwatch watch;
    renderer.set_time(t);
    renderer.set_robot(poses);
    renderer.render(top_rays, poses[top_link], sim::kColor, top);
    const auto rgb = watch.lap();
    renderer.render(rgbd_rays, poses[rgbd_link], sim::kDepth | sim::kIncidence, depth);
    const auto depth_frame = watch.lap();
    camera_sensor.capture(top.rgb, Eigen::Vector3d(0.0, 0.48 * std::cos(0.8 * t), 0.0), dt, captured);
    const auto camera_model = watch.lap();
    depth_sensor.measure(depth.depth, depth.incidence, measured);
    cloud = depth_sensor.point_cloud(measured);
    const auto depth_model = watch.lap();
    if (f < 0) continue;
    const std::vector<std::pair<double, double>> laps{rgb, depth_frame, camera_model, depth_model};
    for (size_t i = 0; i < 4; ++i) cpu[stages[i]].push_back(laps[i].first), wall[stages[i]].push_back(laps[i].second);
    cpu["frame_pair"].push_back(rgb.first + depth_frame.first);
    wall["frame_pair"].push_back(rgb.second + depth_frame.second);
    cpu["frame_pair_with_sensors"].push_back(rgb.first + depth_frame.first + camera_model.first + depth_model.first);
    wall["frame_pair_with_sensors"].push_back(rgb.second + depth_frame.second + camera_model.second + depth_model.second);
  }

  std::cout << "humanav_bench_sim: " << scene.name << ", " << frames << " frame pairs, one thread (setup " << std::fixed
            << std::setprecision(0) << setup_ms << " ms)\n";
  std::cout << std::left << std::setw(26) << "stage" << std::right << std::setw(14) << "cpu median ms" << std::setw(11) << "cpu p90"
            << std::setw(8) << "Hz" << std::setw(15) << "wall median ms" << std::setw(8) << "Hz" << "\n"
            << std::setprecision(2);
  std::ostringstream json;
  json << std::setprecision(4) << "{\n  \"scene\": \"" << scene.name << "\",\n  \"frames\": " << frames
       << ",\n  \"clock\": \"thread_cpu (wall_* fields: wall time)\",\n  \"setup_ms\": " << setup_ms << ",\n";
  for (const auto& stage : stages) {
    const Stats c = stats(cpu[stage]), w = stats(wall[stage]);
    std::cout << std::left << std::setw(26) << stage << std::right << std::setw(14) << c.median << std::setw(11) << c.p90 << std::setw(8)
              << 1000.0 / c.median << std::setw(15) << w.median << std::setw(8) << 1000.0 / w.median << "\n";
    json << "  \"" << stage << "_ms_median\": " << c.median << ",\n  \"" << stage << "_ms_p90\": " << c.p90 << ",\n  \"" << stage
         << "_ms_mean\": " << c.mean << ",\n  \"" << stage << "_wall_ms_median\": " << w.median << ",\n";
  }
  const double pair_hz = 1000.0 / stats(cpu["frame_pair"]).median;
  const double sensors_hz = 1000.0 / stats(cpu["frame_pair_with_sensors"]).median;
  const double sensors_wall_hz = 1000.0 / stats(wall["frame_pair_with_sensors"]).median;
  json << "  \"frame_pair_hz_median\": " << pair_hz << ",\n  \"frame_pair_with_sensors_hz_median\": " << sensors_hz
       << ",\n  \"frame_pair_with_sensors_wall_hz_median\": " << sensors_wall_hz << ",\n  \"target_hz\": 30,\n  \"meets_target\": "
       << (sensors_hz >= 30 ? "true" : "false") << "\n}\n";
  std::cout << "frame pair: " << pair_hz << " Hz, with sensor models: " << sensors_hz << " Hz (CPU time; wall: " << sensors_wall_hz
            << " Hz; target 30 Hz)\n";
  if (!json_path.empty()) {
    std::ofstream out(json_path);
    out << json.str();
    if (!out) {
      std::cerr << "humanav_bench_sim: cannot write " << json_path << "\n";
      return 1;
    }
  }
  return 0;
}
