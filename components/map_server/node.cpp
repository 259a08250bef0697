// map_server: publishes the static map (thesis 4.1) latched on map/static_octomap, so that
// components started later get it too. The map is an OctoMap file (map_file: .bt or .ot) or,
// for demos, the static objects of a simulator world exported at start (scene + resolution, as
// humanav_scene_to_octomap does). A missing or unreadable file exits with an error naming it.
#include <humanav/map_server/map_source.hpp>
#include <humanav/msg/octomap.hpp>
#include <humanav/runtime/component.hpp>
#include <humanav/topics.hpp>

#include <chrono>

namespace {

using humanav::runtime::Component;
using humanav::runtime::ParamError;
namespace msg = humanav::msg;

struct MapServerNode {
  explicit MapServerNode(Component& c) : writer(c.participant(), humanav::topics::map_static_octomap) {
    auto& p = c.params();
    const std::string file = p.get<std::string>("map_file", "", "OctoMap file (.bt binary or .ot full)");
    const std::string scene = p.get<std::string>("scene", "", "or: a simulator world whose static part is exported");
    const double resolution = p.get_in_range("resolution", 0.02, 0.005, 1.0, "m, voxel size of a scene export");
    const bool binary = p.get("binary", true, "publish occupied/free only (compact) instead of probabilities");
    if (file.empty() == scene.empty()) throw ParamError(file.empty() ? "map_file" : "scene", "give exactly one of map_file and scene");

    const auto t0 = std::chrono::steady_clock::now();
    std::unique_ptr<octomap::OcTree> tree;
    std::string source;
    if (!file.empty()) {
      try {
        tree = humanav::map_server::load_octomap_file(file);
      } catch (const std::exception& e) {
        throw ParamError("map_file", e.what());
      }
      source = "'" + file + "'";
    } else {
      try {
        tree = humanav::map_server::export_scene(scene, resolution);
      } catch (const std::exception& e) {
        throw ParamError("scene", e.what());
      }
      source = "the static part of scene '" + scene + "'";
    }
    msg::Owned<humanav_msg_OctoMap> m;
    m->header.stamp_ns = 0;   // a static map holds at all times
    m->header.seq = 0;
    msg::assign(m->header.frame_id, "map");
    msg::to_octomap_msg(*tree, binary, *m);
    writer.write(*m);
    c.count_out();
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    double x0, y0, z0, x1, y1, z1;
    tree->getMetricMin(x0, y0, z0);
    tree->getMetricMax(x1, y1, z1);
    c.log().info("published {} on map/static_octomap: {} leaves at {} m, [{:.2f} {:.2f} {:.2f}] .. [{:.2f} {:.2f} {:.2f}], {} bytes, {:.0f} ms",
                 source, tree->getNumLeafNodes(), tree->getResolution(), x0, y0, z0, x1, y1, z1, m->data._length, ms);
  }

  humanav::dds::Writer<humanav_msg_OctoMap> writer;
};

}  // namespace

int main(int argc, char** argv) {
  return humanav::runtime::run_component(argc, argv, "map_server", [](Component& c) { c.emplace<MapServerNode>(c); });
}
