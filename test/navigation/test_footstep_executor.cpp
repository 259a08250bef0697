// FootstepExecutor (thesis 5.5) against a scripted robot: views before planning, chunks of two
// steps (a T-step alone, a special action after a stop), slip correction of each chunk's first step, replanning on invalidation and deviation,
// replanning from the feet as they stand, the views turned toward unknown terrain, failures with reasons.
#include <humanav/navigator/footstep_executor.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

namespace nav = humanav::navigator;
using humanav::geometry::Pose2;
using nav::Foot;

namespace {

constexpr int64_t kMs = 1'000'000;

/// A robot that executes footstep commands exactly (plus an optional slip per step) and stands.
struct ScriptedRobot {
  nav::Feet feet{{0, 0.0475, 0}, {0, -0.0475, 0}, Foot::right};
  Pose2 slip{0, 0, 0};

  void execute(const nav::FootstepCommandOut& c) {
    for (const auto& s : c.steps) {
      const Pose2 stance = feet.sole(humanav::robot::other_foot(s.swing));
      Pose2 landed = humanav::geometry::compose(stance, s.displacement);
      landed.x += slip.x, landed.y += slip.y, landed.theta += slip.theta;
      (s.swing == Foot::left ? feet.left : feet.right) = landed;
      feet.stance = s.swing;
    }
  }
};

/// A straight plan of planar steps of `length` from feet side by side at the origin; the last
/// step closes the feet.
std::vector<nav::PlanStep> straight_plan(int steps, double length = 0.08) {
  std::vector<nav::PlanStep> plan;
  Foot f = Foot::left;
  for (int i = 0; i < steps; ++i) {
    nav::PlanStep s;
    s.foot = f;
    s.pose = {length * (i + 1), f == Foot::left ? 0.0475 : -0.0475, 0};
    plan.push_back(s);
    f = humanav::robot::other_foot(f);
  }
  plan.back().pose.x = plan[plan.size() - 2].pose.x;
  return plan;
}

/// A 2 x 2 m heightmap at 1 cm from (-1, -1): height(x, y) at each cell centre, NaN unknown.
std::shared_ptr<humanav::grid::HeightGrid> map_of(const std::function<float(double, double)>& height) {
  auto map = std::make_shared<humanav::grid::HeightGrid>(humanav::grid::HeightGrid::unknown(0.01, -1, -1, 200, 200));
  for (int y = 0; y < map->height; ++y)
    for (int x = 0; x < map->width; ++x) {
      const float h = height(map->center_x(x), map->center_y(y));
      if (std::isnan(h)) continue;
      map->heights[map->index(x, y)] = h;
      map->variances[map->index(x, y)] = 1e-4f;
    }
  return map;
}

/// Every stop's views at head_pitch (raised only beside tall obstacles, the default):
/// alternate_raised_views is tested on its own.
nav::FootstepExecutorOptions fixed_views() {
  nav::FootstepExecutorOptions o;
  o.alternate_raised_views = false;
  return o;
}

class Harness {
 public:
  explicit Harness(nav::FootstepExecutorOptions o = fixed_views()) : executor(o) { executor.on_feet(robot.feet); }

  /// The heightmap the executor has, and gets again after every stop's views.
  void set_map(std::shared_ptr<const humanav::grid::HeightGrid> m) {
    map = std::move(m);
    executor.on_heightmap(0, map);
  }

  /// A goal, the views before planning (6 s), then `plan` as the answer to its first request
  /// (its first chunk is sent, and executed by the next run).
  void plan_goal(const nav::GoalSpec& goal, const std::vector<nav::PlanStep>& plan) {
    handle(executor.on_goal(goal));
    run(6.0);
    handle(executor.on_plan(requests.at(0).id, plan));
  }

  /// Runs the clock for `seconds` in 10 ms ticks; answers walks, measurements and heightmaps.
  void run(double seconds) {
    for (int i = 0; i < static_cast<int>(seconds * 100); ++i) {
      now += 10 * kMs;
      handle(executor.tick(now));
      while (pending_walk && reject && reject(*pending_walk)) {
        const uint32_t id = pending_walk->id;
        pending_walk.reset();
        handle(executor.on_walk_status(id, nav::FootstepExecutor::Walk::rejected, 0, "step 1: not reachable by the legs"));
      }
      if (pending_walk) {
        robot.execute(*pending_walk);
        executor.on_feet(robot.feet);
        handle(executor.on_walk_status(pending_walk->id, nav::FootstepExecutor::Walk::done,
                                       static_cast<uint32_t>(pending_walk->steps.size()), ""));
        pending_walk.reset();
      }
      if (views == 2 && measure) {   // the second view of a stop: depth_odometry and the heightmap answer
        executor.on_measurement(now);
        executor.on_heightmap(now, map);
        views = 0;
      }
    }
  }

  void handle(const nav::ExecutorOutput& out) {
    if (out.status) statuses.push_back(*out.status);
    if (out.request) requests.push_back(*out.request);
    if (out.footsteps) commands.push_back(*out.footsteps), pending_walk = *out.footsteps;
    if (out.head) {
      heads.push_back(*out.head);
      // The sweep to the second view: depth_odometry combines the two views once it holds.
      if (out.head->seconds == nav::FootstepExecutorOptions{}.sweep_s) views = 2;
    }
    for (const auto& n : out.notes) notes.push_back(n);
  }

  ScriptedRobot robot;
  nav::FootstepExecutor executor;
  int64_t now = 0;
  std::optional<nav::FootstepCommandOut> pending_walk;
  std::vector<nav::Status> statuses;
  std::vector<nav::PlanRequest> requests;
  std::vector<nav::FootstepCommandOut> commands;
  std::vector<nav::HeadCommand> heads;
  std::vector<std::string> notes;
  std::shared_ptr<const humanav::grid::HeightGrid> map;
  int views = 0;
  bool measure = true;
  std::function<bool(const nav::FootstepCommandOut&)> reject;   // true: the controller rejects the command
};

/// From feet side by side at the origin: a T-step of the left foot, then the step-over (right lead,
/// left trail) landing 27 cm ahead.
std::vector<nav::PlanStep> step_over_plan() {
  return {{Foot::left, {0.05, 0.06, M_PI / 2}, 0, nav::StepAction::t_step, 0},
          {Foot::right, {0.27, -0.0475, 0}, 0, nav::StepAction::over, 0},
          {Foot::left, {0.27, 0.0475, 0}, 0, nav::StepAction::over, 0}};
}

nav::GoalSpec goal_at(double x, double y = 0, uint32_t id = 1) {
  nav::GoalSpec g;
  g.id = id;
  g.pose = {x, y, 0};
  g.position_tolerance = 0.05;
  return g;
}

}  // namespace

TEST(FootstepExecutor, TheNearViewsLookRightAndLeftAgainLowerBeforeThePlanIsAskedFor) {
  // near_views (off by default): views 35 deg down for depth_odometry, then 50 deg down for the
  // floor before the feet; the plan is asked for after the second pair.
  auto o = fixed_views();
  o.head_pitch = 5 * M_PI / 180;
  o.near_views = true;
  Harness h(o);
  h.handle(h.executor.on_goal(goal_at(0.4)));
  h.run(5.0);
  EXPECT_TRUE(h.requests.empty()) << "no plan between the two pairs";
  h.run(3.0);
  ASSERT_EQ(h.heads.size(), 5u);
  EXPECT_NEAR(h.heads[0].pitch, o.head_pitch, 1e-9);
  EXPECT_NEAR(h.heads[1].pitch, o.head_pitch, 1e-9);
  EXPECT_NEAR(h.heads[2].yaw, -17 * M_PI / 180, 1e-9);
  EXPECT_NEAR(h.heads[2].pitch, o.near_head_pitch, 1e-9);
  EXPECT_NEAR(h.heads[3].yaw, 17 * M_PI / 180, 1e-9);
  EXPECT_NEAR(h.heads[3].pitch, o.near_head_pitch, 1e-9);
  EXPECT_NEAR(h.heads[4].yaw, 0, 1e-9);
  ASSERT_EQ(h.requests.size(), 1u);
}

TEST(FootstepExecutor, LooksLeftAndRightBeforeAskingForAPlan) {
  Harness h;
  h.handle(h.executor.on_goal(goal_at(0.4)));
  EXPECT_EQ(h.executor.status().state, nav::NavState::planning);
  h.run(2.0);
  EXPECT_TRUE(h.requests.empty()) << "no plan before the views";
  h.run(4.0);
  ASSERT_EQ(h.heads.size(), 3u);
  EXPECT_NEAR(h.heads[0].yaw, 17 * M_PI / 180, 1e-9);   // thesis 5.5: +-17 deg, camera 50 deg down
  EXPECT_NEAR(h.heads[1].yaw, -17 * M_PI / 180, 1e-9);
  EXPECT_NEAR(h.heads[2].yaw, 0, 1e-9);
  EXPECT_NEAR(h.heads[0].pitch, 20 * M_PI / 180, 1e-9);
  ASSERT_EQ(h.requests.size(), 1u);
  EXPECT_NEAR(h.requests[0].goal.x, 0.4, 1e-12);
}

TEST(FootstepExecutor, ExecutesTwoStepsPerStopAndReachesTheGoal) {
  Harness h;
  h.handle(h.executor.on_goal(goal_at(0.4)));
  h.run(6.0);
  ASSERT_EQ(h.requests.size(), 1u);
  h.handle(h.executor.on_plan(h.requests[0].id, straight_plan(6)));
  h.run(30.0);
  EXPECT_EQ(h.executor.status().state, nav::NavState::succeeded) << h.executor.status().reason;
  ASSERT_EQ(h.commands.size(), 3u);
  for (const auto& c : h.commands) EXPECT_EQ(c.steps.size(), 2u);
  EXPECT_EQ(h.executor.status().replans, 0u);
  EXPECT_NEAR(h.robot.feet.centre().x, 0.40, 1e-9);
  // A stop (three head commands) after every chunk, plus the one before planning.
  EXPECT_EQ(h.heads.size(), 3u * 4 + 1);   // the last: head back ahead at the goal
}

TEST(FootstepExecutor, TurningInPlaceStopsBeforeAStepThatWouldTurnTheBodyBeyondTheLimit) {
  // A 86 deg turn in place: each step turns its landing 0.5 rad past the other foot (nao.md
  // steps 5/6). Two such steps per stop would turn the views 57 deg between stops.
  std::vector<nav::PlanStep> plan;
  Foot f = Foot::left;
  const double turn = 0.5;
  for (int i = 1; i <= 4; ++i, f = humanav::robot::other_foot(f)) {
    const double yaw = std::min(i, 3) * turn, side = f == Foot::left ? 0.0475 : -0.0475;
    plan.push_back({f, {-side * std::sin(yaw), side * std::cos(yaw), yaw}, 0, nav::StepAction::planar, 0});
  }
  const nav::GoalSpec goal{1, {0, 0, 3 * turn}, 0.05, 0.1};
  Harness h;
  h.plan_goal(goal, plan);
  h.run(30.0);
  EXPECT_EQ(h.executor.status().state, nav::NavState::succeeded) << h.executor.status().reason;
  // The body (the soles' mean heading) turns 14, 29, 29 and 14 deg: one step per stop.
  ASSERT_EQ(h.commands.size(), 4u);
  for (const auto& c : h.commands) EXPECT_EQ(c.steps.size(), 1u);
  EXPECT_NEAR(h.robot.feet.centre().theta, 3 * turn, 1e-9);

  auto wide = fixed_views();
  wide.max_turn_per_stop = 70 * M_PI / 180;
  Harness g(wide);
  g.plan_goal(goal, plan);
  g.run(30.0);
  EXPECT_EQ(g.commands.size(), 2u) << "a wider limit: two steps per stop (the body turns 43 deg each)";
}

TEST(FootstepExecutor, AimsEachChunkFromTheMeasuredStanceSole) {
  Harness h;
  h.robot.slip = {-0.004, 0.0, 0.0};   // every landing 4 mm short (the simulated floor slips)
  h.handle(h.executor.on_goal(goal_at(0.36)));
  h.run(6.0);
  h.handle(h.executor.on_plan(h.requests.at(0).id, straight_plan(7, 0.06)));
  h.run(40.0);
  ASSERT_GE(h.commands.size(), 2u);
  // The second chunk starts from a stance 2 x 4 mm short of its plan: its first step is 8 mm longer.
  EXPECT_NEAR(h.commands[1].steps[0].displacement.x, 0.06 + 0.008, 1e-9);
  EXPECT_NEAR(h.commands[1].steps[1].displacement.x, 0.06, 1e-9);   // the rest follows the plan
  EXPECT_EQ(h.executor.status().replans, 0u);
}

TEST(FootstepExecutor, ReplansFromTheFeetAsTheyStandWhenThePlanIsInvalidated) {
  Harness h;
  h.handle(h.executor.on_goal(goal_at(0.48)));
  h.run(6.0);
  const uint32_t first = h.requests.at(0).id;
  h.handle(h.executor.on_plan(first, straight_plan(7)));
  h.run(0.1);
  ASSERT_EQ(h.commands.size(), 1u);
  // The planner reports that a heightmap update invalidates the plan (an empty answer).
  h.handle(h.executor.on_plan(first, {}, "", false));
  h.run(8.0);
  // After two steps the feet stand 8 cm apart. No squaring step (nothing checks its swept
  // volume): the planner plans from the feet as they stand.
  EXPECT_EQ(h.commands.size(), 1u);
  ASSERT_EQ(h.requests.size(), 2u) << "it asks again";
  EXPECT_EQ(h.executor.status().replans, 1u);
  EXPECT_EQ(h.executor.status().state, nav::NavState::replanning);
}

TEST(FootstepExecutor, NoPlanToAFarGoalPlansToAWaypointTowardItAndThenToTheGoal) {
  Harness h;
  h.handle(h.executor.on_goal(goal_at(1.5)));
  h.run(6.0);
  ASSERT_EQ(h.requests.size(), 1u);
  h.handle(h.executor.on_plan(h.requests.at(0).id, {}, "timeout: no plan within 5 s", false));
  ASSERT_EQ(h.requests.size(), 2u) << "at once: the same map, a nearer goal";
  EXPECT_NEAR(h.requests[1].goal.x, 0.5, 1e-9);
  EXPECT_NEAR(h.requests[1].goal.y, 0.0, 1e-9);
  EXPECT_GE(h.requests[1].yaw_tolerance, M_PI);
  h.handle(h.executor.on_plan(h.requests.at(1).id, straight_plan(7)));
  h.run(20.0);
  ASSERT_EQ(h.requests.size(), 3u) << "the waypoint reached, the goal again";
  EXPECT_NEAR(h.requests[2].goal.x, 1.5, 1e-9);
  bool said = false;
  for (const auto& n : h.notes) said |= n.find("the waypoint is reached") != std::string::npos;
  EXPECT_TRUE(said);
  // Within waypoint_distance of the goal a failed plan counts as before.
  Harness near;
  near.handle(near.executor.on_goal(goal_at(0.4)));
  near.run(6.0);
  near.handle(near.executor.on_plan(near.requests.at(0).id, {}, "goal unreachable", false));
  EXPECT_EQ(near.requests.size(), 1u) << "no waypoint: it looks again first";
}

TEST(FootstepExecutor, ReplansWhenTheStanceSoleIsTooFarFromThePlan) {
  Harness h;
  h.robot.slip = {0.0, 0.03, 0.0};   // 3 cm sideways per step: more than max_deviation
  h.handle(h.executor.on_goal(goal_at(0.48)));
  h.run(6.0);
  h.handle(h.executor.on_plan(h.requests.at(0).id, straight_plan(7)));
  h.run(8.0);
  ASSERT_FALSE(h.notes.empty());
  bool said = false;
  for (const auto& n : h.notes) said |= n.find("from its planned pose") != std::string::npos;
  EXPECT_TRUE(said);
  EXPECT_GE(h.executor.status().replans, 1u);
}

TEST(FootstepExecutor, StopsAfterATStepAndAimsTheStepOverFromTheMeasuredTStance) {
  Harness h;
  h.robot.slip = {0.004, 0.008, 0.04};   // the T-step lands 9 mm and 2.3 deg off its plan
  h.plan_goal(goal_at(0.5), step_over_plan());
  h.run(0.01);                            // the robot executes the T-step
  ASSERT_EQ(h.commands.size(), 1u);
  ASSERT_EQ(h.commands[0].steps.size(), 1u);   // the T-step alone, then a stop with views
  EXPECT_EQ(h.commands[0].steps[0].action, nav::StepAction::t_step);
  const size_t heads_before = h.heads.size();
  h.robot.slip = {0, 0, 0};
  h.run(6.0);
  ASSERT_GE(h.commands.size(), 2u);
  EXPECT_GE(h.heads.size(), heads_before + 2);   // looked before the step-over
  ASSERT_EQ(h.commands[1].steps.size(), 2u);     // lead and trail together
  EXPECT_EQ(h.commands[1].steps[0].action, nav::StepAction::over);
  EXPECT_EQ(h.commands[1].steps[1].action, nav::StepAction::over);
  // Aimed from where the T-step really landed: the lead lands where the plan put it.
  const Pose2 lead = h.robot.feet.sole(Foot::right);
  EXPECT_NEAR(lead.x, 0.27, 1e-9);
  EXPECT_NEAR(lead.y, -0.0475, 1e-9);
  EXPECT_NEAR(lead.theta, 0.0, 1e-9);
  EXPECT_EQ(h.executor.status().replans, 0u);
}

TEST(FootstepExecutor, FromATStanceFarOffItsPlanTheStepOverFollowsThePlanRelativeToTheT) {
  Harness h;
  const std::vector<nav::PlanStep> plan = step_over_plan();
  h.robot.slip = {-0.03, 0.0, 0.0};   // the T stance measured 3 cm short: the lead would need 25 cm
  h.plan_goal(goal_at(0.5), plan);
  h.run(0.01);                         // the robot executes the T-step
  h.robot.slip = {0, 0, 0};
  h.run(6.0);
  ASSERT_GE(h.commands.size(), 2u);
  ASSERT_EQ(h.commands[1].steps.size(), 2u);
  EXPECT_EQ(h.commands[1].steps[0].action, nav::StepAction::over);
  const Pose2 planned = humanav::geometry::relative(plan[0].pose, plan[1].pose);
  EXPECT_NEAR(h.commands[1].steps[0].displacement.x, planned.x, 1e-9);
  EXPECT_NEAR(h.commands[1].steps[0].displacement.y, planned.y, 1e-9);
  EXPECT_EQ(h.executor.status().replans, 0u);   // nothing to replan from in the T posture
  bool said = false;
  for (const auto& n : h.notes) said |= n.find("planned relative step") != std::string::npos;
  EXPECT_TRUE(said);
}

TEST(FootstepExecutor, ARejectedReAimedStepOverGoesAsPlannedRelativeToTheT) {
  Harness h;
  const std::vector<nav::PlanStep> plan = step_over_plan();
  h.robot.slip = {0.004, 0.008, 0.04};   // the T-step lands 9 mm and 2.3 deg off its plan
  int rejected = 0;
  // The controller rejects the first step-over it gets: the re-aimed one.
  h.reject = [&](const nav::FootstepCommandOut& c) {
    return c.steps.front().action == nav::StepAction::over && rejected++ == 0;
  };
  h.plan_goal(goal_at(0.5), plan);
  h.run(0.01);
  h.robot.slip = {0, 0, 0};
  h.run(8.0);
  ASSERT_EQ(rejected, 2) << "the re-aimed step-over (rejected), then the one as planned (accepted)";
  ASSERT_EQ(h.commands.size(), 3u) << "the T-step, the re-aimed step-over, the step-over as planned";
  const Pose2 planned = humanav::geometry::relative(plan[0].pose, plan[1].pose);
  EXPECT_GT(std::abs(h.commands[1].steps[0].displacement.x - planned.x), 1e-3) << "first re-aimed";
  EXPECT_NEAR(h.commands[2].steps[0].displacement.x, planned.x, 1e-9);
  EXPECT_NEAR(h.commands[2].steps[0].displacement.y, planned.y, 1e-9);
  EXPECT_EQ(h.commands[2].steps.size(), 2u);
  EXPECT_NE(h.executor.status().state, nav::NavState::failed) << h.executor.status().reason;

  // A step-over rejected again as planned fails the goal with the controller's reason.
  Harness g;
  g.reject = [](const nav::FootstepCommandOut& c) { return c.steps.front().action == nav::StepAction::over; };
  g.plan_goal(goal_at(0.5), plan);
  g.run(8.0);
  EXPECT_EQ(g.executor.status().state, nav::NavState::failed);
  EXPECT_NE(g.executor.status().reason.find("not reachable"), std::string::npos) << g.executor.status().reason;
}

TEST(FootstepExecutor, AnInvalidationInTheTPostureIsActedOnAfterTheSpecialAction) {
  Harness h;
  h.handle(h.executor.on_goal(goal_at(0.5)));
  h.run(6.0);
  std::vector<nav::PlanStep> plan = step_over_plan();
  plan.push_back({Foot::right, {0.35, -0.0475, 0}, 0, nav::StepAction::planar, 0});
  const uint32_t first = h.requests.at(0).id;
  h.handle(h.executor.on_plan(first, plan));
  h.run(0.01);                                      // the T-step
  h.handle(h.executor.on_plan(first, {}, "", false));   // the planner: a map update invalidates the plan
  h.run(12.0);
  ASSERT_GE(h.commands.size(), 2u);
  ASSERT_EQ(h.commands[1].steps.size(), 2u);        // out of the T posture over the bar first
  EXPECT_EQ(h.commands[1].steps[0].action, nav::StepAction::over);
  ASSERT_EQ(h.requests.size(), 2u) << "then it plans again";
  EXPECT_EQ(h.executor.status().replans, 1u);
}

TEST(FootstepExecutor, NeverChainsTwoSpecialActionsInOneChunk) {
  Harness h;
  h.handle(h.executor.on_goal(goal_at(0.5)));
  h.run(6.0);
  std::vector<nav::PlanStep> plan(6);
  plan[0] = {Foot::left, {0.08, 0.0475, 0}, 0, nav::StepAction::planar, 0};
  plan[1] = {Foot::right, {0.20, -0.0475, 0}, 0.05, nav::StepAction::onto, 0.05};
  plan[2] = {Foot::left, {0.20, 0.0475, 0}, 0.05, nav::StepAction::onto, 0.05};
  plan[3] = {Foot::right, {0.32, -0.0475, 0}, 0.10, nav::StepAction::onto, 0.05};
  plan[4] = {Foot::left, {0.32, 0.0475, 0}, 0.10, nav::StepAction::onto, 0.05};
  plan[5] = {Foot::right, {0.40, -0.0475, 0}, 0.10, nav::StepAction::planar, 0};
  h.handle(h.executor.on_plan(h.requests.at(0).id, plan));
  h.run(30.0);
  ASSERT_GE(h.commands.size(), 4u);
  EXPECT_EQ(h.commands[0].steps.size(), 1u);   // the planar step stops before the special action
  for (size_t c = 1; c <= 2; ++c) {
    ASSERT_EQ(h.commands[c].steps.size(), 2u);
    EXPECT_EQ(h.commands[c].steps[0].action, nav::StepAction::onto);
    EXPECT_EQ(h.commands[c].steps[1].action, nav::StepAction::onto);
  }
  EXPECT_EQ(h.commands[3].steps[0].action, nav::StepAction::planar);
}

TEST(FootstepExecutor, TurnsTheViewsTowardUnknownTerrainAlongThePlan) {
  auto o = fixed_views();
  Harness h(o);
  // Known floor everywhere except to the robot's left front.
  h.set_map(map_of([](double x, double y) { return x > 0.1 && y > 0.05 ? NAN : 0.0f; }));
  h.handle(h.executor.on_goal(goal_at(0.3, 0.3)));
  h.run(6.0);
  // A plan that walks diagonally left into the unknown corner, facing ahead.
  std::vector<nav::PlanStep> plan;
  for (int i = 0; i < 8; ++i) {
    const Foot f = i % 2 ? Foot::right : Foot::left;
    plan.push_back({f, {0.05 * (i + 1), 0.04 * (i + 1) + (f == Foot::left ? 0.0475 : -0.0475), 0}, 0, nav::StepAction::planar, 0});
  }
  h.handle(h.executor.on_plan(h.requests.at(0).id, plan));
  const size_t before = h.heads.size();
  h.run(6.0);
  ASSERT_GE(h.heads.size(), before + 2);
  const double centre = 0.5 * (h.heads[before].yaw + h.heads[before + 1].yaw);
  EXPECT_GT(centre, 10 * M_PI / 180) << "the views look left, toward the unknown cells";
  EXPECT_LE(centre, o.max_look_yaw + 1e-9);
  EXPECT_NEAR(h.heads[before].yaw - h.heads[before + 1].yaw, 2 * o.view_yaw, 1e-9);
}

TEST(FootstepExecutor, WalkingSidewaysTheViewsLookAlongTheWay) {
  auto o = fixed_views();
  Harness h(o);
  const auto map = map_of([](double, double) { return 0.0f; });   // all known: no unknown area to look at
  h.set_map(map);
  h.handle(h.executor.on_goal(goal_at(0, 0.5)));
  h.run(6.0);
  // Sideways to the left, 8 cm per step pair, facing ahead (+x).
  std::vector<nav::PlanStep> plan;
  for (int i = 0; i < 20; ++i) {
    const Foot f = i % 2 ? Foot::right : Foot::left;
    plan.push_back({f, {0, 0.05 * (i / 2 + 1) + (f == Foot::left ? 0.0475 : -0.0475), 0}, 0, nav::StepAction::planar, 0});
  }
  h.handle(h.executor.on_plan(h.requests.at(0).id, plan));
  const size_t before = h.heads.size();
  h.run(20.0);
  // The way goes left at 90 deg: the views turn as far as allowed (max_travel_look_yaw), at most
  // max_view_turn_per_stop per stop (the last stop's cloud must still overlap the new one).
  ASSERT_GE(h.heads.size(), before + 9);
  std::vector<double> centres;   // per stop: left view, right view, back to the centre
  for (size_t i = before; i + 2 < h.heads.size(); i += 3) centres.push_back(0.5 * (h.heads[i].yaw + h.heads[i + 1].yaw));
  EXPECT_NEAR(centres[0], o.max_view_turn_per_stop, 1e-9);
  EXPECT_NEAR(centres[1], 2 * o.max_view_turn_per_stop, 1e-9);
  EXPECT_NEAR(centres[2], o.max_travel_look_yaw, 1e-9);
  // Forward plans keep looking straight ahead.
  Harness ahead(o);
  ahead.set_map(map);
  ahead.handle(ahead.executor.on_goal(goal_at(0.4)));
  ahead.run(6.0);
  ahead.handle(ahead.executor.on_plan(ahead.requests.at(0).id, straight_plan(8)));
  ahead.run(12.0);
  for (const auto& head : ahead.heads) EXPECT_LE(std::abs(head.yaw), o.view_yaw + 1e-9);
}

TEST(FootstepExecutor, RaisesTheViewsBesideAnObstacleTallerThanItStepsAtEveryOrEveryOtherStop) {
  auto o = fixed_views();
  o.raise_every_stop = false;
  Harness h(o);
  // Floor, and a 12 cm block 0.15 m beside the straight path from x 0.3 on (a passage wall).
  const auto block = [](double x, double y) { return x > 0.3 && y > 0.2 && y < 0.4; };
  h.set_map(map_of([&](double x, double y) { return block(x, y) ? 0.12f : 0.0f; }));
  h.handle(h.executor.on_goal(goal_at(0.64)));
  h.run(6.0);
  ASSERT_EQ(h.heads.size(), 3u);
  EXPECT_NEAR(h.heads[0].pitch, o.head_pitch, 1e-9) << "no plan yet: the thesis' low views";
  h.handle(h.executor.on_plan(h.requests.at(0).id, straight_plan(8)));
  const size_t before = h.heads.size();
  h.run(20.0);
  std::vector<double> pitches;   // per stop: left view, right view, back to the centre
  for (size_t i = before; i + 2 < h.heads.size(); i += 3) {
    EXPECT_EQ(h.heads[i].pitch, h.heads[i + 1].pitch) << "both views of a stop at one pitch";
    pitches.push_back(h.heads[i].pitch);
  }
  ASSERT_GE(pitches.size(), 3u);
  EXPECT_NEAR(pitches[0], o.raised_head_pitch, 1e-9);
  EXPECT_NEAR(pitches[1], o.head_pitch, 1e-9) << "low again: the floor near the feet stays in view";
  EXPECT_NEAR(pitches[2], o.raised_head_pitch, 1e-9);

  // raise_every_stop (the default): no low stops between (a passage whose low views hold nothing to align).
  auto every = fixed_views();
  Harness all(every);
  all.set_map(map_of([&](double x, double y) { return block(x, y) ? 0.12f : 0.0f; }));
  all.handle(all.executor.on_goal(goal_at(0.64)));
  all.run(6.0);
  all.handle(all.executor.on_plan(all.requests.at(0).id, straight_plan(8)));
  const size_t first = all.heads.size();
  all.run(20.0);
  std::vector<double> every_pitches;
  for (size_t i = first; i + 2 < all.heads.size(); i += 3) every_pitches.push_back(all.heads[i].pitch);
  ASSERT_GE(every_pitches.size(), 3u);
  for (size_t i = 0; i < 3; ++i) EXPECT_NEAR(every_pitches[i], every.raised_head_pitch, 1e-9) << "stop " << i;

  // A 6 cm bar is stepped over: it needs no raised views.
  Harness bar(o);
  bar.set_map(map_of([&](double x, double y) { return block(x, y) ? 0.06f : 0.0f; }));
  bar.handle(bar.executor.on_goal(goal_at(0.64)));
  bar.run(6.0);
  bar.handle(bar.executor.on_plan(bar.requests.at(0).id, straight_plan(8)));
  bar.run(12.0);
  for (const auto& head : bar.heads) EXPECT_NEAR(head.pitch, o.head_pitch, 1e-9);

  // Two 5 cm steps up to a 10 cm landing that the plan climbs: no raised views either.
  Harness steps(o);
  const auto treads = map_of([](double x, double) { return x >= 0.5 ? 0.10f : x >= 0.2 ? 0.05f : 0.0f; });
  steps.set_map(treads);
  steps.handle(steps.executor.on_goal(goal_at(0.64)));
  steps.run(6.0);
  auto climb = straight_plan(8);
  for (auto& s : climb) s.z = *treads->height_at(s.pose.x, s.pose.y);
  steps.handle(steps.executor.on_plan(steps.requests.at(0).id, climb));
  steps.run(12.0);
  for (const auto& head : steps.heads) EXPECT_NEAR(head.pitch, o.head_pitch, 1e-9);

  // The first tread not seen yet, the second one seen: the plan's landings on the unseen tread
  // are at the stance height (unknown is free), and the seen tread beyond is still no obstacle.
  Harness unseen(o);
  unseen.set_map(map_of([](double x, double) { return x >= 0.5 ? 0.10f : x >= 0.2 ? NAN : 0.0f; }));
  unseen.handle(unseen.executor.on_goal(goal_at(0.4)));
  unseen.run(6.0);
  unseen.handle(unseen.executor.on_plan(unseen.requests.at(0).id, straight_plan(6)));
  unseen.run(12.0);
  for (const auto& head : unseen.heads) EXPECT_NEAR(head.pitch, o.head_pitch, 1e-9);
}

TEST(FootstepExecutor, AlternateRaisedViewsRaiseEveryOtherStopOnOpenFloor) {
  auto o = fixed_views();
  o.alternate_raised_views = true;
  Harness h(o);
  h.set_map(map_of([](double, double) { return 0.0f; }));
  h.handle(h.executor.on_goal(goal_at(0.64)));
  h.run(9.0);
  h.handle(h.executor.on_plan(h.requests.at(0).id, straight_plan(8)));
  h.run(20.0);
  // The first stop takes both pitches (raised left and right, low right and left, back to the
  // centre raised), so that the next, low stop has a low cloud to be aligned to.
  ASSERT_GE(h.heads.size(), 5u);
  const std::vector<double> first{o.raised_head_pitch, o.raised_head_pitch, o.head_pitch, o.head_pitch, o.raised_head_pitch};
  for (size_t i = 0; i < first.size(); ++i) EXPECT_NEAR(h.heads[i].pitch, first[i], 1e-9) << "first stop, motion " << i;
  std::vector<double> pitches;   // per later stop: left view, right view, back to the centre
  for (size_t i = first.size(); i + 2 < h.heads.size(); i += 3) pitches.push_back(h.heads[i].pitch);
  ASSERT_GE(pitches.size(), 4u);
  for (size_t i = 0; i < 4; ++i)
    EXPECT_NEAR(pitches[i], i % 2 ? o.raised_head_pitch : o.head_pitch, 1e-9) << "stop " << i + 1;
  // Off (the default): open floor raises nothing.
  Harness low;
  low.set_map(map_of([](double, double) { return 0.0f; }));
  low.plan_goal(goal_at(0.64), straight_plan(8));
  low.run(20.0);
  for (const auto& head : low.heads) EXPECT_NEAR(head.pitch, o.head_pitch, 1e-9);
}

TEST(FootstepExecutor, AlternatingStopsKeepTheLastPitchAfterATurn) {
  // An 86 deg turn in place, one step (14-29 deg) per stop: each stop keeps the last one's pitch,
  // so that depth_odometry aligns its cloud to the previous one at that pitch (the one two stops
  // back shares too little after two turns).
  std::vector<nav::PlanStep> plan;
  Foot f = Foot::left;
  for (int i = 1; i <= 4; ++i, f = humanav::robot::other_foot(f)) {
    const double yaw = std::min(i, 3) * 0.5, side = f == Foot::left ? 0.0475 : -0.0475;
    plan.push_back({f, {-side * std::sin(yaw), side * std::cos(yaw), yaw}, 0, nav::StepAction::planar, 0});
  }
  for (double max_turn_deg : {10.0, 90.0}) {
    nav::FootstepExecutorOptions o;
    o.alternate_raised_views = true;
    o.alternate_max_turn = max_turn_deg * M_PI / 180;
    Harness h(o);
    h.handle(h.executor.on_goal({1, {0, 0, 1.5}, 0.05, 0.1}));
    h.run(9.0);
    h.handle(h.executor.on_plan(h.requests.at(0).id, plan));
    h.run(30.0);
    EXPECT_EQ(h.executor.status().state, nav::NavState::succeeded) << h.executor.status().reason;
    std::vector<double> pitches;   // per later stop: left view, right view, back to the centre
    for (size_t i = 5; i + 2 < h.heads.size(); i += 3) pitches.push_back(h.heads[i].pitch);
    ASSERT_GE(pitches.size(), 3u);
    const auto kept = std::count_if(h.notes.begin(), h.notes.end(), [](const std::string& n) { return n.find("head pitch again") != std::string::npos; });
    if (max_turn_deg < 20) {
      for (size_t i = 0; i < 3; ++i) EXPECT_NEAR(pitches[i], o.raised_head_pitch, 1e-9) << "stop " << i + 1;
      EXPECT_GE(kept, 3);
    } else {
      for (size_t i = 0; i < 3; ++i) EXPECT_NEAR(pitches[i], i % 2 ? o.raised_head_pitch : o.head_pitch, 1e-9) << "stop " << i + 1;
      EXPECT_EQ(kept, 0);
    }
  }
}

TEST(FootstepExecutor, FailsWithTheReason) {
  {
    Harness h;
    h.handle(h.executor.on_goal(goal_at(0.4), "goal frame 'map' is not 'odom'"));
    EXPECT_EQ(h.executor.status().state, nav::NavState::failed);
    EXPECT_NE(h.executor.status().reason.find("goal refused"), std::string::npos);
  }
  {
    auto o = fixed_views();
    o.max_plan_failures = 2;
    Harness h(o);
    h.handle(h.executor.on_goal(goal_at(0.4)));
    h.run(6.0);
    h.handle(h.executor.on_plan(h.requests.at(0).id, {}, "goal unreachable", false));
    EXPECT_EQ(h.executor.status().state, nav::NavState::replanning);
    h.run(12.0);
    ASSERT_EQ(h.requests.size(), 2u);
    h.handle(h.executor.on_plan(h.requests.at(1).id, {}, "goal unreachable", false));
    EXPECT_EQ(h.executor.status().state, nav::NavState::failed);
    EXPECT_NE(h.executor.status().reason.find("goal unreachable"), std::string::npos);
  }
  {
    Harness h;
    h.handle(h.executor.on_goal(goal_at(0.4)));
    h.run(6.0);
    h.reject = [](const nav::FootstepCommandOut&) { return true; };   // the controller refuses every chunk
    h.handle(h.executor.on_plan(h.requests.at(0).id, straight_plan(5)));
    h.run(0.01);
    EXPECT_NE(h.executor.status().state, nav::NavState::failed) << "a first rejection is planned again";
    h.run(6.0);
    ASSERT_EQ(h.requests.size(), 2u) << "a new plan after the views";
    h.handle(h.executor.on_plan(h.requests.at(1).id, straight_plan(5)));
    h.run(0.01);
    EXPECT_EQ(h.commands.size(), 2u);
    EXPECT_EQ(h.executor.status().state, nav::NavState::failed) << "the second in a row fails the goal";
    EXPECT_NE(h.executor.status().reason.find("not reachable"), std::string::npos) << h.executor.status().reason;
  }
  {
    // The count is per goal: a rejection left over from the last goal does not fail the next one.
    Harness h;
    h.reject = [](const nav::FootstepCommandOut&) { return true; };
    h.handle(h.executor.on_goal(goal_at(0.4)));
    h.run(6.0);
    h.handle(h.executor.on_plan(h.requests.at(0).id, straight_plan(5)));
    h.run(0.01);
    h.handle(h.executor.on_goal(goal_at(0.3)));
    h.run(6.0);
    h.handle(h.executor.on_plan(h.requests.back().id, straight_plan(4)));
    h.run(0.01);
    EXPECT_NE(h.executor.status().state, nav::NavState::failed) << "the new goal's first rejection is planned again";
  }
  {
    Harness h;
    h.measure = false;   // depth_odometry never answers: the executor goes on after the timeout, and says so
    h.handle(h.executor.on_goal(goal_at(0.4)));
    h.run(10.0);
    ASSERT_EQ(h.requests.size(), 1u);
    ASSERT_FALSE(h.notes.empty());
    EXPECT_NE(h.notes[0].find("no depth_odometry pose"), std::string::npos);
  }
}

TEST(FootstepExecutor, AnUnansweredPlanRequestIsAskedAgainAfterANewLook) {
  // plan/footstep_goal is volatile: a planner that started after the stop never saw the request,
  // nor the stop's depth_odometry pose it plans from (clutter_bar seed 1 timed out so, waiting).
  Harness h;
  h.handle(h.executor.on_goal(goal_at(0.4)));
  h.run(6.0);
  ASSERT_EQ(h.requests.size(), 1u);
  const size_t heads = h.heads.size();
  h.run(nav::FootstepExecutorOptions{}.plan_retry_s + 0.1);
  ASSERT_FALSE(h.notes.empty());
  EXPECT_NE(h.notes.back().find("looking again"), std::string::npos) << h.notes.back();
  EXPECT_EQ(h.requests.size(), 1u);   // not before the new views
  h.run(6.0);
  EXPECT_GT(h.heads.size(), heads + 2);
  ASSERT_EQ(h.requests.size(), 2u);
  EXPECT_NE(h.requests[1].id, h.requests[0].id);
  h.handle(h.executor.on_plan(h.requests[0].id, straight_plan(6)));   // too late: nobody waits for it
  EXPECT_TRUE(h.commands.empty());
  h.handle(h.executor.on_plan(h.requests[1].id, straight_plan(6)));
  EXPECT_FALSE(h.commands.empty());
}

TEST(FootstepExecutor, APlannerThatNeverAnswersFailsTheGoalAfterThePlanTimeout) {
  Harness h;
  h.handle(h.executor.on_goal(goal_at(0.4)));
  h.run(6.0);
  h.run(nav::FootstepExecutorOptions{}.plan_timeout_s + 1.0);
  EXPECT_GE(h.requests.size(), 3u);
  EXPECT_EQ(h.executor.status().state, nav::NavState::failed);
  EXPECT_NE(h.executor.status().reason.find("no footstep plan within 30 s"), std::string::npos) << h.executor.status().reason;
}

TEST(FootstepExecutor, AnEmptyPlanThatWasFoundMeansAtTheGoal) {
  Harness h;
  h.handle(h.executor.on_goal(goal_at(0.1)));   // beyond its tolerance by the executor's measure, within by the planner's
  h.run(6.0);
  h.handle(h.executor.on_plan(h.requests.at(0).id, {}, "", true));
  EXPECT_EQ(h.executor.status().state, nav::NavState::succeeded);
}

TEST(FootstepExecutor, PullsASlightlyTooLongCorrectedStepIntoTheLimits) {
  Harness h;
  h.handle(h.executor.on_goal(goal_at(0.4)));
  h.run(6.0);
  auto plan = straight_plan(6, 0.0805);   // the first step 0.5 mm beyond the controller's 8 cm
  h.handle(h.executor.on_plan(h.requests.at(0).id, plan));
  ASSERT_EQ(h.commands.size(), 1u);
  EXPECT_NEAR(h.commands[0].steps[0].displacement.x, 0.08, 1e-12);
  EXPECT_EQ(h.executor.status().replans, 0u);
  EXPECT_EQ(h.requests.size(), 1u);
}

TEST(FootstepExecutor, AMidPlanPlanarStepFarBeyondTheLimitsIsClampedNotReplanned) {
  Harness h;
  h.robot.slip = {-0.012, 0.0, 0.0};   // 2 x 1.2 cm short: the next chunk's first step would be 10.4 cm
  h.handle(h.executor.on_goal(goal_at(0.4)));
  h.run(6.0);
  h.handle(h.executor.on_plan(h.requests.at(0).id, straight_plan(6)));
  h.run(6.0);
  ASSERT_GE(h.commands.size(), 2u);
  EXPECT_NEAR(h.commands[1].steps[0].displacement.x, 0.08, 1e-12);
  EXPECT_EQ(h.executor.status().replans, 0u);
}

TEST(FootstepExecutor, PlansWhoseFirstStepTheFeetCannotMakeFailTheGoalInsteadOfLooping) {
  // A planner that shifted its start (the map refused the stance) answers every request with the
  // same plan, its first step 9.1 cm from the measured stance: no endless replanning.
  auto o = fixed_views();
  o.max_plan_failures = 3;
  Harness h(o);
  h.handle(h.executor.on_goal(goal_at(0.4)));
  h.run(6.0);
  for (size_t i = 0; i < 3; ++i) {
    ASSERT_EQ(h.requests.size(), i + 1);
    h.handle(h.executor.on_plan(h.requests.back().id, straight_plan(6, 0.091)));
  }
  EXPECT_TRUE(h.commands.empty());
  EXPECT_EQ(h.executor.status().state, nav::NavState::failed);
  EXPECT_NE(h.executor.status().reason.find("no usable footstep plan"), std::string::npos) << h.executor.status().reason;
  EXPECT_NE(h.executor.status().reason.find("(3 plans)"), std::string::npos) << h.executor.status().reason;
}

TEST(FootstepExecutor, OptionsAreValidated) {
  auto o = fixed_views();
  EXPECT_EQ(nav::validate(o), "");
  o.steps_per_stop = 0;
  EXPECT_NE(nav::validate(o), "");
  o = {};
  o.max_look_yaw = 1.9;
  EXPECT_NE(nav::validate(o), "");
  o = {};
  o.raised_head_pitch = -45 * M_PI / 180;   // beyond HeadPitch's range
  EXPECT_NE(nav::validate(o), "");
  o = {};
  o.max_view_turn_per_stop = 0;
  EXPECT_NE(nav::validate(o), "");
}
