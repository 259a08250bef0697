// nearest_standable_centre: a stance the map refuses (the pose estimate and the heightmap disagree
// by a centimetre at a bar) starts the plan from the nearest stance the map accepts.
#include <humanav/footstep_planner/start_pose.hpp>

#include "cached_ihms.hpp"

#include <gtest/gtest.h>

using namespace humanav::footstep_planner;
using humanav::geometry::Pose2;

namespace {

using humanav::footstep_planner::testing::ihms;

TerrainMap bar_map() {
  TerrainMap m = TerrainMap::flat(1.0, 1.0, 0.004);
  m.fill_box(0.60, 0.0, 0.64, 1.0, 0.06);   // a 6 cm bar, 4 cm deep, at x 0.60 .. 0.64
  return m;
}

/// The centre whose toes reach `overlap` m into the bar (the sole's front edge from the limits).
Pose2 toes_into_bar(const FootstepPlanner& planner, double overlap) {
  const EngineLimits limits;
  const double front = limits.foot.center_x + 0.5 * limits.foot.length;
  return {0.60 - planner.options().footprint_grow - front + overlap, 0.5, 0.0};
}

}  // namespace

TEST(StartPose, AStanceTheMapAcceptsStaysWhereItIs) {
  const FootstepPlanner planner(ActionSet::nao(), ihms());
  const auto s = nearest_standable_centre(planner, bar_map(), {0.3, 0.5, 0.0}, 0.03);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->distance, 0.0);
  EXPECT_EQ(s->centre.x, 0.3);
}

TEST(StartPose, ToesOverTheBarEdgeMoveBackJustClearOfIt) {
  const FootstepPlanner planner(ActionSet::nao(), ihms());
  const TerrainMap map = bar_map();
  const Pose2 estimated = toes_into_bar(planner, 0.01);
  ASSERT_TRUE(planner.standing_problem(map, estimated)) << "the test needs a refused stance";
  const auto s = nearest_standable_centre(planner, map, estimated, 0.03);
  ASSERT_TRUE(s);
  EXPECT_FALSE(planner.standing_problem(map, s->centre));
  EXPECT_LT(s->centre.x, estimated.x);                 // away from the bar
  EXPECT_GE(estimated.x - s->centre.x, 0.01 - 1e-9);   // at least the overlap ...
  EXPECT_LE(s->distance, 0.01 + 0.004 + 0.005 + 1e-9);  // ... and not much more (cells, search step)
  EXPECT_EQ(s->centre.theta, estimated.theta);
}

TEST(StartPose, NothingWithinTheShiftIsNullopt) {
  const FootstepPlanner planner(ActionSet::nao(), ihms());
  const TerrainMap map = bar_map();
  EXPECT_FALSE(nearest_standable_centre(planner, map, toes_into_bar(planner, 0.02), 0.005));
  EXPECT_FALSE(nearest_standable_centre(planner, map, {0.62, 0.5, 0.0}, 0.03));   // astride the bar
}

TEST(StartPose, TheGroundUnderTheFeetIsWhereTheFeetStand) {
  // The map has the bar's edge a centimetre under the toes; the robot stands there (its soles
  // measured 2 mm above the floor). Under the feet the map becomes the floor, the rest of the bar
  // stays, and the plan starts from the stance itself.
  const FootstepPlanner planner(ActionSet::nao(), ihms());
  const TerrainMap map = bar_map();
  const Pose2 stance = toes_into_bar(planner, 0.01);
  ASSERT_TRUE(planner.standing_problem(map, stance));
  const TerrainMap fixed = with_ground_under_feet(planner, map, FootstepPlanner::side_by_side(stance), 0.002);
  EXPECT_FALSE(planner.standing_problem(fixed, stance)) << *planner.standing_problem(fixed, stance);
  EXPECT_FLOAT_EQ(fixed.height_at(0.603, 0.5 + 0.0475), 0.0f);   // under the left toes
  EXPECT_FLOAT_EQ(fixed.height_at(0.63, 0.5), 0.06f);            // beyond them: still the bar
  EXPECT_FLOAT_EQ(fixed.height_at(0.603, 0.5 + 0.11), 0.06f);    // beside the left foot: not touched
  const auto r = planner.plan(fixed, stance, {0.3, 0.5, 0.0});
  ASSERT_TRUE(r.ok()) << status_name(r.status) << ": " << r.reason;
  EXPECT_NEAR(r.transitions.front().from.z, 0.0, 1e-9);
  EXPECT_NEAR(FootstepPlanner::centre_of(r.transitions.front().from).x, stance.x, 1e-9);
}

TEST(StartPose, ABodyWithinTheSafetyCellsOfAWallStartsBesideIt) {
  // Sideways in a passage the robot stands a few millimetres closer to an arm-height wall than
  // the standing IHM's safety cells allow. The ground under the feet does not clear the body;
  // the plan starts from the nearest stance that map accepts, away from the wall.
  const FootstepPlanner planner(ActionSet::nao(), ihms());
  const Pose2 stance{0.5, 0.5, 0.0};
  TerrainMap map = TerrainMap::flat(1.0, 1.0, 0.004);
  // The wall's face (left of the robot) moves in until the standing body touches it.
  for (double face = 0.9; face > 0.55; face -= 0.004) {
    map = TerrainMap::flat(1.0, 1.0, 0.004);
    map.fill_box(0.0, face, 1.0, 1.0, 0.40);
    if (planner.standing_problem(map, stance)) break;
  }
  const auto refused = planner.standing_problem(map, stance);
  ASSERT_TRUE(refused) << "the test needs a wall the standing body touches";
  EXPECT_NE(refused->find("body collides"), std::string::npos) << *refused;
  const TerrainMap fixed = with_ground_under_feet(planner, map, FootstepPlanner::side_by_side(stance), 0.0);
  ASSERT_TRUE(planner.standing_problem(fixed, stance)) << "the feet's ground leaves the body's collision";
  const auto s = nearest_standable_centre(planner, fixed, stance, 0.03);
  ASSERT_TRUE(s);
  EXPECT_GT(s->distance, 0.0);
  EXPECT_LT(s->centre.y, stance.y) << "away from the wall";
  EXPECT_FALSE(planner.standing_problem(fixed, s->centre));
}
