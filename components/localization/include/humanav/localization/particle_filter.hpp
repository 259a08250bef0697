#pragma once
// The particle set of Monte Carlo localization (thesis 4.2, eq. 4.1-4.2) over the 6D torso pose
// x_t = [x y z roll pitch yaw] in the map frame: initialisation, the motion model (4.3-4.5),
// importance weights from log-likelihoods, low-variance resampling and the weighted mean and
// covariance.

#include <humanav/geometry/se3.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <random>
#include <span>
#include <vector>

namespace humanav::localization {

using geometry::Pose3;
using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

struct Particle {
  Pose3 pose = Pose3::Identity();   // torso in the map frame
  double weight = 0;
};

/// Standard deviations of the motion noise eps_u (4.5), scaled with the magnitude of u_t: per
/// component sigma_j = per_m_j * |translation(u)| + per_rad_j * |rotation angle(u)| + min_j, with
/// components x, y, z, roll, pitch, yaw of eps in the torso frame after the motion. The minima
/// keep the set diverse while the robot stands (the thesis scales only with u).
struct MotionNoise {
  Vector6d per_m = (Vector6d() << 0.10, 0.10, 0.02, 0.02, 0.02, 0.10).finished();     // [m/m, rad/m]
  Vector6d per_rad = (Vector6d() << 0.02, 0.02, 0.005, 0.02, 0.02, 0.15).finished();  // [m/rad, rad/rad]
  Vector6d min = (Vector6d() << 0.002, 0.002, 0.002, 0.002, 0.002, 0.003).finished(); // per update [m, rad]
};

/// sigma of eps_u for one odometry displacement u_t (4.5).
Vector6d motion_sigma(const Pose3& u, const MotionNoise& noise);

/// Weighted mean and covariance of the set over (x, y, z, roll, pitch, yaw); angles of each
/// particle are taken relative to the mean's (wrapped), the mean rotation is the normalised
/// sign-aligned quaternion average.
struct Estimate {
  Pose3 mean = Pose3::Identity();
  Matrix6d covariance = Matrix6d::Zero();
};

enum class ResamplingPolicy { every_update, effective_sample_size };

class ParticleFilter {
 public:
  explicit ParticleFilter(uint64_t seed = 1) : rng_(seed) {}

  /// M particles drawn from N(mean, covariance) over (x, y, z, roll, pitch, yaw) (covariance of
  /// the pose's xyz_rpy components; angles added to the mean's), equal weights.
  void init_gaussian(const Pose3& mean, const Matrix6d& covariance, int count);
  /// Replaces the set (weights are normalised).
  void set_particles(std::vector<Particle> particles);

  /// Prediction (4.4): x_t^i = x_{t-1}^i (+) u_t (+) eps, eps ~ N(0, Sigma_u) (4.5).
  void predict(const Pose3& u, const MotionNoise& noise);

  /// Correction: w^i proportional to w^i * exp(log_likelihood^i) (4.6), normalised. Returns false
  /// (and leaves the weights) when no likelihood is finite.
  bool weight(std::span<const double> log_likelihoods);

  /// Effective sample size 1 / sum w^2 of the normalised weights.
  double effective_sample_size() const;
  /// Low-variance (systematic) resampling (Thrun et al. 2005, Table 4.4) to `count` particles
  /// (0: keep the size), weights 1/M afterwards.
  void resample(int count = 0);
  /// Resamples according to the policy (ESS below `ess_ratio` * M); true when it did.
  bool maybe_resample(ResamplingPolicy policy, double ess_ratio, int count = 0);

  Estimate estimate() const;
  /// The particle with the highest weight.
  const Particle& best() const;

  const std::vector<Particle>& particles() const { return particles_; }
  std::vector<Particle>& particles() { return particles_; }
  size_t size() const { return particles_.size(); }
  bool empty() const { return particles_.empty(); }
  std::mt19937_64& rng() { return rng_; }

 private:
  std::vector<Particle> particles_;
  std::mt19937_64 rng_;
};

/// Weighted estimate of any particle set (used by ParticleFilter::estimate()).
Estimate estimate_of(std::span<const Particle> particles);

}  // namespace humanav::localization
