// Contracts of planner2d, navigator (velocity and footstep mode) and mapping as black boxes over DDS: answers on plan/path,
// nav/status and control/walk, and the bad-input rules of issue 5 (malformed or impossible goals
// answered with a failed status and the reason, bad grids and clouds dropped with a log line while
// the component keeps running).
#include <humanav/contract/harness.hpp>
#include <humanav/geometry/se3.hpp>
#include <humanav/grid/grid2d.hpp>
#include <humanav/msg/eigen.hpp>
#include <humanav/msg/grid.hpp>
#include <humanav/msg/pcl.hpp>
#include <humanav/msg/plan.hpp>
#include <humanav/topics.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <thread>

using namespace std::chrono_literals;
namespace contract = humanav::contract;
namespace msg = humanav::msg;
namespace topics = humanav::topics;
using humanav::geometry::Pose2;

namespace {

/// A free 3 x 2 m room (2 cm cells) with a wall from the south edge at x = 1.5 up to y = 1.2.
humanav::grid::Grid2D room() {
  auto g = humanav::grid::Grid2D::covering({0, 0}, {3, 2}, 0.02, humanav::grid::kFree);
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      const auto c = g.center({x, y});
      const bool border = x == 0 || y == 0 || x == g.width - 1 || y == g.height - 1;
      if (border || (std::abs(c.x() - 1.5) < 0.05 && c.y() < 1.2)) g.at({x, y}) = humanav::grid::kOccupied;
    }
  return g;
}

void write_grid(humanav::dds::Writer<humanav_msg_OccupancyGrid>& w, const humanav::grid::Grid2D& g, int64_t stamp) {
  msg::Owned<humanav_msg_OccupancyGrid> m;
  m->header.stamp_ns = stamp;
  msg::assign(m->header.frame_id, "map");
  msg::to_grid_msg(g, *m);
  w.write(*m);
}

void write_pose(humanav::dds::Writer<humanav_msg_PoseEstimate>& w, const Pose2& p, int64_t stamp) {
  msg::Owned<humanav_msg_PoseEstimate> m;
  m->header.stamp_ns = stamp;
  msg::assign(m->header.frame_id, "map");
  m->pose = msg::to_pose_msg(humanav::geometry::to_pose3(p, 0.33));
  w.write(*m);
}

void write_goal(humanav::dds::Writer<humanav_msg_Goal>& w, uint32_t id, double x, double y, const char* frame = "map") {
  msg::Owned<humanav_msg_Goal> m;
  msg::assign(m->header.frame_id, frame);
  m->id = id;
  m->pose = msg::to_pose_msg(humanav::geometry::to_pose3(Pose2{x, y, 0}));
  m->position_tolerance = 0.1;
  m->yaw_tolerance = M_PI;
  w.write(*m);
}

}  // namespace

TEST(NavigationContract, PlannerAnswersEveryGoalAndDropsBadGrids) {
  const int domain = contract::unique_domain();
  contract::Bus bus(domain);
  auto paths = bus.reader(topics::plan_path);
  auto grid = bus.writer(topics::map_grid);
  auto pose = bus.writer(topics::localization_pose);
  auto goal = bus.writer(topics::nav_goal);
  contract::ComponentUnderTest node("planner2d", domain, "robot_radius: 0.15\npreferred_clearance: 0.2\n");
  ASSERT_TRUE(paths->wait_for_writers(1, 10s)) << node.output_text();
  ASSERT_TRUE(goal.wait_for_readers(1, 10s));

  // A malformed grid (cells do not match the size): dropped with a log line.
  msg::Owned<humanav_msg_OccupancyGrid> bad;
  msg::assign(bad->header.frame_id, "map");
  bad->resolution = 0.02;
  bad->width = 10;
  bad->height = 10;
  bad->origin.orientation.w = 1;
  grid.write(*bad);
  ASSERT_TRUE(node.wait_for_log("map/grid", 5s)) << node.output_text();

  write_grid(grid, room(), 1'000'000'000);
  write_pose(pose, {0.5, 0.5, 0}, 1'000'000'000);
  std::this_thread::sleep_for(300ms);
  auto answer = [&](uint32_t id) {
    return bus.wait_for(*paths, [id](const humanav_msg_Path2D& p) { return p.goal_id == id; }, 10s);
  };

  write_goal(goal, 1, 2.5, 0.5);   // behind the wall: around its northern end
  auto a = answer(1);
  ASSERT_TRUE(a) << node.output_text();
  EXPECT_EQ(a->data->result, humanav_msg_PLAN_FOUND) << msg::view(a->data->reason);
  double max_y = 0;
  for (const auto& p : msg::view(a->data->poses)) max_y = std::max(max_y, p.y);
  EXPECT_GT(max_y, 1.2 + 0.15);
  EXPECT_EQ(msg::view(a->data->header.frame_id), "map");

  write_goal(goal, 2, 1.5, 0.5);   // inside the wall
  a = answer(2);
  ASSERT_TRUE(a) << node.output_text();
  EXPECT_EQ(a->data->result, humanav_msg_PLAN_GOAL_REJECTED);
  EXPECT_NE(std::string(msg::view(a->data->reason)).find("inside an obstacle"), std::string::npos);

  write_goal(goal, 3, 7.0, 0.5);   // off the map
  a = answer(3);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->data->result, humanav_msg_PLAN_GOAL_REJECTED);
  EXPECT_NE(std::string(msg::view(a->data->reason)).find("off the map"), std::string::npos);

  write_goal(goal, 4, 2.5, 0.5, "odom");   // wrong frame
  a = answer(4);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->data->result, humanav_msg_PLAN_GOAL_REJECTED);
  EXPECT_NE(std::string(msg::view(a->data->reason)).find("odom"), std::string::npos);
  EXPECT_TRUE(node.running());
  EXPECT_TRUE(node.stop().success()) << node.output_text();
}

TEST(NavigationContract, NavigatorFollowsAPathAndFailsBadGoals) {
  const int domain = contract::unique_domain();
  contract::Bus bus(domain);
  auto status = bus.reader(topics::nav_status);
  auto walk = bus.reader(topics::control_walk);
  auto goal = bus.writer(topics::nav_goal);
  auto path = bus.writer(topics::plan_path);
  auto estimate = bus.writer(topics::localization_pose);
  auto odometry = bus.writer(topics::odometry);
  contract::ComponentUnderTest node("navigator", domain);
  ASSERT_TRUE(status->wait_for_writers(1, 10s)) << node.output_text();
  ASSERT_TRUE(goal.wait_for_readers(1, 10s));
  ASSERT_TRUE(odometry.wait_for_readers(1, 10s));

  // Until the answer comes: a reader can see the navigator's status writer before that writer
  // has matched the reader, and a volatile sample written in between is not delivered.
  std::optional<humanav::dds::Received<humanav_msg_NavigationStatus>> s;
  for (int attempt = 0; attempt < 5 && !s; ++attempt) {
    write_goal(goal, 1, 1.0, 0.0, "odom");
    s = bus.wait_for(*status, [](const humanav_msg_NavigationStatus& m) {
      return m.goal_id == 1 && m.state == humanav_msg_NAV_FAILED;
    }, 2s);
  }
  ASSERT_TRUE(s) << node.output_text();
  EXPECT_NE(std::string(msg::view(s->data->reason)).find("odom"), std::string::npos);

  // A valid goal, the estimate, odometry at 50 Hz and the planner's path: walking commands.
  write_goal(goal, 2, 1.0, 0.0);
  ASSERT_TRUE(bus.wait_for(*status, [](const humanav_msg_NavigationStatus& m) {
    return m.goal_id == 2 && m.state == humanav_msg_NAV_PLANNING;
  }, 10s)) << node.output_text();
  write_pose(estimate, {0, 0, 0}, 10'000'000);
  msg::Owned<humanav_msg_Path2D> p;
  msg::assign(p->header.frame_id, "map");
  p->goal_id = 2;
  p->result = humanav_msg_PLAN_FOUND;
  std::vector<Pose2> poses;
  for (double x = 0; x <= 1.0001; x += 0.05) poses.push_back({x, 0, 0});
  msg::assign_path(*p, poses);
  path.write(*p);
  ASSERT_TRUE(bus.wait_for(*status, [](const humanav_msg_NavigationStatus& m) {
    return m.goal_id == 2 && m.state == humanav_msg_NAV_EXECUTING;
  }, 10s)) << node.output_text();
  double max_vx = 0;
  for (int i = 1; i <= 60; ++i) {
    const int64_t stamp = 10'000'000 + i * 20'000'000LL;
    msg::Owned<humanav_msg_Odometry> o;
    o->header.stamp_ns = stamp;
    msg::assign(o->header.frame_id, "odom");
    o->pose = msg::to_pose_msg(humanav::geometry::to_pose3(Pose2{0, 0, 0}, 0.33));
    o->stance_foot_pose.orientation.w = 1;
    odometry.write(*o);
    if (i % 10 == 0) write_pose(estimate, {0, 0, 0}, stamp);
    std::this_thread::sleep_for(5ms);
    for (auto& w : walk->take()) max_vx = std::max(max_vx, w.data->vx);
  }
  for (auto& w : bus.collect(*walk, 300ms)) max_vx = std::max(max_vx, w.data->vx);
  EXPECT_GT(max_vx, 0.0) << node.output_text();
  EXPECT_LE(max_vx, 0.1);
  EXPECT_TRUE(node.stop().success()) << node.output_text();
}

TEST(NavigationContract, MappingDropsBadCloudsAndKeepsRunning) {
  const int domain = contract::unique_domain();
  contract::Bus bus(domain);
  auto cloud = bus.writer(topics::rgbd_points);
  auto health = bus.reader(topics::system_health);
  contract::ComponentUnderTest node("mapping", domain, "extent: [0, 0, 3, 2]\n");
  ASSERT_TRUE(cloud.wait_for_readers(1, 10s)) << node.output_text();

  auto send = [&](const pcl::PointCloud<pcl::PointXYZ>& c, const char* frame, int64_t stamp) {
    msg::Owned<humanav_msg_PointCloud> m;
    msg::to_cloud_msg(c, *m);
    m->header.stamp_ns = stamp;
    msg::assign(m->header.frame_id, frame);
    cloud.write(*m);
  };
  pcl::PointCloud<pcl::PointXYZ> nan_cloud(4, 4);
  const float q = std::numeric_limits<float>::quiet_NaN();
  for (auto& p : nan_cloud.points) p = pcl::PointXYZ(q, q, q);
  nan_cloud.is_dense = false;
  pcl::PointCloud<pcl::PointXYZ> ok(2, 1);
  ok.points = {pcl::PointXYZ(0, 0, 1), pcl::PointXYZ(0.1f, 0, 1)};
  // rgbd/points is best effort: a sample written while discovery settles may be lost, so each
  // is sent until the node names the reason.
  auto send_until = [&](const pcl::PointCloud<pcl::PointXYZ>& c, const char* frame, int64_t stamp, const std::string& why) {
    for (int i = 0; i < 25; ++i) {
      send(c, frame, stamp);
      if (node.wait_for_log(why, 200ms)) return true;
    }
    return false;
  };
  EXPECT_TRUE(send_until(nan_cloud, "RgbdCamera_optical", 1'000'000'000, "no finite point")) << node.output_text();
  EXPECT_TRUE(send_until(ok, "no_such_link", 2'000'000'000, "not a link of the robot")) << node.output_text();
  send(ok, "RgbdCamera_optical", 3'000'000'000);
  std::this_thread::sleep_for(200ms);
  EXPECT_TRUE(send_until(ok, "RgbdCamera_optical", 2'500'000'000, "not newer")) << node.output_text();
  auto h = bus.wait_for(*health, [](const humanav_msg_Health& m) {
    return msg::view(m.component) == "mapping" && m.state == humanav_msg_HEALTH_OK && m.samples_rejected >= 3;
  }, 5s);
  EXPECT_TRUE(h) << node.output_text();
  EXPECT_TRUE(node.running());
  EXPECT_TRUE(node.stop().success()) << node.output_text();
}

namespace {

void write_odometry(humanav::dds::Writer<humanav_msg_Odometry>& w, int64_t stamp, const Pose2& stance_sole) {
  msg::Owned<humanav_msg_Odometry> o;
  o->header.stamp_ns = stamp;
  msg::assign(o->header.frame_id, "odom");
  o->pose = msg::to_pose_msg(humanav::geometry::to_pose3(Pose2{stance_sole.x, stance_sole.y + 0.0475, stance_sole.theta}, 0.33));
  o->stance_foot = humanav_msg_FOOT_RIGHT;
  o->stance_foot_pose = msg::to_pose_msg(humanav::geometry::to_pose3(stance_sole));
  w.write(*o);
}

}  // namespace

// Thesis 5.5 over DDS: the navigator in footstep mode looks left and right before it asks for a
// plan, asks plan/footstep_goal, executes two footsteps of the plan on control/footsteps, and
// refuses a goal in the wrong frame with the reason.
TEST(NavigationContract, FootstepNavigatorLooksAsksAndSteps) {
  const int domain = contract::unique_domain();
  contract::Bus bus(domain);
  auto status = bus.reader(topics::nav_status);
  auto head = bus.reader(topics::control_joint_trajectory);
  auto requests = bus.reader(topics::plan_footstep_goal);
  auto steps = bus.reader(topics::control_footsteps);
  auto goal = bus.writer(topics::nav_goal);
  auto odometry = bus.writer(topics::odometry);
  auto plans = bus.writer(topics::plan_footsteps);
  contract::ComponentUnderTest node("navigator", domain, "control: footsteps\nfootsteps: {update_timeout_s: 0.5}\n");
  ASSERT_TRUE(status->wait_for_writers(1, 10s)) << node.output_text();
  ASSERT_TRUE(goal.wait_for_readers(1, 10s));
  ASSERT_TRUE(odometry.wait_for_readers(1, 10s));
  int64_t stamp = 1'000'000'000;
  auto tick = [&](double seconds) {   // odometry at 50 Hz: the navigator's clock
    for (int i = 0; i < static_cast<int>(seconds * 50); ++i) {
      stamp += 20'000'000;
      write_odometry(odometry, stamp, {0, -0.0475, 0});
      std::this_thread::sleep_for(2ms);
    }
  };
  tick(0.2);

  // Status also goes out once a second (sim time): odometry between the polls, so that a status
  // written before the navigator's writer matched this reader comes again.
  auto wait_status = [&](auto pred) {
    std::optional<humanav::dds::Received<humanav_msg_NavigationStatus>> got;
    for (int i = 0; i < 40 && !got; ++i) {
      tick(0.1);
      got = bus.wait_for(*status, pred, 200ms);
    }
    return got;
  };
  write_goal(goal, 1, 1.0, 0.0, "map");   // the heightmap's frame is odom
  auto refused = wait_status([](const humanav_msg_NavigationStatus& m) { return m.goal_id == 1 && m.state == humanav_msg_NAV_FAILED; });
  ASSERT_TRUE(refused) << node.output_text();
  EXPECT_NE(std::string(msg::view(refused->data->reason)).find("'odom'"), std::string::npos);

  write_goal(goal, 2, 0.4, 0.0, "odom");
  ASSERT_TRUE(wait_status([](const humanav_msg_NavigationStatus& m) { return m.goal_id == 2 && m.state == humanav_msg_NAV_PLANNING; }))
      << node.output_text();
  tick(5.0);   // the views (about 4 s), then no depth_odometry answer within 0.5 s: it goes on
  std::vector<double> yaws;
  for (auto& h : head->take())
    if (h.data->points._length == 1) yaws.push_back(h.data->points._buffer[0].positions._buffer[0]);
  ASSERT_GE(yaws.size(), 2u) << node.output_text();
  EXPECT_NEAR(yaws[0], 17 * M_PI / 180, 1e-9);
  EXPECT_NEAR(yaws[1], -17 * M_PI / 180, 1e-9);
  auto request = bus.wait_for(*requests, [](const humanav_msg_Goal&) { return true; }, 5s);
  ASSERT_TRUE(request) << node.output_text();
  EXPECT_EQ(std::string(msg::view(request->data->header.frame_id)), "odom");

  // A found plan of three planar steps: the first two go out as one command.
  msg::Owned<humanav_msg_FootstepPlan> plan;
  msg::assign(plan->header.frame_id, "odom");
  plan->goal_id = request->data->id;
  plan->epsilon = 1.0;
  auto dst = msg::resize(plan->steps, 3);
  for (int i = 0; i < 3; ++i) {
    dst[i].foot = i % 2 ? humanav_msg_FOOT_RIGHT : humanav_msg_FOOT_LEFT;
    dst[i].pose = msg::to_msg(Pose2{0.06 * (i + 1), i % 2 ? -0.0475 : 0.0475, 0});
    dst[i].action = humanav_msg_STEP_PLANAR;
  }
  plans.write(*plan);
  auto command = bus.wait_for(*steps, [](const humanav_msg_FootstepCommand&) { return true; }, 5s);
  ASSERT_TRUE(command) << node.output_text();
  ASSERT_EQ(command->data->steps._length, 2u);
  EXPECT_EQ(command->data->steps._buffer[0].swing_foot, humanav_msg_FOOT_LEFT);
  EXPECT_NEAR(command->data->steps._buffer[0].displacement.x, 0.06, 1e-6);
  EXPECT_NEAR(command->data->steps._buffer[0].displacement.y, 0.095, 1e-6);
  EXPECT_TRUE(node.stop().success()) << node.output_text();
}
