#include <humanav/sim/true_robot.hpp>

#include <random>

namespace humanav::sim {
namespace {

Pose3 perturbed(const Pose3& origin, double translation_sigma, double rotation_sigma, std::mt19937_64& rng) {
  std::normal_distribution<double> t(0.0, translation_sigma), r(0.0, rotation_sigma);
  Pose3 delta = geometry::pose_from_xyz_rpy(t(rng), t(rng), t(rng), r(rng), r(rng), r(rng));
  return origin * delta;
}

}  // namespace

camera::Intrinsics nominal_top_camera_intrinsics() { return camera::Intrinsics{640, 480, 544.0, 544.0, 320.0, 240.0, 0.0}; }

const std::vector<std::string>& marker_mount_joints() {
  static const std::vector<std::string> joints{"l_hand_marker_joint", "r_hand_marker_joint", "l_foot_marker_joint",
                                               "r_foot_marker_joint"};
  return joints;
}

TrueRobot TrueRobot::exact(const robot::RobotModel& nominal) {
  TrueRobot t{nominal, nominal.zero_configuration(), nominal_top_camera_intrinsics(), nominal_top_camera_intrinsics(), {}};
  return t;
}

TrueRobot TrueRobot::draw(const robot::RobotModel& nominal, const RobotErrorModel& e) {
  std::mt19937_64 rng(e.seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  TrueRobot t = exact(nominal);
  for (size_t v = 0; v < nominal.num_variables(); ++v) {
    const auto& j = nominal.joints()[nominal.variable_joints()[v]];
    // Mimic joints share their master's servo and encoder; the gripper is not a kinematic joint.
    if (j.mimic_master >= 0 || j.name == "LHand" || j.name == "RHand") continue;
    t.joint_offsets[v] = e.joint_offset_sigma * unit(rng);
  }
  nominal.apply_mimic(t.joint_offsets);
  auto& k = t.top_camera;
  k.fx += e.focal_sigma * unit(rng);
  k.fy = k.fx + 0.3 * e.focal_sigma * unit(rng);  // square-ish pixels, like the published V4 calibration
  k.cx += e.principal_point_sigma * unit(rng);
  k.cy += e.principal_point_sigma * unit(rng);
  k.kappa = e.kappa_mean + e.kappa_sigma * unit(rng);
  int camera = t.model.joint_index("CameraTop_joint");
  Pose3 camera_mount = perturbed(t.model.joints()[camera].origin, e.camera_translation_sigma, e.camera_rotation_sigma, rng);
  t.model.set_joint_origin(camera, camera_mount);
  t.true_mounts["CameraTop_joint"] = camera_mount;
  // A marker is stuck on a surface: misplaced along it, hardly off it (the plate is the xy-plane).
  for (auto& joint : marker_mount_joints()) {
    int j = t.model.joint_index(joint);
    Pose3 origin = t.model.joints()[j].origin;
    origin.translation() += origin.linear() * Eigen::Vector3d(e.marker_translation_sigma * unit(rng),
                                                              e.marker_translation_sigma * unit(rng),
                                                              e.marker_height_sigma * unit(rng));
    t.model.set_joint_origin(j, origin);
    t.true_mounts[joint] = origin;
  }
  return t;
}

}  // namespace humanav::sim
