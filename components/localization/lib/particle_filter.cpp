#include <humanav/localization/particle_filter.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace humanav::localization {

Vector6d motion_sigma(const Pose3& u, const MotionNoise& noise) {
  const double translation = u.translation().norm();
  const double rotation = Eigen::AngleAxisd(u.linear()).angle();
  return noise.per_m * translation + noise.per_rad * rotation + noise.min;   // (4.5): Sigma_u scaled with |u_t|
}

void ParticleFilter::init_gaussian(const Pose3& mean, const Matrix6d& covariance, int count) {
  if (count <= 0) throw std::invalid_argument("particle count must be positive");
  Eigen::LLT<Matrix6d> llt(covariance);
  Matrix6d L = Matrix6d::Zero();
  if (llt.info() == Eigen::Success) {
    L = llt.matrixL();
  } else {
    // positive semi-definite (e.g. zeros on the diagonal): eigen decomposition
    Eigen::SelfAdjointEigenSolver<Matrix6d> es(covariance);
    L = es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
  }
  const Vector6d m = geometry::xyz_rpy(mean);
  std::normal_distribution<double> n01(0.0, 1.0);
  particles_.assign(count, {});
  for (auto& p : particles_) {
    Vector6d z;
    for (int j = 0; j < 6; ++j) z[j] = n01(rng_);
    p.pose = geometry::pose_from_xyz_rpy(m + L * z);
    p.weight = 1.0 / count;
  }
}

void ParticleFilter::set_particles(std::vector<Particle> particles) {
  particles_ = std::move(particles);
  double sum = 0;
  for (const auto& p : particles_) sum += p.weight;
  for (auto& p : particles_) p.weight = sum > 0 ? p.weight / sum : 1.0 / particles_.size();
}

void ParticleFilter::predict(const Pose3& u, const MotionNoise& noise) {
  const Vector6d sigma = motion_sigma(u, noise);
  std::normal_distribution<double> n01(0.0, 1.0);
  for (auto& p : particles_) {
    Vector6d e;
    for (int j = 0; j < 6; ++j) e[j] = sigma[j] * n01(rng_);
    p.pose = p.pose * u * geometry::pose_from_xyz_rpy(e);   // (4.4): x (+) u_t (+) eps_u
  }
}

bool ParticleFilter::weight(std::span<const double> log_likelihoods) {
  if (log_likelihoods.size() != particles_.size()) throw std::invalid_argument("one log-likelihood per particle");
  double top = -std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < particles_.size(); ++i)
    if (particles_[i].weight > 0 && std::isfinite(log_likelihoods[i])) top = std::max(top, log_likelihoods[i]);
  if (!std::isfinite(top)) return false;
  double sum = 0;
  std::vector<double> w(particles_.size());
  for (size_t i = 0; i < particles_.size(); ++i) {
    const double l = log_likelihoods[i];
    w[i] = std::isfinite(l) ? particles_[i].weight * std::exp(l - top) : 0.0;   // (4.6), shifted for range
    sum += w[i];
  }
  if (!(sum > 0)) return false;
  for (size_t i = 0; i < particles_.size(); ++i) particles_[i].weight = w[i] / sum;
  return true;
}

double ParticleFilter::effective_sample_size() const {
  double sum_sq = 0;
  for (const auto& p : particles_) sum_sq += p.weight * p.weight;
  return sum_sq > 0 ? 1.0 / sum_sq : 0.0;
}

void ParticleFilter::resample(int count) {
  const size_t M = count > 0 ? static_cast<size_t>(count) : particles_.size();
  if (particles_.empty() || M == 0) return;
  // Low-variance sampler: one random offset r in [0, 1/M), then the M equally spaced pointers.
  std::uniform_real_distribution<double> uniform(0.0, 1.0 / static_cast<double>(M));
  const double r = uniform(rng_);
  std::vector<Particle> out;
  out.reserve(M);
  double c = particles_[0].weight;
  size_t i = 0;
  for (size_t m = 0; m < M; ++m) {
    const double U = r + static_cast<double>(m) / static_cast<double>(M);
    while (U > c && i + 1 < particles_.size()) c += particles_[++i].weight;
    out.push_back({particles_[i].pose, 1.0 / static_cast<double>(M)});
  }
  particles_ = std::move(out);
}

bool ParticleFilter::maybe_resample(ResamplingPolicy policy, double ess_ratio, int count) {
  const bool size_change = count > 0 && static_cast<size_t>(count) != particles_.size();
  if (policy == ResamplingPolicy::every_update || size_change ||
      effective_sample_size() < ess_ratio * static_cast<double>(particles_.size())) {
    resample(count);
    return true;
  }
  return false;
}

Estimate estimate_of(std::span<const Particle> particles) {
  Estimate e;
  if (particles.empty()) return e;
  double sum = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector4d q_sum = Eigen::Vector4d::Zero();
  const Eigen::Quaterniond q_ref(particles[0].pose.linear());
  for (const auto& p : particles) {
    position += p.weight * p.pose.translation();
    Eigen::Quaterniond q(p.pose.linear());
    if (q.coeffs().dot(q_ref.coeffs()) < 0) q.coeffs() = -q.coeffs();
    q_sum += p.weight * q.coeffs();
    sum += p.weight;
  }
  if (!(sum > 0)) return e;
  position /= sum;
  Eigen::Quaterniond q_mean;
  q_mean.coeffs() = q_sum.normalized();
  e.mean = Pose3::Identity();
  e.mean.linear() = q_mean.toRotationMatrix();
  e.mean.translation() = position;
  const Vector6d m = geometry::xyz_rpy(e.mean);
  for (const auto& p : particles) {
    Vector6d d = geometry::xyz_rpy(p.pose) - m;
    for (int j = 3; j < 6; ++j) d[j] = geometry::normalize_angle(d[j]);
    e.covariance += (p.weight / sum) * d * d.transpose();
  }
  return e;
}

Estimate ParticleFilter::estimate() const { return estimate_of(particles_); }

const Particle& ParticleFilter::best() const {
  if (particles_.empty()) throw std::logic_error("no particles");
  return *std::max_element(particles_.begin(), particles_.end(),
                           [](const Particle& a, const Particle& b) { return a.weight < b.weight; });
}

}  // namespace humanav::localization
