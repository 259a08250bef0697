// The Kalman heightmap (thesis 5.2, eqs 5.2-5.3), its growth within the memory limit, the
// Heightmap message conversion, and the builder placing combined clouds with depth_odometry's
// estimate.
#include "../depth_odometry/synthetic_stop.hpp"

#include <humanav/heightmap/heightmap_builder.hpp>
#include <humanav/msg/heightmap.hpp>

#include <gtest/gtest.h>

#include <fstream>

namespace {

namespace hm = humanav::heightmap;
namespace msg = humanav::msg;
using humanav::geometry::Pose3;
using humanav::geometry::pose_from_xyz_rpy;
using Cloud = pcl::PointCloud<pcl::PointXYZ>;

Cloud points(std::initializer_list<Eigen::Vector3f> ps) {
  Cloud c;
  for (const auto& p : ps) c.push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  return c;
}

hm::HeightFilterOptions small_map() {
  hm::HeightFilterOptions o;
  o.resolution = 0.01;
  o.limit = {-1, -1, 1, 1};
  o.growth_step = 0.1;
  return o;
}

TEST(HeightFilter, FirstObservationThenKalmanUpdate) {
  hm::HeightFilter f(small_map());
  const double k = f.options().sigma_per_square_metre;
  f.insert(points({{0.005f, 0.005f, 0.10f}}), {1.0f});
  const auto& g = f.grid();
  const size_t c = g.index(g.column_of(0.005), g.row_of(0.005));
  ASSERT_TRUE(g.known(c));
  EXPECT_FLOAT_EQ(g.heights[c], 0.10f);
  const double var1 = k * k;                     // sigma_z = k d^2, d = 1 m
  EXPECT_NEAR(g.variances[c], var1, 1e-12);
  f.insert(points({{0.005f, 0.005f, 0.12f}}), {2.0f});
  const double var2 = std::pow(k * 4, 2);        // d = 2 m: sigma_z 4x larger
  EXPECT_NEAR(f.grid().heights[c], (var2 * 0.10 + var1 * 0.12) / (var1 + var2), 1e-6);   // (5.2)
  EXPECT_NEAR(f.grid().variances[c], var1 * var2 / (var1 + var2), 1e-12);               // (5.3)
  EXPECT_LT(f.grid().heights[c], 0.1015f);       // the far measurement counts little
}

TEST(HeightFilter, AfterWalkingTheOldMeasurementCountsLess) {
  // The prediction step: the variance of a cell grows by (drift x metres walked)^2.
  hm::HeightFilterOptions o = small_map();
  o.drift_per_metre = 0.01;
  hm::HeightFilter f(o);
  const double k = f.options().sigma_per_square_metre, drift = f.options().drift_per_metre;
  f.insert(points({{0.005f, 0.005f, 0.10f}}), {1.0f}, 0.0);
  f.insert(points({{0.005f, 0.005f, 0.12f}}), {1.0f}, 2.0);   // 2 m later, same range
  const auto& g = f.grid();
  const size_t c = g.index(g.column_of(0.005), g.row_of(0.005));
  const double var = k * k, old = var + std::pow(2 * drift, 2);
  EXPECT_NEAR(g.heights[c], (var * 0.10 + old * 0.12) / (var + old), 1e-6);
  EXPECT_GT(g.heights[c], 0.119f);   // not the plain average 0.11
  hm::HeightFilterOptions thesis = small_map();
  thesis.drift_per_metre = 0;        // off: equation 5.2 as printed
  hm::HeightFilter plain(thesis);
  plain.insert(points({{0.005f, 0.005f, 0.10f}}), {1.0f}, 0.0);
  plain.insert(points({{0.005f, 0.005f, 0.12f}}), {1.0f}, 2.0);
  EXPECT_NEAR(plain.grid().heights[c], 0.11, 1e-6);
}

TEST(HeightFilter, AnOverhangSeenAboveTheFloorKeepsTheHigherSurface) {
  // Floor seen under an overhang, then the overhang's top (0.40 m) from a raised view, then the
  // floor again: the cell stays at the top; plain Kalman fusion (surface_gap 0) averages them.
  const auto observe = [](hm::HeightFilter& f) {
    f.insert(points({{0.005f, 0.005f, 0.0f}}), {0.6f});
    f.insert(points({{0.005f, 0.005f, 0.40f}}), {1.0f});
    return f.insert(points({{0.005f, 0.005f, 0.0f}}), {0.6f});
  };
  hm::HeightFilter gated(small_map());
  const auto last = observe(gated);
  EXPECT_EQ(last.below_surface, 1u);
  EXPECT_FLOAT_EQ(*gated.grid().height_at(0.005, 0.005), 0.40f);
  hm::HeightFilterOptions off = small_map();
  off.surface_gap = 0;
  hm::HeightFilter fused(off);
  observe(fused);
  EXPECT_LT(*fused.grid().height_at(0.005, 0.005), 0.2f);
  // Within the gap it is one surface: fused by (5.2).
  hm::HeightFilter same(small_map());
  same.insert(points({{0.005f, 0.005f, 0.10f}}), {1.0f});
  const auto near = same.insert(points({{0.005f, 0.005f, 0.12f}}), {1.0f});
  EXPECT_EQ(near.cells_raised + near.below_surface, 0u);
  EXPECT_NEAR(*same.grid().height_at(0.005, 0.005), 0.11, 1e-6);
}

// A camera 0.36 m up looking 50 deg down at the floor 0.3 m ahead (the Nao's views, thesis 5.5).
hm::Viewpoints camera_before(float x) { return {{Eigen::Vector3f(x - 0.30f, 0.005f, 0.36f), Eigen::Vector3f(x - 0.30f, 0.005f, 0.36f)}, 0}; }

TEST(HeightFilter, ARayPassingUnderAStaleSurfaceClearsIt) {
  // A bar's top (6 cm) placed a cell too far forward by one cloud; the next cloud sees the floor
  // there and just beyond, and the ray to the point beyond passes 4 cm under the stale top.
  const auto observe = [](const hm::HeightFilterOptions& o, bool with_viewpoints) {
    hm::HeightFilter f(o);
    f.insert(points({{0.105f, 0.005f, 0.06f}}), {1.0f});
    const auto from = camera_before(0.125f);
    const auto s = f.insert(points({{0.105f, 0.005f, 0.0f}, {0.125f, 0.005f, 0.0f}}), {0.45f, 0.45f}, 0,
                            with_viewpoints ? &from : nullptr);
    return std::pair{s, *f.grid().height_at(0.105, 0.005)};
  };
  hm::HeightFilterOptions o = small_map();
  o.free_space_stride = 1;
  const auto [cleared, floor] = observe(o, true);
  EXPECT_EQ(cleared.cells_cleared, 1u);
  EXPECT_NEAR(floor, 0.0, 1e-6);   // and measured again by the same cloud
  // Without free space (off, or no viewpoints) the higher surface stays (surface_gap).
  EXPECT_FLOAT_EQ(observe(o, false).second, 0.06f);
  o.free_space_band = 0;
  EXPECT_FLOAT_EQ(observe(o, true).second, 0.06f);
}

TEST(HeightFilter, ALongRayClearsStaleSurfacesNearAndFarAlongItAndKeepsTheFloor) {
  // A raised view's ray, 3 m from a floor point back to its camera (0.45 m up), over known floor
  // all the way: it passes 6 cm under a stale top 0.2 m from the point and 4.5 cm under another
  // 1.9 m from it, many tiles apart (the tile bounds must not skip either), and clears both; the
  // floor it passes over stays. A tall box aside keeps the highest known surface above the ray.
  hm::HeightFilterOptions o = small_map();
  o.limit = {-3, -1, 1, 1};
  o.free_space_stride = 1;
  hm::HeightFilter f(o);
  Cloud first = points({{0.205f, 0.005f, 0.09f}, {-1.495f, 0.005f, 0.33f}, {0.505f, 0.505f, 0.6f}});
  std::vector<float> ranges(first.size(), 1.0f);
  for (float x = -2.495f; x < 0.45f; x += 0.05f)
    if (std::abs(x - 0.205f) > 0.01f && std::abs(x + 1.495f) > 0.01f) first.push_back(pcl::PointXYZ(x, 0.005f, 0.0f)), ranges.push_back(1.0f);
  f.insert(first, ranges);
  const hm::Viewpoints camera{{Eigen::Vector3f(-2.595f, 0.005f, 0.45f), Eigen::Vector3f(-2.595f, 0.005f, 0.45f)}, 0};
  const auto s = f.insert(points({{0.405f, 0.005f, 0.0f}}), {3.0f}, 0, &camera);
  EXPECT_EQ(s.cells_cleared, 2u);
  EXPECT_FALSE(f.grid().height_at(0.205, 0.005).has_value());
  EXPECT_FALSE(f.grid().height_at(-1.495, 0.005).has_value());
  EXPECT_FLOAT_EQ(*f.grid().height_at(-0.995, 0.005), 0.0f);
  EXPECT_FLOAT_EQ(*f.grid().height_at(0.505, 0.505), 0.6f);
}

TEST(HeightFilter, RaysFarUnderAnOverhangOrEndingOnAFaceClearNothing) {
  hm::HeightFilterOptions o = small_map();
  o.free_space_stride = 1;
  hm::HeightFilter f(o);
  f.insert(points({{0.105f, 0.005f, 0.40f}, {0.305f, 0.005f, 0.06f}}), {1.0f, 1.0f});   // an overhang's top, a bar's top
  // The floor under the overhang, 0.38 m under its top (beyond the band), and a point on the
  // bar's front face that falls into the top's cell (the last centimetre of its ray is skipped).
  const auto under = camera_before(0.125f), face = camera_before(0.305f);
  const auto s1 = f.insert(points({{0.125f, 0.005f, 0.0f}}), {0.45f}, 0, &under);
  const auto s2 = f.insert(points({{0.305f, 0.005f, 0.02f}}), {0.45f}, 0, &face);
  EXPECT_EQ(s1.cells_cleared + s2.cells_cleared, 0u);
  EXPECT_FLOAT_EQ(*f.grid().height_at(0.105, 0.005), 0.40f);
  EXPECT_FLOAT_EQ(*f.grid().height_at(0.305, 0.005), 0.06f);
}

TEST(HeightFilter, TheHighestPointOfACellIsItsMeasurement) {
  hm::HeightFilter f(small_map());
  auto s = f.insert(points({{0.001f, 0.001f, 0.02f}, {0.009f, 0.009f, 0.07f}, {0.005f, 0.002f, 0.04f}}), {1, 1, 1});
  EXPECT_EQ(s.cells_updated, 1u);
  EXPECT_EQ(s.cells_new, 1u);
  EXPECT_FLOAT_EQ(*f.grid().height_at(0.005, 0.005), 0.07f);
}

TEST(HeightFilter, GrowsToCoverPointsKeepsCellsAndStaysWithinTheLimit) {
  hm::HeightFilter f(small_map());
  f.insert(points({{0.05f, 0.05f, 0.1f}}), {1});
  const int w0 = f.grid().width;
  auto s = f.insert(points({{-0.55f, 0.75f, 0.2f}, {5.0f, 0.0f, 0.3f}, {NAN, 0.f, 0.f}}), {1, 1, 1});
  EXPECT_EQ(s.outside_limit, 1u);
  EXPECT_EQ(s.not_finite, 1u);
  EXPECT_GT(f.grid().width, w0);
  EXPECT_FLOAT_EQ(*f.grid().height_at(0.05, 0.05), 0.1f);     // moved, not lost
  EXPECT_FLOAT_EQ(*f.grid().height_at(-0.55, 0.75), 0.2f);
  EXPECT_FALSE(f.grid().height_at(0.5, -0.5).has_value());
  EXPECT_LE(f.grid().origin_x + f.grid().width * f.grid().resolution, 1.0 + 1e-9);
  EXPECT_EQ(f.known_cells(), 2u);
  EXPECT_EQ(humanav::heightmap::validate(hm::HeightFilterOptions{}), "");
  hm::HeightFilterOptions huge;
  huge.limit = {-1000, -1000, 1000, 1000};
  EXPECT_NE(hm::validate(huge), "");
}

TEST(HeightmapMessage, RoundTripAndRefusals) {
  auto g = humanav::grid::HeightGrid::unknown(0.004, 0.5, -1.0, 5, 4);
  g.heights[3] = 0.05f;
  g.variances[3] = 1e-6f;
  msg::Owned<humanav_msg_Heightmap> m;
  msg::to_heightmap_msg(g, *m);
  humanav::grid::HeightGrid back;
  ASSERT_EQ(msg::to_height_grid(*m, back), "");
  EXPECT_EQ(back.width, 5);
  EXPECT_EQ(back.height, 4);
  EXPECT_DOUBLE_EQ(back.origin_x, 0.5);
  EXPECT_FLOAT_EQ(back.heights[3], 0.05f);
  EXPECT_TRUE(std::isnan(back.heights[0]));
  EXPECT_EQ(msg::validate_height_grid(g), "");

  g.variances[3] = NAN;   // a known cell without a variance: never published, never accepted
  EXPECT_NE(msg::validate_height_grid(g).find("variance"), std::string::npos);
  msg::to_heightmap_msg(g, *m);
  EXPECT_NE(msg::to_height_grid(*m, back).find("cell 3"), std::string::npos);
  g.variances[3] = 1e-6f;
  g.heights[2] = INFINITY;
  EXPECT_NE(msg::validate_height_grid(g).find("infinite"), std::string::npos);
  g.heights[2] = NAN;
  msg::to_heightmap_msg(g, *m);
  m->width = 6;
  EXPECT_NE(msg::to_height_grid(*m, back).find("expected width x height"), std::string::npos);
  m->width = 5;
  m->origin.orientation = {0, 0, 0.7071, 0.7071};
  EXPECT_NE(msg::to_height_grid(*m, back).find("rotated"), std::string::npos);
  m->origin.orientation = {0, 0, 0, 1};
  m->resolution = 0;
  EXPECT_NE(msg::to_height_grid(*m, back).find("resolution"), std::string::npos);
}

struct BuilderFixture : ::testing::Test {
  humanav::robot::RobotModel model = humanav::robot::RobotModel::nao();
  humanav::test::StopFeeder feeder{model};
  humanav::test::SyntheticWorld world = humanav::test::cluttered_world();

  /// A stop of the robot into the builder; returns the combined cloud's stamp (the newer view's).
  int64_t stop(hm::HeightmapBuilder& b, int64_t t0, const Pose3& odom, const Pose3& truth) {
    feeder.stand(
        t0, world, odom, truth, [&](int64_t t, const Pose3& p, const Pose3& s) { ASSERT_EQ(b.add_odometry(t, p, s), ""); },
        [&](int64_t t, const Eigen::VectorXd& q) { ASSERT_EQ(b.add_joints(t, q), ""); },
        [&](int64_t t, const pcl::PointCloud<pcl::PointXYZ>& c) { ASSERT_EQ(b.add_cloud(t, "RgbdCamera_optical", c).error, ""); });
    return t0 + 1'500'000'000;
  }
};

TEST_F(BuilderFixture, PlacesTheCombinedCloudWithTheDepthOdometryEstimate) {
  hm::HeightmapOptions o;
  o.filter.resolution = 0.01;
  hm::HeightmapBuilder b(model, o);
  // Odometry is 5 cm off in x; depth_odometry's estimate for the cloud's stamp is the truth.
  const Pose3 truth = pose_from_xyz_rpy(0, 0, 0.31, 0, 0, 0), odom = pose_from_xyz_rpy(0.05, 0, 0.31, 0, 0, 0);
  const int64_t stamp = stop(b, 1'000'000'000, odom, truth);
  EXPECT_TRUE(b.process().empty());   // waits for the estimate
  EXPECT_EQ(b.pending(), 1u);
  ASSERT_EQ(b.add_estimate(stamp, truth), "");
  auto updates = b.process();
  ASSERT_EQ(updates.size(), 1u);
  EXPECT_TRUE(updates[0].corrected);
  EXPECT_GT(updates[0].insert.cells_new, 1000u);
  const auto& g = b.filter().grid();
  EXPECT_NEAR(*g.height_at(1.05, 0.0), 0.06, 0.005);   // on the bar (x 1.0 .. 1.1): in place with the estimate
  EXPECT_NEAR(*g.height_at(0.6, 0.0), 0.0, 0.005);     // the floor
  EXPECT_NEAR(*g.height_at(0.725, 0.555), 0.10, 0.005);   // the near edges of the blocks each view sees
  EXPECT_NEAR(*g.height_at(0.725, -0.605), 0.08, 0.005);
  EXPECT_NEAR(*g.height_at(0.98, 0.0), 0.0, 0.005);    // in front of the bar: with odometry it would be on it
}

TEST_F(BuilderFixture, WithoutAnEstimateTheCloudGoesInAfterTheWaitAndSaysSo) {
  hm::HeightmapOptions o;
  o.filter.resolution = 0.01;
  o.estimate_wait_s = 0.5;
  hm::HeightmapBuilder b(model, o);
  const Pose3 pose = pose_from_xyz_rpy(0, 0, 0.31, 0, 0, 0);
  const int64_t stamp = stop(b, 1'000'000'000, pose, pose);
  EXPECT_TRUE(b.process().empty());
  ASSERT_EQ(b.add_odometry(stamp + 600'000'000, pose, pose), "");
  auto updates = b.process();
  ASSERT_EQ(updates.size(), 1u);
  EXPECT_FALSE(updates[0].corrected);
  EXPECT_NE(updates[0].note.find("no depth_odometry pose"), std::string::npos) << updates[0].note;
  EXPECT_NE(b.add_estimate(1, Pose3(Eigen::Matrix4d::Constant(NAN))), "");
}

}  // namespace

TEST(HeightGridMedian, RemovesSingleCellNoiseAndKeepsEdgesAndUnknownCells) {
  auto g = humanav::grid::HeightGrid::unknown(0.004, 0, 0, 40, 20);
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 30; ++x) {   // columns 30.. stay unknown
      g.heights[g.index(x, y)] = x >= 15 ? 0.05f : 0.0f;   // a 5 cm step at column 15
      g.variances[g.index(x, y)] = 1e-6f;
    }
  g.heights[g.index(5, 10)] = 0.01f;   // a 1 cm spike in one cell
  const auto m = humanav::grid::median_filtered(g, 2, 5);
  EXPECT_FLOAT_EQ(m.heights[m.index(5, 10)], 0.0f);
  EXPECT_FLOAT_EQ(m.heights[m.index(14, 10)], 0.0f);    // the edge stays where it was
  EXPECT_FLOAT_EQ(m.heights[m.index(15, 10)], 0.05f);
  EXPECT_TRUE(std::isnan(m.heights[m.index(35, 10)]));
  EXPECT_FLOAT_EQ(m.variances[m.index(5, 10)], 1e-6f);
}

TEST(HeightGridCovering, GrowsWithUnknownCellsOnTheSameLattice) {
  auto g = humanav::grid::HeightGrid::unknown(0.01, 0.0, 0.0, 10, 10);
  g.heights[g.index(3, 4)] = 0.02f;
  g.variances[g.index(3, 4)] = 1e-6f;
  const auto c = humanav::grid::covering(g, -0.05, 0.02, 0.3, 0.08);
  EXPECT_NEAR(c.origin_x, -0.05, 1e-12);
  EXPECT_NEAR(c.origin_y, 0.0, 1e-12);
  EXPECT_EQ(c.width, 35);
  EXPECT_EQ(c.height, 10);
  EXPECT_FLOAT_EQ(*c.height_at(0.035, 0.045), 0.02f);   // the same cell, moved by 5 columns
  EXPECT_FALSE(c.height_at(0.25, 0.05));
  EXPECT_EQ(humanav::grid::covering(g, 0.01, 0.01, 0.05, 0.05).width, 10);   // inside: unchanged
}

TEST(HeightGridDump, RoundTripsHeightsAndRefusesATruncatedFile) {
  auto g = humanav::grid::HeightGrid::unknown(0.004, -0.5, 1.25, 7, 3);
  g.heights[g.index(2, 1)] = 0.05f;
  g.heights[g.index(6, 2)] = -0.0125f;
  const std::string path = ::testing::TempDir() + "height_dump.bin";
  ASSERT_TRUE(humanav::grid::write_height_dump(path, g));
  const auto back = humanav::grid::read_height_dump(path);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->width, 7);
  EXPECT_EQ(back->height, 3);
  EXPECT_DOUBLE_EQ(back->resolution, 0.004);
  EXPECT_DOUBLE_EQ(back->origin_x, -0.5);
  EXPECT_DOUBLE_EQ(back->origin_y, 1.25);
  EXPECT_FLOAT_EQ(*back->height_at(-0.5 + 2.5 * 0.004, 1.25 + 1.5 * 0.004), 0.05f);
  EXPECT_FLOAT_EQ(*back->height_at(-0.5 + 6.5 * 0.004, 1.25 + 2.5 * 0.004), -0.0125f);
  EXPECT_FALSE(back->height_at(-0.5 + 0.5 * 0.004, 1.25 + 0.5 * 0.004));
  EXPECT_EQ(back->variances.size(), back->cells());

  std::ofstream(path, std::ios::binary) << "7 3 0.004 -0.5 1.25\n" << "short";
  std::string why;
  EXPECT_FALSE(humanav::grid::read_height_dump(path, &why));
  EXPECT_NE(why.find("fewer heights"), std::string::npos) << why;
  std::ofstream(path) << "not a dump\n";
  EXPECT_FALSE(humanav::grid::read_height_dump(path, &why));
  EXPECT_NE(why.find("not a heightmap dump"), std::string::npos) << why;
}

TEST(HeightmapFarFloor, FloorBeyondTheRangeIsLeftOutObstaclesAndNearFloorStay) {
  // A raised view's points from a torso at (1, 0) over a sole at z 0.01: near floor, far floor,
  // a far box top, and far floor of the second (newer) view.
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::vector<float> ranges;
  auto add = [&](float x, float y, float z) { cloud.push_back({x, y, z}), ranges.push_back(static_cast<float>(x)); };
  add(1.5f, 0.0f, 0.012f);    // 0.5 m: kept
  add(2.6f, 0.3f, -0.015f);   // 1.63 m, 2.5 cm under the sole: far floor, left out
  add(2.6f, 0.0f, 0.40f);     // 1.6 m, a box top: kept
  add(1.0f, 1.4f, 0.03f);     // newer view from here on (split 3): 1.4 m, far floor, left out
  add(1.0f, 1.2f, 0.0f);      // 1.2 m: kept
  hm::HeightmapOptions o;     // floor_max_range 1.3 m, floor_band 4 cm
  const auto k = hm::without_far_floor(cloud, ranges, 3, {1.0, 0.0}, 0.01, o);
  ASSERT_EQ(k.points.size(), 3u);
  EXPECT_EQ(k.far_floor, 2u);
  EXPECT_EQ(k.split, 2u) << "two of the older view's three points are kept";
  EXPECT_FLOAT_EQ(k.points[1].z, 0.40f);
  EXPECT_FLOAT_EQ(k.ranges[2], 1.0f);
  o.floor_max_range = 0;   // off: everything goes in
  EXPECT_EQ(hm::without_far_floor(cloud, ranges, 3, {1.0, 0.0}, 0.01, o).points.size(), cloud.size());
}
