#include <humanav/localization/observation_model.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace humanav::localization {
namespace {

constexpr double kLogSqrt2Pi = 0.91893853320467274178;   // log(sqrt(2 pi))

double sigma_r(double d_hat, const ObservationParams& p) {
  return std::max(p.sigma_r_min, p.sigma_r_per_m2 * d_hat * d_hat);   // (4.12): sigma_r proportional to d_hat^2
}

/// |d - d_hat| at which w phi(., sigma) = cutoff_fraction * (1 - w) / z_max.
double cutoff_of(double sigma, const ObservationParams& p) {
  const double peak = p.hit_weight / (sigma * std::sqrt(2 * M_PI));
  const double uniform = (1.0 - p.hit_weight) / p.z_max;
  const double ratio = peak / (p.cutoff_fraction * std::max(uniform, 1e-300));
  return ratio > 1 ? sigma * std::sqrt(2.0 * std::log(ratio)) : 0.0;
}

/// log p(r_k | m, x) of (4.12) from the expected range d (float path of the batch).
inline float ray_log_p(float d, const RayBatch& r, size_t k) {
  const float e = d - r.range[k];
  if (!(std::abs(e) <= r.cutoff[k])) return r.log_uniform;   // miss or beyond the cut-off
  // log(w phi + u) = log u + log(1 + (w phi(0) / u) exp(-e^2 / (2 sigma^2)))
  return r.log_uniform + std::log1p(r.hit_over_uniform[k] * std::exp(-e * e * r.inv_two_sigma_sq[k]));
}

struct CameraSoA {
  std::vector<float> r, t;   // 9 and 3 floats per camera
  explicit CameraSoA(std::span<const Pose3> cameras) : r(9 * cameras.size()), t(3 * cameras.size()) {
    for (size_t i = 0; i < cameras.size(); ++i) {
      const auto& R = cameras[i].linear();
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) r[9 * i + 3 * a + b] = static_cast<float>(R(a, b));
      for (int a = 0; a < 3; ++a) t[3 * i + a] = static_cast<float>(cameras[i].translation()[a]);
    }
  }
};

inline float square(float x) { return x * x; }

/// The camera nearest the mean camera position.
size_t reference_particle(const CameraSoA& cam, size_t M) {
  float mean[3] = {0, 0, 0};
  for (size_t i = 0; i < M; ++i)
    for (int a = 0; a < 3; ++a) mean[a] += cam.t[3 * i + a] / static_cast<float>(M);
  size_t best = 0;
  float best_d = std::numeric_limits<float>::infinity();
  for (size_t i = 0; i < M; ++i) {
    const float d = square(cam.t[3 * i] - mean[0]) + square(cam.t[3 * i + 1] - mean[1]) + square(cam.t[3 * i + 2] - mean[2]);
    if (d < best_d) best_d = d, best = i;
  }
  return best;
}

}  // namespace

double log_gaussian(double d, double sigma) { return -kLogSqrt2Pi - std::log(sigma) - d * d / (2 * sigma * sigma); }   // (4.7)

double ray_likelihood(double d, double d_hat, const ObservationParams& p) {
  const double sigma = sigma_r(d_hat, p);
  const double uniform = (1.0 - p.hit_weight) / p.z_max;
  if (d_hat < 0 || d_hat > p.z_max) return 0.0;   // (4.12): 0 outside [0, z_max]
  const double e = d - d_hat;
  if (!std::isfinite(d) || std::abs(e) > cutoff_of(sigma, p)) return uniform;
  return p.hit_weight * std::exp(log_gaussian(e, sigma)) + uniform;   // (4.12)
}

RayBatch make_ray_batch(std::span<const Eigen::Vector3f> endpoints, const ObservationParams& p) {
  RayBatch b;
  const double uniform = (1.0 - p.hit_weight) / p.z_max;
  b.log_uniform = static_cast<float>(std::log(uniform));
  for (const auto& e : endpoints) {
    const double d_hat = e.norm();
    if (!(d_hat > 0) || d_hat > p.z_max) continue;   // rays beyond the maximum range are ignored (4.2)
    const Eigen::Vector3f u = e / static_cast<float>(d_hat);
    const double sigma = sigma_r(d_hat, p);
    const double cutoff = cutoff_of(sigma, p);
    b.dx.push_back(u.x());
    b.dy.push_back(u.y());
    b.dz.push_back(u.z());
    b.range.push_back(static_cast<float>(d_hat));
    b.cutoff.push_back(static_cast<float>(cutoff));
    b.limit.push_back(static_cast<float>(d_hat + cutoff));
    b.inv_two_sigma_sq.push_back(static_cast<float>(1.0 / (2 * sigma * sigma)));
    b.hit_over_uniform.push_back(static_cast<float>(p.hit_weight / (sigma * std::sqrt(2 * M_PI)) / uniform));
  }
  return b;
}

void add_ray_log_likelihoods(const RayCastMap& map, std::span<const Pose3> cameras, const RayBatch& rays,
                             const ObservationParams& params, std::span<double> out) {
  const size_t M = cameras.size();
  if (M == 0 || rays.size() == 0) return;
  const CameraSoA cam(cameras);
  // (4.11) as a product: per ray log p = log u + log(1 + h exp(-e^2 / 2 sigma^2)); the second
  // factors are multiplied in double and their log taken every kFold rays (each is at most
  // 1 + h, a few hundred: kFold of them stay far inside double's range), instead of a log per ray.
  constexpr size_t kFold = 32;
  std::vector<double> sum(M, 0.0), product(M, 1.0);
  std::vector<float> dirs(3 * M);
  // The particles' copies of a ray form a narrow bundle: the free space of one reference copy
  // (the particle nearest the mean) lets every other copy skip to where it may hit something.
  const size_t ref = reference_particle(cam, M);
  std::vector<float> offset(M);
  for (size_t i = 0; i < M; ++i)
    offset[i] = std::sqrt(square(cam.t[3 * i] - cam.t[3 * ref]) + square(cam.t[3 * i + 1] - cam.t[3 * ref + 1]) +
                          square(cam.t[3 * i + 2] - cam.t[3 * ref + 2]));
  RayCastMap::FreeSpace free;
  for (size_t k = 0; k < rays.size(); ++k) {
    const float ux = rays.dx[k], uy = rays.dy[k], uz = rays.dz[k];
    // the ray in the map frame for every particle (a straight, vectorisable loop)
    for (size_t i = 0; i < M; ++i) {
      const float* R = &cam.r[9 * i];
      dirs[3 * i + 0] = R[0] * ux + R[1] * uy + R[2] * uz;
      dirs[3 * i + 1] = R[3] * ux + R[4] * uy + R[5] * uz;
      dirs[3 * i + 2] = R[6] * ux + R[7] * uy + R[8] * uz;
    }
    const float limit = rays.limit[k], range = rays.range[k], cutoff = rays.cutoff[k];
    const float h = rays.hit_over_uniform[k], inv_two_sigma_sq = rays.inv_two_sigma_sq[k];
    const float* dref = &dirs[3 * ref];
    map.free_space(&cam.t[3 * ref], dref, limit, free);
    for (size_t i = 0; i < M; ++i) {
      const float* d = &dirs[3 * i];
      const float spread = std::sqrt(square(d[0] - dref[0]) + square(d[1] - dref[1]) + square(d[2] - dref[2]));
      const float start = map.known_free(free, offset[i], spread);
      const float e = map.cast_from(&cam.t[3 * i], d, limit, start) - range;
      if (std::abs(e) <= cutoff) product[i] *= 1.0 + static_cast<double>(h * std::exp(-e * e * inv_two_sigma_sq));   // (4.12)
    }
    if ((k + 1) % kFold == 0 || k + 1 == rays.size())
      for (size_t i = 0; i < M; ++i) {
        sum[i] += std::log(product[i]);
        product[i] = 1.0;
      }
  }
  const double uniform_part = static_cast<double>(rays.size()) * static_cast<double>(rays.log_uniform);
  for (size_t i = 0; i < M; ++i) out[i] += params.ray_weight * (sum[i] + uniform_part);
}

void add_ray_log_likelihoods_naive(const octomap::OcTree& tree, std::span<const Pose3> cameras, const RayBatch& rays,
                                   const ObservationParams& params, std::span<double> out) {
  for (size_t i = 0; i < cameras.size(); ++i) {
    const Eigen::Vector3d o = cameras[i].translation();
    const octomap::point3d origin(static_cast<float>(o.x()), static_cast<float>(o.y()), static_cast<float>(o.z()));
    double sum = 0;
    for (size_t k = 0; k < rays.size(); ++k) {
      const Eigen::Vector3d u = cameras[i].linear() * Eigen::Vector3d(rays.dx[k], rays.dy[k], rays.dz[k]);
      octomap::point3d end;
      float d = RayCastMap::kMiss;
      if (tree.castRay(origin, octomap::point3d(static_cast<float>(u.x()), static_cast<float>(u.y()), static_cast<float>(u.z())),
                       end, /*ignoreUnknownCells=*/true, rays.limit[k]))
        d = (end - origin).norm();
      sum += ray_log_p(d, rays, k);
    }
    out[i] += params.ray_weight * sum;
  }
}

void add_pose_log_likelihoods(const RayCastMap& map, std::span<const Particle> particles, const PoseMeasurements& m,
                              const ObservationParams& p, std::span<double> out) {
  for (size_t i = 0; i < particles.size(); ++i) {
    const Pose3& x = particles[i].pose;
    double l = 0;
    if (m.has_height) {
      const auto floor = map.floor_below(x.translation(), p.floor_min_depth);
      const double z_ground = floor ? x.translation().z() - *floor : m.torso_height + p.no_floor_distance;
      l += log_gaussian(z_ground - m.torso_height, p.sigma_z);   // (4.8)
    }
    if (m.has_attitude) {
      const Eigen::Vector3d rpy = geometry::rpy_from_rotation(x.linear());
      l += log_gaussian(geometry::normalize_angle(rpy[0] - m.roll), p.sigma_roll);     // (4.9)
      l += log_gaussian(geometry::normalize_angle(rpy[1] - m.pitch), p.sigma_pitch);   // (4.10)
    }
    out[i] += l;
  }
}

}  // namespace humanav::localization
