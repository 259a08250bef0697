#include <humanav/footstep_planner/planner.hpp>
#include <humanav/footstep_planner/problem_dump.hpp>
#include <humanav/sim/walking_gait.hpp>
#include <humanav/sim/walking_limits.hpp>

#include "world_heightmap.hpp"

#include "cached_ihms.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <random>

using namespace humanav::footstep_planner;
using humanav::geometry::Pose2;

namespace {

using humanav::footstep_planner::testing::ihms;

PlannerOptions exhaustive(HeuristicKind h = HeuristicKind::dijkstra, double eps = 1.0) {
  PlannerOptions o;
  o.heuristic = h;
  o.initial_epsilon = eps;
  o.time_limit = 0;   // until epsilon = 1 is done
  return o;
}

/// A map of `sx` x `sy` m at 4 mm with a bar across it at x = bar_x.
TerrainMap bar_map(double sx, double sy, double bar_x, double width, float height) {
  TerrainMap m = TerrainMap::flat(sx, sy, 0.004);
  m.fill_box(bar_x - 0.5 * width, 0, bar_x + 0.5 * width, sy, height);
  return m;
}

bool uses(const PlanResult& r, ActionKind kind) {
  for (const auto& s : r.steps())
    if (s.kind == kind) return true;
  return false;
}

/// Corners' x range of a footprint.
std::pair<double, double> x_extent(Foot foot, const Pose2& sole) {
  double lo = 1e9, hi = -1e9;
  for (const Eigen::Vector2d& c : humanav::robot::footprint_corners(EngineLimits{}.foot, foot, sole, 0.0))
    lo = std::min(lo, c.x()), hi = std::max(hi, c.x());
  return {lo, hi};
}

}  // namespace

TEST(InverseHeightmap, TheCacheRemembersWhatMotionItWasAnimatedFrom) {
  // A cache animated from another gait is regenerated, not trusted (load_or_generate_ihms).
  EXPECT_EQ(ihms().motion(), motion_fingerprint());
  EXPECT_EQ(motion_fingerprint(), motion_fingerprint());
  IhmGeneratorOptions other;
  other.mask_grow += 0.001;
  EXPECT_NE(motion_fingerprint(other), motion_fingerprint());
  const std::string path = ::testing::TempDir() + "/ihm_motion_test.bin";
  IhmSet stale = ihms();
  stale.set_motion(42);
  ASSERT_TRUE(stale.save(path));
  IhmSet loaded;
  std::string why;
  ASSERT_TRUE(loaded.load(path, why)) << why;
  EXPECT_EQ(loaded.motion(), 42u);
  EXPECT_EQ(loaded.size(), ihms().size());
}

TEST(InverseHeightmap, StepOverSweepsTheSwingFootHighAboveTheBar) {
  const auto* over = ihms().find({13, Context::t_posture, 0});
  ASSERT_NE(over, nullptr);
  // Between where the lead foot starts (the sole before the T-step) and where it lands, the
  // lowest body part is the swing foot at its apex: 8 cm above the sole, the foot box 5 mm up.
  const auto set = ActionSet::nao();
  const Pose2 t_foot = humanav::geometry::compose({0, 0.095, 0}, mirrored_for(Foot::right, set[12].step));
  const Pose2 lead_start = humanav::geometry::relative(t_foot, {0, 0.095, 0});
  const Pose2 lead_end = mirrored_for(Foot::left, set[13].lead);
  const double mx = 0.5 * (lead_start.x + lead_end.x), my = 0.5 * (lead_start.y + lead_end.y);
  const double lowest = over->lowest_near(mx, my, 0.02);
  EXPECT_GT(lowest, 0.07);    // clears a 6 cm bar
  EXPECT_LT(lowest, 0.10);    // and it is the foot, not nothing
  // a planar step never lifts the foot that high
  const auto& planar = ihms().find({1, Context::forward, 0})->cells;
  EXPECT_LT(std::min_element(planar.begin(), planar.end(), [](auto& a, auto& b) { return a.min_z < b.min_z; })->min_z, 0.04);
}

TEST(Collision, AStepOverLandsItsFeetFartherFromTheBarThanAPlanarStep) {
  // A 4 cm bar 6 cm high: from a stance at x 0.545 the T-step and step-over pass with the planar
  // footprint margin (4 mm), but the lead lands too close for special_footprint_grow (12 mm);
  // from 0.555 both pass (humanav_fsp_probe).
  TerrainMap map = TerrainMap::flat(1.4, 1.0, 0.004);
  map.fill_box(0.68, 0, 0.72, 1.0, 0.06);
  const TerrainIndex index(map);
  const auto crosses = [&](double stance_x, double special_grow) {
    PlannerOptions o = exhaustive();
    o.special_footprint_grow = special_grow;
    const FootstepPlanner planner(ActionSet::nao(), ihms(), o);
    const FootState stance{{stance_x, 0.5, 0.0436}, Foot::right, Context::together, 0};
    std::string why;
    const auto t = planner.successor(map, index, stance, 12, &why);
    if (!t) return "T-step: " + why;
    const auto over = planner.successor(map, index, t->to, 13, &why);
    return over ? std::string("ok") : why;
  };
  EXPECT_EQ(crosses(0.545, 0.004), "ok");
  EXPECT_NE(crosses(0.545, 0.012).find("lead footprint not flat"), std::string::npos) << crosses(0.545, 0.012);
  EXPECT_EQ(crosses(0.555, 0.012), "ok");
}

TEST(Collision, APlanarStepKeepsItsToeFartherFromARiserThanItsSide) {
  // A 5 cm riser at x 0.70 ahead of a right stance: every planar step from stances 0.40 .. 0.62
  // keeps planar_toe_heel_grow (1.5 cm) between its toe and the riser's first cell centre
  // (0.702); with the toe margin down to footprint_grow (4 mm) some land within 1 cm of it.
  TerrainMap map = TerrainMap::flat(1.4, 1.0, 0.004);
  map.fill_box(0.70, 0, 1.4, 1.0, 0.05);
  const TerrainIndex index(map);
  const auto closest_toe = [&](double toe_heel_grow) {
    PlannerOptions o = exhaustive();
    o.planar_toe_heel_grow = toe_heel_grow;
    const FootstepPlanner planner(ActionSet::nao(), ihms(), o);
    double toe = -1;
    for (double x = 0.40; x <= 0.62; x += 0.005) {
      const FootState stance{{x, 0.5, 0.0}, Foot::right, Context::together, 0};
      for (int a = 0; a < static_cast<int>(planner.actions().size()); ++a) {
        if (planner.actions()[a].kind != ActionKind::planar) continue;
        if (const auto t = planner.successor(map, index, stance, a)) toe = std::max(toe, x_extent(t->to.stance, t->to.sole).second);
      }
    }
    return toe;
  };
  const double with_margin = closest_toe(0.015), without = closest_toe(0.004);
  EXPECT_GT(with_margin, 0.65);   // the steps still reach toward the riser
  EXPECT_LT(with_margin, 0.702 - 0.015);
  EXPECT_GT(without, 0.702 - 0.010);
}

TEST(Collision, StepOverAcceptsASixCentimetreBarAndRejectsATallerOne) {
  const FootstepPlanner planner(ActionSet::nao(), ihms(), exhaustive());
  FootState t_state{{1.0, 0.8, -M_PI / 2}, Foot::right, Context::t_posture, 0};
  const TerrainMap flat = TerrainMap::flat(2.0, 1.6, 0.004);
  std::string why;
  const auto free_move = planner.successor(flat, TerrainIndex(flat), t_state, 13, &why);
  ASSERT_TRUE(free_move) << why;
  // the bar fills the gap between the starting feet (T foot, lead start) and the landings
  const double gap_start = std::max(x_extent(Foot::right, t_state.sole).second, x_extent(Foot::left, humanav::geometry::compose(
      t_state.sole, humanav::geometry::relative(mirrored_for(Foot::right, ActionSet::nao()[12].step), {}))).second);
  const double gap_end = std::min(x_extent(free_move->steps[0].foot, free_move->steps[0].pose).first,
                                  x_extent(free_move->steps[1].foot, free_move->steps[1].pose).first);
  ASSERT_GT(gap_end - gap_start, 0.04);
  const double centre = 0.5 * (gap_start + gap_end);
  const TerrainMap low = bar_map(2.0, 1.6, centre, 0.03, 0.06f);
  const TerrainMap high = bar_map(2.0, 1.6, centre, 0.03, 0.10f);
  EXPECT_TRUE(planner.successor(low, TerrainIndex(low), t_state, 13, &why)) << why;
  EXPECT_FALSE(planner.successor(high, TerrainIndex(high), t_state, 13, &why));
  EXPECT_NE(why.find("collides"), std::string::npos) << why;
  // a planar step into the bar is rejected as well
  FootState standing{{centre - 0.16, 0.8, 0}, Foot::right, Context::forward, 0};
  EXPECT_FALSE(planner.successor(low, TerrainIndex(low), standing, 1, &why));
}

TEST(Collision, AStepOversTrailLandsAheadOfTheLeadAndTheLeadSwingsNextFromBehind) {
  // The next step's slip slides the robot back; a trail heel beside the lead's, a few mm beyond
  // the bar, slid into it (test/sim Collisions.ATrailLandedAheadOfTheLead...). The next state's
  // context is forward, whose IHMs sweep the lead from behind the trail.
  const FootstepPlanner planner(ActionSet::nao(), ihms(), exhaustive());
  const FootState t_state{{1.0, 0.8, -M_PI / 2}, Foot::right, Context::t_posture, 0};
  const TerrainMap flat = TerrainMap::flat(2.0, 1.6, 0.004);
  std::string why;
  const auto over = planner.successor(flat, TerrainIndex(flat), t_state, 13, &why);
  ASSERT_TRUE(over) << why;
  ASSERT_EQ(over->steps.size(), 2u);
  const auto trail = humanav::geometry::relative(over->steps[0].pose, over->steps[1].pose);
  EXPECT_NEAR(trail.x, 0.02, 0.0075);   // on the 1 cm state grid
  EXPECT_NEAR(std::abs(trail.y), kStandingSeparation, 0.0075);
  EXPECT_EQ(over->to.context, Context::forward);
  EXPECT_NE(ihms().find({1, Context::forward, 0}), nullptr);
}

TEST(Planner, PlanarOnlyFailsWhereAStepOverIsNeeded) {
  // 4 cm wide: the simulated T-step sweeps its foot 3.5 cm high up to 14 cm ahead of the
  // stance, which leaves a 5.5 cm gap before the step-over's landing (docs/footstep_planning.md).
  const TerrainMap map = bar_map(1.4, 1.0, 0.7, 0.04, 0.05f);
  PlannerOptions o;
  o.time_limit = 10;
  o.stop_after_first = true;
  const FootstepPlanner full(ActionSet::nao(), ihms(), o);
  ActionSet::Options planar;
  planar.planar_only = true;
  const FootstepPlanner planar_only(ActionSet::nao(planar), ihms(), o);
  const auto r = full.plan(map, {0.35, 0.5, 0}, {1.05, 0.5, 0});
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_TRUE(uses(r, ActionKind::over));
  EXPECT_TRUE(uses(r, ActionKind::t_step));
  const auto p = planar_only.plan(map, {0.35, 0.5, 0}, {1.05, 0.5, 0});
  EXPECT_FALSE(p.ok());
  EXPECT_FALSE(p.reason.empty());
}

TEST(Planner, ClimbsOntoAndDownFromAPlatform) {
  TerrainMap map = TerrainMap::flat(1.8, 1.0, 0.004);
  map.fill_box(0.6, 0, 1.2, 1.0, 0.04f);
  const FootstepPlanner planner(ActionSet::nao(), ihms(), PlannerOptions{});
  const auto r = planner.plan(map, {0.3, 0.5, 0}, {1.5, 0.5, 0});
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_TRUE(uses(r, ActionKind::onto));
  EXPECT_TRUE(uses(r, ActionKind::down));
}

TEST(Planner, AHeightChangeNeedsMostOfItsFootprintKnown) {
  TerrainMap map = TerrainMap::flat(1.8, 1.0, 0.004);
  map.fill_box(0.6, 0, 1.2, 1.0, 0.04f);
  const auto r = FootstepPlanner(ActionSet::nao(), ihms(), PlannerOptions{}).plan(map, {0.3, 0.5, 0}, {1.5, 0.5, 0});
  ASSERT_TRUE(r.ok()) << r.reason;
  const auto steps = r.steps();
  const auto onto = std::find_if(steps.begin(), steps.end(), [](const auto& s) { return s.kind == ActionKind::onto; });
  ASSERT_NE(onto, steps.end());
  // The heel half of the lead's footprint not seen (the riser's shadow, or views that never
  // looked there): the known half is a level 4 cm tread, which alone would do for walking on.
  TerrainMap unseen = map;
  unseen.fill_box(onto->pose.x - 0.12, 0, onto->pose.x, 1.0, std::nanf(""));
  for (double share : {0.0, 0.75}) {
    PlannerOptions o;
    o.height_change_min_known_share = share;
    const auto why = FootstepPlanner(ActionSet::nao(), ihms(), o).check_plan(unseen, r);
    if (share == 0) {
      EXPECT_FALSE(why.has_value()) << *why;
    } else {
      ASSERT_TRUE(why.has_value());
      EXPECT_NE(why->find("known (a height change needs 75 %)"), std::string::npos) << *why;
    }
  }
}

TEST(Planner, AraStarImprovesToEpsilonOneAndEqualsAStar) {
  TerrainMap map = TerrainMap::flat(0.8, 0.6, 0.004);
  map.fill_box(0.38, 0.25, 0.45, 0.32, 0.2f);   // a block to walk around
  const Pose2 start{0.2, 0.3, 0}, goal{0.6, 0.32, 0};
  const auto ara = FootstepPlanner(ActionSet::nao(), ihms(), exhaustive(HeuristicKind::dijkstra, 8.0)).plan(map, start, goal);
  const auto astar = FootstepPlanner(ActionSet::nao(), ihms(), exhaustive(HeuristicKind::dijkstra, 1.0)).plan(map, start, goal);
  ASSERT_TRUE(ara.ok()) << ara.reason;
  ASSERT_TRUE(astar.ok()) << astar.reason;
  ASSERT_GE(ara.solutions.size(), 2u);
  EXPECT_DOUBLE_EQ(ara.solutions.front().epsilon, 8.0);
  EXPECT_DOUBLE_EQ(ara.solutions.back().epsilon, 1.0);
  EXPECT_GE(ara.solutions.front().cost, ara.solutions.back().cost);
  EXPECT_NEAR(ara.cost, astar.cost, 1e-9);
  EXPECT_LE(ara.first_solution_s, ara.planning_time_s);
}

TEST(Heuristic, NeitherHeuristicOverestimatesOnSmallMaps) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  const auto set = ActionSet::nao();
  const auto params = HeuristicParams::for_actions(set);
  int checked = 0;
  for (int trial = 0; trial < 3; ++trial) {
    TerrainMap map = TerrainMap::flat(0.8, 0.6, 0.004);
    // a block beside the way and one to walk around
    const double x = 0.38 + 0.05 * u(rng);
    map.fill_box(x, 0.22 + 0.05 * u(rng), x + 0.06, 0.34, static_cast<float>(0.1 + 0.1 * u(rng)));
    map.fill_box(0.1, 0.0, 0.2, 0.08, 0.3f);
    const Pose2 start{0.2, 0.3, 0}, goal{0.6, 0.28 + 0.06 * u(rng), 0};
    const auto opt = FootstepPlanner(set, ihms(), exhaustive()).plan(map, start, goal);
    ASSERT_TRUE(opt.ok()) << opt.reason;
    const PlannerOptions o;
    const DijkstraHeuristic dijkstra(map, goal.x, goal.y, o.goal_position_tolerance, params);
    const FootstepPlanner planner(set, ihms(), o);
    const DijkstraHeuristic body(map, goal.x, goal.y, o.goal_position_tolerance, params, o.dijkstra_cell, &planner.body_core());
    double remaining = opt.cost;
    auto check = [&](const FootState& s) {
      const Pose2 c = FootstepPlanner::centre_of(s);
      const double euclid = std::max(0.0, std::hypot(c.x - goal.x, c.y - goal.y) - o.goal_position_tolerance) / params.v_max;
      EXPECT_LE(euclid, remaining + 1e-9);
      EXPECT_LE(dijkstra.distance(c.x, c.y) / params.v_max, remaining + 1e-9) << "trial " << trial;
      if (s.context != Context::t_posture) {
        EXPECT_LE(body.distance(c.x, c.y, c.theta) / params.v_max, remaining + 1e-9) << "trial " << trial;
      }
      ++checked;
    };
    const auto& first = opt.transitions.front().from;
    check(first);
    for (const auto& t : opt.transitions) {
      remaining -= set[t.action].duration;
      check(t.to);
    }
    // the Dijkstra heuristic is the better informed one at the start
    const Pose2 c = FootstepPlanner::centre_of(first);
    EXPECT_GE(dijkstra.distance(c.x, c.y) + 1e-9, std::hypot(c.x - goal.x, c.y - goal.y) - 0.06);
  }
  EXPECT_GT(checked, 10);
}

// The Dijkstra heuristic's walk regions and jumps, the goal-heading bound and the T-posture bound
// against the optimal cost-to-go (A*, eps = 1) along optimal plans over a bar and up and down a
// platform, where they charge for the special actions.
TEST(Heuristic, WalkAndJumpDijkstraAndTurnBoundsDoNotOverestimateOverABarAndAPlatform) {
  const auto set = ActionSet::nao();
  const PlannerOptions o;
  const FootstepPlanner planner(set, ihms(), o);
  const auto& params = planner.heuristic_params();
  ASSERT_TRUE(params.walk_and_jump);
  TerrainMap platform = TerrainMap::flat(1.3, 0.6, 0.004);
  platform.fill_box(0.45, 0, 0.85, 0.6, 0.03f);
  struct Case {
    TerrainMap map;
    Pose2 start, goal;
  };
  const Case cases[] = {{bar_map(1.0, 0.6, 0.5, 0.03, 0.04f), {0.25, 0.3, 0}, {0.8, 0.3, 0.3}},
                        {platform, {0.2, 0.3, 0}, {1.1, 0.3, 0}}};
  int checked = 0;
  for (const auto& c : cases) {
    const auto opt = FootstepPlanner(set, ihms(), exhaustive()).plan(c.map, c.start, c.goal);
    ASSERT_TRUE(opt.ok()) << opt.reason;
    ASSERT_TRUE(uses(opt, ActionKind::over) || uses(opt, ActionKind::onto));
    const DijkstraHeuristic walk(c.map, c.goal.x, c.goal.y, o.goal_position_tolerance, params);
    double remaining = opt.cost;
    auto check = [&](const FootState& s) {
      const Pose2 centre = FootstepPlanner::centre_of(s);
      const double d = walk.distance(centre.x, centre.y) / params.v_max;
      EXPECT_LE(d, remaining + 1e-9) << "at " << centre.x << ", " << centre.y;
      if (s.context == Context::t_posture) {
        EXPECT_LE(params.special_time, remaining + 1e-9);
      } else {
        EXPECT_LE(turn_time(centre.theta, c.goal.theta, o.goal_yaw_tolerance, params), remaining + 1e-9);
      }
      ++checked;
    };
    check(opt.transitions.front().from);
    for (const auto& t : opt.transitions) {
      remaining -= set[t.action].duration;
      check(t.to);
    }
  }
  EXPECT_GT(checked, 10);
}

// Two bars 12 cm apart: the ground between them is narrower than the robot, so it is no corridor
// for the walk-and-jump heuristic (the plain one walks along it) - going along it costs the way
// round, and crossing both bars at once is no jump.
TEST(Heuristic, WalkAndJumpDijkstraHasNoCorridorBetweenCloseBars) {
  TerrainMap map = TerrainMap::flat(1.6, 1.6, 0.004);
  map.fill_box(0.2, 0.72, 1.4, 0.74, 0.05f);
  map.fill_box(0.2, 0.86, 1.4, 0.88, 0.05f);
  const FootstepPlanner planner(ActionSet::nao(), ihms(), PlannerOptions{});
  auto plain_params = planner.heuristic_params();
  plain_params.walk_and_jump = false;
  const DijkstraHeuristic walk(map, 1.5, 0.8, 0.05, planner.heuristic_params());
  const DijkstraHeuristic plain(map, 1.5, 0.8, 0.05, plain_params);
  // from the corridor's far mouth the plain heuristic goes straight through it (1.3 m)
  EXPECT_NEAR(plain.distance(0.1, 0.8), 1.35, 0.05);
  EXPECT_GT(walk.distance(0.1, 0.8), plain.distance(0.1, 0.8) + 0.1);
  EXPECT_TRUE(std::isfinite(walk.distance(0.8, 0.8)));   // the cells between the bars have a value
  // a single bar is one jump: the two heuristics agree across it (0.82 m for the T-step and the
  // step-over, as two edges of 0.41 m or one jump)
  const TerrainMap one = bar_map(1.6, 1.0, 0.8, 0.03, 0.05f);
  const DijkstraHeuristic walk_one(one, 1.4, 0.5, 0.05, planner.heuristic_params());
  const DijkstraHeuristic plain_one(one, 1.4, 0.5, 0.05, plain_params);
  EXPECT_NEAR(walk_one.distance(0.3, 0.5), plain_one.distance(0.3, 0.5), 0.06);
  EXPECT_GT(walk_one.distance(0.3, 0.5), 1.05 + planner.heuristic_params().level_change_cost - 0.06);
}

TEST(BadInput, ClearFailuresWithReasons) {
  const FootstepPlanner planner(ActionSet::nao(), ihms(), PlannerOptions{});
  const Pose2 start{0.3, 0.5, 0}, goal{1.0, 0.5, 0};
  TerrainMap nan_map = TerrainMap::flat(1.4, 1.0, 0.004);
  nan_map.resolution = std::numeric_limits<double>::quiet_NaN();
  auto r = planner.plan(nan_map, start, goal);
  EXPECT_EQ(r.status, PlanStatus::map_invalid);
  EXPECT_NE(r.reason.find("resolution"), std::string::npos) << r.reason;

  TerrainMap inf_map = TerrainMap::flat(1.4, 1.0, 0.004);
  inf_map.at(10, 10) = std::numeric_limits<float>::infinity();
  EXPECT_EQ(planner.plan(inf_map, start, goal).status, PlanStatus::map_invalid);
  EXPECT_NE(validate_terrain(TerrainMap::flat(0.1, 0.1, 0.004), std::vector<float>(625, std::nanf(""))), "");

  TerrainMap wrong = TerrainMap::flat(1.4, 1.0, 0.004);
  wrong.heights.resize(100);
  r = planner.plan(wrong, start, goal);
  EXPECT_EQ(r.status, PlanStatus::map_invalid);
  EXPECT_NE(r.reason.find("heights for"), std::string::npos) << r.reason;

  // goal on top of a 20 cm block: flat, but nothing leads up there
  TerrainMap block = TerrainMap::flat(1.4, 1.0, 0.004);
  block.fill_box(0.8, 0.3, 1.2, 0.7, 0.2f);
  r = planner.plan(block, start, goal);
  EXPECT_EQ(r.status, PlanStatus::goal_invalid);
  EXPECT_NE(r.reason.find("unreachable"), std::string::npos) << r.reason;

  // start astride a bar
  const TerrainMap bar = bar_map(1.4, 1.0, 0.3, 0.03, 0.05f);
  r = planner.plan(bar, start, goal);
  EXPECT_EQ(r.status, PlanStatus::start_invalid);
  EXPECT_NE(r.reason.find("start in collision"), std::string::npos) << r.reason;

  // the planner stays usable
  EXPECT_TRUE(planner.plan(TerrainMap::flat(1.4, 1.0, 0.004), start, goal).ok());
}

TEST(Planner, UnknownCellsAreFree) {
  TerrainMap map = TerrainMap::flat(1.4, 1.0, 0.004);
  map.fill_box(0.5, 0, 0.9, 1.0, std::nanf(""));
  const auto r = FootstepPlanner(ActionSet::nao(), ihms(), PlannerOptions{}).plan(map, {0.3, 0.5, 0}, {1.1, 0.5, 0});
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_FALSE(uses(r, ActionKind::t_step));
}

TEST(Planner, FeetApartStartFromBothSolesWithTheContextsWhereTheyStand) {
  // The navigator no longer squares the feet up (a step nothing checks): the plan starts from them.
  const Pose2 stance{0.3, 0.45, 0};   // right sole; the left one 6 cm behind its standing place
  const Pose2 behind{0.24, 0.45 + kStandingSeparation, 0}, ahead{0.36, 0.45 + kStandingSeparation, 0};
  EXPECT_EQ(context_of_feet(stance, behind), Context::forward);
  EXPECT_EQ(context_of_feet(behind, stance), Context::backward);
  EXPECT_EQ(context_of_feet(stance, ahead), Context::backward);
  EXPECT_EQ(context_of_feet(stance, {0.305, 0.59, 0.03}), Context::together);   // a side step apart
  EXPECT_EQ(context_of_feet(stance, {0.33, 0.575, M_PI / 2}), Context::t_posture);
  const TerrainMap map = TerrainMap::flat(1.4, 1.0, 0.004);
  PlannerOptions quick;
  quick.time_limit = 0.5;   // the first solution is enough here
  const FootstepPlanner planner(ActionSet::nao(), ihms(), quick);
  const Pose2 centre = centre_beside(stance, Foot::right);
  for (const Pose2& left : {behind, ahead}) {
    const StandingFeet feet{stance, left, Foot::right};
    const auto r = planner.plan(map, centre, {1.1, 0.5, 0}, feet);
    ASSERT_TRUE(r.ok()) << r.reason;
    ASSERT_EQ(r.start_states.size(), 2u) << "either foot may swing first";
    for (const auto& s : r.start_states) {
      const Pose2& sole = feet.sole(s.stance);
      EXPECT_NEAR(s.sole.x, sole.x, 1e-9);
      EXPECT_NEAR(s.sole.y, sole.y, 1e-9);
      EXPECT_EQ(s.context, context_of_feet(sole, feet.sole(humanav::robot::other_foot(s.stance))));
    }
    const auto steps = r.steps();
    ASSERT_FALSE(steps.empty());
    const auto& first = steps.front();
    const Pose2 from = feet.sole(humanav::robot::other_foot(first.foot));
    EXPECT_LE(std::hypot(first.pose.x - from.x, first.pose.y - from.y), 0.17) << "a step from where the other sole stands";
  }
  // In the T posture only the T foot carries (its special action follows).
  const StandingFeet t_posture{{0.33, 0.45 - 0.125, -M_PI / 2}, {0.3, 0.45, 0}, Foot::right};
  const auto t = planner.plan(TerrainMap::flat(1.4, 1.0, 0.004), centre_beside(t_posture.right, Foot::right), {1.1, 0.5, 0}, t_posture);
  ASSERT_EQ(t.start_states.size(), 1u);
  EXPECT_EQ(t.start_states[0].context, Context::t_posture);
}

TEST(Planner, AFewScatteredCellsOfAFarViewCountAsUnknown) {
  // Beyond x = 0.7 the map knows one cell in 20, each 1-2 cm below the floor (a far view over a
  // drop): judged cell by cell the goal has 1 cm of relief and is refused.
  TerrainMap map = TerrainMap::flat(1.4, 1.0, 0.004);
  map.fill_box(0.7, 0, 1.4, 1.0, std::nanf(""));
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> below(-0.02f, -0.01f);
  for (int iy = 0; iy < map.height; ++iy)
    for (int ix = map.cell_x(0.7) + 1; ix < map.width; ++ix)
      if (rng() % 20 == 0) map.at(ix, iy) = below(rng);
  for (double share : {0.0, 0.15}) {
    PlannerOptions o;
    o.min_known_share = share;
    const auto r = FootstepPlanner(ActionSet::nao(), ihms(), o).plan(map, {0.3, 0.5, 0}, {1.1, 0.5, 0});
    if (share == 0) {
      EXPECT_EQ(r.status, PlanStatus::goal_invalid) << r.reason;
      EXPECT_NE(r.reason.find("not flat"), std::string::npos) << r.reason;
    } else {
      ASSERT_TRUE(r.ok()) << r.reason;
    }
  }
}

TEST(Planner, MapChangeInvalidatesOnlyWhenThePlanIsAffected) {
  TerrainMap map = TerrainMap::flat(1.6, 1.2, 0.004);
  const FootstepPlanner planner(ActionSet::nao(), ihms(), PlannerOptions{});
  const auto r = planner.plan(map, {0.3, 0.6, 0}, {1.3, 0.6, 0});
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_FALSE(planner.check_plan(map, r));
  TerrainMap far = map;
  far.fill_box(0.6, 1.0, 0.9, 1.2, 0.15f);   // beside the path
  EXPECT_FALSE(planner.check_plan(far, r)) << *planner.check_plan(far, r);
  TerrainMap blocked = map;
  blocked.fill_box(0.75, 0.5, 0.85, 0.7, 0.15f);   // on it
  const auto why = planner.check_plan(blocked, r);
  ASSERT_TRUE(why);
  EXPECT_NE(why->find("step"), std::string::npos);
}

// The planner carries its own copy of the controller's limits so that it needs no simulator; the
// copy must be what the walking engine enforces, or plans would be refused when executed.
TEST(FootstepActions, EngineLimitsAgreeWithTheWalkingController) {
  const EngineLimits planner;
  const humanav::sim::ControllerLimits engine;
  auto same = [](const humanav::robot::StepRange& a, const humanav::robot::StepRange& b) {
    return a.x_min == b.x_min && a.x_max == b.x_max && a.y_min == b.y_min && a.y_max == b.y_max &&
           a.theta_min == b.theta_min && a.theta_max == b.theta_max && a.mirror_theta == b.mirror_theta;
  };
  EXPECT_TRUE(same(planner.planar, engine.planar));
  EXPECT_TRUE(same(planner.t_step, engine.t_step));
  for (const auto* special : {&engine.over, &engine.onto, &engine.down}) EXPECT_TRUE(same(planner.special, *special));
  EXPECT_DOUBLE_EQ(planner.special_height, engine.onto.height_max);
  EXPECT_DOUBLE_EQ(-planner.special_height, engine.down.height_min);
  EXPECT_DOUBLE_EQ(planner.foot.length, engine.footprint.length);
  EXPECT_DOUBLE_EQ(planner.foot.width, engine.footprint.width);
  EXPECT_DOUBLE_EQ(planner.foot.center_x, engine.footprint.center_x);
  EXPECT_DOUBLE_EQ(planner.foot.outward_y, engine.footprint.outward_y);
  EXPECT_DOUBLE_EQ(planner.foot_clearance, engine.foot_clearance);
  EXPECT_DOUBLE_EQ(kStandingSeparation, humanav::sim::GaitParams{}.stand_foot_separation);
  // and the same verdict on a step the controller clips (footprints overlap)
  const Pose2 overlapping{0.0, 0.075, 0.0};
  humanav::sim::RelativeFootstep step;
  step.swing_foot = humanav::robot::Foot::left;
  step.action = humanav::sim::FootstepAction::planar;
  step.displacement = overlapping;
  EXPECT_EQ(footprints_overlap(overlapping, planner), humanav::sim::footprints_overlap(step, engine));
  EXPECT_TRUE(footprints_overlap(overlapping, planner));
  // every planar step and the T-step land where the planner puts them: the controller clips none
  for (const Action& a : ActionSet::nao().actions()) {
    if (a.kind != ActionKind::planar && a.kind != ActionKind::t_step) continue;
    step.action = a.kind == ActionKind::planar ? humanav::sim::FootstepAction::planar : humanav::sim::FootstepAction::t_step;
    step.displacement = a.step;
    const auto clipped = humanav::sim::clip_foot_collision(step, engine);
    ASSERT_TRUE(clipped) << a.name;
    EXPECT_EQ(clipped->displacement.y, a.step.y) << a.name;
  }
}

namespace {

/// A 1 x 1 m map with relief (random boxes), some unknown cells and an origin off the grids.
TerrainMap rough_map(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  TerrainMap m = TerrainMap::flat(1.0, 1.0, 0.004, 0.0013, -0.0021);
  for (int i = 0; i < 12; ++i) {
    const double x = 0.1 + 0.8 * u(rng), y = 0.1 + 0.8 * u(rng);
    m.fill_box(x, y, x + 0.02 + 0.15 * u(rng), y + 0.02 + 0.15 * u(rng), i % 4 == 0 ? std::nanf("") : static_cast<float>(0.1 * u(rng)));
  }
  return m;
}

}  // namespace

// The search's footprint check reads row spans with per-row block extrema and caches nothing
// across maps; it must see exactly the cells the plain row scan sees, and those must be the
// cells whose centres lie in the grown foot box.
TEST(Terrain, FootprintSupportWithTheIndexMatchesTheCellScan) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  const EngineLimits limits;
  int compared = 0, uneven = 0;
  for (int trial = 0; trial < 4; ++trial) {
    const TerrainMap map = rough_map(rng);
    const TerrainIndex index(map);
    for (int i = 0; i < 400; ++i) {
      const Pose2 sole{0.15 + 0.7 * u(rng), 0.15 + 0.7 * u(rng), M_PI * (2 * u(rng) - 1)};
      const Foot foot = i % 2 ? Foot::left : Foot::right;
      const auto fast = footprint_support(map, sole, foot, limits, 0.004, &index);
      const auto plain = footprint_support(map, sole, foot, limits, 0.004);
      // brute force: every cell whose centre is inside the grown box
      FootprintSupport brute;
      brute.top = -1e9, brute.bottom = 1e9;
      const double c = std::cos(sole.theta), s = std::sin(sole.theta);
      const Eigen::Vector2d centre = limits.foot.centre_at(foot, sole);
      const double cx = centre.x(), cy = centre.y();
      for (int iy = 0; iy < map.height; ++iy)
        for (int ix = 0; ix < map.width; ++ix) {
          const double dx = map.centre_x(ix) - cx, dy = map.centre_y(iy) - cy;
          if (std::abs(c * dx + s * dy) > 0.084 || std::abs(-s * dx + c * dy) > 0.048 || std::isnan(map.at(ix, iy))) continue;
          brute.top = std::max<double>(brute.top, map.at(ix, iy)), brute.bottom = std::min<double>(brute.bottom, map.at(ix, iy));
          ++brute.known;
        }
      ASSERT_EQ(plain.known, brute.known) << "sole " << sole.x << " " << sole.y << " " << sole.theta;
      if (brute.known == 0) continue;
      EXPECT_DOUBLE_EQ(plain.top, brute.top);
      EXPECT_DOUBLE_EQ(plain.bottom, brute.bottom);
      if (fast.top != fast.bottom || plain.top != plain.bottom) ++uneven;
      // a box without relief is accepted whole (its known count is the bounding box's)
      EXPECT_GT(fast.known, 0);
      EXPECT_NEAR(fast.top, plain.top, 1e-6);
      EXPECT_NEAR(fast.bottom, plain.bottom, 1e-6);
      ++compared;
    }
  }
  EXPECT_GT(compared, 1000);
  EXPECT_GT(uneven, 100);   // the relief was actually exercised
}

// The IHM test skips blocks of cells by bounds on the terrain near them; a bound below the true
// maximum would miss collisions.
TEST(Terrain, TileBoundsAreNeverBelowTheTerrain) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  const TerrainMap map = rough_map(rng);
  const TerrainIndex index(map);
  for (int i = 0; i < 300; ++i) {
    const double x = u(rng), y = u(rng), r = 0.01 + 0.3 * u(rng);
    float top = -std::numeric_limits<float>::infinity();
    for (int iy = 0; iy < map.height; ++iy)
      for (int ix = 0; ix < map.width; ++ix)
        if (std::hypot(map.centre_x(ix) - x, map.centre_y(iy) - y) <= r && !std::isnan(map.at(ix, iy))) top = std::max(top, map.at(ix, iy));
    EXPECT_GE(index.top_near(x, y, r), top);
    EXPECT_GE(index.top_within(x, y, r), top);
    EXPECT_GE(index.top_near_coarse(x, y, r), top);
  }
}

// The search looks up where each action lands from a state on the grid (per heading bin); the
// lookup must agree with snapping the step from scratch, which is what a state just off the
// grid gets.
TEST(Planner, TabulatedLandingsAgreeWithSnappingFromScratch) {
  const FootstepPlanner planner(ActionSet::nao(), ihms(), PlannerOptions{});
  const TerrainMap flat = TerrainMap::flat(2.0, 2.0, 0.004);
  const TerrainIndex index(flat);
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> cell(60, 140), bin(0, 71);
  const double step = 2 * M_PI / 72;
  int same = 0, total = 0;
  for (int i = 0; i < 300; ++i) {
    const double theta = (bin(rng) - 36 + 0.5) * step;
    const FootState on{{cell(rng) * 0.01, cell(rng) * 0.01, theta}, i % 2 ? Foot::left : Foot::right, i % 3 ? Context::forward : Context::t_posture, 0};
    FootState off = on;
    off.sole.x += 1e-7, off.sole.y -= 1e-7;
    for (int a : planner.actions().allowed(on.context)) {
      const auto t = planner.successor(flat, index, on, a), u = planner.successor(flat, index, off, a);
      ASSERT_EQ(t.has_value(), u.has_value()) << "action " << a;
      if (!t) continue;
      ++total;
      same += std::hypot(t->to.sole.x - u->to.sole.x, t->to.sole.y - u->to.sole.y) < 1e-9 &&
              std::abs(std::remainder(t->to.sole.theta - u->to.sole.theta, 2 * M_PI)) < 1e-9;
    }
  }
  EXPECT_GT(total, 1000);
  EXPECT_EQ(same, total);
}

// The clutter course's narrow passage (components/sim/worlds/clutter_course.yaml, x 4.4-4.7): at
// arm height too narrow for the Nao facing forward, so a plan through it turns sideways (thesis
// 5.5.4). The heightmap is the world rasterised at 4 mm (the arm boxes make the 2.5D map 0.40 m
// high beside a slot). In a 0.22 m slot (the world's first design) no action is collision-free
// even sideways (the IHMs of a sideways step reach ~11 cm ahead of and behind the centre, plus the
// 8 mm margin); the planner needs ~0.26 m (docs/footstep_planning.md), and the world now has
// 0.30 m. The plan is tested on the world's passage, the body-aware heuristic on the world's first
// passage (0.22 m; at 0.30 m the conservative core test blocks nothing).
TEST(Heuristic, BodyAwareDijkstraBlocksFacingForwardInTheNarrowPassage) {
  const TerrainMap map = worlds::clutter_passage_map_narrowed(0.22);
  const FootstepPlanner planner(ActionSet::nao(), ihms(), PlannerOptions{});
  const PlannerOptions o;
  const DijkstraHeuristic h(map, 5.1, 1.0, o.goal_position_tolerance, planner.heuristic_params(), o.dijkstra_cell, &planner.body_core());
  EXPECT_TRUE(std::isinf(h.distance(4.55, 1.0, 0.0)));          // the arms do not fit
  EXPECT_TRUE(std::isfinite(h.distance(4.55, 1.0, M_PI / 2)));  // sideways they might
  EXPECT_TRUE(std::isfinite(h.distance(4.2, 1.0, 0.0)));        // in front of it: free
  EXPECT_GT(h.blocked_headings(), 0u);
  // facing forward in front of the passage costs at least the way in sideways
  EXPECT_GE(h.distance(4.3, 1.0, 0.0), h.distance(4.3, 1.0, M_PI / 2) - 1e-9);
}

TEST(Heuristic, TPostureStatesAreRatedOnTheBodyAwareGraph) {
  const TerrainMap map = worlds::clutter_passage_map_narrowed(0.22);
  const FootstepPlanner planner(ActionSet::nao(), ihms(), PlannerOptions{});
  const PlannerOptions o;
  const DijkstraHeuristic h(map, 5.1, 1.0, o.goal_position_tolerance, planner.heuristic_params(), o.dijkstra_cell,
                            &planner.body_core(), o.heuristic_heading_bins);
  for (const double x : {4.2, 4.3, 4.55}) {
    double least = std::numeric_limits<double>::infinity();
    for (int bin = 0; bin < o.heuristic_heading_bins; ++bin)
      least = std::min(least, h.distance(x, 1.0, -M_PI + (bin + 0.5) * 2 * M_PI / o.heuristic_heading_bins));
    EXPECT_DOUBLE_EQ(h.distance_any_heading(x, 1.0), least) << "x " << x;
  }
}

TEST(Heuristic, WhereTheBodyFitsEverywhereEveryHeadingGetsTheWalkAndJumpValue) {
  const TerrainMap map = worlds::world_heightmap("clutter_course", 1.5, 0.5, 4.2, 1.5, 0.004);   // the steps
  const FootstepPlanner planner(ActionSet::nao(), ihms(), PlannerOptions{});
  const PlannerOptions o;
  const DijkstraHeuristic plain(map, 4.0, 1.0, o.goal_position_tolerance, planner.heuristic_params(), o.dijkstra_cell);
  const DijkstraHeuristic body(map, 4.0, 1.0, o.goal_position_tolerance, planner.heuristic_params(), o.dijkstra_cell,
                               &planner.body_core(), o.heuristic_heading_bins);
  EXPECT_EQ(body.blocked_headings(), 0u);
  for (const double x : {1.7, 2.15, 2.8, 3.5}) {
    ASSERT_TRUE(std::isfinite(plain.distance(x, 1.0))) << "x " << x;
    for (const double theta : {0.0, M_PI / 2, 2.0})
      EXPECT_DOUBLE_EQ(body.distance(x, 1.0, theta), plain.distance(x, 1.0)) << "x " << x << " heading " << theta;
    EXPECT_DOUBLE_EQ(body.distance_any_heading(x, 1.0), plain.distance(x, 1.0)) << "x " << x;
  }
}

TEST(Planner, ClimbsTheClutterCourseStepsUpAndDownWithTheBodyAwareHeuristic) {
  const TerrainMap map = worlds::world_heightmap("clutter_course", 1.4, 0.5, 4.2, 1.5, 0.004);
  PlannerOptions o;
  o.body_aware_heuristic = true;   // deploy/manifests/clutter_sim.yaml
  o.time_limit = 30;               // generous: a test, not a benchmark
  o.cpu_time_limit = true;
  o.stop_after_first = true;
  const FootstepPlanner planner(ActionSet::nao(), ihms(), o);
  const auto r = planner.plan(map, {1.7, 1.0, 0}, {4.0, 1.0, 0});
  ASSERT_TRUE(r.ok()) << r.reason;
  int onto = 0, down = 0;
  for (const auto& t : r.transitions) {
    onto += planner.actions()[t.action].kind == ActionKind::onto;
    down += planner.actions()[t.action].kind == ActionKind::down;
  }
  EXPECT_EQ(onto, 2);
  EXPECT_EQ(down, 2);
  EXPECT_FALSE(planner.check_plan(map, r).has_value());
  // every lead and trail of them keeps height_change_footprint_grow (2 cm) from the risers
  for (const auto& step : r.steps()) {
    if (changes_height(step.kind)) {
      EXPECT_TRUE(footprint_support(map, step.pose, step.foot, planner.limits(), 0.0195).flat(o.flatness))
          << step_action_name(step.kind) << " at x " << step.pose.x;
    }
  }
}

TEST(Planner, TurnsSidewaysThroughTheClutterCoursePassage) {
  const TerrainMap map = worlds::clutter_passage_map(0.30);   // the world's own slot
  PlannerOptions o;
  o.time_limit = 30;   // generous: a test, not a benchmark (bench_footsteps --passage times it)
  o.cpu_time_limit = true;
  o.stop_after_first = true;
  const FootstepPlanner planner(ActionSet::nao(), ihms(), o);
  const auto r = planner.plan(map, {3.8, 1.0, 0}, {5.1, 1.0, 0});
  ASSERT_TRUE(r.ok()) << r.reason;
  int inside = 0;
  for (const auto& s : r.steps())
    if (s.pose.x > 4.42 && s.pose.x < 4.68) {
      ++inside;
      EXPECT_LT(std::abs(std::cos(s.pose.theta)), 0.5) << "a sole in the passage facing along it at x " << s.pose.x;
    }
  EXPECT_GT(inside, 0);
  EXPECT_FALSE(planner.check_plan(map, r).has_value());   // and the plan replays on the map
}

namespace {

/// Ground with uniform noise of +-3 mm, as the camera-built heightmap has after the node's median.
TerrainMap noisy_ground(double sx, double sy, uint32_t seed) {
  TerrainMap m = TerrainMap::flat(sx, sy, 0.004);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> noise(-0.003f, 0.003f);
  for (auto& h : m.heights) h = noise(rng);
  return m;
}

/// A lane along x from start (0.4, 0.6) to goal (1.6, 0.6) with a bar across it: the walk-and-jump
/// heuristic's value at the start.
class WalkAndJumpAcrossALane : public ::testing::Test {
 protected:
  double from_start(const TerrainMap& m) const {
    return DijkstraHeuristic(m, goal.x, goal.y, tol, params).distance(start.x, start.y);
  }
  const FootstepPlanner planner{ActionSet::nao(), ihms(), PlannerOptions{}};
  const HeuristicParams& params = planner.heuristic_params();
  const double tol = 0.05;
  const Pose2 start{0.4, 0.6, 0}, goal{1.6, 0.6, 0};
};

}  // namespace

// The clutter course's bar as the cameras mapped it (clutter_course, seed 1): 6 cm high but 8 cm
// wide (two views 4 cm apart), noisy ground, and its far end not yet seen (unknown: free). A
// step-over clears ~5 cm: the walk-and-jump heuristic must not jump it (it did, and ARA* filled
// the 2 m in front of it until the 5 s limit), while a 4 cm bar stays one jump. (The body-aware
// variant keeps its own graph: combined with this one it closed the 0.30 m passage.)
TEST_F(WalkAndJumpAcrossALane, JumpsOnlyBarsAStepOverClears) {
  // the bar from x 0.976, as the mapped one (0.776-0.856 in the course's odometry frame): the
  // heuristic's 2 cm cells see its width only to a cell, and an 8 cm bar this placed covers five
  auto course = [](double bar_width) {
    TerrainMap m = noisy_ground(2.0, 2.2, 7);
    m.fill_box(0.976, 0.0, 0.976 + bar_width, 1.8, 0.06f);
    m.fill_box(0.9, 1.8, 1.1, 2.2, std::numeric_limits<float>::quiet_NaN());   // the bar's end: not seen
    return m;
  };
  const double straight = goal.x - start.x - tol;
  const double round = 2 * std::hypot(0.6, 1.4) - tol;   // past the bar's (unknown) end at y 1.8-2.2
  EXPECT_GT(from_start(course(0.08)), round - 0.15);
  const double narrow = from_start(course(0.04));
  EXPECT_LT(narrow, straight + params.level_change_cost + 0.1);
  EXPECT_GT(narrow, straight + params.level_change_cost - 0.1);
}

// A bar across a lane 0.30 m wide between tall blocks: a step-over faces along its move and
// sweeps the arms ~0.18 m beside the robot (above 17 cm) in the T posture and after landing, so
// the lane is no jump and the heuristic takes the way round; with the blocks 0.6 m apart it is one.
TEST_F(WalkAndJumpAcrossALane, JumpsNoBarWhereTheArmsHitBlocks) {
  auto gate = [](double width) {
    TerrainMap m = noisy_ground(2.0, 2.2, 11);
    m.fill_box(0.98, 0.0, 1.02, 1.8, 0.05f);                        // the bar
    m.fill_box(0.6, 0.0, 1.4, 0.6 - 0.5 * width, 0.30f);            // blocks along it, both sides
    m.fill_box(0.6, 0.6 + 0.5 * width, 1.4, 1.8, 0.30f);
    return m;
  };
  const double straight = goal.x - start.x - tol;
  EXPECT_LT(from_start(gate(0.60)), straight + params.level_change_cost + 0.1);
  EXPECT_GT(from_start(gate(0.30)), 2 * std::hypot(0.6, 1.2) - tol - 0.15);
}

// Map 6 problem 0 of the benchmark (seed 1) in small: a platform whose only way down towards the
// goal passes a tall block on it. Its walk cells are reached from the start side; the cells in
// front of its edge must not take the goal's cost across it (a plateau of 10^6 states for ARA*'s
// first search): their values stay near those of the walk cells just behind them.
TEST(Heuristic, WalkAndJumpDijkstraCarriesNoCostAcrossWhereTheRobotDoesNotFit) {
  const FootstepPlanner planner(ActionSet::nao(), ihms(), PlannerOptions{});
  const auto& params = planner.heuristic_params();
  TerrainMap m = noisy_ground(1.6, 2.0, 3);
  m.fill_box(0.6, 0.0, 1.1, 0.55, 0.058f);     // the platform, at the map's edge
  m.fill_box(0.79, 0.19, 1.07, 0.40, 0.28f);   // the block on it: 15 cm strips beside it
  m.fill_box(0.55, 0.55, 1.15, 1.5, 0.30f);    // a wall from the platform: the way round is long
  const DijkstraHeuristic h(m, 1.35, 0.25, 0.05, params);
  for (double y : {0.15, 0.3, 0.45}) {
    const double walk = h.distance(0.45, y), edge = h.distance(0.56, y);
    ASSERT_TRUE(std::isfinite(walk) && std::isfinite(edge));
    EXPECT_GT(edge, walk - 0.2) << "at y " << y;
  }
}

TEST(ProblemDump, AFailedProblemReadsBackWithItsOptions) {
  TerrainMap map = TerrainMap::flat(0.4, 0.3, 0.004, -0.1, 0.2);
  map.fill_box(0.1, 0.2, 0.14, 0.5, 0.05f);
  PlanningProblem problem;
  problem.start = {0.0, 0.3, 0.5};
  problem.goal = {0.25, 0.35, -1.0};
  problem.options.time_limit = 5;
  problem.options.body_aware_heuristic = true;
  problem.options.special_footprint_grow = 0.012;
  problem.options.goal_yaw_tolerance = 0.2;
  problem.level_tolerance = 0.005;
  problem.outcome = "timeout: no plan within 5 s";
  const std::string base = ::testing::TempDir() + "fsp_problem";
  ASSERT_TRUE(write_problem(base, map, problem));
  const auto back = read_problem(base + "_problem.txt");
  ASSERT_TRUE(back);
  EXPECT_NEAR(back->start.theta, 0.5, 1e-9);
  EXPECT_NEAR(back->goal.x, 0.25, 1e-9);
  EXPECT_NEAR(back->goal.theta, -1.0, 1e-9);
  EXPECT_DOUBLE_EQ(back->options.time_limit, 5);
  EXPECT_TRUE(back->options.body_aware_heuristic);
  EXPECT_NEAR(back->options.special_footprint_grow, 0.012, 1e-12);
  EXPECT_NEAR(back->options.goal_yaw_tolerance, 0.2, 1e-9);
  EXPECT_NEAR(back->level_tolerance, 0.005, 1e-12);
  EXPECT_FALSE(back->feet) << "feet side by side";
  problem.feet = StandingFeet{{0.01, 0.25, 0.5}, {-0.02, 0.35, 0.45}, Foot::left};
  ASSERT_TRUE(write_problem(base, map, problem));
  const auto apart = read_problem(base + "_problem.txt");
  ASSERT_TRUE(apart && apart->feet);
  EXPECT_EQ(apart->feet->stance, Foot::left);
  EXPECT_NEAR(apart->feet->right.x, 0.01, 1e-9);
  EXPECT_NEAR(apart->feet->left.y, 0.35, 1e-9);
  EXPECT_NEAR(apart->feet->left.theta, 0.45, 1e-9);
  const auto grid = humanav::grid::read_height_dump(base + "_map.bin");
  ASSERT_TRUE(grid);
  EXPECT_FLOAT_EQ(*grid->height_at(0.12, 0.3), 0.05f);

  std::ofstream(base + "_bad.txt") << "start 0 0 0\ngoal 1 1 0\nflatnes 0.01\n";
  std::string why;
  EXPECT_FALSE(read_problem(base + "_bad.txt", &why));
  EXPECT_NE(why.find("unknown key 'flatnes'"), std::string::npos) << why;
  std::ofstream(base + "_bad.txt") << "start 0 0 0\n";
  EXPECT_FALSE(read_problem(base + "_bad.txt", &why));
  EXPECT_NE(why.find("needs a start and a goal"), std::string::npos) << why;
}
