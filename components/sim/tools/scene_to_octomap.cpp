// humanav_scene_to_octomap <scene.yaml> -o out.bt [--resolution 0.02]: the static part of a scene
// as the OctoMap the planner loads (occupied solids, free elsewhere inside the scene bounds).

#include <humanav/sim/octomap_export.hpp>
#include <humanav/sim/scene.hpp>

#include <CLI/CLI.hpp>

#include <chrono>
#include <iostream>

int main(int argc, char** argv) {
  CLI::App app{"Exports the static objects of a simulator scene to an OctoMap (.bt)"};
  std::string scene_name, output;
  humanav::sim::OctomapExportOptions options;
  bool unknown_free_space = false;
  app.add_option("scene", scene_name, "scene file or name of a shipped world")->required();
  app.add_option("-o,--output", output, "output .bt file")->required();
  app.add_option("--resolution", options.resolution, "voxel edge in metres")->check(CLI::PositiveNumber);
  app.add_flag("--no-free", unknown_free_space, "leave free space unknown instead of marking it free");
  CLI11_PARSE(app, argc, argv);
  options.mark_free = !unknown_free_space;
  try {
    using namespace humanav::sim;
    const auto start = std::chrono::steady_clock::now();
    const Scene scene = load_scene(world_path(scene_name));
    auto tree = static_octree(scene, options);
    if (!tree->writeBinary(output)) throw std::runtime_error("cannot write " + output);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cout << output << ": " << tree->getNumLeafNodes() << " leaves at " << options.resolution << " m, " << seconds << " s\n";
  } catch (const std::exception& e) {
    std::cerr << "humanav_scene_to_octomap: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
