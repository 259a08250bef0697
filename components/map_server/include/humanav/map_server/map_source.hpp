#pragma once
// Where the static map comes from (thesis 4.1: the static parts of the environment, built in CAD
// there): an OctoMap file, or the static objects of a simulator scene exported on the spot.

#include <octomap/OcTree.h>

#include <memory>
#include <string>

namespace humanav::map_server {

/// Reads an OctoMap file: .bt (binary, OcTree::readBinary) or .ot (full, AbstractOcTree::read,
/// must hold an OcTree). Throws std::runtime_error naming the file and what is wrong with it
/// (missing, unreadable, not an OctoMap, another tree class, empty).
std::unique_ptr<octomap::OcTree> load_octomap_file(const std::string& path);

/// The static part of a simulator scene (world name or scene file) at `resolution`, as the
/// simulator's exporter makes it (humanav_scene_to_octomap). Throws std::runtime_error.
std::unique_ptr<octomap::OcTree> export_scene(const std::string& scene, double resolution);

}  // namespace humanav::map_server
