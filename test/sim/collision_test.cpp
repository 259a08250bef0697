// Scene geometry (FCL objects, foot support) and whole-body collision and fall detection of the
// walking engine: walls, the 6 cm bar of thesis 5.4, a 5 cm platform, holes.

#include "walking_test_util.hpp"

#include <humanav/sim/scene_geometry.hpp>

#include <gtest/gtest.h>

#include <optional>

namespace humanav::sim {
namespace {

using namespace testing;
using geometry::Pose2;

// ---------------------------------------------------------------- scene geometry

TEST(SceneGeometry, SurfaceHeightOfEveryWalkableShape) {
  SceneObject box = box_ahead("box", 1.0, {0.4, 0.4, 0.05}, true);
  SceneObject ramp;
  ramp.name = "ramp";
  ramp.type = SceneObject::Type::ramp;
  ramp.size = {1.0, 0.5, 0.1};   // rises 10 cm over 1 m along +x
  ramp.pose = geometry::pose_from_xyz_rpy(2.0, 0, 0, 0, 0, 0);
  ramp.walkable = true;
  SceneObject stairs;
  stairs.name = "stairs";
  stairs.type = SceneObject::Type::stairs;
  stairs.steps = 3;
  stairs.step_height = 0.04;
  stairs.step_depth = 0.2;
  stairs.size = {0.6, 0.6, 0.12};
  stairs.pose = geometry::pose_from_xyz_rpy(0, 2.0, 0, 0, 0, 0);
  stairs.walkable = true;
  SceneObject drum;
  drum.name = "drum";
  drum.type = SceneObject::Type::cylinder;
  drum.size = {0.2, 0.2, 0.3};
  drum.pose = geometry::pose_from_xyz_rpy(-1.0, 0, 0, 0, 0, 0);
  drum.walkable = true;
  SceneObject obstacle = box_ahead("obstacle", -2.0, {0.3, 0.3, 0.2}, false);
  const Scene scene = scene_with({box, ramp, stairs, drum, obstacle});
  const SceneGeometry world(scene);

  EXPECT_NEAR(*world.surface_height(0.0, 0.0, 1.0), 0.0, 1e-12);          // floor
  EXPECT_NEAR(*world.surface_height(1.2, 0.0, 1.0), 0.05, 1e-12);         // box top
  EXPECT_NEAR(*world.surface_height(1.2, 0.0, 0.03), 0.0, 1e-12);         // below the top: the floor
  EXPECT_NEAR(*world.surface_height(2.5, 0.0, 1.0), 0.05, 1e-9);          // ramp half way up
  EXPECT_NEAR(*world.surface_height(2.9, 0.1, 1.0), 0.09, 1e-9);
  EXPECT_NEAR(*world.surface_height(2.9, 0.1, 0.08), 0.0, 1e-9);          // under the slope: the floor
  EXPECT_NEAR(*world.surface_height(0.1, 2.0, 1.0), 0.04, 1e-12);         // first tread
  EXPECT_NEAR(*world.surface_height(0.5, 2.0, 1.0), 0.12, 1e-12);         // third tread
  EXPECT_NEAR(*world.surface_height(-1.0, 0.1, 1.0), 0.3, 1e-12);         // cylinder top
  EXPECT_NEAR(*world.surface_height(-1.85, 0.0, 1.0), 0.0, 1e-12);        // non-walkable: not support
  EXPECT_FALSE(world.surface_height(50.0, 0.0, 1.0).has_value());         // off the floor
  EXPECT_FALSE(world.surface_height(0.0, 0.0, -0.01).has_value());        // nothing below
  EXPECT_EQ(world.bodies().size(), 1u + 1 + 1 + 3 + 1 + 1);               // stairs: a box per step
}

TEST(SceneGeometry, MovingObjectsFollowTheirScript) {
  SceneObject walker;
  walker.name = "walker";
  walker.type = SceneObject::Type::person;
  walker.size = {0.3, 0.45, 1.7};
  walker.is_static = false;
  Motion m;
  m.waypoints = {{0, 0, 0}, {2, 0, 0}};
  m.speed = 0.5;
  walker.motion = m;
  const Scene scene = scene_with({walker});
  SceneGeometry world(scene);
  world.update(2.0);   // 1 m along
  double lowest_x = 1e9, highest_x = -1e9;
  for (const auto& body : world.bodies()) {
    if (body.name != "walker") continue;
    const auto& aabb = body.collision->getAABB();
    lowest_x = std::min(lowest_x, aabb.min_.x());
    highest_x = std::max(highest_x, aabb.max_.x());
  }
  EXPECT_GT(lowest_x, 0.6);
  EXPECT_LT(highest_x, 1.4);
}

// ---------------------------------------------------------------- collisions and falls

class Collisions : public ::testing::Test {
 protected:
  robot::RobotModel nominal = robot::RobotModel::nao();
  TrueRobot exact = TrueRobot::exact(nominal);
};

TEST_F(Collisions, WalkingIntoAWallReportsAContact) {
  const Scene scene = scene_with({box_ahead("wall", 0.5, {0.1, 2.0, 1.0}, false)});
  WalkingEngine e(exact, scene, WalkingParams{});
  EXPECT_TRUE(e.contacts().empty());
  ASSERT_TRUE(e.command(WalkCommand{1, 0.1, 0, 0}).accepted);
  // The body is kinematic: it is not pushed back, it keeps reporting the contact.
  std::optional<Contact> first;
  run_for(e, 10.0, [&] {
    for (const auto& c : e.contacts())
      if (c.object == "wall" && !first) first = c;
  });
  ASSERT_TRUE(first.has_value());
  EXPECT_GT(first->depth, 0.0);
  EXPECT_NEAR(first->point.x(), 0.5, 0.02);
  EXPECT_FALSE(first->link.empty());
  EXPECT_GE(e.counters().world_collisions, 1u);
  bool event = false;
  for (const auto& ev : e.take_events())
    event |= ev.kind == MotionEvent::Kind::collision && ev.text.find("wall") != std::string::npos;
  EXPECT_TRUE(event);
}

TEST_F(Collisions, StandingAndWalkingOnTheFloorIsNoCollision) {
  const Scene scene = scene_with({});
  WalkingEngine e(exact, scene, WalkingParams{});
  ASSERT_TRUE(e.command(WalkCommand{1, 0.1, 0, 0.1}).accepted);
  run_for(e, 10.0);
  EXPECT_EQ(e.counters().world_collisions, 0u);
  EXPECT_EQ(e.counters().self_collisions, 0u);
  EXPECT_FALSE(e.fallen());
}

/// Robot facing +x with the bar (or platform) 3.5 cm before its toes. The T-step turns the left
/// foot 90 deg beside the right toes, the right foot crosses over (landing in the T relation),
/// and the left foot follows to stand beside it (docs/walking.md, "Step-over").
std::vector<RelativeFootstep> cross_sequence(FootstepAction action, double height, double right_x) {
  const Pose2 right0{0, -0.0475, 0}, left_t{0.05, 0.0625, M_PI / 2}, right1{right_x, -0.0475, 0},
      left1{right_x, 0.0475, 0};
  return {step_between(Foot::left, right0, left_t, FootstepAction::t_step),
          step_between(Foot::right, left_t, right1, action, height),
          step_between(Foot::left, right1, left1, action, 0.0)};
}

/// How far the left footprint (sole pose `left`, URDF foot box) stays outside the right one at
/// `right` in the plane: the smallest distance of a corner of either to the other's rectangle
/// (negative: inside).
double footprint_gap(const Pose3& left, const Pose3& right) {
  const robot::Footprint foot;
  const auto corners = [&](const Pose3& sole, Foot which) {
    std::vector<Eigen::Vector2d> out;
    for (const Eigen::Vector2d& c : robot::footprint_corners(foot, which, {}, 0.0))
      out.push_back((sole * Eigen::Vector3d(c.x(), c.y(), 0)).head<2>());
    return out;
  };
  const auto outside = [&](const Eigen::Vector2d& p, const Pose3& sole, Foot which) {   // signed distance to the rectangle
    const Eigen::Vector3d q = sole.inverse() * Eigen::Vector3d(p.x(), p.y(), sole.translation().z());
    const Eigen::Vector2d centre = foot.centre(which);
    const double dx = std::abs(q.x() - centre.x()) - 0.5 * foot.length, dy = std::abs(q.y() - centre.y()) - 0.5 * foot.width;
    return dx > 0 && dy > 0 ? std::hypot(dx, dy) : std::max(dx, dy);
  };
  double gap = 1e9;
  for (const auto& p : corners(left, Foot::left)) gap = std::min(gap, outside(p, right, Foot::right));
  for (const auto& p : corners(right, Foot::right)) gap = std::min(gap, outside(p, left, Foot::left));
  return gap;
}

/// The gap between the footprints of feet standing side by side (1.9 cm).
double standing_gap() {
  const robot::Footprint foot;
  return GaitParams{}.stand_foot_separation - foot.width + 2 * foot.outward_y;
}

TEST(SpecialActions, TheTrailTurnsBackBeforeItPassesTheLeadsHeel) {
  // The trail (the T foot) swings from the T posture to 2 cm ahead of the lead. Turning all the
  // way along its move, its inner heel corner swept through the lead's heel - within 5 mm on the
  // exact robot, and with 1.2 deg joint offsets it touched on 10 of 20 drawn robots stepping onto
  // a platform. Turned back within 60 % of the move it keeps its distance while beside the lead.
  const auto closest_approach = [](FootstepAction action, double turn_within) {
    GaitParams gait;
    gait.over.turn_within = gait.onto.turn_within = turn_within;
    GaitState lead_stance;   // the lead (right) carries; the trail (left) stands in the T posture
    lead_stance.stance = Foot::right;
    lead_stance.other_sole = geometry::to_pose3(geometry::relative({0.25, -0.0475, 0}, {0.05, 0.0625, M_PI / 2}));
    const RelativeFootstep trail = step(Foot::left, 0.02, 0.095, 0, action, 0.0);
    const GaitPhase phase = plan_step(lead_stance, trail, false, true, gait);
    double closest = 1e9;
    for (int k = 0; k <= 400; ++k) {
      const Pose3 sole = sample_phase(phase, phase.duration * k / 400.0, gait).swing;
      if (sole.translation().z() < 0.07) closest = std::min(closest, footprint_gap(sole, Pose3::Identity()));
    }
    return closest;
  };
  for (FootstepAction action : {FootstepAction::over, FootstepAction::onto}) {
    EXPECT_GT(closest_approach(action, GaitParams{}.onto.turn_within), standing_gap() - 1e-4) << step_action_name(action);
  }
  // (The step-over's trail passes 8 cm up, above the lead's foot box.)
  EXPECT_LT(closest_approach(FootstepAction::onto, 1.0), standing_gap() - 0.003) << "turning all the way";
}

TEST(TStep, TheTurningFootSwingsLittleBeyondWhereItsToesStartedAndStaysOffTheStanceFoot) {
  // The room a bar has before the step-over ends where the T-step's swept foot reaches (the
  // planner's IHMs, docs/walking.md). Pivoting on the inner heel corner swung the foot 2.3 cm
  // beyond where its toes started; on the inner edge under the ankle 1.1 cm.
  const GaitParams gait;
  RelativeFootstep t;
  t.swing_foot = Foot::left;
  t.displacement = {0.03, 0.125, M_PI / 2};
  t.action = FootstepAction::t_step;
  const GaitPhase phase = plan_step(standing_state(Foot::right, gait), t, true, true, gait);
  const robot::Footprint foot;
  const double toe = foot.center_x + 0.5 * foot.length;
  double ahead = -1, inner = 1;
  for (int k = 0; k <= 200; ++k) {
    const Pose3 sole = sample_phase(phase, phase.duration * k / 200.0, gait).swing;
    for (const Eigen::Vector2d& c : robot::footprint_corners(foot, Foot::left, {}, 0.0)) {
      const Eigen::Vector3d corner = sole * Eigen::Vector3d(c.x(), c.y(), 0);
      ahead = std::max(ahead, corner.x());
      if (corner.x() > toe - foot.length && corner.x() < toe) inner = std::min(inner, corner.y());
    }
  }
  EXPECT_LT(ahead, toe + 0.012);   // 11.1 cm ahead of the stance sole (the inner heel pivot: 12.3)
  EXPECT_GT(inner, robot::footprint_corners(foot, Foot::right, {}, 0.0)[2].y());   // never over the stance foot (its outer edge)
}

TEST_F(Collisions, StepOverTheSixCentimetreBarAfterATStep) {
  const Scene scene = scene_with({box_ahead("bar", 0.135, {0.06, 1.0, 0.06}, false)});
  for (uint64_t seed : {1, 2, 3}) {
    WalkingParams wp;  WalkingEngine e(exact, scene, wp, seed);
    auto result = e.command(command_of(cross_sequence(FootstepAction::over, 0.0, 0.27)));
    ASSERT_TRUE(result.accepted) << result.reason;
    run_until_still(e);
    EXPECT_FALSE(e.fallen()) << e.status().reason;
    EXPECT_EQ(e.status().state, WalkState::done);
    EXPECT_EQ(e.counters().world_collisions, 0u) << "seed " << seed;
    EXPECT_EQ(e.counters().self_collisions, 0u) << "seed " << seed;
    EXPECT_GT(e.sole_pose(Foot::left).translation().x() - 0.06, 0.195);    // both heels beyond the bar
    EXPECT_GT(e.sole_pose(Foot::right).translation().x() - 0.06, 0.195);
    EXPECT_LT(e.max_ik_error(), 0.002);
  }
}

TEST_F(Collisions, TurningWalksOfDrawnRobotsKeepTheirFeetApart) {
  // The true robot's joint offsets (1.2 deg per joint) shift a swinging foot by several mm
  // toward the stance foot, which the controller does not know. Feet standing apart leave 1.9 cm
  // (the foot box lies 6 mm outward of the ankle); a turning step is clipped to the controller's
  // foot clearance. With 1 mm of it, 6 of 20 drawn robots touched feet turning in place.
  const Scene scene = scene_with({});
  for (const WalkCommand& walk : {WalkCommand{1, 0.1, 0, 0}, WalkCommand{1, 0.0, 0, 0.4}, WalkCommand{1, 0.05, 0, 0.3}}) {
    int touched = 0;
    for (uint64_t seed = 1; seed <= 20; ++seed) {
      RobotErrorModel errors;
      errors.seed = seed;
      const TrueRobot drawn = TrueRobot::draw(nominal, errors);
      WalkingEngine e(drawn, scene, WalkingParams{}, seed);
      ASSERT_TRUE(e.command(walk).accepted);
      run_for(e, 8.0);
      touched += e.counters().self_collisions > 0;
    }
    EXPECT_EQ(touched, 0) << "vx " << walk.vx << " vtheta " << walk.vtheta;
  }
}

TEST_F(Collisions, PlanarStepIntoTheBarIsACollision) {
  const Scene scene = scene_with({box_ahead("bar", 0.135, {0.06, 1.0, 0.06}, false)});
  WalkingEngine e(exact, scene, WalkingParams{});
  ASSERT_TRUE(e.command(command_of({step(Foot::left, 0.08, 0.095, 0), step(Foot::right, 0.08, -0.095, 0)})).accepted);
  run_until_still(e);
  EXPECT_GE(e.counters().world_collisions, 1u);
  bool bar = false;
  for (const auto& ev : e.take_events())
    bar |= ev.kind == MotionEvent::Kind::collision && ev.text.find("bar") != std::string::npos;
  EXPECT_TRUE(bar);
}

TEST_F(Collisions, StepOntoTheFiveCentimetrePlatformWithStepOnto) {
  const Scene scene = scene_with({box_ahead("platform", 0.135, {0.3, 0.8, 0.05}, true)});
  WalkingEngine e(exact, scene, WalkingParams{});
  auto result = e.command(command_of(cross_sequence(FootstepAction::onto, 0.05, 0.25)));
  ASSERT_TRUE(result.accepted) << result.reason;
  run_until_still(e);
  EXPECT_FALSE(e.fallen()) << e.status().reason;
  EXPECT_EQ(e.status().state, WalkState::done);
  EXPECT_NEAR(e.sole_pose(Foot::left).translation().z(), 0.05, 1e-6);
  EXPECT_NEAR(e.sole_pose(Foot::right).translation().z(), 0.05, 1e-6);
  EXPECT_NEAR(e.torso_pose().translation().z(), 0.05 + 0.31, 0.005);
  EXPECT_EQ(e.counters().world_collisions, 0u);
  EXPECT_EQ(e.counters().self_collisions, 0u);

  // And down again over the far edge (x = 0.435), planned from where the feet are now (the
  // feet slipped a little on the way up): T-step on the platform, step-down, the other foot follows.
  const Pose2 right = geometry::to_pose2(e.sole_pose(Foot::right));
  const Pose2 left_t = geometry::compose(right, Pose2{0.05, 0.11, M_PI / 2});
  const Pose2 right_down{0.435 + 0.075, right.y, right.theta};    // heel 1.5 cm beyond the edge
  const Pose2 left_down = geometry::compose(right_down, Pose2{0, 0.095, 0});
  result = e.command(command_of({step_between(Foot::left, right, left_t, FootstepAction::t_step),
                                 step_between(Foot::right, left_t, right_down, FootstepAction::down, -0.05),
                                 step_between(Foot::left, right_down, left_down, FootstepAction::down, 0.0)},
                                2));
  ASSERT_TRUE(result.accepted) << result.reason;
  run_until_still(e);
  EXPECT_FALSE(e.fallen()) << e.status().reason;
  EXPECT_NEAR(e.sole_pose(Foot::left).translation().z(), 0.0, 1e-6);
  EXPECT_NEAR(e.sole_pose(Foot::right).translation().z(), 0.0, 1e-6);
  EXPECT_EQ(e.counters().world_collisions, 0u);
  EXPECT_EQ(e.counters().self_collisions, 0u);
  for (const auto& ev : e.take_events())
    if (ev.kind == MotionEvent::Kind::collision || ev.kind == MotionEvent::Kind::self_collision)
      ADD_FAILURE() << ev.stamp_ns * 1e-9 << " s: " << ev.text;
}

TEST_F(Collisions, PlanarStepOntoThePlatformIsAFall) {
  // A planar step covers at most half a foot: half the sole lands on the platform's edge.
  const Scene scene = scene_with({box_ahead("platform", 0.105, {0.5, 0.8, 0.05}, true)});
  WalkingEngine e(exact, scene, exact_params());
  ASSERT_TRUE(e.command(command_of({step(Foot::left, 0.08, 0.095, 0), step(Foot::right, 0.08, -0.095, 0)})).accepted);
  run_until_still(e);
  EXPECT_TRUE(e.fallen());
  EXPECT_EQ(e.status().state, WalkState::fallen);
  EXPECT_EQ(e.counters().falls, 1u);
  EXPECT_NE(e.status().reason.find("the left foot is supported under only"), std::string::npos) << e.status().reason;
  EXPECT_LT(e.torso_pose().translation().z(), 0.15);   // lying down
  bool event = false;
  for (const auto& ev : e.take_events()) event |= ev.kind == MotionEvent::Kind::fall;
  EXPECT_TRUE(event);
  // Further walking is refused until the robot is reset.
  auto walk = e.command(WalkCommand{2, 0.1, 0, 0});
  EXPECT_FALSE(walk.accepted);
  EXPECT_NE(walk.reason.find("fallen"), std::string::npos);
  EXPECT_FALSE(e.command(straight_steps(2, 0.05)).accepted);
  e.reset();
  EXPECT_FALSE(e.fallen());
  EXPECT_EQ(e.status().state, WalkState::idle);
  EXPECT_TRUE(e.command(WalkCommand{3, -0.05, 0, 0}).accepted);
}

TEST_F(Collisions, LevelActionOntoHigherGroundIsAFall) {
  // The step-over lands its whole sole on a 5 cm platform: too high for a level action.
  const Scene scene = scene_with({box_ahead("platform", 0.135, {0.5, 0.8, 0.05}, true)});
  WalkingEngine e(exact, scene, exact_params());
  ASSERT_TRUE(e.command(command_of(cross_sequence(FootstepAction::over, 0.0, 0.27))).accepted);
  run_until_still(e);
  EXPECT_TRUE(e.fallen());
  EXPECT_NE(e.status().reason.find("landed 5.0 cm from the stance foot's height; a step-over step allows"),
            std::string::npos)
      << e.status().reason;
}

TEST_F(Collisions, SteppingOverAnEdgeIntoAHoleIsAFall) {
  Scene scene;
  scene.name = "ledge";
  SceneObject floor = floor_plane(1.0);   // the floor ends 12 cm in front of the toes
  floor.pose = geometry::pose_from_xyz_rpy(-0.28, 0, 0, 0, 0, 0);
  scene.objects.push_back(floor);
  WalkingEngine e(exact, scene, exact_params());
  ASSERT_TRUE(e.command(command_of({step(Foot::left, 0.08, 0.095, 0), step(Foot::right, 0.08, -0.095, 0),
                                    step(Foot::left, 0.08, 0.095, 0)}))
                  .accepted);
  run_until_still(e);
  EXPECT_TRUE(e.fallen());
  EXPECT_NE(e.status().reason.find("supported under only"), std::string::npos) << e.status().reason;
}

TEST_F(Collisions, StepOntoWithTheWrongHeightIsAFall) {
  const Scene scene = scene_with({box_ahead("platform", 0.135, {0.5, 0.8, 0.05}, true)});
  WalkingEngine e(exact, scene, exact_params());
  ASSERT_TRUE(e.command(command_of(cross_sequence(FootstepAction::onto, 0.02, 0.25))).accepted);
  run_until_still(e);
  EXPECT_TRUE(e.fallen());
  EXPECT_NE(e.status().reason.find("commanded 2.0 cm"), std::string::npos) << e.status().reason;
}

TEST_F(Collisions, ATrailLandedAheadOfTheLeadKeepsItsHeelOffTheBarWhenTheNextStepSlips) {
  // The gait never moves a resting heel back; slip does: the next landing slides the robot back as
  // a rigid body (stride loss of the 6 cm step, ~7 mm, plus noise), the trail's heel with it. With
  // the lead's heel 8 mm beyond the bar (what its 22 cm reach leaves, docs/navigation_in_clutter.md)
  // a trail landed beside it slid into the bar on most seeds; the planner's step-over lands the
  // trail 2 cm ahead (footstep_planner/actions.cpp). The lead is aimed from where the T foot
  // really stands, as the navigator aims it from the measured T.
  const Scene scene = scene_with({box_ahead("bar", 0.135, {0.06, 1.0, 0.06}, false)});
  const double bar_far_x = 0.195, heel = 0.06, gap = 0.008, lead_x = bar_far_x + heel + gap;
  const Pose2 right0{0, -0.0475, 0}, left_t{0.05, 0.0625, M_PI / 2}, right1{lead_x, -0.0475, 0};
  for (double trail_ahead : {0.0, 0.02}) {
    int runs = 0, touched = 0;
    for (uint64_t seed = 1; seed <= 20; ++seed) {
      WalkingEngine e(exact, scene, WalkingParams{}, seed);
      ASSERT_TRUE(e.command(command_of({step_between(Foot::left, right0, left_t, FootstepAction::t_step)})).accepted);
      run_until_still(e);
      const Pose2 t_foot = geometry::to_pose2(e.sole_pose(Foot::left));
      const Pose2 left1{lead_x + trail_ahead, 0.0475, 0};
      const auto result = e.command(command_of({step_between(Foot::right, t_foot, right1, FootstepAction::over),
                                                step_between(Foot::left, right1, left1, FootstepAction::over),
                                                step(Foot::right, 0.06, -0.095, 0), step(Foot::left, 0.06, 0.095, 0)},
                                               2));
      if (!result.accepted) continue;   // the T landed too far back for the lead's reach (the navigator re-plans)
      ++runs;
      run_until_still(e);
      EXPECT_FALSE(e.fallen()) << e.status().reason;
      touched += e.counters().world_collisions > 0;
    }
    EXPECT_GE(runs, 12);
    if (trail_ahead == 0) EXPECT_GE(touched, runs / 2) << "trail beside the lead";
    else EXPECT_EQ(touched, 0) << "trail " << trail_ahead << " m ahead of the lead";
  }
}

}  // namespace
}  // namespace humanav::sim
