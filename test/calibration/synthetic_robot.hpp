#pragma once
// A perturbed "true" Nao for the calibration unit tests, drawn like the simulator's true
// robot (components/sim true_robot: offsets on every non-mimic non-hand joint, top-camera
// intrinsics with kappa ~ -0.05, camera mount and marker placements), and observations of it
// made by the robot's own forward kinematics, independently of the calibration's residual code.

#include <humanav/calibration/calibration_model.hpp>
#include <humanav/calibration/optimizer.hpp>
#include <humanav/calibration/pool.hpp>

#include <cmath>
#include <random>

namespace humanav::calibration::test {

inline camera::Intrinsics nominal_intrinsics() { return camera::Intrinsics{640, 480, 544.0, 544.0, 320.0, 240.0, 0.0}; }

struct SyntheticRobot {
  CalibrationModel model{robot::RobotModel::nao(), CalibrationSetup::nao()};
  robot::RobotModel truth = robot::RobotModel::nao();
  robot::JointVector<double> true_offsets = truth.zero_configuration();
  camera::Intrinsics true_intrinsics = nominal_intrinsics();
  CalibrationParameters nominal = nominal_parameters(model, nominal_intrinsics());

  explicit SyntheticRobot(uint64_t seed = 1, double offset_sigma_deg = 1.2) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> unit(0.0, 1.0);
    for (size_t v = 0; v < truth.num_variables(); ++v) {
      const auto& j = truth.joints()[truth.variable_joints()[v]];
      if (j.mimic_master >= 0 || j.name == "LHand" || j.name == "RHand") continue;
      true_offsets[v] = offset_sigma_deg * M_PI / 180.0 * unit(rng);
    }
    truth.apply_mimic(true_offsets);
    true_intrinsics.fx += 10.0 * unit(rng);
    true_intrinsics.fy = true_intrinsics.fx + 3.0 * unit(rng);
    true_intrinsics.cx += 8.0 * unit(rng);
    true_intrinsics.cy += 8.0 * unit(rng);
    true_intrinsics.kappa = -0.05 + 0.01 * unit(rng);
    perturb_mount("CameraTop_joint", 0.003, 1.5 * M_PI / 180.0, rng);
    for (const char* m : {"l_hand_marker_joint", "r_hand_marker_joint", "l_foot_marker_joint", "r_foot_marker_joint"})
      perturb_mount(m, 0.004, 0.0, rng);
  }

  /// The marker pixel the true robot shows for encoder readings q_hat.
  Eigen::Vector2d true_pixel(int eef, const robot::JointVector<double>& q_hat) const {
    const auto poses = truth.link_poses<double>(q_hat + true_offsets);
    const Pose3& optical = poses[truth.link_index(model.setup().optical_link)];
    const Eigen::Vector3d marker = poses[truth.link_index(model.setup().end_effectors[eef].marker_link)].translation();
    return camera::CameraModel(true_intrinsics).project(optical.inverse() * marker, 0.0).value();
  }

  std::vector<Observation> observe(const std::vector<Posture>& postures, double pixel_sigma, uint64_t seed) const {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0.0, pixel_sigma);
    std::vector<Observation> out;
    for (const auto& p : postures)
      out.push_back({p.end_effector, p.joints, true_pixel(p.end_effector, p.joints) + Eigen::Vector2d(noise(rng), noise(rng))});
    return out;
  }

  /// RMS (degrees) of the estimated minus the true offsets of the calibrated joints.
  double joint_offset_rms_error_deg(const CalibrationParameters& p) const {
    double sum = 0;
    for (size_t j = 0; j < model.joints().size(); ++j) {
      double e = p.joint_offsets[j] - true_offsets[model.joints()[j].variable];
      sum += e * e;
    }
    return std::sqrt(sum / model.joints().size()) * 180.0 / M_PI;
  }

 private:
  void perturb_mount(const std::string& joint, double translation_sigma, double rotation_sigma, std::mt19937_64& rng) {
    std::normal_distribution<double> t(0.0, translation_sigma), r(0.0, rotation_sigma);
    int j = truth.joint_index(joint);
    truth.set_joint_origin(j, truth.joints()[j].origin * geometry::pose_from_xyz_rpy(t(rng), t(rng), t(rng), r(rng), r(rng), r(rng)));
  }
};

/// A perturbed robot with a pool, its observations (0.3 px noise) and a separate validation
/// set: built once per test executable (the FCL checks of the pool take a moment).
struct Scenario {
  SyntheticRobot robot;
  Pool pool;
  std::vector<Observation> observations;   // one per pool posture
  std::vector<Observation> validation;     // postures of another pool
};

inline const Scenario& scenario() {
  static const Scenario s = [] {
    Scenario sc;
    PoolConfig config;
    config.postures_per_end_effector = 150;
    config.seed = 7;
    sc.pool = generate_pool(sc.robot.model, sc.robot.nominal, config);
    sc.observations = sc.robot.observe(sc.pool.postures, 0.3, 11);
    config.postures_per_end_effector = 50;
    config.seed = 8;
    sc.validation = sc.robot.observe(generate_pool(sc.robot.model, sc.robot.nominal, config).postures, 0.3, 12);
    return sc;
  }();
  return s;
}

inline std::vector<Observation> pick(const std::vector<Observation>& all, const std::vector<int>& indices) {
  std::vector<Observation> out;
  for (int i : indices) out.push_back(all[i]);
  return out;
}

}  // namespace humanav::calibration::test
