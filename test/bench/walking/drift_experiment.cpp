#include "drift_experiment.hpp"

#include <humanav/robot/odometry.hpp>
#include <humanav/sim/joint_sensors.hpp>

#include <cmath>

namespace humanav::bench {
namespace {

sim::Scene flat_floor() {
  sim::Scene scene;
  scene.name = "drift_floor";
  sim::SceneObject floor;
  floor.name = "floor";
  floor.type = sim::SceneObject::Type::plane;
  floor.size = {40, 40, 0};
  floor.walkable = true;
  scene.objects.push_back(floor);
  return scene;
}

Eigen::Vector2d sole_midpoint(const sim::WalkingEngine& e) {
  return 0.5 * (e.sole_pose(sim::Foot::left).translation().head<2>() +
                e.sole_pose(sim::Foot::right).translation().head<2>());
}

}  // namespace

DriftRun run_drift_walk(uint64_t seed, const DriftOptions& options) {
  const robot::RobotModel nominal = robot::RobotModel::nao();
  sim::RobotErrorModel errors = options.robot_errors;
  errors.seed = seed;
  const sim::TrueRobot truth = sim::TrueRobot::draw(nominal, errors);
  const sim::Scene scene = flat_floor();
  sim::WalkingEngine engine(truth, scene, options.walking, seed);
  // The sensors a robot driver would have: encoders (true offsets, 0.1 deg) and the IMU.
  sim::JointEncoders encoders(nominal, truth.joint_offsets, sim::EncoderModel{}, seed * 7919 + 1);
  sim::Imu imu(sim::ImuModel{}, seed * 7919 + 2);
  robot::FkOdometry odometry(nominal);
  odometry.reset(encoders.read(engine.joint_positions()), engine.stance_foot(), engine.torso_pose());

  DriftRun run;
  run.seed = seed;
  auto measure = [&] {
    const auto reading = imu.read(engine.torso_pose().linear(), engine.torso_angular_velocity());
    std::optional<robot::ImuAttitude> attitude;
    if (options.use_imu) attitude = robot::ImuAttitude{reading.roll, reading.pitch};
    odometry.update(encoders.read(engine.joint_positions()), engine.stance_foot(), attitude);
  };
  const Eigen::Vector2d odometry_start = odometry.torso().translation().head<2>();
  Eigen::Vector2d last_midpoint = sole_midpoint(engine);
  uint32_t steps_seen = 0;
  auto record_step = [&] {
    if (engine.status().steps_done == steps_seen) return;
    steps_seen = engine.status().steps_done;
    const Eigen::Vector2d midpoint = sole_midpoint(engine);
    run.distance += (midpoint - last_midpoint).norm();
    last_midpoint = midpoint;
    run.truth.push_back(geometry::to_pose2(engine.torso_pose()));
    run.odometry.push_back(geometry::to_pose2(odometry.torso()));
  };

  engine.command(sim::WalkCommand{1, options.vx, 0.0, options.vtheta});
  const int64_t limit_ns = static_cast<int64_t>(3 * options.distance / std::max(options.vx, 0.01) * 1e9);
  while (engine.time_ns() < limit_ns &&
         (odometry.torso().translation().head<2>() - odometry_start).norm() < options.distance) {
    engine.step(options.tick_ns);
    measure();
    record_step();
  }
  engine.command(sim::WalkCommand{2, 0, 0, 0});
  while (engine.walking()) {
    engine.step(options.tick_ns);
    measure();
    record_step();
  }
  const Eigen::Vector3d t = engine.torso_pose().translation(), o = odometry.torso().translation();
  run.xy_error = (t.head<2>() - o.head<2>()).norm();
  const double yaw_difference = geometry::yaw_of(engine.torso_pose()) - geometry::yaw_of(odometry.torso());
  run.yaw_error = std::abs(geometry::normalize_angle(yaw_difference));
  run.truth.push_back(geometry::to_pose2(engine.torso_pose()));
  run.odometry.push_back(geometry::to_pose2(odometry.torso()));
  return run;
}

DriftSummary run_drift_statistics(int runs, uint64_t first_seed, const DriftOptions& options) {
  DriftSummary s;
  for (int i = 0; i < runs; ++i) {
    s.runs.push_back(run_drift_walk(first_seed + i, options));
    s.mean_cm_per_m += s.runs.back().cm_per_m() / runs;
    s.mean_deg_per_m += s.runs.back().deg_per_m() / runs;
  }
  return s;
}

}  // namespace humanav::bench
