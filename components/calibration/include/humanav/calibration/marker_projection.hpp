#pragma once
// The measurement model of thesis (2.7)/(2.8), templated on the scalar so that Ceres
// differentiates it automatically through the robot's templated forward kinematics:
//   predict(theta, q_hat) = proj_K,kappa( optical_from_camera * [R | -R c] * F_EEF(q_hat + q_off) * m_EEF )

#include <humanav/calibration/calibration_model.hpp>

#include <Eigen/Geometry>

#include <array>
#include <vector>

namespace humanav::calibration {

/// theta in the storage form Ceres optimises (the rotation as a unit quaternion).
struct ParameterBlocks {
  std::array<double, 5> intrinsics{};           // fx fy cx cy kappa
  std::array<double, 3> camera_translation{};   // camera link origin in the reference link (c)
  std::array<double, 4> camera_rotation{};      // Eigen storage order x y z w, reference_from_camera
  std::vector<std::array<double, 3>> markers;
  std::vector<double> joint_offsets;

  static ParameterBlocks from(const CalibrationParameters& p);
  /// Back to the natural form; the image size comes from `image`.
  CalibrationParameters to_parameters(const camera::Intrinsics& image) const;
};

/// Pixel of end effector `eef`'s marker for joint readings q_hat (all robot variables).
/// `chain_offsets[k]` is the offset of the k-th calibrated joint of that chain (chain order,
/// EndEffector::calibrated_joints). The readings may be of the scalar S as well (R = S): that
/// differentiates the prediction with respect to the encoder readings (noise_model.hpp).
template <class S, class R = double>
Eigen::Matrix<S, 2, 1> predict_marker(const CalibrationModel& model, int eef, const robot::JointVector<R>& q_hat,
                                      const S* intrinsics, const S* camera_translation, const S* camera_rotation,
                                      const S* marker, const S* const* chain_offsets) {
  using Vector3S = Eigen::Matrix<S, 3, 1>;
  const EndEffector& e = model.end_effectors()[eef];
  // (2.3) q = q_hat + q_off for the calibrated joints; the others use the reading as is.
  robot::JointVector<S> q = q_hat.template cast<S>();
  for (size_t k = 0; k < e.calibrated_joints.size(); ++k)
    q[model.joints()[e.calibrated_joints[k]].variable] += *chain_offsets[k];
  // F^N_EEF m_EEF: the marker in the reference (head) frame (A.12, A.14).
  const geometry::Isometry3<S> reference_from_eef = e.chain.transform<S>(model.robot(), q);
  const Vector3S marker_in_reference = reference_from_eef * Vector3S(marker[0], marker[1], marker[2]);
  // [R | -R c] with R = rotation^T, c = translation: the marker in the camera link (2.8).
  Eigen::Map<const Eigen::Quaternion<S>> reference_from_camera(camera_rotation);
  const Vector3S c(camera_translation[0], camera_translation[1], camera_translation[2]);
  const Vector3S in_camera = reference_from_camera.conjugate() * (marker_in_reference - c);
  const Vector3S in_optical = model.optical_from_camera().template cast<S>() * in_camera;
  return camera::project<S>(intrinsics, in_optical);   // (A.11)
}

}  // namespace humanav::calibration
