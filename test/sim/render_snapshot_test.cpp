// The snapshot core: four PNGs of a scene with the robot standing at its start.

#include "snapshot.hpp"

#include <humanav/robot/robot_model.hpp>
#include <humanav/sim/scene.hpp>

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <filesystem>

namespace {

using namespace humanav;

TEST(Snapshot, StandingRobotHasItsSolesOnTheFloor) {
  const sim::Scene scene = sim::load_scene(sim::world_path("two_level"));
  const robot::RobotModel nao = robot::RobotModel::nao();
  const auto poses = sim::standing_at_start(scene, nao);
  EXPECT_NEAR(poses[nao.link_index("l_sole")].translation().z(), 0.0, 1e-6);
  EXPECT_NEAR(poses[nao.link_index("r_sole")].translation().z(), 0.0, 1e-6);
  // Knees bent as the walking engine stands: lower than the straight-legged 0.333 m.
  const double torso_z = poses[nao.root_link()].translation().z();
  EXPECT_GT(torso_z, 0.28);
  EXPECT_LT(torso_z, 0.333);
  EXPECT_NEAR(poses[nao.root_link()].translation().x(), scene.robot.pose.x, 1e-6);
  const sim::Scene stage = sim::load_scene(sim::world_path("calibration_stage"));
  EXPECT_NEAR(sim::standing_at_start(stage, nao)[nao.root_link()].translation().z(), stage.robot.fixed_base_height, 1e-6);
}

TEST(Snapshot, WritesTheFourImages) {
  const sim::Scene scene = sim::load_scene(sim::world_path("clutter_course"));
  const robot::RobotModel nao = robot::RobotModel::nao();
  sim::SnapshotOptions options;
  options.directory = (std::filesystem::temp_directory_path() / "humanav_snapshot_test").string();
  options.top_view_max_pixels = 300;
  const auto files = sim::write_snapshots(scene, nao, sim::standing_at_start(scene, nao), options);
  ASSERT_EQ(files.size(), 4u);
  const std::vector<std::pair<int, int>> sizes{{640, 480}, {320, 240}, {640, 480}, {300, 0}};
  for (size_t i = 0; i < files.size(); ++i) {
    const cv::Mat img = cv::imread(files[i]);
    ASSERT_FALSE(img.empty()) << files[i];
    EXPECT_EQ(img.cols, sizes[i].first) << files[i];
    if (sizes[i].second) {
      EXPECT_EQ(img.rows, sizes[i].second) << files[i];
    }
  }
}

}  // namespace
