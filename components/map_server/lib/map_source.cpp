#include <humanav/map_server/map_source.hpp>
#include <humanav/sim/octomap_export.hpp>
#include <humanav/sim/scene.hpp>

#include <octomap/AbstractOcTree.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace humanav::map_server {

std::unique_ptr<octomap::OcTree> load_octomap_file(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw std::runtime_error("map file '" + path + "' does not exist");
  if (!fs::is_regular_file(path, ec)) throw std::runtime_error("map file '" + path + "' is not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("map file '" + path + "' cannot be opened for reading");
  std::string first_line;
  std::getline(in, first_line);
  in.seekg(0);
  std::unique_ptr<octomap::OcTree> tree;
  if (first_line.rfind("# Octomap OcTree binary file", 0) == 0) {
    tree = std::make_unique<octomap::OcTree>(0.1);
    if (!tree->readBinary(in)) throw std::runtime_error("map file '" + path + "' is not a readable binary OctoMap");
  } else if (first_line.rfind("# Octomap OcTree file", 0) == 0) {
    std::unique_ptr<octomap::AbstractOcTree> any(octomap::AbstractOcTree::read(in));
    if (!any) throw std::runtime_error("map file '" + path + "' is not a readable OctoMap");
    auto* octree = dynamic_cast<octomap::OcTree*>(any.get());
    if (!octree) throw std::runtime_error("map file '" + path + "' holds a " + any->getTreeType() + ", not an OcTree");
    any.release();
    tree.reset(octree);
  } else {
    throw std::runtime_error("map file '" + path + "' is not an OctoMap file (.bt or .ot): it starts with '" +
                             first_line.substr(0, 40) + "'");
  }
  if (tree->size() == 0) throw std::runtime_error("map file '" + path + "' holds an empty OctoMap");
  return tree;
}

std::unique_ptr<octomap::OcTree> export_scene(const std::string& scene, double resolution) {
  if (!(resolution > 0)) throw std::runtime_error("resolution must be positive");
  const sim::Scene s = sim::load_scene(sim::world_path(scene));
  sim::OctomapExportOptions options;
  options.resolution = resolution;
  return sim::static_octree(s, options);
}

}  // namespace humanav::map_server
