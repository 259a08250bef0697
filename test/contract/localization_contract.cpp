// Contracts of map_server and localization (issue 5, thesis 4.1-4.2).
//   map_server: publishes the static OctoMap latched (a late reader gets it) from a .bt file made
//     by the simulator's exporter (humanav_scene_to_octomap, `./humanav sim octomap`) or from a
//     world's static part; a missing or foreign file ends it with a message naming the file.
//   localization with sim + map_server in two_level: waits for an initial pose, takes it from
//     localization/initial_pose, drops bad clouds (empty, NaN only, unknown frame, out-of-order
//     stamp) and bad initial poses with a logged reason while the filter keeps its state, and
//     while the robot walks publishes localization/pose (frame map, 6x6 covariance) within
//     0.2 m of sim/ground_truth (the test may read sim/*; the node does not) and the particles.
#include <humanav/contract/harness.hpp>
#include <humanav/msg/eigen.hpp>
#include <humanav/msg/octomap.hpp>
#include <humanav/process/subprocess.hpp>
#include <humanav/topics.hpp>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>

using namespace std::chrono_literals;
namespace contract = humanav::contract;
namespace msg = humanav::msg;
namespace topics = humanav::topics;

namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("humanav-loc-contract-" + std::to_string(getpid()) + "-" + name)).string();
}

std::string bin(const std::string& name) {
  const char* dir = std::getenv("HUMANAV_BIN_DIR");
  return (std::filesystem::path(dir ? dir : "build/bin") / name).string();
}

bool occupied(const octomap::OcTree& tree, double x, double y, double z) {
  const auto* node = tree.search(x, y, z);
  return node && tree.isNodeOccupied(node);
}

msg::Owned<humanav_msg_PointCloud> cloud(int64_t stamp, const char* frame, std::vector<float> xyz, uint32_t width) {
  msg::Owned<humanav_msg_PointCloud> c;
  c->header.stamp_ns = stamp;
  msg::assign(c->header.frame_id, frame);
  c->width = width;
  c->height = width ? static_cast<uint32_t>(xyz.size() / 3 / width) : 0;
  msg::assign(c->xyz, std::span<const float>(xyz));
  return c;
}

}  // namespace

TEST(MapServerContract, PublishesTheExportedBtFileLatched) {
  const std::string bt = temp_path("two_level.bt");
  humanav::process::SpawnOptions spawn;
  spawn.argv = {bin("humanav_scene_to_octomap"), "two_level", "-o", bt, "--resolution", "0.05"};
  humanav::process::Subprocess exporter(spawn);
  const auto exported = exporter.wait(60s);
  ASSERT_TRUE(exported && exported->success()) << "humanav_scene_to_octomap failed";
  ASSERT_TRUE(std::filesystem::exists(bt));

  const int domain = contract::unique_domain();
  contract::Bus bus(domain);
  contract::ComponentUnderTest node("map_server", domain, "map_file: " + bt + "\n");
  ASSERT_TRUE(node.wait_for_log("published", 30s)) << node.output_text();
  // a reader joining after the publication still gets the map (transient local)
  auto reader = bus.reader(topics::map_static_octomap);
  auto m = bus.wait_for(*reader, [](const humanav_msg_OctoMap&) { return true; }, 10s);
  ASSERT_TRUE(m) << node.output_text();
  EXPECT_EQ(msg::view(m->data->header.frame_id), "map");
  const auto tree = msg::to_octree(*m->data);
  ASSERT_TRUE(tree);
  EXPECT_DOUBLE_EQ(tree->getResolution(), 0.05);
  EXPECT_TRUE(occupied(*tree, 3.0, 2.0, -0.02)) << "the lower floor";
  EXPECT_TRUE(occupied(*tree, 3.0, -0.05, 1.0)) << "the south wall";
  EXPECT_TRUE(occupied(*tree, 5.0, 2.0, 0.2)) << "the upper level";
  EXPECT_FALSE(occupied(*tree, 3.0, 2.0, 0.5)) << "air above the lower floor";
  EXPECT_TRUE(node.running());
  std::filesystem::remove(bt);
}

TEST(MapServerContract, RefusesAMissingOrForeignFileNamingIt) {
  const int domain = contract::unique_domain();
  const std::string missing = temp_path("missing.bt");
  {
    contract::ComponentUnderTest node("map_server", domain, "map_file: " + missing + "\n");
    const auto status = node.wait_exit(20s);
    ASSERT_TRUE(status) << node.output_text();
    EXPECT_NE(status->code, 0);
    EXPECT_NE(node.output_text().find(missing), std::string::npos) << node.output_text();
  }
  const std::string text = temp_path("notes.bt");
  std::ofstream(text) << "not a map\n";
  contract::ComponentUnderTest node("map_server", domain, "map_file: " + text + "\n");
  const auto status = node.wait_exit(20s);
  ASSERT_TRUE(status) << node.output_text();
  EXPECT_NE(status->code, 0);
  EXPECT_NE(node.output_text().find("not an OctoMap file"), std::string::npos) << node.output_text();
  std::filesystem::remove(text);
}

TEST(LocalizationContract, TracksTheWalkingSimulatedNaoAndDropsBadInput) {
  const int domain = contract::unique_domain();
  contract::Bus bus(domain);
  auto poses = bus.reader(topics::localization_pose, humanav::dds::reader_qos(msg::QosProfile::command, 256));
  auto particles = bus.reader(topics::localization_particles);
  auto truth = bus.reader(topics::sim_ground_truth, humanav::dds::reader_qos(msg::QosProfile::sensor, 512));
  auto initial = bus.writer(topics::localization_initial_pose);
  auto bad_clouds = bus.writer(topics::rgbd_points);
  auto walk = bus.writer(topics::control_walk);
  contract::ComponentUnderTest sim("sim", domain,
                                   "scene: two_level\nseed: 6\nrender_labels: false\n"
                                   "rates: {top_camera_hz: 0, rgbd_hz: 6, ground_truth_hz: 50}\n");
  contract::ComponentUnderTest map_server("map_server", domain, "scene: two_level\n");
  contract::ComponentUnderTest node("localization", domain, "log_period_s: 1\n");

  // no initial pose yet: the node waits and says why
  ASSERT_TRUE(node.wait_for_log("static map:", 60s)) << node.output_text();
  ASSERT_TRUE(node.wait_for_log("no initial pose yet", 30s)) << node.output_text();
  EXPECT_FALSE(poses->take().size());

  // a bad initial pose is refused, then the true one from ground truth is taken
  auto start = bus.wait_for(*truth, [](const humanav_msg_GroundTruth&) { return true; }, 10s);
  ASSERT_TRUE(start);
  ASSERT_TRUE(initial.wait_for_readers(1, 10s));
  msg::Owned<humanav_msg_PoseEstimate> pose0;
  pose0->header.stamp_ns = start->data->header.stamp_ns;
  pose0->pose = start->data->torso;
  Eigen::Map<Eigen::Matrix<double, 6, 6, Eigen::RowMajor>> covariance(pose0->covariance);
  covariance.setZero();
  covariance.diagonal() << 0.05 * 0.05, 0.05 * 0.05, 1e-4, 1e-4, 1e-4, 0.05 * 0.05;
  msg::assign(pose0->header.frame_id, "odom");
  initial.write(*pose0);
  ASSERT_TRUE(node.wait_for_log("dropped a sample on localization/initial_pose: frame_id 'odom' is not 'map'", 10s)) << node.output_text();
  msg::assign(pose0->header.frame_id, "map");
  initial.write(*pose0);
  ASSERT_TRUE(node.wait_for_log("initial pose .* accepted", 10s)) << node.output_text();
  auto first = bus.wait_for(*poses, [](const humanav_msg_PoseEstimate&) { return true; }, 30s);
  ASSERT_TRUE(first) << node.output_text();

  // bad clouds, each dropped with its reason
  ASSERT_TRUE(bad_clouds.wait_for_readers(1, 10s));
  const int64_t now = first->data->header.stamp_ns;
  const std::vector<float> nan(3 * 64, std::nanf(""));
  std::vector<float> wall;
  for (int i = 0; i < 64; ++i) wall.insert(wall.end(), {0.01f * i, 0.0f, 1.5f});
  // rgbd/points keeps the last sample only (sensor QoS): one bad cloud at a time
  auto expect_dropped = [&](const msg::Owned<humanav_msg_PointCloud>& c, const std::string& reason) {
    bad_clouds.write(*c);
    EXPECT_TRUE(node.wait_for_log("dropped a sample on rgbd/points: " + reason, 10s)) << reason << "\n" << node.output_text();
  };
  expect_dropped(cloud(now + 1, "RgbdCamera_optical", {}, 0), "empty cloud");
  expect_dropped(cloud(now + 2, "RgbdCamera_optical", nan, 8), "no valid points");
  expect_dropped(cloud(now + 3, "kinect_link", wall, 8), "unknown frame_id 'kinect_link'");
  expect_dropped(cloud(1'000'000, "RgbdCamera_optical", wall, 8), "stamp .* out of order");   // long before the last update

  // walk forward and check every estimate against ground truth at its stamp
  ASSERT_TRUE(walk.wait_for_readers(1, 10s));
  humanav_msg_WalkCommand go{};
  go.id = 1;
  go.vx = 0.08;
  go.vtheta = 0.05;
  walk.write(go);
  std::map<int64_t, Eigen::Vector3d> true_positions;
  size_t estimates = 0;
  double max_error = 0, x_start = start->data->torso.position.x, x_end = x_start;
  std::optional<humanav::dds::Received<humanav_msg_PoseEstimate>> last_pose;
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (std::chrono::steady_clock::now() < deadline && x_end < x_start + 0.6) {
    for (auto& t : truth->take()) {
      true_positions[t.data->header.stamp_ns] = msg::to_eigen(t.data->torso.position);
      x_end = t.data->torso.position.x;
    }
    for (auto& p : poses->take()) {
      auto it = true_positions.lower_bound(p.data->header.stamp_ns - 10'000'000);
      if (it == true_positions.end() || std::abs(it->first - p.data->header.stamp_ns) > 20'000'000) continue;   // truth not here yet
      const Eigen::Vector3d e = msg::to_eigen(p.data->pose.position) - it->second;
      max_error = std::max(max_error, e.head<2>().norm());
      ++estimates;
      last_pose = std::move(p);
    }
    std::this_thread::sleep_for(20ms);
  }
  go.id = 2;
  go.vx = go.vtheta = 0;
  walk.write(go);
  std::printf("%zu estimates while walking %.2f m, max horizontal error %.3f m\n", estimates, x_end - x_start, max_error);
  EXPECT_GT(x_end, x_start + 0.3) << "the robot walked";
  EXPECT_GE(estimates, 10u) << node.output_text();
  EXPECT_LT(max_error, 0.2);
  ASSERT_TRUE(last_pose);
  EXPECT_EQ(msg::view(last_pose->data->header.frame_id), "map");
  const Eigen::Matrix<double, 6, 6, Eigen::RowMajor> c(last_pose->data->covariance);
  EXPECT_TRUE(c.isApprox(c.transpose(), 1e-9)) << c;
  using Matrix6d = Eigen::Matrix<double, 6, 6>;
  const double smallest_eigenvalue = Eigen::SelfAdjointEigenSolver<Matrix6d>(Matrix6d(c)).eigenvalues().minCoeff();
  EXPECT_GT(smallest_eigenvalue, -1e-12);
  EXPECT_GT(c(0, 0), 0.0);
  EXPECT_LT(std::sqrt(c(0, 0) + c(1, 1)), 0.2) << "the filter is confident while tracking";

  auto set = bus.wait_for(*particles, [](const humanav_msg_ParticleCloud&) { return true; }, 10s);
  ASSERT_TRUE(set);
  EXPECT_EQ(set->data->particles._length, 500u);
  EXPECT_EQ(msg::view(set->data->header.frame_id), "map");
  double weights = 0;
  for (const auto& p : msg::view(set->data->particles)) weights += p.weight;
  EXPECT_NEAR(weights, 1.0, 1e-6);
  EXPECT_TRUE(node.running());
  EXPECT_FALSE(node.wait_for_log("error|terminate", 1ms)) << node.output_text();
}
