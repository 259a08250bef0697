#pragma once
// OctoMap messages <-> octomap::OcTree.

#include <humanav/msg/message.hpp>
#include <humanav/msg/types.hpp>

#include <octomap/OcTree.h>

#include <memory>
#include <string>

namespace humanav::msg {

/// The tree of an OctoMap message (binary or full); throws std::invalid_argument naming the
/// problem (unknown tree class, resolution mismatch, unreadable data).
std::unique_ptr<octomap::OcTree> to_octree(const humanav_msg_OctoMap& map);

/// Serialises a tree: binary (occupied/free only, compact) or full (probabilities).
void to_octomap_msg(const octomap::OcTree& tree, bool binary, humanav_msg_OctoMap& out);

}  // namespace humanav::msg
