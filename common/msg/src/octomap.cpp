#include <humanav/msg/octomap.hpp>

#include <sstream>
#include <stdexcept>

namespace humanav::msg {

std::unique_ptr<octomap::OcTree> to_octree(const humanav_msg_OctoMap& map) {
  if (view(map.id) != "OcTree") throw std::invalid_argument("unsupported octree class '" + std::string(view(map.id)) + "'");
  if (!(map.resolution > 0)) throw std::invalid_argument("octree resolution must be positive");
  auto tree = std::make_unique<octomap::OcTree>(map.resolution);
  std::string bytes(reinterpret_cast<const char*>(map.data._buffer), map.data._length);
  std::istringstream in(bytes);
  bool ok = static_cast<bool>(map.binary ? tree->readBinaryData(in) : tree->readData(in));
  if (!ok) throw std::invalid_argument("octree data is not readable");
  return tree;
}

void to_octomap_msg(const octomap::OcTree& tree, bool binary, humanav_msg_OctoMap& out) {
  std::ostringstream s;
  bool ok = static_cast<bool>(binary ? tree.writeBinaryData(s) : tree.writeData(s));
  if (!ok) throw std::runtime_error("cannot serialise the octree");
  const std::string bytes = s.str();
  assign(out.id, "OcTree");
  out.resolution = tree.getResolution();
  out.binary = binary;
  auto data = resize(out.data, bytes.size());
  std::copy(bytes.begin(), bytes.end(), data.begin());
}

}  // namespace humanav::msg
