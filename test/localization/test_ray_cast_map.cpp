// The dense ray caster against octomap::OcTree::castRay (same map, same rays), its distance grid
// against brute force, and the floor levels (thesis 4.8).
#include "synthetic_world.hpp"

#include <humanav/localization/ray_cast_map.hpp>

#include <gtest/gtest.h>

#include <random>

using namespace humanav;
using localization::RayCastMap;

namespace {

struct CastCase {
  Eigen::Vector3f origin, direction;
  float max_range;
};

/// Our cast and castRay (ignoreUnknown = true) agree: both miss, or both hit within one voxel.
void expect_same_as_cast_ray(const octomap::OcTree& tree, const RayCastMap& map, const std::vector<CastCase>& cases,
                             size_t* hits_out = nullptr) {
  const float res = static_cast<float>(tree.getResolution());
  size_t hits = 0, mismatches = 0;
  for (const auto& c : cases) {
    octomap::point3d end;
    const octomap::point3d o(c.origin.x(), c.origin.y(), c.origin.z());
    const bool hit = tree.castRay(o, octomap::point3d(c.direction.x(), c.direction.y(), c.direction.z()), end, true, c.max_range);
    const float ours = map.cast(c.origin, c.direction, c.max_range);
    if (hit) {
      ++hits;
      const float theirs = (end - o).norm();
      if (!(std::abs(ours - theirs) <= res)) {
        // A difference is only acceptable at the range limit, where rounding decides whether the
        // last voxel's centre is in range.
        if (std::abs(theirs - c.max_range) > res) {
          ++mismatches;
          ADD_FAILURE() << "origin " << c.origin.transpose() << " dir " << c.direction.transpose() << " castRay " << theirs
                        << " ours " << ours << " (max " << c.max_range << ")";
        }
      }
    } else if (ours != RayCastMap::kMiss && std::abs(ours - c.max_range) > res) {
      ++mismatches;
      ADD_FAILURE() << "castRay missed, ours hit at " << ours << " origin " << c.origin.transpose() << " dir "
                    << c.direction.transpose();
    }
    if (mismatches > 10) break;
  }
  if (hits_out) *hits_out = hits;
}

std::vector<CastCase> random_cases(size_t n, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, float max_range, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u01(0, 1);
  std::normal_distribution<float> n01(0, 1);
  std::vector<CastCase> out;
  for (size_t i = 0; i < n; ++i) {
    CastCase c;
    c.origin = lo + (hi - lo).cwiseProduct(Eigen::Vector3f(u01(rng), u01(rng), u01(rng)));
    c.direction = Eigen::Vector3f(n01(rng), n01(rng), n01(rng)).normalized();
    c.max_range = max_range > 0 ? max_range : 0.2f + 6.0f * u01(rng);
    out.push_back(c);
  }
  return out;
}

}  // namespace

TEST(RayCastMap, EqualsCastRayOnRandomRaysInTheRoom) {
  const auto world = test::SyntheticWorld::room();
  const auto tree = world.octree(0.02);
  const RayCastMap map(*tree);
  EXPECT_GT(map.occupied_voxels(), 10000u);
  size_t hits = 0;
  // origins inside the room (camera-like heights), long range: every ray hits except steep ones
  // leaving through the open top (no ceiling; about a quarter of random directions)
  expect_same_as_cast_ray(*tree, map, random_cases(4000, {0.05f, 0.05f, 0.05f}, {3.95f, 2.95f, 0.95f}, 20.0f, 1), &hits);
  EXPECT_GT(hits, 2500u);
  // random limits: hits and misses by range
  expect_same_as_cast_ray(*tree, map, random_cases(4000, {0.05f, 0.05f, 0.05f}, {3.95f, 2.95f, 0.95f}, -1.0f, 2));
  // origins anywhere, also inside obstacles and outside the occupied extent
  expect_same_as_cast_ray(*tree, map, random_cases(4000, {-1.0f, -1.0f, -0.5f}, {5.0f, 4.0f, 2.0f}, 20.0f, 3));
}

TEST(RayCastMap, EqualsCastRayOnAxisAlignedAndCameraRays) {
  const auto world = test::SyntheticWorld::room();
  const auto tree = world.octree(0.05);
  const RayCastMap map(*tree);
  std::vector<CastCase> cases;
  // exactly axis-aligned (zero direction components) and from voxel corners
  for (float x : {0.5f, 1.0f, 2.0f})
    for (const Eigen::Vector3f& d : {Eigen::Vector3f(1, 0, 0), Eigen::Vector3f(-1, 0, 0), Eigen::Vector3f(0, 1, 0), Eigen::Vector3f(0, 0, -1),
                                    Eigen::Vector3f(0, 0, 1), Eigen::Vector3f(0.6f, 0.8f, 0)})
      cases.push_back({Eigen::Vector3f(x, 1.5f, 0.5f), d, 10.0f});
  // a camera 0.6 m up looking 30 deg down: grazing floor rays
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<float> ang(-0.5f, 0.5f);
  for (int i = 0; i < 2000; ++i) {
    const float yaw = 3.0f * ang(rng), down = 0.52f + ang(rng);
    cases.push_back({Eigen::Vector3f(1.0f, 1.0f, 0.6f),
                     Eigen::Vector3f(std::cos(down) * std::cos(yaw), std::cos(down) * std::sin(yaw), -std::sin(down)), 5.0f});
  }
  expect_same_as_cast_ray(*tree, map, cases);
}

TEST(RayCastMap, EqualsCastRayInTheSimulatorsTwoLevelMapFormat) {
  // Unknown space (no free marking): castRay with ignoreUnknown walks through it, so do we.
  const auto world = test::SyntheticWorld::room();
  const auto tree = world.octree(0.04, /*mark_free=*/false);
  const RayCastMap map(*tree);
  expect_same_as_cast_ray(*tree, map, random_cases(3000, {0.05f, 0.05f, 0.05f}, {3.95f, 2.95f, 0.95f}, -1.0f, 5));
}

TEST(RayCastMap, DistanceGridIsTheExactEuclideanDistanceTransform) {
  octomap::OcTree tree(0.1);
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> u(0.0, 2.0);
  std::vector<Eigen::Vector3d> occupied;
  for (int i = 0; i < 40; ++i) {
    Eigen::Vector3d p(u(rng), u(rng), u(rng));
    const octomap::point3d c = tree.keyToCoord(tree.coordToKey(p.x(), p.y(), p.z()));
    tree.updateNode(c, true);
    occupied.emplace_back(c.x(), c.y(), c.z());
  }
  const RayCastMap map(tree);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    const auto clearance = map.clearance(p);
    if (!clearance) continue;   // outside the occupied extent
    const octomap::point3d c = tree.keyToCoord(tree.coordToKey(p.x(), p.y(), p.z()));
    double best = 1e9;
    for (const auto& o : occupied) best = std::min(best, (o - Eigen::Vector3d(c.x(), c.y(), c.z())).norm());
    // floored to whole voxels
    EXPECT_NEAR(*clearance, std::floor(best / 0.1 + 1e-6) * 0.1, 1e-9) << p.transpose();
  }
}

TEST(RayCastMap, FloorLevelsOfTheRoom) {
  const auto world = test::SyntheticWorld::room();
  const auto tree = world.octree(0.02);
  const RayCastMap map(*tree);
  // on the lower floor: the surface at 0 (voxel centre within half a voxel)
  auto floor = map.floor_below({1.0, 1.0, 0.33}, 0.1);
  ASSERT_TRUE(floor);
  EXPECT_NEAR(*floor, 0.0, 0.011);
  // on the platform: 0.1
  floor = map.floor_below({3.5, 2.6, 0.43}, 0.1);
  ASSERT_TRUE(floor);
  EXPECT_NEAR(*floor, 0.1, 0.011);
  // beside the crate, its top is not "below" a torso next to it, the floor is
  floor = map.floor_below({0.6, 2.3, 0.33}, 0.1);
  ASSERT_TRUE(floor);
  EXPECT_NEAR(*floor, 0.0, 0.011);
  // above the crate's top (0.3) the crate is the nearest level below
  floor = map.floor_below({0.9, 2.3, 0.63}, 0.1);
  ASSERT_TRUE(floor);
  EXPECT_NEAR(*floor, 0.3, 0.011);
  EXPECT_FALSE(map.floor_below({10, 10, 0.3}, 0.1)) << "outside the map";

  auto levels = map.floor_levels(0.9, 2.3, 0.35);
  ASSERT_EQ(levels.size(), 1u) << "the crate top has headroom, the floor under it has none";
  EXPECT_NEAR(levels[0], 0.3, 0.011);
  levels = map.floor_levels(1.0, 1.0, 0.35);
  ASSERT_EQ(levels.size(), 1u);
  EXPECT_NEAR(levels[0], 0.0, 0.011);
  levels = map.floor_levels(-0.05, 1.0, 0.35);
  ASSERT_EQ(levels.size(), 1u) << "in the west wall's column only its top is a level";
  EXPECT_NEAR(levels[0], 1.0, 0.011);
  EXPECT_TRUE(map.occupied({2.5, 0.7, 0.5}));
  EXPECT_FALSE(map.occupied({1.0, 1.0, 0.5}));
}

TEST(RayCastMap, RefusesEmptyAndOversizedMaps) {
  octomap::OcTree empty(0.05);
  EXPECT_THROW(RayCastMap{empty}, std::invalid_argument);
  const auto tree = test::SyntheticWorld::room().octree(0.05);
  EXPECT_THROW(RayCastMap(*tree, 1000), std::invalid_argument);
}

TEST(RayCastMap, BundlesSkipTheirSharedFreeSpaceExactly) {
  // The particles' copies of one camera ray: origins a few cm apart, directions a few degrees.
  const auto world = test::SyntheticWorld::room();
  const auto tree = world.octree(0.02);
  const RayCastMap map(*tree);
  std::mt19937_64 rng(8);
  std::normal_distribution<float> n01(0, 1);
  std::uniform_real_distribution<float> u01(0, 1);
  size_t skipped = 0, total = 0;
  for (int bundle = 0; bundle < 300; ++bundle) {
    const Eigen::Vector3f origin(0.3f + 3.4f * u01(rng), 0.3f + 2.4f * u01(rng), 0.2f + 0.6f * u01(rng));
    const Eigen::Vector3f direction = Eigen::Vector3f(n01(rng), n01(rng), n01(rng) - 0.5f).normalized();
    const float limit = 0.5f + 5.0f * u01(rng);
    RayCastMap::FreeSpace free;
    map.free_space(origin.data(), direction.data(), limit, free);
    for (int i = 0; i < 40; ++i) {
      const float spread_scale = 0.05f * u01(rng);
      const Eigen::Vector3f o = origin + 0.03f * Eigen::Vector3f(n01(rng), n01(rng), n01(rng));
      const Eigen::Vector3f d = (direction + spread_scale * Eigen::Vector3f(n01(rng), n01(rng), n01(rng))).normalized();
      const float start = map.known_free(free, (o - origin).norm(), (d - direction).norm());
      skipped += start > 0;
      ++total;
      const float plain = map.cast(o, d, limit), bundled = map.cast_from(o.data(), d.data(), limit, start);
      if (plain == RayCastMap::kMiss) {
        EXPECT_EQ(bundled, RayCastMap::kMiss) << "bundle " << bundle << " ray " << i;
      } else {
        EXPECT_FLOAT_EQ(bundled, plain) << "bundle " << bundle << " ray " << i << " start " << start;
      }
    }
  }
  EXPECT_GT(skipped, total / 2) << "most copies skip part of the way";
}
