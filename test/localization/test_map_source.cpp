// map_server's map sources: OctoMap files (.bt, .ot) and the static part of a simulator world;
// every unusable file is refused with its name and the reason.
#include <humanav/map_server/map_source.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using humanav::map_server::export_scene;
using humanav::map_server::load_octomap_file;

namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("humanav_map_source_" + std::to_string(::getpid()) + "_" + name)).string();
}

octomap::OcTree small_tree() {
  octomap::OcTree tree(0.05);
  for (int i = 0; i < 20; ++i) tree.updateNode(octomap::point3d(0.05f * i, 0.1f, 0.2f), true);
  tree.updateNode(octomap::point3d(0.3f, 0.5f, 0.2f), false);
  return tree;
}

void expect_refused(const std::string& path, const std::string& reason) {
  try {
    load_octomap_file(path);
    ADD_FAILURE() << path << " was accepted";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(reason), std::string::npos) << what;
  }
}

}  // namespace

TEST(MapSource, ReadsBinaryAndFullOctoMapFiles) {
  const octomap::OcTree tree = small_tree();
  const std::string bt = temp_path("map.bt"), ot = temp_path("map.ot");
  ASSERT_TRUE(tree.writeBinaryConst(bt));
  ASSERT_TRUE(tree.write(ot));
  for (const auto& path : {bt, ot}) {
    const auto loaded = load_octomap_file(path);
    EXPECT_DOUBLE_EQ(loaded->getResolution(), 0.05);
    const auto* node = loaded->search(0.5, 0.1, 0.2);
    ASSERT_NE(node, nullptr) << path;
    EXPECT_TRUE(loaded->isNodeOccupied(node));
    node = loaded->search(0.3, 0.5, 0.2);
    ASSERT_NE(node, nullptr) << path;
    EXPECT_FALSE(loaded->isNodeOccupied(node));
    std::filesystem::remove(path);
  }
}

TEST(MapSource, RefusesUnusableFilesNamingThem) {
  expect_refused(temp_path("missing.bt"), "does not exist");
  expect_refused(std::filesystem::temp_directory_path().string(), "not a regular file");
  const std::string text = temp_path("notes.bt");
  std::ofstream(text) << "hello\n";
  expect_refused(text, "not an OctoMap file");
  const std::string truncated = temp_path("truncated.bt");
  std::ofstream(truncated) << "# Octomap OcTree binary file\nid OcTree\nsize 12\nres 0.05\ndata\n";
  expect_refused(truncated, "OctoMap");
  const std::string empty = temp_path("empty.bt");
  ASSERT_TRUE(octomap::OcTree(0.05).writeBinaryConst(empty));
  expect_refused(empty, "empty");
  for (const auto& p : {text, truncated, empty}) std::filesystem::remove(p);
}

TEST(MapSource, ExportsTheStaticPartOfASimulatorWorld) {
  const auto tree = export_scene("two_level", 0.05);
  EXPECT_DOUBLE_EQ(tree->getResolution(), 0.05);
  EXPECT_GT(tree->getNumLeafNodes(), 1000u);
  double x0, y0, z0, x1, y1, z1;
  tree->getMetricMin(x0, y0, z0);
  tree->getMetricMax(x1, y1, z1);
  EXPECT_GT(x1 - x0, 2.0);
  EXPECT_GT(y1 - y0, 2.0);
  EXPECT_GT(z1 - z0, 0.5) << "two levels";
  EXPECT_THROW(export_scene("no_such_world", 0.05), std::exception);
  EXPECT_THROW(export_scene("two_level", 0.0), std::runtime_error);
}
