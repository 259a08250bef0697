#include <humanav/localization/params.hpp>

#include <cmath>

namespace humanav::localization {
namespace {

Vector6d get6(runtime::Params& p, const std::string& key, const Vector6d& def, std::string_view what) {
  const std::vector<double> v = p.get<std::vector<double>>(key, std::vector<double>(def.data(), def.data() + 6), what);
  if (v.size() != 6) throw runtime::ParamError(key, "takes 6 values [x, y, z, roll, pitch, yaw]");
  Vector6d out;
  for (int i = 0; i < 6; ++i) {
    if (!std::isfinite(v[i]) || v[i] < 0) throw runtime::ParamError(key, "values must be finite and >= 0");
    out[i] = v[i];
  }
  return out;
}

}  // namespace

LocalizerOptions read_options(runtime::Params& p) {
  LocalizerOptions o;
  o.particles = p.get_in_range("particles", o.particles, 1, 100000, "particles M (thesis 4.5: 500)");
  o.seed = static_cast<uint64_t>(p.get_in_range<int64_t>("seed", 1, 0, INT64_MAX, "seed of the filter's random numbers"));
  const std::string policy = p.get_choice("resampling", "every_update", {"every_update", "effective_sample_size"},
                                          "when to resample (thesis 4.2: after every correction)");
  o.resampling = policy == "every_update" ? ResamplingPolicy::every_update : ResamplingPolicy::effective_sample_size;
  o.ess_ratio = p.get_in_range("ess_ratio", o.ess_ratio, 0.0, 1.0, "resample when ESS < ratio * M (effective_sample_size)");
  o.initial_pose = p.get<std::vector<double>>("initial_pose", {}, "[x, y, yaw] or [x, y, z, roll, pitch, yaw] in map; empty: wait for the topic");
  o.initial_sigma = get6(p, "initial_sigma", o.initial_sigma, "sigma of the initial particles (m, rad)");
  o.measured_height_and_attitude = p.get("measured_height_and_attitude", o.measured_height_and_attitude,
                                         "initial z from floor + FK height, roll/pitch from the IMU");
  o.global_init = p.get("global_init.enabled", o.global_init, "start with particles over the free floor of the region");
  o.global.region = p.get<std::vector<double>>("global_init.region", {}, "[x_min, y_min, x_max, y_max]; empty: the map");
  o.global.particles = p.get_in_range("global_init.particles", o.global.particles, 1, 1000000, "particles of the global initialisation");
  o.global.headroom = p.get_in_range("global_init.headroom", o.global.headroom, 0.0, 3.0, "m free above a floor level");
  o.global.clearance = p.get_in_range("global_init.clearance", o.global.clearance, 0.0, 1.0, "m from the torso to the nearest obstacle");
  o.min_update_interval_s = p.get_in_range("min_update_interval_s", o.min_update_interval_s, 0.0, 10.0,
                                           "skip clouds sooner than this after the last update (0: use every cloud)");

  o.motion.per_m = get6(p, "motion.per_m", o.motion.per_m, "sigma of eps_u per m of translation (4.5)");
  o.motion.per_rad = get6(p, "motion.per_rad", o.motion.per_rad, "sigma of eps_u per rad of rotation (4.5)");
  o.motion.min = get6(p, "motion.min", o.motion.min, "sigma of eps_u per update, at rest");

  auto& ob = o.observation;
  ob.z_max = p.get_in_range("observation.z_max", ob.z_max, 0.1, 50.0, "m, z_max (4.12)");
  ob.hit_weight = p.get_in_range("observation.hit_weight", ob.hit_weight, 0.01, 0.99, "w (4.12)");
  ob.sigma_r_per_m2 = p.get_in_range("observation.sigma_r_per_m2", ob.sigma_r_per_m2, 0.0, 1.0, "k_r: sigma_r = k_r d^2 (4.12)");
  ob.sigma_r_min = p.get_in_range("observation.sigma_r_min", ob.sigma_r_min, 1e-4, 1.0, "m, lower bound of sigma_r");
  ob.cutoff_fraction = p.get_in_range("observation.cutoff_fraction", ob.cutoff_fraction, 1e-9, 1.0,
                                      "Gaussian term dropped below this fraction of the uniform one");
  ob.sigma_z = p.get_in_range("observation.sigma_z", ob.sigma_z, 1e-4, 1.0, "m (4.8)");
  ob.sigma_roll = p.get_in_range("observation.sigma_roll", ob.sigma_roll, 1e-4, 1.0, "rad (4.9)");
  ob.sigma_pitch = p.get_in_range("observation.sigma_pitch", ob.sigma_pitch, 1e-4, 1.0, "rad (4.10)");
  ob.floor_min_depth = p.get_in_range("observation.floor_min_depth", ob.floor_min_depth, 0.0, 2.0, "m below the torso");
  ob.no_floor_distance = p.get_in_range("observation.no_floor_distance", ob.no_floor_distance, 0.0, 10.0, "m");
  ob.ray_weight = p.get_in_range("observation.ray_weight", ob.ray_weight, 0.0, 1.0, "exponent on the ray likelihood (4.11)");

  auto& s = o.sampling;
  s.rays = p.get_in_range("sampling.rays", s.rays, 1, 10000, "rays per cloud (thesis 4.5: ~100)");
  s.ground_fraction = p.get_in_range("sampling.ground_fraction", s.ground_fraction, 0.0, 1.0, "share of ground rays (thesis 4.2: half)");
  s.min_range = p.get_in_range("sampling.min_range", s.min_range, 0.0, 10.0, "m");
  s.max_range = p.get_in_range("sampling.max_range", s.max_range, 0.1, 50.0, "m; farther readings are ignored (4.2)");
  s.pixel_stride = p.get_in_range("sampling.pixel_stride", s.pixel_stride, 1, 64, "candidate grid stride (pixels)");
  auto& g = s.ground;
  g.height_window = p.get_in_range("sampling.ground.height_window", g.height_window, 0.001, 2.0, "m around the floor level (4.2)");
  g.distance_threshold = p.get_in_range("sampling.ground.distance_threshold", g.distance_threshold, 0.001, 0.5, "m, RANSAC inliers");
  g.max_tilt = p.get_in_range("sampling.ground.max_tilt_deg", g.max_tilt * 180 / M_PI, 0.0, 90.0, "deg, normal from +z") * M_PI / 180;
  g.max_iterations = p.get_in_range("sampling.ground.max_iterations", g.max_iterations, 1, 100000, "RANSAC iterations");
  g.min_inliers = p.get_in_range("sampling.ground.min_inliers", g.min_inliers, 3, 1000000, "points for a plane");

  o.buffer_span_ns = static_cast<int64_t>(p.get_in_range("buffer.span_s", 1e-9 * static_cast<double>(o.buffer_span_ns), 0.1, 60.0,
                                                         "s of odometry, joint and IMU history") * 1e9);
  o.buffer_tolerance_ns = static_cast<int64_t>(p.get_in_range("buffer.tolerance_s", 1e-9 * static_cast<double>(o.buffer_tolerance_ns),
                                                              0.0, 1.0, "s past the newest sample still answered") * 1e9);
  if (auto reason = validate(o); !reason.empty()) throw runtime::ParamError("localization", reason);
  return o;
}

}  // namespace humanav::localization
