#pragma once
// The observation model of thesis 4.2: p(o_t | m, x_t) = p(r_t | m, x_t) p(z_t | m, x_t)
// p(roll_t | x_t) p(pitch_t | x_t) (4.6), evaluated in log space for every particle.
//
//   phi(d, sigma) = (sigma sqrt(2 pi))^-1 exp(-d^2 / (2 sigma^2))                          (4.7)
//   p(z_hat | m, x)     = phi(z_ground - z_hat, sigma_z)     z_ground: torso over the floor   (4.8)
//   p(roll_hat | x)     = phi(roll - roll_hat, sigma_roll)                                     (4.9)
//   p(pitch_hat | x)    = phi(pitch - pitch_hat, sigma_pitch)                                  (4.10)
//   p(r | m, x)         = prod_k p(r_k | m, x)                                                 (4.11)
//   p(r_k | m, x)       = w phi(d(r_k) - d_hat(r_k), sigma_r) + (1 - w) / z_max,
//                         sigma_r = max(sigma_r_min, k_r d_hat^2)                              (4.12)
// d(r_k) is the expected range by ray casting in the static map from the particle's camera pose,
// d_hat the measured one. lambda of (4.7) is 1 for the angles: sigmas of a few degrees make the
// mass outside (-pi, pi] negligible.
//
// Truncation: the Gaussian term of (4.12) is taken as 0 where |d - d_hat| exceeds the range at
// which it falls below `cutoff_fraction` of the uniform term. That bounds every cast to
// d_hat + cutoff (early termination) and changes a ray's likelihood by less than that fraction.

#include <humanav/localization/particle_filter.hpp>
#include <humanav/localization/ray_cast_map.hpp>

#include <octomap/OcTree.h>

#include <Eigen/Core>

#include <span>
#include <vector>

namespace humanav::localization {

struct ObservationParams {
  double z_max = 5.0;              // m, maximum range of the depth sensor (4.12; Xtion 0.5-5 m)
  double hit_weight = 0.8;         // w of (4.12)
  double sigma_r_per_m2 = 0.01;    // k_r: sigma_r = k_r d_hat^2 (4.12, Khoshelham and Oude Elberink 2012)
  double sigma_r_min = 0.03;       // m, floor of sigma_r: map voxels, calibration, particle spread
  double cutoff_fraction = 0.01;   // truncation of the Gaussian term (above)
  double sigma_z = 0.02;           // m, torso height over the floor (4.8)
  double sigma_roll = 0.035;       // rad, IMU roll (4.9)
  double sigma_pitch = 0.035;      // rad, IMU pitch (4.10)
  double floor_min_depth = 0.1;    // m: the floor level is the highest surface at least this far below the torso
  double no_floor_distance = 0.5;  // m: particles without a floor below score as if their height were off by this
  double ray_weight = 1.0;         // exponent on p(r | m, x) (1: the product of (4.11) as in the thesis)
};

/// log phi(d, sigma) of (4.7).
double log_gaussian(double d, double sigma);
/// p(r_k | m, x) of (4.12) for expected range d (RayCastMap::kMiss or beyond the cutoff: the
/// Gaussian term is 0) and measured range d_hat.
double ray_likelihood(double d, double d_hat, const ObservationParams& params);

/// The sampled rays of one depth image, prepared for casting (structure of arrays).
struct RayBatch {
  std::vector<float> dx, dy, dz;     // unit directions in the camera frame
  std::vector<float> range;          // measured d_hat (m)
  std::vector<float> limit;          // cast range: d_hat + cutoff (m)
  std::vector<float> cutoff;         // |d - d_hat| beyond which the Gaussian term is 0 (m)
  std::vector<float> inv_two_sigma_sq;
  std::vector<float> hit_over_uniform;   // w phi(0, sigma_r) / ((1 - w) / z_max)
  float log_uniform = 0;                 // log((1 - w) / z_max)
  size_t size() const { return range.size(); }
};

/// Endpoints in the camera frame -> rays with their sigma_r and cut-offs.
RayBatch make_ray_batch(std::span<const Eigen::Vector3f> endpoints, const ObservationParams& params);

/// Adds ray_weight * log p(r_t | m, x^i) (4.11-4.12) to out[i] for each camera pose (map from
/// camera optical frame), casting in the dense map. Ray-major order: every particle's copy of a
/// ray is cast before the next ray, so the bundle's voxels stay in cache.
void add_ray_log_likelihoods(const RayCastMap& map, std::span<const Pose3> cameras, const RayBatch& rays,
                             const ObservationParams& params, std::span<double> out);
/// The same with octomap::OcTree::castRay per particle and ray (the straightforward reference
/// the benchmark compares with; identical model and truncation).
void add_ray_log_likelihoods_naive(const octomap::OcTree& tree, std::span<const Pose3> cameras, const RayBatch& rays,
                                   const ObservationParams& params, std::span<double> out);

/// The non-ray measurements at the cloud's stamp.
struct PoseMeasurements {
  double torso_height = 0;   // z_hat: torso over the stance sole by FK (4.8)
  double roll = 0, pitch = 0;   // IMU (4.9, 4.10)
  bool has_height = true, has_attitude = true;
};

/// Adds log p(z_hat | m, x) + log p(roll | x) + log p(pitch | x) (4.8-4.10) to out[i].
void add_pose_log_likelihoods(const RayCastMap& map, std::span<const Particle> particles, const PoseMeasurements& m,
                              const ObservationParams& params, std::span<double> out);

}  // namespace humanav::localization
