// humanav_sim_snapshot <scene> [-o dir]: PNG snapshots of a scene with the robot standing at its
// start as the simulator starts it.

#include "snapshot.hpp"

#include <humanav/sim/scene.hpp>

#include <CLI/CLI.hpp>

#include <iostream>

int main(int argc, char** argv) {
  CLI::App app{"Writes camera, depth, label and top-view PNGs of a simulator scene"};
  std::string scene_name, directory = ".", prefix;
  double time = 0.0;
  bool noise = false;
  app.add_option("scene", scene_name, "scene file or name of a shipped world (components/sim/worlds)")->required();
  app.add_option("-o,--output", directory, "output directory");
  app.add_option("--prefix", prefix, "file name prefix (default: the scene's name)");
  app.add_option("--time", time, "sim time of the scripted objects (s)");
  app.add_flag("--camera-noise", noise, "pass the top camera through the sensor model");
  CLI11_PARSE(app, argc, argv);
  try {
    using namespace humanav;
    const sim::Scene scene = sim::load_scene(sim::world_path(scene_name));
    const robot::RobotModel robot = robot::RobotModel::nao();
    sim::SnapshotOptions options;
    options.directory = directory;
    options.prefix = prefix;
    options.time = time;
    options.camera_noise = noise;
    for (const auto& path : sim::write_snapshots(scene, robot, sim::standing_at_start(scene, robot), options)) std::cout << path << "\n";
  } catch (const std::exception& e) {
    std::cerr << "humanav_sim_snapshot: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
