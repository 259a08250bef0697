// Scene -> OctoMap: static solids occupied, free space free, non-static objects left out, and
// ray casts in the map hit where the scene's surfaces are.

#include <humanav/sim/octomap_export.hpp>
#include <humanav/sim/scene.hpp>

#include <gtest/gtest.h>

#include <filesystem>

namespace {

using namespace humanav::sim;

const char* kRoom = R"(name: room
bounds: {min: [-1, -1, -0.1], max: [3, 1, 1]}
objects:
  - {name: floor, type: box, size: [4, 2, 0.05], pose: {xyz: [1, 0, -0.05]}, walkable: true}
  - {name: crate, type: box, size: [0.4, 0.6, 0.3], pose: {xyz: [2.0, 0.0, 0.0]}}
  - {name: pole, type: cylinder, radius: 0.05, height: 0.8, pose: {xyz: [0.0, 0.6, 0.0]}}
  - {name: ball, type: sphere, radius: 0.1, pose: {xyz: [1.0, -0.5, 0.1]}, static: false}
)";

bool occupied(octomap::OcTree& tree, double x, double y, double z) {
  octomap::OcTreeNode* node = tree.search(x, y, z);
  return node && tree.isNodeOccupied(node);
}
bool known_free(octomap::OcTree& tree, double x, double y, double z) {
  octomap::OcTreeNode* node = tree.search(x, y, z);
  return node && !tree.isNodeOccupied(node);
}

TEST(OctomapExport, StaticSolidsAreOccupiedTheRestFree) {
  const Scene scene = parse_scene(kRoom, "room.yaml");
  auto tree = static_octree(scene, {0.02, true});
  EXPECT_DOUBLE_EQ(tree->getResolution(), 0.02);
  for (double x = 1.83; x < 2.18; x += 0.05)
    for (double y = -0.28; y < 0.28; y += 0.05)
      for (double z = 0.01; z < 0.3; z += 0.05) EXPECT_TRUE(occupied(*tree, x, y, z)) << x << " " << y << " " << z;
  EXPECT_TRUE(occupied(*tree, 0.0, 0.6, 0.75));   // the pole
  EXPECT_TRUE(occupied(*tree, 0.5, 0.0, -0.03));  // the floor slab
  EXPECT_TRUE(known_free(*tree, 2.0, 0.0, 0.35)); // above the crate
  EXPECT_TRUE(known_free(*tree, 1.5, 0.0, 0.5));
  EXPECT_TRUE(known_free(*tree, 1.0, -0.5, 0.1)) << "non-static objects are not in the map";
}

TEST(OctomapExport, RayCastsHitTheCrateAtItsDistance) {
  const Scene scene = parse_scene(kRoom, "room.yaml");
  auto tree = static_octree(scene);
  octomap::point3d end;
  // From x = 0.5 toward +x at 15 cm height: the crate's face is at x = 1.8.
  ASSERT_TRUE(tree->castRay(octomap::point3d(0.5f, 0.0f, 0.15f), octomap::point3d(1, 0, 0), end, true, 5.0));
  EXPECT_NEAR(end.x(), 1.8, 0.03);
  // Straight down onto the floor's top at z = 0.
  ASSERT_TRUE(tree->castRay(octomap::point3d(0.5f, 0.2f, 0.8f), octomap::point3d(0, 0, -1), end, true, 5.0));
  EXPECT_NEAR(end.z(), 0.0, 0.03);
}

TEST(OctomapExport, WritesABinaryTreeThatReadsBack) {
  const Scene scene = parse_scene(kRoom, "room.yaml");
  const std::string path = (std::filesystem::temp_directory_path() / "humanav_room_test.bt").string();
  write_static_octomap(scene, path, {0.05, true});
  octomap::OcTree read(0.1);
  ASSERT_TRUE(read.readBinary(path));
  EXPECT_DOUBLE_EQ(read.getResolution(), 0.05);
  EXPECT_TRUE(occupied(read, 2.0, 0.0, 0.15));
  EXPECT_TRUE(known_free(read, 1.0, 0.0, 0.6));
  EXPECT_THROW(write_static_octomap(scene, "/nonexistent_dir/x.bt"), std::runtime_error);
}

TEST(OctomapExport, ShippedWorldExports) {
  const Scene scene = load_scene(world_path("clutter_course"));
  auto tree = static_octree(scene, {0.05, true});
  EXPECT_TRUE(occupied(*tree, 1.2, 1.0, 0.03)) << "the bar";
  EXPECT_TRUE(known_free(*tree, 1.2, 1.0, 0.15)) << "above the bar";
  EXPECT_TRUE(known_free(*tree, 4.55, 1.0, 0.25)) << "the passage";
}

}  // namespace
