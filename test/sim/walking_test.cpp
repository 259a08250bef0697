// Walking engine: command validation, execution of steps and velocity walks, sway, joint
// trajectories, fixed base, determinism.

#include "walking_test_util.hpp"

#include <humanav/robot/odometry.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <deque>

namespace humanav::sim {
namespace {

using namespace testing;

class Walking : public ::testing::Test {
 protected:
  robot::RobotModel nominal = robot::RobotModel::nao();
  TrueRobot exact = TrueRobot::exact(nominal);
  Scene scene = scene_with({});
};

void expect_unmoved(const WalkingEngine& e, const Pose3& torso) {
  EXPECT_LT((e.torso_pose().translation() - torso.translation()).norm(), 1e-9);
  EXPECT_LT(geometry::rotation_angle(e.torso_pose().linear(), torso.linear()), 1e-9);
}

// ---------------------------------------------------------------- command validation

TEST_F(Walking, RejectsFootstepsOutsideTheControllerLimitsAndStaysPut) {
  WalkingEngine e(exact, scene, exact_params());
  run_for(e, 0.2);
  const Pose3 start = e.torso_pose();
  struct Case {
    RelativeFootstep step;
    std::string reason;
  } cases[] = {
      {step(Foot::left, 0.12, 0.095, 0), "forward displacement"},
      {step(Foot::left, -0.06, 0.095, 0), "forward displacement"},
      {step(Foot::left, 0.0, 0.05, 0), "lateral separation"},            // feet would cross
      {step(Foot::left, 0.0, 0.20, 0), "lateral separation"},
      {step(Foot::right, 0.0, 0.095, 0), "lateral separation"},          // right foot to the left
      {step(Foot::left, 0.0, 0.12, 0.8), "rotation"},
      {step(Foot::left, 0.0, 0.12, 0, FootstepAction::planar, 0.05), "height"},
      {step(Foot::right, 0.0, -0.12, 0, FootstepAction::over), "must follow a T-step"},
      {step(Foot::right, 0.0, -0.12, 0, FootstepAction::onto, 0.05), "must follow a T-step"},
      {step(Foot::left, 0.0, 0.12, 0.4, FootstepAction::t_step), "|rotation|"},
  };
  uint32_t id = 10;
  for (const auto& c : cases) {
    auto result = e.command(command_of({c.step}, ++id));
    EXPECT_FALSE(result.accepted) << c.reason;
    EXPECT_NE(result.reason.find(c.reason), std::string::npos) << result.reason;
    EXPECT_EQ(e.status().state, WalkState::rejected);
    EXPECT_EQ(e.status().command_id, id);
    EXPECT_EQ(e.status().reason, result.reason);
    run_for(e, 1.0);
    expect_unmoved(e, start);
    EXPECT_EQ(e.status().steps_queued, 0u);
  }
}

TEST_F(Walking, RejectsAWholeCommandWhenOneStepIsBadAndNamesIt) {
  WalkingEngine e(exact, scene, exact_params());
  auto c = straight_steps(4, 0.05);
  c.steps[2].displacement.x = 0.2;
  auto result = e.command(c);
  ASSERT_FALSE(result.accepted);
  EXPECT_EQ(result.reason.rfind("step 2:", 0), 0u) << result.reason;
  EXPECT_EQ(e.status().steps_queued, 0u);
}

TEST_F(Walking, RejectsStepOntoHigherThanSevenCentimetres) {
  WalkingEngine e(exact, scene, exact_params());
  auto result = e.command(command_of({step(Foot::left, 0.0, 0.12, M_PI / 2, FootstepAction::t_step),
                                      step(Foot::right, -0.11, -0.2, -M_PI / 2, FootstepAction::onto, 0.09)}));
  ASSERT_FALSE(result.accepted);
  EXPECT_NE(result.reason.find("height 9 cm outside [-7 cm, 7 cm]"), std::string::npos) << result.reason;
}

TEST_F(Walking, AcceptsAndExecutesTheTwelveReferenceStepsForBothFeet) {
  // nao.md: swing foot relative to the right stance foot; mirrored for the left stance foot.
  const double reference[12][3] = {{0, .16, 0},     {.08, .09, 0},   {-.04, .09, 0}, {0, .12, 0},
                                   {.05, .14, 0},   {.01, .13, -.5}, {.015, .10, .5}, {.04, .12, .3},
                                   {-.03, .12, .5}, {.06, .12, 0},   {.04, .10, 0},  {-.02, .12, 0}};
  for (const auto& r : reference)
    for (Foot swing : {Foot::left, Foot::right}) {
      const double mirror = swing == Foot::left ? 1 : -1;
      WalkingEngine e(exact, scene, exact_params());
      auto result = e.command(command_of({step(swing, r[0], mirror * r[1], mirror * r[2])}));
      ASSERT_TRUE(result.accepted) << result.reason;
      run_until_still(e);
      EXPECT_EQ(e.status().state, WalkState::done);
      EXPECT_EQ(e.status().steps_done, 1u);
      EXPECT_EQ(e.counters().world_collisions, 0u);
      EXPECT_EQ(e.counters().self_collisions, 0u) << "reference step " << r[0] << " " << r[1] << " " << r[2];
      EXPECT_LT(e.max_ik_error(), 1e-4);
    }
}

TEST_F(Walking, AStepOverFollowsATStepSentAloneAfterTheRobotCameToRest) {
  // The navigator sends the T-step alone, takes its views, then sends the special action. The
  // settle after the T kept the T's crouch: standing up in the T posture stretched the stance hip
  // to its limit, and the exact robot's step-over was "not reachable at 0 % of the motion".
  WalkingEngine e(exact, scene, exact_params());
  const auto t_step = e.command(command_of({step(Foot::left, 0.05, 0.11, M_PI / 2, FootstepAction::t_step)}));
  ASSERT_TRUE(t_step.accepted) << t_step.reason;
  run_until_still(e);
  const double torso_z = e.torso_pose().translation().z();
  const auto result = e.command(command_of({step(Foot::right, -0.11, -0.22, -M_PI / 2, FootstepAction::over),
                                            step(Foot::left, 0.02, 0.095, 0, FootstepAction::over)},
                                           2));
  ASSERT_TRUE(result.accepted) << result.reason;
  run_until_still(e);
  EXPECT_EQ(e.status().state, WalkState::done);
  EXPECT_FALSE(e.fallen());
  EXPECT_LT(e.max_ik_error(), 0.003);   // standing up in the T: 15 mm
  EXPECT_GT(e.torso_pose().translation().z(), torso_z + 0.02);   // up again after the special action
}

TEST_F(Walking, AStepSentDuringTheStepOverIsCheckedFromTheJointsWhereTheStepOverEnds) {
  // The navigator sends the next chunk while the trail foot is still over the bar. The check
  // started the leg IK from the joints of that moment, knee raised: every next step was "not
  // reachable at 0 % of the motion (sole off by 2.2 / 7.4 cm)" (clutter_bar CI runs of 25 Dec).
  for (double into_trail : {2.0, 3.0, 3.8}) {
    WalkingEngine e(exact, scene, exact_params());
    ASSERT_TRUE(e.command(command_of({step(Foot::right, 0.03, -0.125, -M_PI / 2, FootstepAction::t_step)})).accepted);
    run_until_still(e);
    ASSERT_TRUE(e.command(command_of({step(Foot::left, -0.11, 0.22, M_PI / 2, FootstepAction::over),
                                      step(Foot::right, 0.02, -0.095, 0, FootstepAction::over)},
                                     2))
                    .accepted);
    run_for(e, e.params().gait.over.duration + into_trail);
    ASSERT_TRUE(e.walking());
    const auto next = e.command(command_of({step(Foot::left, 0.04, 0.13, 0.19), step(Foot::right, 0.04, -0.12, 0)}, 3));
    ASSERT_TRUE(next.accepted) << into_trail << " s into the trail step: " << next.reason;
    run_until_still(e);
    EXPECT_FALSE(e.fallen());
    EXPECT_EQ(e.status().steps_done, 3u);   // the trail step and the two
    EXPECT_LT(e.max_ik_error(), 0.003);
  }
}

TEST_F(Walking, RejectsJointTargetsOutsideTheLimitsNamingTheJoint) {
  WalkingEngine e(exact, scene, exact_params());
  const Pose3 start = e.torso_pose();
  const auto q0 = e.joint_positions();
  JointTrajectory t;
  t.id = 5;
  t.joint_names = {"LShoulderPitch", "HeadYaw"};
  t.points = {{{0.5, 0.2}, 500'000'000}, {{2.5, 0.2}, 1'000'000'000}};
  auto result = e.command(t);
  ASSERT_FALSE(result.accepted);
  EXPECT_NE(result.reason.find("LShoulderPitch target 2.5000 rad at point 1 is outside its limits"), std::string::npos)
      << result.reason;
  EXPECT_EQ(e.status().state, WalkState::rejected);
  run_for(e, 1.0);
  expect_unmoved(e, start);
  EXPECT_LT((e.joint_positions() - q0).norm(), 1e-12);

  JointTrajectory unknown = t;
  unknown.joint_names = {"LShoulderPitch", "Tail"};
  EXPECT_NE(e.command(unknown).reason.find("unknown joint 'Tail'"), std::string::npos);
  JointTrajectory mimic;
  mimic.joint_names = {"RHipYawPitch"};
  mimic.points = {{{0.1}, 500'000'000}};
  EXPECT_NE(e.command(mimic).reason.find("follows LHipYawPitch"), std::string::npos);
}

TEST_F(Walking, LegTrajectoriesOnlyWhileStanding) {
  WalkingEngine e(exact, scene, exact_params());
  ASSERT_TRUE(e.command(straight_steps(4, 0.05)).accepted);
  run_for(e, 0.3);
  JointTrajectory legs;
  legs.joint_names = {"LKneePitch"};
  legs.points = {{{1.0}, 500'000'000}};
  auto result = e.command(legs);
  EXPECT_FALSE(result.accepted);
  EXPECT_NE(result.reason.find("only while standing"), std::string::npos) << result.reason;
  // Head and arm motions are fine while walking.
  JointTrajectory head;
  head.joint_names = {"HeadYaw", "HeadPitch"};
  head.points = {{{0.5, 0.3}, 500'000'000}};
  EXPECT_TRUE(e.command(head).accepted);
  run_until_still(e);
  EXPECT_NEAR(e.commanded_joint_positions()[nominal.variable_index("HeadYaw")], 0.5, 1e-9);
  EXPECT_EQ(e.status().steps_done, 4u);
}

TEST_F(Walking, JointTrajectoryReachesItsTargetsInTime) {
  WalkingEngine e(exact, scene, exact_params());
  JointTrajectory t;
  t.id = 9;
  t.joint_names = {"LShoulderPitch", "RElbowRoll"};
  t.points = {{{0.5, 1.0}, 800'000'000}, {{0.2, 1.2}, 1'600'000'000}};
  ASSERT_TRUE(e.command(t).accepted);
  EXPECT_EQ(e.status().state, WalkState::moving_joints);
  run_for(e, 0.8);
  EXPECT_NEAR(e.commanded_joint_positions()[nominal.variable_index("LShoulderPitch")], 0.5, 1e-6);
  run_for(e, 1.0);
  EXPECT_NEAR(e.commanded_joint_positions()[nominal.variable_index("LShoulderPitch")], 0.2, 1e-9);
  EXPECT_NEAR(e.commanded_joint_positions()[nominal.variable_index("RElbowRoll")], 1.2, 1e-9);
  EXPECT_EQ(e.status().state, WalkState::done);
}

TEST_F(Walking, CrossedArmsAreReportedAsSelfCollision) {
  WalkingEngine e(exact, scene, exact_params());
  EXPECT_EQ(e.counters().self_collisions, 0u);
  JointTrajectory cross;
  cross.joint_names = {"LShoulderPitch", "LShoulderRoll", "LElbowYaw", "LElbowRoll",
                       "RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll"};
  cross.points = {{{0.5, 0.1, 0.0, -1.54, 0.5, -0.1, 0.0, 1.54}, 1'000'000'000}};
  ASSERT_TRUE(e.command(cross).accepted);
  run_for(e, 1.5);
  EXPECT_EQ(e.counters().self_collisions, 1u);   // one pair, counted once while it keeps touching
  bool wrists = false;
  for (const auto& c : e.self_contacts()) wrists |= c.link_a + c.link_b == "l_wristr_wrist";
  EXPECT_TRUE(wrists);
  bool reported = false;
  for (const auto& event : e.take_events()) reported |= event.kind == MotionEvent::Kind::self_collision;
  EXPECT_TRUE(reported);
}

// ---------------------------------------------------------------- execution

TEST_F(Walking, StraightWalkWithoutSlipEndsAtTheCommandedPose) {
  WalkingEngine e(exact, scene, exact_params());
  const Pose3 right0 = e.sole_pose(Foot::right);
  ASSERT_TRUE(e.command(straight_steps(8, 0.05)).accepted);
  run_until_still(e);
  EXPECT_EQ(e.status().state, WalkState::done);
  EXPECT_EQ(e.status().steps_done, 8u);
  // Eight steps of 5 cm: the last (right) sole lands 8 x 5 cm ahead of where it stood... minus
  // its own head start: right foot steps 2, 4, 6, 8 land at 0.10, 0.20, 0.30, 0.40.
  const Pose3 right = geometry::relative(right0, e.sole_pose(Foot::right));
  const Pose3 left = geometry::relative(right0, e.sole_pose(Foot::left));
  EXPECT_NEAR(right.translation().x(), 0.40, 1e-4);
  EXPECT_NEAR(right.translation().y(), 0.0, 1e-4);
  EXPECT_NEAR(left.translation().x(), 0.35, 1e-4);
  EXPECT_NEAR(left.translation().y(), 0.095, 1e-4);
  EXPECT_NEAR(geometry::yaw_of(right), 0.0, 1e-4);
  EXPECT_NEAR(right.translation().z(), 0.0, 1e-6);
  EXPECT_EQ(e.counters().world_collisions + e.counters().self_collisions, 0u);
  // 8 steps at 0.55 s plus the settling.
  EXPECT_NEAR(e.time(), 8 * 0.55 + 0.4, 0.05);
}

TEST_F(Walking, TurningStepsEndAtTheCommandedHeading) {
  WalkingEngine e(exact, scene, exact_params());
  const Pose3 left0 = e.sole_pose(Foot::left);
  // Left opens by 0.3 rad, right closes parallel: 0.3 rad per pair.
  ASSERT_TRUE(e.command(command_of({step(Foot::left, 0.02, 0.10, 0.3), step(Foot::right, 0.0, -0.095, 0),
                                    step(Foot::left, 0.02, 0.10, 0.3), step(Foot::right, 0.0, -0.095, 0)}))
                  .accepted);
  run_until_still(e);
  EXPECT_NEAR(geometry::yaw_of(geometry::relative(left0, e.sole_pose(Foot::left))), 0.6, 1e-4);
  EXPECT_NEAR(geometry::yaw_of(e.torso_pose()), 0.6, 0.02);
}

TEST_F(Walking, VelocityWalkGoesAtTheNaoSpeedAndStopsOnZero) {
  WalkingEngine e(exact, scene, WalkingParams{});   // with slip: a real Nao loses some stride
  ASSERT_TRUE(e.command(WalkCommand{3, 0.5, 0, 0}).accepted);   // clamped to 0.1 m/s
  run_for(e, 2.0);
  const double x0 = e.torso_pose().translation().x();
  run_for(e, 11.0);   // an even number of steps (20 x 0.55 s) keeps the sway phase
  const double speed = (e.torso_pose().translation().x() - x0) / 11.0;
  EXPECT_GT(speed, 0.08);
  EXPECT_LT(speed, 0.105);
  EXPECT_EQ(e.status().state, WalkState::walking);
  ASSERT_TRUE(e.command(WalkCommand{4, 0, 0, 0}).accepted);
  run_until_still(e, 5);
  EXPECT_EQ(e.status().state, WalkState::done);
  // Stopped with the feet side by side.
  const Pose3 apart = geometry::relative(e.sole_pose(Foot::right), e.sole_pose(Foot::left));
  EXPECT_NEAR(apart.translation().x(), 0.0, 0.01);
  EXPECT_NEAR(apart.translation().y(), 0.095, 0.01);
  EXPECT_LT(e.time(), 13.0 + 2 * 0.55 + 0.5);
}

TEST_F(Walking, VelocityWalkTurnsAndSidesteps) {
  WalkingEngine turn(exact, scene, exact_params());
  ASSERT_TRUE(turn.command(WalkCommand{1, 0.0, 0.0, 0.3}).accepted);
  run_for(turn, 6.6);   // 12 steps
  EXPECT_NEAR(geometry::normalize_angle(geometry::yaw_of(turn.torso_pose()) - 0.3 * 6.6), 0.0, 0.2);
  EXPECT_EQ(turn.counters().self_collisions, 0u);

  WalkingEngine side(exact, scene, exact_params());
  ASSERT_TRUE(side.command(WalkCommand{1, 0.0, 0.04, 0.0}).accepted);
  run_for(side, 11.0);
  EXPECT_NEAR(side.torso_pose().translation().y(), 0.04 * 11.0, 0.06);
  EXPECT_EQ(side.counters().self_collisions, 0u);
}

TEST_F(Walking, CameraRollSwaysBeyondThreeDegreesWithDetectableExtrema) {
  WalkingEngine e(exact, scene, WalkingParams{});
  ASSERT_TRUE(e.command(WalkCommand{1, 0.1, 0, 0}).accepted);
  const int camera = nominal.link_index("CameraTop");
  std::vector<double> roll;
  run_for(e, 8.0, [&] { roll.push_back(geometry::rpy_from_rotation(e.link_poses()[camera].linear())[0] * 180 / M_PI); });
  // Thesis 3.3.1: running average over 0.1 s, extrema beyond 3 deg are the steady moments.
  std::vector<double> smooth(roll.size(), 0.0);
  for (size_t i = 5; i + 5 < roll.size(); ++i) {
    for (size_t k = i - 5; k <= i + 5; ++k) smooth[i] += roll[k] / 11;
  }
  int extrema = 0;
  double largest = 0;
  for (size_t i = 100; i + 6 < smooth.size(); ++i) {   // after the first second
    const bool peak = smooth[i] > smooth[i - 1] && smooth[i] >= smooth[i + 1];
    const bool trough = smooth[i] < smooth[i - 1] && smooth[i] <= smooth[i + 1];
    if ((peak || trough) && std::abs(smooth[i]) > 3.0) ++extrema;
    largest = std::max(largest, std::abs(smooth[i]));
  }
  EXPECT_GT(largest, 4.0);
  // One extremum per step (0.55 s) over the 7 seconds.
  EXPECT_GE(extrema, 11);
  EXPECT_LE(extrema, 14);
}

TEST_F(Walking, SameSeedSameRunOtherSeedOtherRun) {
  const TrueRobot errors = TrueRobot::draw(nominal, RobotErrorModel{});
  auto trajectory = [&](uint64_t seed) {
    WalkingEngine e(errors, scene, WalkingParams{}, seed);
    e.command(WalkCommand{1, 0.1, 0, 0.1});
    std::vector<Pose3> poses;
    run_for(e, 6.0, [&] { poses.push_back(e.torso_pose()); });
    return poses;
  };
  const auto a = trajectory(7), b = trajectory(7), c = trajectory(8);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) ASSERT_TRUE(a[i].matrix() == b[i].matrix()) << "tick " << i;
  EXPECT_GT((a.back().translation() - c.back().translation()).norm(), 1e-4);
}

TEST_F(Walking, FixedBaseHoldsTheTorsoAndMovesLegs) {
  Scene held = scene;
  held.robot.fixed_base = true;
  held.robot.fixed_base_height = 0.5;
  WalkingEngine e(exact, held, exact_params());
  EXPECT_TRUE(e.fixed_base());
  EXPECT_NEAR(e.torso_pose().translation().z(), 0.5, 1e-12);
  auto walk = e.command(WalkCommand{1, 0.1, 0, 0});
  EXPECT_FALSE(walk.accepted);
  EXPECT_NE(walk.reason.find("fixed-base"), std::string::npos);
  JointTrajectory legs;
  legs.joint_names = {"LHipPitch", "LKneePitch", "RHipRoll"};
  legs.points = {{{-0.8, 1.2, -0.3}, 1'000'000'000}};
  ASSERT_TRUE(e.command(legs).accepted);
  run_for(e, 1.5);
  EXPECT_NEAR(e.torso_pose().translation().z(), 0.5, 1e-12);
  EXPECT_NEAR(e.commanded_joint_positions()[nominal.variable_index("LKneePitch")], 1.2, 1e-9);
}

TEST_F(Walking, TrueJointsFollowServoSemantics) {
  const TrueRobot errors = TrueRobot::draw(nominal, RobotErrorModel{});
  WalkingEngine e(errors, scene, WalkingParams{});
  run_for(e, 0.1);
  // true = commanded + offset (sim/joint_sensors.hpp), so encoders read the commands.
  EXPECT_LT((e.joint_positions() - e.commanded_joint_positions() - errors.joint_offsets).norm(), 1e-12);
}

}  // namespace
}  // namespace humanav::sim
