// mapping library (thesis 4.1, 4.3, 4.4): the beam model (4.15) with ground endpoints, the
// projection over the floor level (underpass, upper level, static map fallback) and the Mapper's
// handling of bad clouds.
#include <humanav/mapping/local_map.hpp>
#include <humanav/mapping/mapper.hpp>
#include <humanav/mapping/projection.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace {

using namespace humanav;
using mapping::LocalMap;
using mapping::InsertStats;
using mapping::LocalMapOptions;
using Cloud = pcl::PointCloud<pcl::PointXYZ>;

/// A floor patch at height z (x in [x0, x1], y in [-w, w]) plus a wall at x = wall_x up to wall_h.
Cloud floor_and_wall(double z, double x0, double x1, double w, double wall_x, double wall_h, double step = 0.02) {
  Cloud c;
  for (double x = x0; x <= x1; x += step)
    for (double y = -w; y <= w; y += step) c.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
  for (double h = z + 0.03; h <= z + wall_h; h += step)
    for (double y = -w; y <= w; y += step) c.emplace_back(static_cast<float>(wall_x), static_cast<float>(y), static_cast<float>(h));
  c.width = static_cast<uint32_t>(c.size());
  c.height = 1;
  return c;
}

const octomap::OcTreeNode* node_at(const octomap::OcTree& t, double x, double y, double z) {
  return t.search(x, y, z);
}

TEST(LocalMap, BeamModelMarksEndpointsOccupiedAndBeamsFree) {
  LocalMapOptions o;
  o.resolution = 0.02;
  LocalMap map(o);
  // Sensor at 0.5 m height looking at a wall at x = 1.5 (floor z = 0 between).
  const Cloud c = floor_and_wall(0.0, 0.6, 1.4, 0.3, 1.5, 0.6);
  const auto stats = map.insert_in_map(c, {0, 0, 0.5}, 0.0);
  EXPECT_TRUE(stats.ground_found);
  EXPECT_GT(stats.ground_points, 500u);
  const auto& t = map.tree();
  // (4.15) endpoints: l_occ once -> p = p_hit.
  const auto* wall = node_at(t, 1.5, 0.0, 0.3);
  ASSERT_NE(wall, nullptr);
  EXPECT_NEAR(wall->getLogOdds(), o.l_occ, 1e-4);
  EXPECT_TRUE(t.isNodeOccupied(wall));
  // Voxels the beams passed: l_free.
  const auto* air = node_at(t, 1.0, 0.0, 0.3);
  ASSERT_NE(air, nullptr);
  EXPECT_LT(air->getLogOdds(), 0.f);
  EXPECT_FALSE(t.isNodeOccupied(air));
}

TEST(LocalMap, GroundEndpointsAreNotOccupied) {
  LocalMap map;
  const Cloud c = floor_and_wall(0.0, 0.6, 1.4, 0.3, 1.5, 0.6);
  map.insert_in_map(c, {0, 0, 0.5}, 0.0);
  size_t occupied_floor = 0, checked = 0;
  for (double x = 0.7; x < 1.35; x += 0.1)
    for (double y = -0.25; y < 0.25; y += 0.1) {
      ++checked;
      const auto* n = map.tree().search(x, y, 0.0);
      if (n && map.tree().isNodeOccupied(n)) ++occupied_floor;
    }
  EXPECT_EQ(occupied_floor, 0u) << "of " << checked << " floor voxels";
}

TEST(LocalMap, RepeatedInsertionsAccumulateLogOddsUpToTheClamp) {
  LocalMapOptions o;
  LocalMap map(o);
  const Cloud c = floor_and_wall(0.0, 0.6, 1.4, 0.3, 1.5, 0.6);
  for (int i = 0; i < 3; ++i) map.insert_in_map(c, {0, 0, 0.5}, 0.0);
  const auto* wall = map.tree().search(1.5, 0.0, 0.3);
  ASSERT_NE(wall, nullptr);
  EXPECT_NEAR(wall->getLogOdds(), 3 * o.l_occ, 1e-3);   // (4.14) summed
  for (int i = 0; i < 20; ++i) map.insert_in_map(c, {0, 0, 0.5}, 0.0);
  EXPECT_NEAR(wall->getLogOdds(), std::log(o.clamp_max / (1 - o.clamp_max)), 1e-3);
}

TEST(LocalMap, ClampedFreeVoxelsAreSkippedAndStillBecomeOccupied) {
  LocalMapOptions o;
  LocalMap map(o);
  const Cloud wall = floor_and_wall(0.0, 0.6, 1.4, 0.3, 1.5, 0.6);
  EXPECT_EQ(map.insert_in_map(wall, {0, 0, 0.5}, 0.0).clamped_free_skipped, 0u);
  InsertStats last;
  for (int i = 0; i < 8; ++i) last = map.insert_in_map(wall, {0, 0, 0.5}, 0.0);
  EXPECT_GT(last.clamped_free_skipped, last.free_voxels / 2);
  const float clamp_min = map.tree().getClampingThresMinLog();
  const auto* air = map.tree().search(1.0, 0.0, 0.3);
  ASSERT_NE(air, nullptr);
  EXPECT_FLOAT_EQ(air->getLogOdds(), clamp_min);
  // Something appears in the cleared space: the skipped voxels are still updated as hits.
  const Cloud box = floor_and_wall(0.0, 0.6, 0.9, 0.3, 1.0, 0.4);
  for (int i = 0; i < 4; ++i) map.insert_in_map(box, {0, 0, 0.5}, 0.0);
  const auto* hit = map.tree().search(1.0, 0.0, 0.3);
  ASSERT_NE(hit, nullptr);
  EXPECT_TRUE(map.tree().isNodeOccupied(hit));
}

TEST(LocalMap, FarEndpointsOnlyClearSpace) {
  LocalMapOptions o;
  o.max_range = 1.0;
  LocalMap map(o);
  Cloud c;
  for (double y = -0.2; y <= 0.2; y += 0.02) c.emplace_back(3.0f, static_cast<float>(y), 0.5f);
  map.insert_in_map(c, {0, 0, 0.5}, 0.0);
  EXPECT_EQ(map.tree().search(3.0, 0.0, 0.5), nullptr);   // beyond max_range: untouched
  EXPECT_EQ(map.tree().search(1.1, 0.0, 0.5), nullptr);
  // Cleared up to max_range (as OctoMap: the voxel holding the beam's end at max_range is not).
  const auto* n = map.tree().search(0.95, 0.0, 0.5);
  ASSERT_NE(n, nullptr);
  EXPECT_FALSE(map.tree().isNodeOccupied(n));
}

/// A depth-camera-like cloud in the map frame: beams from `sensor` over a fan of directions to a
/// wall, a box and a floor at z = 0, some beyond max_range (open directions), some sharing
/// endpoint voxels.
Cloud camera_like_scene(const Eigen::Vector3f& sensor) {
  Cloud c;
  for (int v = 0; v < 60; ++v)
    for (int u = 0; u < 80; ++u) {
      const Eigen::Vector3f d = Eigen::Vector3f(1.0f, (u - 40) * 0.012f, (v - 30) * 0.012f - 0.25f).normalized();
      float t = 6.0f;                                          // open space: beyond max_range
      if (d.z() < 0) t = std::min(t, -sensor.z() / d.z());    // floor
      t = std::min(t, (2.3f - sensor.x()) / d.x());           // wall at x = 2.3
      const Eigen::Vector3f p = sensor + t * d;
      if (std::abs(p.y()) > 0.5f && t > 1.5f && p.x() > 2.0f) t = 6.0f;   // a door: open beyond the wall
      const Eigen::Vector3f q = sensor + t * d;
      c.emplace_back(q.x(), q.y(), q.z());
    }
  for (int i = 0; i < 200; ++i) c.emplace_back(1.2f + 0.001f * (i % 7), 0.1f + 0.001f * (i % 5), 0.2f);   // shared voxel
  c.width = static_cast<uint32_t>(c.size());
  c.height = 1;
  return c;
}

/// Leaves of `a` missing in `b` or with other log odds, and the leaf counts.
size_t differing_leaves(const octomap::OcTree& a, const octomap::OcTree& b) {
  size_t differing = 0;
  for (auto it = a.begin_leafs(), end = a.end_leafs(); it != end; ++it) {
    const auto* n = b.search(it.getKey(), it.getDepth());
    if (!n || b.nodeHasChildren(n) || std::abs(n->getLogOdds() - it->getLogOdds()) > 1e-6f) ++differing;
  }
  return differing;
}

TEST(LocalMap, EqualsOctomapInsertPointCloudWithoutGround) {
  // Without a ground plane (floor_z far from the floor) the beam model is OctoMap's
  // insertPointCloud(discretize, lazy_eval, max_range): the same voxels with the same log odds,
  // over several clouds from moving sensors with pruning in between (pruned nodes expanded,
  // clamped voxels left alone).
  LocalMapOptions o;
  o.max_range = 3.0;
  LocalMap map(o);
  octomap::OcTree reference(o.resolution);
  reference.setProbHit(map.tree().getProbHit());
  reference.setProbMiss(map.tree().getProbMiss());
  reference.setClampingThresMin(o.clamp_min);
  reference.setClampingThresMax(o.clamp_max);
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3f sensor(0.03f * static_cast<float>(k % 4), 0.011f * k, 0.45f + 0.004f * k);
    const Cloud c = camera_like_scene(sensor);
    const auto stats = map.insert_in_map(c, sensor.cast<double>(), -10.0);
    EXPECT_FALSE(stats.ground_found);
    octomap::Pointcloud pc;
    for (const auto& p : c) pc.push_back(p.x, p.y, p.z);
    reference.insertPointCloud(pc, octomap::point3d(sensor.x(), sensor.y(), sensor.z()), o.max_range, true, true);
    if (k % 3 == 2) {
      map.finish_updates();
      reference.updateInnerOccupancy();
      reference.prune();
    }
  }
  map.finish_updates();
  reference.updateInnerOccupancy();
  reference.prune();
  EXPECT_GT(reference.getNumLeafNodes(), 10000u);
  EXPECT_EQ(map.tree().getNumLeafNodes(), reference.getNumLeafNodes());
  EXPECT_EQ(differing_leaves(reference, map.tree()), 0u);
  EXPECT_EQ(differing_leaves(map.tree(), reference), 0u);
}

TEST(LocalMap, InvalidOptionsAreNamed) {
  LocalMapOptions o;
  o.l_free = 0.2;
  EXPECT_NE(mapping::validate(o).find("l_free"), std::string::npos);
  o = {};
  o.resolution = 0;
  EXPECT_FALSE(mapping::validate(o).empty());
}

// ---- projection (4.4) ----

std::shared_ptr<octomap::OcTree> tree_with(const std::vector<Eigen::Vector3d>& occupied, double res = 0.02) {
  auto t = std::make_shared<octomap::OcTree>(res);
  for (const auto& p : occupied) t->updateNode(p.x(), p.y(), p.z(), true);
  t->updateInnerOccupancy();
  return t;
}

/// Occupied boxes of voxels in [min, max].
void fill_box(std::vector<Eigen::Vector3d>& pts, Eigen::Vector3d min, Eigen::Vector3d max, double res = 0.02) {
  for (double x = min.x() + res / 2; x < max.x(); x += res)
    for (double y = min.y() + res / 2; y < max.y(); y += res)
      for (double z = min.z() + res / 2; z < max.z(); z += res) pts.emplace_back(x, y, z);
}

int8_t cell(const grid::Grid2D& g, double x, double y) { return g.at(*g.cell_of(x, y)); }

TEST(Projection, UsesOnlyTheRobotsVerticalExtentAboveTheFloor) {
  std::vector<Eigen::Vector3d> pts;
  fill_box(pts, {0, 0, -0.04}, {2, 2, 0.0});           // the floor slab: filtered out
  fill_box(pts, {0.4, 0.4, 0.0}, {0.6, 0.6, 0.3});      // a box on the floor: obstacle
  fill_box(pts, {1.0, 0.2, 0.7}, {1.6, 1.8, 0.74});     // a table top above the robot: underpass
  fill_box(pts, {1.2, 1.2, 0.5}, {1.3, 1.3, 0.56});     // a lamp hanging into the robot's extent
  auto local = std::make_shared<octomap::OcTree>(0.02);
  mapping::ProjectedMap p(grid::Grid2D::covering({0, 0}, {2, 2}, 0.02), 0.02);
  p.set_static_map(tree_with(pts));
  EXPECT_TRUE(p.set_floor(0.0, *local));
  const auto& g = p.update();
  EXPECT_GE(cell(g, 0.5, 0.5), 50);
  EXPECT_EQ(cell(g, 1.1, 1.0), grid::kUnknown);   // under the table: nothing in the band (no free info either)
  EXPECT_GE(cell(g, 1.25, 1.25), 50);
  EXPECT_EQ(cell(g, 0.2, 1.5), grid::kUnknown);   // only floor below
}

TEST(Projection, UpperLevelIgnoresTheLowerLevelsObstacles) {
  std::vector<Eigen::Vector3d> pts;
  fill_box(pts, {0, 0, -0.04}, {1, 2, 0.0});              // lower floor
  fill_box(pts, {1, 0, 0}, {2, 2, 0.26});                  // upper level (top at 0.26)
  fill_box(pts, {0.4, 0.4, 0.0}, {0.5, 0.5, 0.2});         // a low box on the lower level
  fill_box(pts, {1.5, 1.5, 0.26}, {1.6, 1.6, 0.5});        // a box on the upper level
  fill_box(pts, {0.2, 1.5, 0.6}, {0.3, 1.6, 0.7});         // lower level: 0.6 m up, in the upper band
  mapping::ProjectedMap p(grid::Grid2D::covering({0, 0}, {2, 2}, 0.02), 0.02);
  p.set_static_map(tree_with(pts));
  auto local = std::make_shared<octomap::OcTree>(0.02);
  p.set_floor(0.0, *local);
  auto g = p.update();
  EXPECT_GE(cell(g, 0.45, 0.45), 50);
  EXPECT_GE(cell(g, 1.3, 1.0), 50);   // from below, the upper level is a wall
  EXPECT_LT(cell(g, 0.25, 1.55), 50); // 0.6 m up: above the Nao on the lower level
  EXPECT_TRUE(p.set_floor(0.26, *local));
  g = p.update();
  EXPECT_NE(cell(g, 0.45, 0.45), 100);          // below the upper floor level: not in the band
  EXPECT_LT(cell(g, 0.45, 0.45), 50);
  EXPECT_EQ(cell(g, 1.3, 1.0), grid::kUnknown); // the upper floor itself is floor
  EXPECT_GE(cell(g, 1.55, 1.55), 50);
  EXPECT_GE(cell(g, 0.25, 1.55), 50);           // 0.34 m above the upper level: in its band
  EXPECT_FALSE(p.set_floor(0.261, *local));     // same band: nothing rebuilt
}

TEST(Projection, LocalKnowledgeOverridesTheStaticMap) {
  std::vector<Eigen::Vector3d> pts;
  fill_box(pts, {0.4, 0.4, 0.16}, {0.6, 0.6, 0.3});  // in the static map, gone in reality
  mapping::ProjectedMap p(grid::Grid2D::covering({0, 0}, {1, 1}, 0.02), 0.02);
  p.set_static_map(tree_with(pts));
  LocalMap local;
  local.set_observer([&](const octomap::OcTreeKey& k, float l) { p.on_local_voxel(k, l); });
  p.set_floor(0.0, local.tree());
  EXPECT_GE(cell(p.update(), 0.5, 0.5), 50);
  // Beams through the box's place (sensor at x = 0, endpoints on a wall at x = 0.9).
  Cloud c;
  for (double y = 0.3; y <= 0.7; y += 0.01)
    for (double z = 0.02; z <= 0.4; z += 0.01) c.emplace_back(0.91f, static_cast<float>(y), static_cast<float>(z));
  for (int i = 0; i < 5; ++i) local.insert_in_map(c, {0.0, 0.5, 0.2}, -1.0);
  const auto& g = p.update();
  EXPECT_LT(cell(g, 0.5, 0.5), 50);     // now free: the local map knows
  EXPECT_GE(cell(g, 0.91, 0.5), 50);    // the wall it saw
  EXPECT_EQ(cell(g, 0.1, 0.9), grid::kUnknown);
}

TEST(Projection, FloorTopBelow) {
  std::vector<Eigen::Vector3d> pts;
  fill_box(pts, {0, 0, 0.2}, {1, 1, 0.26});
  auto t = tree_with(pts);
  auto top = mapping::floor_top_below(*t, 0.5, 0.5, 0.4, 0.0);
  ASSERT_TRUE(top);
  EXPECT_NEAR(*top, 0.26, 1e-6);
  EXPECT_FALSE(mapping::floor_top_below(*t, 1.5, 0.5, 0.4, 0.0));
}

// ---- Mapper: bad input ----

TEST(Mapper, RejectsBadCloudsAndKeepsRunning) {
  const auto nao = robot::RobotModel::nao();
  mapping::MapperOptions o;
  o.extent = {0, 0, 2, 2};
  mapping::Mapper m(nao, o);
  auto empty = std::make_shared<Cloud>();
  EXPECT_NE(m.add_cloud(1, "RgbdCamera_optical", empty).find("empty"), std::string::npos);
  auto nan = std::make_shared<Cloud>();
  const float q = std::numeric_limits<float>::quiet_NaN();
  for (int i = 0; i < 10; ++i) nan->emplace_back(q, q, q);
  EXPECT_NE(m.add_cloud(2, "RgbdCamera_optical", nan).find("finite"), std::string::npos);
  auto ok = std::make_shared<Cloud>(floor_and_wall(0, 0.6, 1.0, 0.2, 1.2, 0.3));
  EXPECT_NE(m.add_cloud(3, "no_such_frame", ok).find("not a link"), std::string::npos);
  EXPECT_EQ(m.add_cloud(10, "RgbdCamera_optical", ok), "");
  EXPECT_NE(m.add_cloud(5, "RgbdCamera_optical", ok).find("not newer"), std::string::npos);
  EXPECT_FALSE(m.add_estimate(1, geometry::Pose3(Eigen::Translation3d(NAN, 0, 0))).empty());
  EXPECT_FALSE(m.add_joints(1, Eigen::VectorXd::Zero(3)).empty());
  EXPECT_TRUE(m.waiting_for_pose());
  EXPECT_TRUE(m.process().empty());   // nothing to insert without a pose
}

}  // namespace
