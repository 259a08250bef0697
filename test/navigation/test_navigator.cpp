// The navigator's state machine and the pure pursuit controller: goal, plan, follow, replan,
// stop at the goal, failures (rejected goals, no path for too long, lost localization, falls).
#include <humanav/navigator/navigator.hpp>
#include <humanav/navigator/pure_pursuit.hpp>

#include <gtest/gtest.h>

#include <cmath>

namespace {

using namespace humanav;
using navigator::Navigator;
using navigator::NavState;
using navigator::PlanOutcome;

constexpr int64_t kMs = 1'000'000;

std::vector<geometry::Pose2> straight(double x0, double x1, double y = 0) {
  std::vector<geometry::Pose2> p;
  for (double x = x0; x <= x1 + 1e-9; x += 0.05) p.push_back({x, y, 0});
  return p;
}

navigator::GoalSpec goal(uint32_t id, double x, double y) {
  navigator::GoalSpec g;
  g.id = id;
  g.pose = {x, y, 0};
  g.position_tolerance = 0.1;
  return g;
}

Navigator make() {
  return Navigator(navigator::NavigatorOptions{}, std::make_unique<navigator::PurePursuitController>());
}

/// Integrates the commands of `nav` (perfect walking) for `seconds` from `pose`, 50 Hz poses.
geometry::Pose2 drive(Navigator& nav, geometry::Pose2 pose, int64_t& t, double seconds, navigator::Velocity* last = nullptr) {
  navigator::Velocity v;
  for (int i = 0; i < static_cast<int>(seconds * 50); ++i) {
    t += 20 * kMs;
    const auto out = nav.on_pose(t, pose, t);
    if (out.control.velocity) v = *out.control.velocity;
    pose.x += 0.02 * (v.vx * std::cos(pose.theta) - v.vy * std::sin(pose.theta));
    pose.y += 0.02 * (v.vx * std::sin(pose.theta) + v.vy * std::cos(pose.theta));
    pose.theta += 0.02 * v.vtheta;
    if (nav.status().state == NavState::succeeded || nav.status().state == NavState::failed) break;
  }
  if (last) *last = v;
  return pose;
}

TEST(Navigator, GoalPlanExecuteAndStopAtTheGoal) {
  auto nav = make();
  auto out = nav.on_goal(goal(1, 1.0, 0.0));
  ASSERT_TRUE(out.status);
  EXPECT_EQ(out.status->state, NavState::planning);
  int64_t t = 0;
  EXPECT_FALSE(nav.on_pose(t, {0, 0, 0}, t).control.velocity);   // no path yet: no commands
  out = nav.on_plan(1, PlanOutcome::found, straight(0, 1), "");
  EXPECT_EQ(out.status->state, NavState::executing);
  navigator::Velocity last;
  const auto end = drive(nav, {0, 0, 0}, t, 30, &last);
  EXPECT_EQ(nav.status().state, NavState::succeeded);
  EXPECT_LT(std::hypot(end.x - 1.0, end.y), 0.1);
  EXPECT_TRUE(last.is_stop());   // the last command stops the walk
  EXPECT_LT(t, 15'000 * kMs);    // ~1 m at <= 0.1 m/s
}

TEST(Navigator, SpeedLimitsAndTurningInPlace) {
  navigator::PurePursuitController c;
  c.follow(straight(0, 1), goal(1, 1, 0));
  auto out = c.step(0, {0, 0, M_PI / 2});   // facing away to the left: turn right on the spot
  ASSERT_TRUE(out.velocity);
  EXPECT_EQ(out.velocity->vx, 0);
  EXPECT_LT(out.velocity->vtheta, 0);
  EXPECT_TRUE(c.turning_in_place());
  out = c.step(0, {0, 0, 0});
  EXPECT_GT(out.velocity->vx, 0);
  EXPECT_LE(out.velocity->vx, 0.1);
  EXPECT_LE(std::abs(out.velocity->vtheta), 0.4);
}

TEST(Navigator, FollowsEachNewPathAndCountsReplans) {
  auto nav = make();
  nav.on_goal(goal(1, 2.0, 0.0));
  nav.on_plan(1, PlanOutcome::found, straight(0, 2), "");
  int64_t t = 0;
  auto pose = drive(nav, {0, 0, 0}, t, 5);
  // The planner found the old path blocked and sends a detour north.
  std::vector<geometry::Pose2> detour = {{pose.x, pose.y, 0}, {1.0, 0.5, 0}, {1.5, 0.5, 0}, {2.0, 0.0, 0}};
  auto out = nav.on_plan(1, PlanOutcome::found, detour, "");
  EXPECT_EQ(out.status->state, NavState::executing);
  EXPECT_EQ(nav.status().replans, 1u);
  double max_y = 0;
  for (int i = 0; i < 40 && nav.status().state == NavState::executing; ++i) {
    pose = drive(nav, pose, t, 1);
    max_y = std::max(max_y, pose.y);
  }
  EXPECT_EQ(nav.status().state, NavState::succeeded);
  EXPECT_GT(max_y, 0.3);   // it took the detour
}

TEST(Navigator, PlansForOtherGoalsAreIgnored) {
  auto nav = make();
  nav.on_goal(goal(2, 1.0, 0.0));
  auto out = nav.on_plan(1, PlanOutcome::found, straight(0, 1), "");
  EXPECT_FALSE(out.status);
  EXPECT_EQ(nav.status().state, NavState::planning);
}

TEST(Navigator, APlanArrivingBeforeItsGoalIsUsed) {
  auto nav = make();
  EXPECT_FALSE(nav.on_plan(1, PlanOutcome::goal_rejected, {}, "goal (9.00, 0.00) is off the map").status);
  auto out = nav.on_goal(goal(1, 9.0, 0.0));
  ASSERT_TRUE(out.status);
  EXPECT_EQ(out.status->state, NavState::failed);
  EXPECT_NE(out.status->reason.find("off the map"), std::string::npos);
  nav.on_plan(2, PlanOutcome::found, straight(0, 1), "");
  out = nav.on_goal(goal(2, 1.0, 0.0));
  EXPECT_EQ(out.status->state, NavState::executing);
}

TEST(Navigator, NoPathStopsAndWaitsThenFails) {
  auto nav = make();
  nav.on_goal(goal(1, 2.0, 0.0));
  nav.on_plan(1, PlanOutcome::found, straight(0, 2), "");
  int64_t t = 0;
  auto pose = drive(nav, {0, 0, 0}, t, 3);
  auto out = nav.on_plan(1, PlanOutcome::no_path, {}, "no collision-free path to the goal");
  ASSERT_TRUE(out.control.velocity);
  EXPECT_TRUE(out.control.velocity->is_stop());
  EXPECT_EQ(nav.status().state, NavState::replanning);
  // A path appears again within the timeout: it continues.
  t += 10'000 * kMs;
  nav.on_pose(t, pose, t);
  EXPECT_EQ(nav.status().state, NavState::replanning);
  nav.on_plan(1, PlanOutcome::found, straight(pose.x, 2), "");
  EXPECT_EQ(nav.status().state, NavState::executing);
  nav.on_plan(1, PlanOutcome::no_path, {}, "blocked");
  t += navigator::NavigatorOptions{}.blocked_timeout_ns + 1;
  out = nav.on_pose(t, pose, t);
  ASSERT_TRUE(out.status);
  EXPECT_EQ(out.status->state, NavState::failed);
  EXPECT_NE(out.status->reason.find("no path"), std::string::npos);
}

TEST(Navigator, RejectedAndInvalidGoalsFail) {
  auto nav = make();
  auto out = nav.on_goal(goal(1, 1, 0), "goal frame 'odom' is not 'map'");
  EXPECT_EQ(out.status->state, NavState::failed);
  EXPECT_NE(out.status->reason.find("odom"), std::string::npos);
  nav.on_goal(goal(2, 1, 0));
  out = nav.on_plan(2, PlanOutcome::goal_rejected, {}, "goal (1.00, 0.00) is inside an obstacle");
  ASSERT_TRUE(out.status);
  EXPECT_EQ(out.status->state, NavState::failed);
  EXPECT_NE(out.status->reason.find("inside an obstacle"), std::string::npos);
}

TEST(Navigator, PlannerSilenceFails) {
  auto nav = make();
  nav.on_goal(goal(1, 1, 0));
  nav.on_pose(0, {0, 0, 0}, 0);
  const auto out = nav.on_pose(navigator::NavigatorOptions{}.plan_timeout_ns + 1, {0, 0, 0}, 0);
  ASSERT_TRUE(out.status);
  EXPECT_EQ(out.status->state, NavState::failed);
}

TEST(Navigator, StaleLocalizationStopsUntilEstimatesReturn) {
  auto nav = make();
  nav.on_goal(goal(1, 2, 0));
  nav.on_plan(1, PlanOutcome::found, straight(0, 2), "");
  auto out = nav.on_pose(0, {0, 0, 0}, 0);
  ASSERT_TRUE(out.control.velocity);
  EXPECT_GT(out.control.velocity->vx, 0);
  out = nav.on_pose(2'000 * kMs, {0.1, 0, 0}, 0);   // newest estimate 2 s old
  ASSERT_TRUE(out.control.velocity);
  EXPECT_TRUE(out.control.velocity->is_stop());
  out = nav.on_pose(2'300 * kMs, {0.1, 0, 0}, 0);
  EXPECT_FALSE(out.control.velocity);   // stays stopped, no command spam
  out = nav.on_pose(2'600 * kMs, {0.1, 0, 0}, 2'500 * kMs);
  ASSERT_TRUE(out.control.velocity);
  EXPECT_GT(out.control.velocity->vx, 0);
  EXPECT_EQ(nav.status().state, NavState::executing);
}

TEST(Navigator, AFallEndsTheRunAndANewGoalReplacesTheOld) {
  auto nav = make();
  nav.on_goal(goal(1, 2, 0));
  nav.on_plan(1, PlanOutcome::found, straight(0, 2), "");
  auto out = nav.on_goal(goal(2, 0, 1));
  ASSERT_TRUE(out.control.velocity);
  EXPECT_TRUE(out.control.velocity->is_stop());
  EXPECT_EQ(nav.status().goal_id, 2u);
  EXPECT_EQ(nav.status().state, NavState::planning);
  out = nav.on_walk_failure("the robot fell");
  EXPECT_EQ(out.status->state, NavState::failed);
  EXPECT_NE(out.status->reason.find("fell"), std::string::npos);
}

TEST(Navigator, TurnsToTheGoalHeadingWhenAsked) {
  auto nav = make();
  auto g = goal(1, 0.5, 0);
  g.pose.theta = M_PI / 2;
  g.yaw_tolerance = 0.1;
  nav.on_goal(g);
  nav.on_plan(1, PlanOutcome::found, straight(0, 0.5), "");
  int64_t t = 0;
  const auto end = drive(nav, {0, 0, 0}, t, 40);
  EXPECT_EQ(nav.status().state, NavState::succeeded);
  EXPECT_NEAR(end.theta, M_PI / 2, 0.12);
}

TEST(Navigator, OptionsAreValidated) {
  navigator::PurePursuitOptions o;
  o.min_speed = 0.5;
  EXPECT_FALSE(navigator::validate(o).empty());
  navigator::NavigatorOptions n;
  n.plan_timeout_ns = 0;
  EXPECT_FALSE(navigator::validate(n).empty());
}

}  // namespace
