// Distance transform, A* and the replanning planner (thesis 4.4) on small grids.
#include <humanav/grid/distance_field.hpp>
#include <humanav/planner2d/astar.hpp>
#include <humanav/planner2d/planner.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <queue>
#include <random>

namespace {

using namespace humanav;
using grid::Grid2D;

Grid2D free_grid(int w, int h, double res = 0.05) {
  return Grid2D::covering({0, 0}, {w * res, h * res}, res, grid::kFree);
}

void block(Grid2D& g, double x0, double y0, double x1, double y1) {
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      const auto c = g.center({x, y});
      if (c.x() >= x0 && c.x() <= x1 && c.y() >= y0 && c.y() <= y1) g.at({x, y}) = grid::kOccupied;
    }
}

TEST(DistanceField, DiscCheckMatchesBruteForce) {
  Grid2D g = free_grid(40, 30);
  std::mt19937 rng(3);
  for (int i = 0; i < 25; ++i) g.at({static_cast<int>(rng() % 40), static_cast<int>(rng() % 30)}) = grid::kOccupied;
  g.at({5, 5}) = grid::kUnknown;
  const grid::DistanceField f(g);
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      // Brute force: distance from the cell centre to the nearest obstacle cell's near side.
      double best = std::numeric_limits<double>::infinity();
      for (int v = 0; v < g.height; ++v)
        for (int u = 0; u < g.width; ++u)
          if (g.at({u, v}) != grid::kFree) best = std::min(best, (std::hypot(u - x, v - y) - 0.5) * g.resolution);
      best = std::max(best, 0.0);
      EXPECT_NEAR(f.clearance({x, y}), best, 1e-3) << x << ", " << y;
      const auto c = g.center({x, y});
      for (double r : {0.05, 0.12, 0.2}) EXPECT_EQ(f.disc_free(c.x(), c.y(), r), best >= r);
    }
  EXPECT_TRUE(f.is_obstacle({5, 5}));   // unknown blocks by default
  EXPECT_FALSE(f.disc_free(-1, 0.5, 0.01));   // off the grid
}

TEST(DistanceField, UnknownCanBeFree) {
  Grid2D g = free_grid(10, 10);
  g.at({5, 5}) = grid::kUnknown;
  grid::DistanceFieldOptions o;
  o.unknown_is_obstacle = false;
  EXPECT_FALSE(grid::DistanceField(g, o).is_obstacle({5, 5}));
}

/// Dijkstra over the same 8-connected graph and costs as A* (the reference optimum).
double dijkstra(const grid::DistanceField& f, const Eigen::Vector2d& s, const Eigen::Vector2d& t, const planner2d::AStarOptions& o) {
  const Grid2D& g = f.grid();
  const auto sc = *g.cell_of(s.x(), s.y()), tc = *g.cell_of(t.x(), t.y());
  std::vector<double> d(g.cells.size(), std::numeric_limits<double>::infinity());
  using E = std::pair<double, size_t>;
  std::priority_queue<E, std::vector<E>, std::greater<>> q;
  d[g.index(sc)] = 0;
  q.emplace(0, g.index(sc));
  while (!q.empty()) {
    auto [dist, i] = q.top();
    q.pop();
    if (dist > d[i]) continue;
    const grid::Cell c{static_cast<int>(i % g.width), static_cast<int>(i / g.width)};
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const grid::Cell n{c.x + dx, c.y + dy};
        if ((!dx && !dy) || !g.contains(n) || f.clearance(n) < o.robot_radius) continue;
        const double step = g.resolution * std::hypot(dx, dy) * planner2d::clearance_cost(f.clearance(n), o);
        if (dist + step < d[g.index(n)]) d[g.index(n)] = dist + step, q.emplace(dist + step, g.index(n));
      }
  }
  return d[g.index(tc)];
}

TEST(AStar, FindsTheOptimalPathOnRandomGrids) {
  planner2d::AStarOptions o;
  o.robot_radius = 0.03;
  o.preferred_clearance = 0.12;
  o.start_escape_radius = 0;
  std::mt19937 rng(11);
  int solved = 0;
  for (int trial = 0; trial < 30; ++trial) {
    Grid2D g = free_grid(30, 24);
    for (int i = 0; i < 90; ++i) g.at({static_cast<int>(rng() % 30), static_cast<int>(rng() % 24)}) = grid::kOccupied;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) g.at({2 + dx, 2 + dy}) = g.at({27 + dx, 21 + dy}) = grid::kFree;
    const grid::DistanceField f(g);
    const Eigen::Vector2d s = g.center({2, 2}), t = g.center({27, 21});
    const double best = dijkstra(f, s, t, o);
    const auto r = planner2d::plan(f, s, t, o);
    ASSERT_EQ(r.found, std::isfinite(best)) << r.reason;
    if (!r.found) continue;
    ++solved;
    EXPECT_NEAR(r.cost, best, 1e-4 * best);
    EXPECT_EQ(r.points.front(), s);
    EXPECT_EQ(r.points.back(), t);
    for (const auto& p : r.points) EXPECT_GE(f.clearance_at(p.x(), p.y()), o.robot_radius);
  }
  EXPECT_GE(solved, 15);
}

TEST(AStar, StraightLineInTheOpenAndDetourAroundAWall) {
  Grid2D g = free_grid(60, 40);
  planner2d::AStarOptions o;
  o.robot_radius = 0.2;
  o.preferred_clearance = 0.2;
  auto r = planner2d::plan(grid::DistanceField(g), {0.5, 1.0}, {2.5, 1.0}, o);
  ASSERT_TRUE(r.found);
  EXPECT_NEAR(r.cost, 2.0, 0.06);
  block(g, 1.4, 0.0, 1.6, 1.5);   // a wall from the south edge, open in the north
  const grid::DistanceField f(g);
  r = planner2d::plan(f, {0.5, 1.0}, {2.5, 1.0}, o);
  ASSERT_TRUE(r.found);
  double max_y = 0;
  for (const auto& p : r.points) max_y = std::max(max_y, p.y());
  EXPECT_GT(max_y, 1.5 + o.robot_radius);
  EXPECT_FALSE(planner2d::first_collision(f, r.points, 0, o.robot_radius, {0.5, 1.0}, 0.0));
}

TEST(AStar, RejectsGoalsInObstaclesOffTheMapAndUnreachable) {
  Grid2D g = free_grid(40, 40);
  block(g, 1.0, 1.0, 1.2, 1.2);
  const grid::DistanceField f(g);
  planner2d::AStarOptions o;
  EXPECT_NE(planner2d::plan(f, {0.3, 0.3}, {1.1, 1.1}, o).reason.find("collision"), std::string::npos);
  EXPECT_NE(planner2d::plan(f, {0.3, 0.3}, {5, 1}, o).reason.find("off the map"), std::string::npos);
  Grid2D walled = free_grid(40, 40);
  block(walled, 0.9, 0.0, 1.1, 2.0);   // splits the map
  const auto r = planner2d::plan(grid::DistanceField(walled), {0.4, 1.0}, {1.6, 1.0}, o);
  EXPECT_FALSE(r.found);
  EXPECT_NE(r.reason.find("no collision-free path"), std::string::npos);
}

TEST(AStar, StartInCollisionMayEscape) {
  Grid2D g = free_grid(40, 40);
  block(g, 0.0, 0.0, 2.0, 0.25);   // the robot stands 0.05 m from a wall (closer than its radius)
  planner2d::AStarOptions o;
  const auto r = planner2d::plan(grid::DistanceField(g), {1.0, 0.3}, {1.0, 1.5}, o);
  EXPECT_TRUE(r.found) << r.reason;
  o.start_escape_radius = 0;
  EXPECT_FALSE(planner2d::plan(grid::DistanceField(g), {1.0, 0.3}, {1.0, 1.5}, o).found);
}

// ---- the planner's replanning (4.4) ----

planner2d::PlannerOptions planner_options() {
  planner2d::PlannerOptions o;
  o.astar.robot_radius = 0.15;
  o.astar.preferred_clearance = 0.15;
  return o;
}

TEST(Planner, PlansWhenGoalMapAndPoseAreKnown) {
  planner2d::Planner p(planner_options());
  EXPECT_FALSE(p.set_goal(1, {2.5, 1.0, 0}, 0.1));   // no map, no pose yet
  EXPECT_FALSE(p.set_map(free_grid(60, 40)));
  const auto a = p.set_pose({0.5, 1.0, 0});
  ASSERT_TRUE(a);
  EXPECT_EQ(a->result, planner2d::PlanResult::found);
  EXPECT_EQ(a->goal_id, 1u);
  EXPECT_NEAR(a->poses.back().x, 2.5, 1e-9);
  EXPECT_TRUE(p.active());
}

TEST(Planner, ReplansOnlyWhenThePathBecomesInvalid) {
  planner2d::Planner p(planner_options());
  Grid2D g = free_grid(60, 40);
  p.set_map(g);
  p.set_pose({0.5, 1.0, 0});
  ASSERT_TRUE(p.set_goal(1, {2.5, 1.0, 0}, 0.1));
  const auto first = p.path();
  // An obstacle away from the path: the path stays.
  Grid2D side = g;
  block(side, 1.4, 1.7, 1.6, 1.9);
  EXPECT_FALSE(p.set_map(side));
  EXPECT_EQ(p.path(), first);
  EXPECT_EQ(p.replans(), 0u);
  // An obstacle on it: a new path around it.
  Grid2D blocked = side;
  block(blocked, 1.4, 0.8, 1.6, 1.2);
  const auto a = p.set_map(blocked);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->result, planner2d::PlanResult::found);
  EXPECT_NE(a->trigger.find("blocked"), std::string::npos);
  EXPECT_EQ(p.replans(), 1u);
  EXPECT_FALSE(planner2d::first_collision(p.field(), p.path(), 0, 0.15, {0.5, 1.0}, 0));
  // The same map again: still valid, no new plan.
  EXPECT_FALSE(p.set_map(blocked));
}

TEST(Planner, LeavingThePathTriggersAReplan) {
  planner2d::Planner p(planner_options());
  p.set_map(free_grid(60, 40));
  p.set_pose({0.5, 1.0, 0});
  ASSERT_TRUE(p.set_goal(1, {2.5, 1.0, 0}, 0.1));
  EXPECT_FALSE(p.set_pose({1.0, 1.05, 0}));
  const auto a = p.set_pose({1.2, 1.6, 0});
  ASSERT_TRUE(a);
  EXPECT_NE(a->trigger.find("left the path"), std::string::npos);
  EXPECT_NEAR(a->poses.front().y, 1.6, 1e-9);
}

TEST(Planner, BadGoalsAreRejectedAndBlockedGoalsRetried) {
  planner2d::Planner p(planner_options());
  Grid2D g = free_grid(60, 40);
  block(g, 2.0, 0.0, 2.2, 2.0);   // wall across the map
  p.set_map(g);
  p.set_pose({0.5, 1.0, 0});
  auto a = p.set_goal(1, {2.1, 1.0, 0}, 0.1);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->result, planner2d::PlanResult::goal_rejected);
  EXPECT_NE(a->reason.find("inside an obstacle"), std::string::npos);
  a = p.set_goal(2, {9.0, 1.0, 0}, 0.1);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->result, planner2d::PlanResult::goal_rejected);
  EXPECT_NE(a->reason.find("off the map"), std::string::npos);
  a = p.set_goal(3, {2.7, 1.0, 0}, 0.1);   // behind the wall
  ASSERT_TRUE(a);
  EXPECT_EQ(a->result, planner2d::PlanResult::no_path);
  EXPECT_FALSE(p.set_map(g));   // still blocked: no repeated answer
  a = p.set_map(free_grid(60, 40));   // the wall is gone
  ASSERT_TRUE(a);
  EXPECT_EQ(a->result, planner2d::PlanResult::found);
  EXPECT_EQ(a->goal_id, 3u);
}

TEST(Planner, ArrivalEndsTheChecks) {
  planner2d::Planner p(planner_options());
  p.set_map(free_grid(60, 40));
  p.set_pose({0.5, 1.0, 0});
  ASSERT_TRUE(p.set_goal(1, {2.5, 1.0, 0}, 0.1));
  EXPECT_FALSE(p.set_pose({2.45, 1.0, 0}));
  EXPECT_FALSE(p.active());
  Grid2D g = free_grid(60, 40);
  block(g, 1.0, 0.0, 1.2, 2.0);
  EXPECT_FALSE(p.set_map(g));
}

}  // namespace
