// The pieces of the particle filter of thesis 4.2: motion model (4.3-4.5), observation model
// (4.7-4.12), the ground / vertical ray split, resampling and the estimate.
#include "synthetic_world.hpp"

#include <humanav/localization/observation_model.hpp>
#include <humanav/localization/particle_filter.hpp>
#include <humanav/localization/ray_sampler.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

using namespace humanav;
using namespace humanav::localization;
using geometry::pose_from_xyz_rpy;

// ---- motion model ----

TEST(MotionModel, NoiseScalesWithTheMotion) {
  MotionNoise noise;
  const Vector6d rest = motion_sigma(Pose3::Identity(), noise);
  EXPECT_TRUE(rest.isApprox(noise.min));
  const Vector6d walk = motion_sigma(pose_from_xyz_rpy(0.1, 0, 0, 0, 0, 0), noise);
  EXPECT_NEAR(walk[0], 0.1 * noise.per_m[0] + noise.min[0], 1e-12);
  const Vector6d turn = motion_sigma(pose_from_xyz_rpy(0, 0, 0, 0, 0, 0.2), noise);
  EXPECT_NEAR(turn[5], 0.2 * noise.per_rad[5] + noise.min[5], 1e-12);
  const Vector6d longer = motion_sigma(pose_from_xyz_rpy(0.2, 0, 0, 0, 0, 0), noise);
  EXPECT_GT(longer[0], walk[0]);
}

TEST(MotionModel, PropagatesByTheOdometryDisplacementInTheParticleFrame) {
  // (4.3): u = x_hat_t (-) x_hat_{t-1}; (4.4): x_t = x_{t-1} (+) u (+) eps
  const Pose3 odom0 = pose_from_xyz_rpy(5, -2, 0.3, 0, 0, 1.0), odom1 = odom0 * pose_from_xyz_rpy(0.1, 0.02, 0, 0, 0, 0.1);
  const Pose3 u = geometry::relative(odom0, odom1);
  ParticleFilter exact(1);
  exact.set_particles({{pose_from_xyz_rpy(1, 1, 0.3, 0, 0, M_PI / 2), 1.0}});
  MotionNoise none;
  none.per_m.setZero();
  none.per_rad.setZero();
  none.min.setZero();
  exact.predict(u, none);
  const Pose3 expected = pose_from_xyz_rpy(1, 1, 0.3, 0, 0, M_PI / 2) * pose_from_xyz_rpy(0.1, 0.02, 0, 0, 0, 0.1);
  EXPECT_TRUE(exact.particles()[0].pose.isApprox(expected, 1e-12));
  // in the map frame the particle (facing +y) moved along +y
  EXPECT_NEAR(exact.particles()[0].pose.translation().y(), 1.1, 1e-9);

  // with noise: the spread matches sigma of (4.5) in the particle's frame
  ParticleFilter noisy(2);
  std::vector<Particle> set(20000, {pose_from_xyz_rpy(1, 1, 0.3, 0, 0, M_PI / 2), 1.0});
  noisy.set_particles(set);
  MotionNoise noise;
  noisy.predict(u, noise);
  const Vector6d sigma = motion_sigma(u, noise);
  Vector6d mean = Vector6d::Zero(), sq = Vector6d::Zero();
  for (const auto& p : noisy.particles()) {
    Vector6d e = geometry::xyz_rpy(geometry::relative(expected, p.pose));
    mean += e / set.size();
    sq += e.cwiseAbs2() / set.size();
  }
  for (int j = 0; j < 6; ++j) {
    EXPECT_NEAR(mean[j], 0.0, 4 * sigma[j] / std::sqrt(set.size())) << j;
    EXPECT_NEAR(std::sqrt(sq[j]), sigma[j], 0.05 * sigma[j]) << j;
  }
}

// ---- observation model ----

TEST(ObservationModel, GaussianOf47) {
  EXPECT_NEAR(std::exp(log_gaussian(0.0, 0.5)), 1.0 / (0.5 * std::sqrt(2 * M_PI)), 1e-12);
  EXPECT_NEAR(std::exp(log_gaussian(0.5, 0.5)), std::exp(-0.5) / (0.5 * std::sqrt(2 * M_PI)), 1e-12);
}

TEST(ObservationModel, MixtureOf412) {
  ObservationParams p;
  const double uniform = (1 - p.hit_weight) / p.z_max;
  // a ray whose expected range matches: Gaussian peak plus the uniform part
  const double d_hat = 2.0, sigma = std::max(p.sigma_r_min, p.sigma_r_per_m2 * d_hat * d_hat);
  EXPECT_NEAR(ray_likelihood(d_hat, d_hat, p), p.hit_weight / (sigma * std::sqrt(2 * M_PI)) + uniform, 1e-9);
  // far off or no hit in the map: only random measurements explain it
  EXPECT_NEAR(ray_likelihood(d_hat + 1.0, d_hat, p), uniform, 1e-12);
  EXPECT_NEAR(ray_likelihood(RayCastMap::kMiss, d_hat, p), uniform, 1e-12);
  // zero outside [0, z_max]
  EXPECT_EQ(ray_likelihood(6.0, 6.0, p), 0.0);
  // a density over d_hat in [0, z_max] for a fixed d: integrates to ~1 (cut-off loses < 1 %)
  double integral = 0;
  const double step = 1e-4;
  for (double dh = 0.5 * step; dh < p.z_max; dh += step) integral += ray_likelihood(2.5, dh, p) * step;
  EXPECT_NEAR(integral, 1.0, 0.02);
}

TEST(ObservationModel, SigmaGrowsWithTheSquaredRange) {
  ObservationParams p;
  p.sigma_r_min = 1e-3;
  p.sigma_r_per_m2 = 0.01;
  // the width of the Gaussian term: the offset at which it halves, per range
  auto half_width = [&](double d_hat) {
    const double uniform = (1 - p.hit_weight) / p.z_max;
    const double peak = ray_likelihood(d_hat, d_hat, p) - uniform;
    double e = 0;
    while (ray_likelihood(d_hat + e, d_hat, p) - uniform > 0.5 * peak) e += 1e-5;
    return e;
  };
  const double w1 = half_width(1.0), w2 = half_width(2.0), w4 = half_width(4.0);
  EXPECT_NEAR(w2 / w1, 4.0, 0.05);
  EXPECT_NEAR(w4 / w2, 4.0, 0.05);
  EXPECT_NEAR(w1, 0.01 * std::sqrt(2 * std::log(2.0)), 1e-4);   // sigma = k d^2 at 1 m
}

TEST(ObservationModel, BatchEqualsTheScalarModelAndTheNaiveCaster) {
  const auto world = test::SyntheticWorld::room();
  const auto tree = world.octree(0.02);
  const RayCastMap map(*tree);
  ObservationParams p;
  std::mt19937_64 rng(3);
  const Pose3 camera = pose_from_xyz_rpy(1.2, 1.0, 0.6, -M_PI / 2 - 0.5, 0, -M_PI / 2 + 0.3);
  const auto cloud = world.render(camera, 32, 24, 1.01, 0.785, 0.0015, rng);
  std::vector<Eigen::Vector3f> endpoints;
  for (size_t i = 0; i + 2 < cloud.size(); i += 3 * 7)
    if (std::isfinite(cloud[i])) endpoints.emplace_back(cloud[i], cloud[i + 1], cloud[i + 2]);
  const RayBatch rays = make_ray_batch(endpoints, p);
  ASSERT_GT(rays.size(), 50u);
  std::vector<Pose3> cameras;
  for (int i = 0; i < 20; ++i) cameras.push_back(camera * pose_from_xyz_rpy(0.01 * i, -0.005 * i, 0, 0, 0.003 * i, 0));
  std::vector<double> fast(cameras.size(), 0.0), naive(cameras.size(), 0.0), scalar(cameras.size(), 0.0);
  add_ray_log_likelihoods(map, cameras, rays, p, fast);
  add_ray_log_likelihoods_naive(*tree, cameras, rays, p, naive);
  for (size_t i = 0; i < cameras.size(); ++i) {
    for (size_t k = 0; k < rays.size(); ++k) {
      const Eigen::Vector3f d = cameras[i].linear().cast<float>() * Eigen::Vector3f(rays.dx[k], rays.dy[k], rays.dz[k]);
      const float e = map.cast(cameras[i].translation().cast<float>(), d, rays.limit[k]);
      scalar[i] += std::log(ray_likelihood(e, rays.range[k], p));
    }
    EXPECT_NEAR(fast[i], scalar[i], 1e-3 * rays.size());
    // castRay and ours agree within a voxel per ray; the sums stay close
    EXPECT_NEAR(fast[i], naive[i], 0.05 * std::abs(naive[i]) + 1.0) << i;
  }
  // the true camera explains the rays about best: the room's floor top (z = 0) lies on a voxel
  // boundary, so the grown floor's top voxel spans [0, 2 cm] (as in the simulator's export) and
  // the best fit sits up to a voxel from the truth; cameras 6 cm and more away are clearly worse
  const auto best = std::max_element(fast.begin(), fast.end()) - fast.begin();
  EXPECT_LE(best, 3);
  for (size_t i = 8; i < fast.size(); ++i) EXPECT_LT(fast[i], fast[0]) << i;
}

TEST(ObservationModel, HeightAndAttitudeTerms) {
  const auto tree = test::SyntheticWorld::room().octree(0.02);
  const RayCastMap map(*tree);
  ObservationParams p;
  PoseMeasurements m;
  m.torso_height = 0.32;
  m.roll = 0.02;
  m.pitch = -0.01;
  std::vector<Particle> particles = {
      {pose_from_xyz_rpy(1, 1, 0.32, 0.02, -0.01, 0), 1},     // matches
      {pose_from_xyz_rpy(1, 1, 0.37, 0.02, -0.01, 0), 1},     // 5 cm too high
      {pose_from_xyz_rpy(1, 1, 0.32, 0.07, -0.01, 0), 1},     // rolled
      {pose_from_xyz_rpy(3.5, 2.6, 0.42, 0.02, -0.01, 0), 1}, // on the platform, 0.32 above it: matches
      {pose_from_xyz_rpy(9, 9, 0.32, 0.02, -0.01, 0), 1},     // no floor below
  };
  std::vector<double> l(particles.size(), 0.0);
  add_pose_log_likelihoods(map, particles, m, p, l);
  // (4.8) with the map's floor level (the top floor voxel's centre, within half a voxel of z = 0)
  const auto floor = map.floor_below({1, 1, 0.32}, p.floor_min_depth);
  ASSERT_TRUE(floor);
  EXPECT_NEAR(*floor, 0.0, 0.011);
  auto height_term = [&](double z) { return log_gaussian(z - *floor - m.torso_height, p.sigma_z); };
  const double attitude = log_gaussian(0, p.sigma_roll) + log_gaussian(0, p.sigma_pitch);
  EXPECT_NEAR(l[0], height_term(0.32) + attitude, 1e-9);
  EXPECT_NEAR(l[1], height_term(0.37) + attitude, 1e-9);
  EXPECT_GT(l[0] - l[1], 1.0) << "5 cm too high";
  EXPECT_NEAR(l[0] - l[2], 0.05 * 0.05 / (2 * p.sigma_roll * p.sigma_roll), 0.01);   // (4.9)
  EXPECT_NEAR(l[3], l[0], 0.6) << "the nearest floor level is the platform";
  EXPECT_LT(l[4], l[1]);
}

// ---- ray sampling ----

TEST(RaySampling, HalfFromTheGroundHalfFromVerticalStructure) {
  const auto world = test::SyntheticWorld::room();
  std::mt19937_64 rng(7);
  // camera 0.6 m up, 30 deg down, looking at the pillar and the east wall: mostly floor
  const Pose3 camera = pose_from_xyz_rpy(1.0, 0.7, 0.6, -M_PI / 2 - 0.52, 0, -M_PI / 2);
  const auto cloud = world.render(camera, 320, 240, 1.01, 0.785, 0.0015, rng);
  RaySamplingParams params;
  const auto candidates = candidate_endpoints(cloud, 320, 240, params);
  ASSERT_GT(candidates.size(), 1000u);
  EXPECT_LE(candidates.size(), 80u * 60u);
  const RaySample s = sample_rays(candidates, camera, 0.0, params, rng);
  ASSERT_TRUE(s.plane_found);
  EXPECT_GT(s.ground_candidates, s.vertical_candidates) << "the camera sees mostly floor";
  EXPECT_EQ(s.ground, 50u);
  EXPECT_EQ(s.vertical, 50u);
  ASSERT_EQ(s.endpoints.size(), 100u);
  for (size_t i = 0; i < s.endpoints.size(); ++i) {
    const Eigen::Vector3d q = camera * s.endpoints[i].cast<double>();
    if (i < s.ground) EXPECT_NEAR(q.z(), 0.0, 0.05) << "ground ray " << i;
    else EXPECT_GT(std::abs(q.z()), 0.02) << "vertical ray " << i;
  }
  // the same seed draws the same rays
  std::mt19937_64 a(9), b(9);
  EXPECT_EQ(sample_rays(candidates, camera, 0.0, params, a).endpoints, sample_rays(candidates, camera, 0.0, params, b).endpoints);
}

TEST(RaySampling, AShortGroupLeavesItsShareToTheOther) {
  std::vector<Eigen::Vector3f> floor_only;
  const Pose3 camera = pose_from_xyz_rpy(0, 0, 0.6, -M_PI, 0, 0);   // looking straight down
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j) floor_only.emplace_back(-0.5f + 0.025f * i, -0.5f + 0.025f * j, 0.6f);
  std::mt19937_64 rng(1);
  RaySamplingParams params;
  params.min_range = 0.1;
  RaySample s = sample_rays(floor_only, camera, 0.0, params, rng);
  EXPECT_EQ(s.ground, 100u);
  EXPECT_EQ(s.vertical, 0u);
  // no plane: every ray is "vertical"
  s = sample_rays(floor_only, camera, 1.0, params, rng);
  EXPECT_FALSE(s.plane_found);
  EXPECT_EQ(s.vertical, 100u);
  // fewer candidates than rays: all of them
  std::vector<Eigen::Vector3f> few(floor_only.begin(), floor_only.begin() + 20);
  s = sample_rays(few, camera, 0.0, params, rng);
  EXPECT_EQ(s.endpoints.size(), 20u);
}

TEST(RaySampling, CandidatesSkipMissingAndOutOfRangeReadings) {
  std::vector<float> xyz = {0, 0, 1, NAN, NAN, NAN, 0, 0, 0.2f, 0, 0, 7, 0.3f, 0.4f, 2};
  RaySamplingParams params;
  params.pixel_stride = 1;
  const auto c = candidate_endpoints(xyz, 5, 1, params);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_FLOAT_EQ(c[1].z(), 2.0f);
  EXPECT_TRUE(candidate_endpoints(xyz, 4, 1, params).empty()) << "size mismatch";
}

// ---- resampling and estimate ----

TEST(Resampling, LowVarianceDrawsInProportionToTheWeights) {
  ParticleFilter f(3);
  std::vector<Particle> set;
  // weights 0.5, 0.25, 0.125, 0.125 over 8 slots: exact counts 4, 2, 1, 1
  const double w[] = {0.5, 0.25, 0.125, 0.125};
  for (int i = 0; i < 4; ++i) set.push_back({pose_from_xyz_rpy(i, 0, 0, 0, 0, 0), w[i]});
  f.set_particles(set);
  EXPECT_NEAR(f.effective_sample_size(), 1.0 / (0.25 + 0.0625 + 2 * 0.015625), 1e-9);
  f.resample(8);
  int counts[4] = {0, 0, 0, 0};
  for (const auto& p : f.particles()) {
    ++counts[static_cast<int>(std::lround(p.pose.translation().x()))];
    EXPECT_DOUBLE_EQ(p.weight, 1.0 / 8);
  }
  EXPECT_EQ(counts[0], 4);
  EXPECT_EQ(counts[1], 2);
  EXPECT_EQ(counts[2], 1);
  EXPECT_EQ(counts[3], 1);
}

TEST(Resampling, PolicyAndWeighting) {
  ParticleFilter f(4);
  std::vector<Particle> set(100, {Pose3::Identity(), 1.0});
  for (int i = 0; i < 100; ++i) set[i].pose = pose_from_xyz_rpy(0.01 * i, 0, 0, 0, 0, 0);
  f.set_particles(set);
  EXPECT_NEAR(f.effective_sample_size(), 100, 1e-9);
  EXPECT_FALSE(f.maybe_resample(ResamplingPolicy::effective_sample_size, 0.5));
  std::vector<double> l(100);
  for (int i = 0; i < 100; ++i) l[i] = -0.5 * std::pow((0.01 * i - 0.5) / 0.02, 2);   // peaked at x = 0.5
  ASSERT_TRUE(f.weight(l));
  EXPECT_LT(f.effective_sample_size(), 20);
  EXPECT_NEAR(f.best().pose.translation().x(), 0.5, 1e-9);
  EXPECT_TRUE(f.maybe_resample(ResamplingPolicy::effective_sample_size, 0.5));
  EXPECT_TRUE(f.maybe_resample(ResamplingPolicy::every_update, 0.5));
  // no finite likelihood: the weights stay
  std::vector<double> bad(100, -std::numeric_limits<double>::infinity());
  EXPECT_FALSE(f.weight(bad));
}

TEST(Estimate, WeightedMeanAndCovarianceAcrossTheYawWrap) {
  std::vector<Particle> set = {{pose_from_xyz_rpy(1.0, 2.0, 0.3, 0, 0, M_PI - 0.1), 0.5},
                               {pose_from_xyz_rpy(1.2, 2.0, 0.3, 0, 0, -M_PI + 0.1), 0.5}};
  const Estimate e = estimate_of(set);
  EXPECT_NEAR(e.mean.translation().x(), 1.1, 1e-12);
  EXPECT_NEAR(std::abs(geometry::yaw_of(e.mean)), M_PI, 1e-9);
  EXPECT_NEAR(e.covariance(0, 0), 0.01, 1e-12);
  EXPECT_NEAR(e.covariance(5, 5), 0.01, 1e-9) << "yaw spread of +-0.1 rad, not 2 pi";
  EXPECT_NEAR(e.covariance(0, 5), 0.01, 1e-9) << "x and yaw grow together";
}

TEST(Initialisation, GaussianMatchesItsCovariance) {
  ParticleFilter f(5);
  Matrix6d cov = Matrix6d::Zero();
  cov.diagonal() << 0.01, 0.0025, 0, 0, 0, 0.04;
  f.init_gaussian(pose_from_xyz_rpy(1, 2, 0.3, 0, 0, 0.5), cov, 20000);
  const Estimate e = f.estimate();
  EXPECT_NEAR(e.mean.translation().x(), 1.0, 0.005);
  EXPECT_NEAR(e.covariance(0, 0), 0.01, 0.0005);
  EXPECT_NEAR(e.covariance(1, 1), 0.0025, 0.0002);
  EXPECT_NEAR(e.covariance(2, 2), 0.0, 1e-12);
  EXPECT_NEAR(e.covariance(5, 5), 0.04, 0.002);
}
