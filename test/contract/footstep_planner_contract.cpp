// Contract of footstep_planner: given map/heightmap, the robot pose (localization/pose) and a
// goal on plan/footstep_goal it publishes plan/footsteps (footsteps from the robot to the goal,
// a step-over for a bar in the way); bad goals and heightmaps get a clear log line, bad goals an
// empty plan, and the node stays available.
#include <humanav/contract/harness.hpp>
#include <humanav/grid/height_grid.hpp>
#include <humanav/msg/heightmap.hpp>
#include <humanav/topics.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

using namespace std::chrono_literals;
namespace contract = humanav::contract;
namespace msg = humanav::msg;
namespace topics = humanav::topics;

namespace {

msg::Owned<humanav_msg_Heightmap> heightmap_with_bar(float bar_height) {
  auto g = humanav::grid::HeightGrid::unknown(0.004, 0, 0, 350, 250);   // 1.4 x 1.0 m
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      const double cx = g.center_x(x);
      g.heights[g.index(x, y)] = std::abs(cx - 0.7) <= 0.02 ? bar_height : 0.0f;
      g.variances[g.index(x, y)] = 1e-6f;
    }
  msg::Owned<humanav_msg_Heightmap> m;
  msg::to_heightmap_msg(g, *m);
  msg::assign(m->header.frame_id, "map");
  m->header.stamp_ns = 1'000'000'000;
  return m;
}

msg::Owned<humanav_msg_Goal> goal(uint32_t id, double x, double y) {
  msg::Owned<humanav_msg_Goal> g;
  msg::assign(g->header.frame_id, "map");
  g->header.stamp_ns = 1'000'000'000;
  g->id = id;
  g->pose.position = {x, y, 0};
  g->pose.orientation = {0, 0, 0, 1};
  g->position_tolerance = 0.05;
  g->yaw_tolerance = 0.35;
  return g;
}

}  // namespace

TEST(FootstepPlannerContract, PlansOverABarAndSurvivesBadInput) {
  const int domain = contract::unique_domain();
  contract::Bus bus(domain);
  auto plans = bus.reader(topics::plan_footsteps);
  auto maps = bus.writer(topics::map_heightmap);
  auto goals = bus.writer(topics::plan_footstep_goal);
  auto poses = bus.writer(topics::localization_pose);
  const std::string dump_dir = ::testing::TempDir() + "fsp_failures_" + std::to_string(domain);
  std::filesystem::create_directories(dump_dir);
  contract::ComponentUnderTest node("footstep_planner", domain, "time_limit: 1.0\nfailure_dump_dir: " + dump_dir + "\n");
  ASSERT_TRUE(node.wait_for_log("inverse heightmaps", 120s)) << node.output_text();
  ASSERT_TRUE(goals.wait_for_readers(1, 10s) && maps.wait_for_readers(1, 10s) && poses.wait_for_readers(1, 10s));

  maps.write(*heightmap_with_bar(0.05f));
  msg::Owned<humanav_msg_PoseEstimate> pose;
  msg::assign(pose->header.frame_id, "map");
  pose->header.stamp_ns = 1'000'000'000;
  pose->pose.position = {0.35, 0.5, 0.31};
  pose->pose.orientation = {0, 0, 0, 1};
  poses.write(*pose);
  std::this_thread::sleep_for(300ms);
  goals.write(*goal(7, 1.05, 0.5));
  auto plan = bus.wait_for(*plans, [](const humanav_msg_FootstepPlan& p) { return p.goal_id == 7; }, 30s);
  ASSERT_TRUE(plan) << node.output_text();
  ASSERT_GT(plan->data->steps._length, 4u) << node.output_text();
  bool over = false;
  for (const auto& s : msg::view(plan->data->steps)) over |= s.action == humanav_msg_STEP_OVER;
  EXPECT_TRUE(over);
  const auto& last = plan->data->steps._buffer[plan->data->steps._length - 1];
  EXPECT_NEAR(last.pose.x, 1.05, 0.15);
  EXPECT_GT(plan->data->epsilon, 0.99);

  // a goal with a NaN pose: rejected, an empty plan, the node keeps running
  auto bad = goal(8, std::nan(""), 0.5);
  goals.write(*bad);
  auto empty = bus.wait_for(*plans, [](const humanav_msg_FootstepPlan& p) { return p.goal_id == 8; }, 10s);
  ASSERT_TRUE(empty) << node.output_text();
  EXPECT_EQ(empty->data->steps._length, 0u);
  EXPECT_TRUE(node.wait_for_log("goal rejected", 5s)) << node.output_text();

  // a goal behind a 20 cm wall nothing crosses: failure with the reason
  auto tall = heightmap_with_bar(0.20f);
  maps.write(*tall);
  goals.write(*goal(9, 1.05, 0.5));
  auto unreachable = bus.wait_for(*plans, [](const humanav_msg_FootstepPlan& p) { return p.goal_id == 9; }, 10s);
  ASSERT_TRUE(unreachable) << node.output_text();
  EXPECT_EQ(unreachable->data->steps._length, 0u);
  EXPECT_TRUE(node.wait_for_log("unreachable", 5s)) << node.output_text();
  // ... written down for humanav_fsp_plan_on_dump: the map it planned on and the problem
  EXPECT_TRUE(node.wait_for_log("footstep_goal_9_problem.txt", 5s)) << node.output_text();
  const auto dumped = humanav::grid::read_height_dump(dump_dir + "/footstep_goal_9_map.bin");
  ASSERT_TRUE(dumped);
  EXPECT_NEAR(*dumped->height_at(0.7, 0.5), 0.20, 1e-6);   // the bar
  EXPECT_NEAR(*dumped->height_at(1.05, 0.5), 0.0, 1e-6);
  std::ifstream problem(dump_dir + "/footstep_goal_9_problem.txt");
  const std::string text((std::istreambuf_iterator<char>(problem)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("goal 1.05 0.5 0"), std::string::npos) << text;
  EXPECT_NE(text.find("time_limit 1\n"), std::string::npos) << text;

  // a heightmap of the wrong size is dropped with a log line
  auto broken = heightmap_with_bar(0.05f);
  broken->heights._length = 10;
  maps.write(*broken);
  EXPECT_TRUE(node.wait_for_log("dropped a sample on map/heightmap", 10s)) << node.output_text();
  EXPECT_TRUE(node.running());
  const auto status = node.stop();
  EXPECT_TRUE(status.success()) << status.describe() << node.output_text();
}
