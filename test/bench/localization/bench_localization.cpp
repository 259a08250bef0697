// humanav_bench_localization: the Monte Carlo localization of thesis 4.2 on the simulated Nao.
//
// The Simulator library runs in-process in two_level and walks a path on the lower level (the
// thesis' Scenario 1: the static map matches the world); the Localizer gets exactly what the
// node would get (joints, IMU, FK odometry, RGB-D clouds, the static OctoMap export) and starts
// from the true initial pose (thesis 4.5: the initial pose is given). Per seed:
//   * accuracy: horizontal error of the estimate against ground truth at every update, and of
//     the odometry alone (aligned at the start);
//   * timing: thread CPU time of each Localizer::process_cloud (500 particles x 100 rays); for
//     every 8th update (up to --timing-updates per seed) also the same update done the
//     straightforward way, on a copy of the localizer taken just before it (same particles, same
//     random numbers, hence the same rays) weighting with octomap::OcTree::castRay per particle
//     and ray (same model, same truncation): the ratio of the two, and of the ray term alone.
// Writes a JSON summary and a PNG of the first seed's trajectories over the map beside it.

#include <humanav/localization/localizer.hpp>
#include <humanav/sim/octomap_export.hpp>
#include <humanav/sim/simulator.hpp>

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <vector>

namespace {

using namespace humanav;
using geometry::Pose3;
namespace loc = humanav::localization;

double cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())))];
}
double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? NAN : s / static_cast<double>(v.size());
}

/// Scenario 1 of the thesis on two_level's lower level: from the start (0.6, 2.0) east through
/// the room, south past the hallway's open end, west into the hallway.
const std::vector<Eigen::Vector2d> kLowerLevelPath = {{2.0, 2.0}, {3.3, 1.7}, {3.9, 1.1}, {3.6, 0.45}, {2.2, 0.42}};

/// Velocity commands toward the next waypoint (driven by ground truth: the path is the same
/// for every seed, the localizer is what is measured).
struct PathFollower {
  std::vector<Eigen::Vector2d> waypoints;
  size_t next = 0;
  bool done() const { return next >= waypoints.size(); }
  sim::WalkCommand command(const Pose3& torso, uint32_t id) {
    while (!done() && (waypoints[next] - torso.translation().head<2>()).norm() < 0.12) ++next;
    if (done()) return {id, 0, 0, 0};
    const Eigen::Vector2d d = waypoints[next] - torso.translation().head<2>();
    const double e = geometry::normalize_angle(std::atan2(d.y(), d.x()) - geometry::yaw_of(torso));
    const double vtheta = std::clamp(1.2 * e, -0.4, 0.4);
    const double vx = std::abs(e) < 0.5 ? 0.1 * std::cos(e) : 0.0;
    return {id, vx, 0, vtheta};
  }
};

struct Sample {
  int64_t stamp = 0;
  Eigen::Vector2d truth, estimate, odometry;
};

struct Run {
  uint64_t seed = 0;
  std::vector<Sample> samples;
  std::vector<double> errors, odometry_errors, update_ms, ray_ms, castray_ms, sampling_ms, weighting_ms;
  std::vector<double> castray_update_ms, our_timed_update_ms, reference_difference_m;
  std::vector<double> ground_rays, vertical_rays;
  size_t refused = 0, waiting = 0;
  double distance = 0;
  bool completed = false, fallen = false;
};

struct Options {
  int timing_updates = 15;        // updates per seed also weighted with castRay
  bool calibrated = true;         // the localizer has the true calibration (as after chapter 2)
  double max_sim_s = 120;
};

Run run_seed(uint64_t seed, std::shared_ptr<const octomap::OcTree> tree, std::shared_ptr<const loc::RayCastMap> map, const Options& o) {
  sim::SimulatorOptions so;
  so.scene = "two_level";
  so.seed = seed;
  so.render_top_camera = false;
  so.render_labels = false;
  sim::Simulator simulator(so);
  loc::LocalizerOptions lo;
  lo.seed = seed;
  loc::Localizer localizer(simulator.nominal_model(), lo);
  localizer.set_map(map);
  if (o.calibrated) localizer.set_calibration(simulator.true_calibration());

  Run run;
  run.seed = seed;
  PathFollower follower{kLowerLevelPath};
  robot::PoseBuffer truth(20'000'000'000, 30'000'000);
  std::optional<Pose3> map_from_odom;   // aligns odometry with the map at the start (for the plot)
  std::optional<Pose3> last_odometry;
  std::optional<Eigen::Vector2d> last_truth_xy;
  uint32_t command_id = 1;
  int updates = 0;
  const int64_t end_ns = so.start_time_ns + static_cast<int64_t>(o.max_sim_s * 1e9);
  int64_t stop_ns = 0;
  while (simulator.now_ns() < end_ns) {
    const auto& out = simulator.step();
    if (out.ground_truth) {
      const Pose3& t = out.ground_truth->torso;
      truth.add(out.ground_truth->stamp_ns, t);
      // walked distance from 1 s apart samples (the torso sways sideways with every step)
      if (!last_truth_xy || out.ground_truth->stamp_ns % 1'000'000'000 < so.step_ns) {
        if (last_truth_xy) run.distance += (t.translation().head<2>() - *last_truth_xy).norm();
        last_truth_xy = t.translation().head<2>();
      }
      run.fallen |= out.ground_truth->fallen;
      if (!localizer.initialized() && !stop_ns) {
        loc::Vector6d sigma;
        sigma << 0.05, 0.05, 0.01, 0.01, 0.01, 0.05;
        localizer.set_initial_pose(out.ground_truth->stamp_ns, t, sigma.cwiseAbs2().asDiagonal());
      }
      if (localizer.initialized() && !stop_ns && out.ground_truth->stamp_ns % 100'000'000 < so.step_ns) {
        const auto c = follower.command(t, command_id++);
        simulator.command(c);
        if (follower.done()) stop_ns = simulator.now_ns();
      }
    }
    if (out.joints) localizer.add_joints(out.joints->stamp_ns, out.joints->positions);
    if (out.imu) localizer.add_imu(out.imu->stamp_ns, out.imu->reading.roll, out.imu->reading.pitch);
    if (out.odometry) {
      localizer.add_odometry(out.odometry->stamp_ns, out.odometry->torso, out.odometry->stance_sole);
      last_odometry = out.odometry->torso;
    }
    if (out.rgbd) {
      const cv::Mat& points = out.rgbd->points;
      const std::span<const float> xyz(points.ptr<float>(), points.total() * 3);
      // every 8th update also as the straightforward castRay update, from the same state (a copy
      // of the localizer: same particles, same random numbers, hence the same rays)
      const bool timed = localizer.initialized() && ++updates % 8 == 0 && static_cast<int>(run.castray_ms.size()) < o.timing_updates;
      std::optional<loc::Localizer> reference;
      if (timed) {
        reference.emplace(localizer);
        reference->set_reference_caster(tree);
      }
      const double t0 = cpu_ms();
      const auto r = localizer.process_cloud(out.rgbd->stamp_ns, "RgbdCamera_optical", xyz, points.cols, points.rows);
      const double update_ms = cpu_ms() - t0;
      if (timed && r.update) {
        const double c0 = cpu_ms();
        const auto rr = reference->process_cloud(out.rgbd->stamp_ns, "RgbdCamera_optical", xyz, points.cols, points.rows);
        run.castray_update_ms.push_back(cpu_ms() - c0);
        run.our_timed_update_ms.push_back(update_ms);
        if (rr.update)
          run.reference_difference_m.push_back(
              (rr.update->estimate.mean.translation() - r.update->estimate.mean.translation()).norm());
      }
      if (!r.error.empty()) ++run.refused;
      if (!r.update) {
        run.waiting += r.error.empty();
        continue;
      }
      const auto true_pose = truth.at(out.rgbd->stamp_ns);
      if (!true_pose || !last_odometry) continue;
      if (!map_from_odom) map_from_odom = *true_pose * last_odometry->inverse();
      Sample s;
      s.stamp = out.rgbd->stamp_ns;
      s.truth = true_pose->translation().head<2>();
      s.estimate = r.update->estimate.mean.translation().head<2>();
      s.odometry = (*map_from_odom * *last_odometry).translation().head<2>();
      run.samples.push_back(s);
      run.errors.push_back((s.estimate - s.truth).norm());
      run.odometry_errors.push_back((s.odometry - s.truth).norm());
      if (!r.update->initialized) {   // initialisation draws particles: not an update
        run.update_ms.push_back(update_ms);
        run.sampling_ms.push_back(r.update->sampling_ms);
        run.weighting_ms.push_back(r.update->weighting_ms);
      }
      run.ground_rays.push_back(static_cast<double>(r.update->ground_rays));
      run.vertical_rays.push_back(static_cast<double>(r.update->vertical_rays));
      // the same updates: the ray term alone on the same particles and rays with both casters
      if (timed) {
        const auto& cameras = localizer.last_cameras();
        const auto& rays = localizer.last_rays();
        std::vector<double> ours(cameras.size(), 0.0), naive(cameras.size(), 0.0);
        const double a = cpu_ms();
        loc::add_ray_log_likelihoods(*map, cameras, rays, lo.observation, ours);
        const double b = cpu_ms();
        loc::add_ray_log_likelihoods_naive(*tree, cameras, rays, lo.observation, naive);
        const double c = cpu_ms();
        run.ray_ms.push_back(b - a);
        run.castray_ms.push_back(c - b);
      }
    }
    if (stop_ns && !simulator.walking().walking() && simulator.now_ns() - stop_ns > 1'000'000'000) {
      run.completed = true;
      break;
    }
  }
  return run;
}

/// Top view of the lower level (occupied voxels 5-60 cm above the floor) with the first run's
/// ground truth, estimate and odometry.
void write_plot(const Run& run, const loc::RayCastMap& map, const std::string& path, double mean_error, double max_error) {
  const double scale = 120;   // px per metre
  const Eigen::Vector3d lo = map.min_corner(), hi = map.max_corner();
  const int width = static_cast<int>((hi.x() - lo.x()) * scale), height = static_cast<int>((hi.y() - lo.y()) * scale);
  cv::Mat image(height + 50, width, CV_8UC3, cv::Scalar(255, 255, 255));
  auto pixel = [&](double x, double y) { return cv::Point(static_cast<int>((x - lo.x()) * scale), static_cast<int>((hi.y() - y) * scale)); };
  const double step = 1.0 / scale;
  for (double y = lo.y() + 0.5 * step; y < hi.y(); y += step)
    for (double x = lo.x() + 0.5 * step; x < hi.x(); x += step) {
      bool occupied = false;
      for (double z = 0.05; z <= 0.6 && !occupied; z += map.resolution()) occupied = map.occupied({x, y, z});
      if (occupied) image.at<cv::Vec3b>(pixel(x, y)) = cv::Vec3b(90, 90, 90);
    }
  auto polyline = [&](auto point_of, const cv::Scalar& colour, int thickness) {
    for (size_t k = 1; k < run.samples.size(); ++k)
      cv::line(image, pixel(point_of(run.samples[k - 1]).x(), point_of(run.samples[k - 1]).y()),
               pixel(point_of(run.samples[k]).x(), point_of(run.samples[k]).y()), colour, thickness, cv::LINE_AA);
  };
  polyline([](const Sample& s) { return s.odometry; }, cv::Scalar(200, 120, 0), 1);   // blue
  polyline([](const Sample& s) { return s.truth; }, cv::Scalar(0, 160, 0), 3);       // green
  polyline([](const Sample& s) { return s.estimate; }, cv::Scalar(0, 0, 220), 1);    // red
  char caption[256];
  std::snprintf(caption, sizeof caption, "seed %llu: green ground truth, red estimate, blue FK odometry; error mean %.3f m, max %.3f m",
                static_cast<unsigned long long>(run.seed), mean_error, max_error);
  cv::putText(image, caption, cv::Point(8, height + 30), cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::imwrite(path, image);
}

std::string json_array(const std::vector<double>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + std::to_string(v[i]);
  return s + "]";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Monte Carlo localization (thesis 4.2) on the simulated Nao: timing against castRay and accuracy"};
  std::string output = "bench-results/localization.json";
  int seeds = 3;
  uint64_t first_seed = 1;
  Options o;
  bool nominal = false;
  app.add_option("--output", output, "JSON summary; the trajectory plot is written beside it (.png)");
  app.add_option("--seeds", seeds, "runs with seeds first-seed, first-seed + 1, ...")->check(CLI::Range(1, 50));
  app.add_option("--first-seed", first_seed, "seed of the first run");
  app.add_option("--timing-updates", o.timing_updates, "updates per seed also weighted with castRay")->check(CLI::Range(1, 1000));
  app.add_flag("--nominal", nominal, "localize with the nominal model instead of the robot's true calibration");
  CLI11_PARSE(app, argc, argv);
  o.calibrated = !nominal;

  const auto wall0 = std::chrono::steady_clock::now();
  const sim::Scene scene = sim::load_scene(sim::world_path("two_level"));
  const std::shared_ptr<const octomap::OcTree> tree = sim::static_octree(scene, {});
  const double grid0 = cpu_ms();
  const auto map = std::make_shared<const loc::RayCastMap>(*tree);
  const double grid_ms = cpu_ms() - grid0;

  std::vector<Run> runs;
  std::vector<double> errors, update_ms, ray_ms, castray_ms, sampling_ms, weighting_ms;
  std::vector<double> castray_update_ms, our_timed_update_ms, reference_difference_m;
  double max_error = 0;
  bool all_completed = true;
  std::printf("%-5s %8s %9s %9s %10s %11s %9s %8s\n", "seed", "dist_m", "mean_m", "max_m", "odom_end_m", "update_ms", "refused", "done");
  for (int i = 0; i < seeds; ++i) {
    runs.push_back(run_seed(first_seed + i, tree, map, o));
    const Run& r = runs.back();
    errors.insert(errors.end(), r.errors.begin(), r.errors.end());
    update_ms.insert(update_ms.end(), r.update_ms.begin(), r.update_ms.end());
    ray_ms.insert(ray_ms.end(), r.ray_ms.begin(), r.ray_ms.end());
    castray_ms.insert(castray_ms.end(), r.castray_ms.begin(), r.castray_ms.end());
    sampling_ms.insert(sampling_ms.end(), r.sampling_ms.begin(), r.sampling_ms.end());
    weighting_ms.insert(weighting_ms.end(), r.weighting_ms.begin(), r.weighting_ms.end());
    castray_update_ms.insert(castray_update_ms.end(), r.castray_update_ms.begin(), r.castray_update_ms.end());
    our_timed_update_ms.insert(our_timed_update_ms.end(), r.our_timed_update_ms.begin(), r.our_timed_update_ms.end());
    reference_difference_m.insert(reference_difference_m.end(), r.reference_difference_m.begin(), r.reference_difference_m.end());
    const double run_max = r.errors.empty() ? NAN : *std::max_element(r.errors.begin(), r.errors.end());
    max_error = std::max(max_error, run_max);
    all_completed &= r.completed && !r.fallen;
    std::printf("%-5llu %8.2f %9.3f %9.3f %10.3f %11.2f %9zu %8s\n", static_cast<unsigned long long>(r.seed), r.distance, mean(r.errors),
                run_max, r.odometry_errors.empty() ? NAN : r.odometry_errors.back(), quantile(r.update_ms, 0.5), r.refused,
                r.completed ? (r.fallen ? "fell" : "yes") : "no");
    std::fflush(stdout);
  }
  // The per-run means are the thesis' statistic (Table 4.1); the target is on each run's mean.
  double worst_run_mean = 0;
  for (const auto& r : runs) worst_run_mean = std::max(worst_run_mean, mean(r.errors));
  const double update_median = quantile(update_ms, 0.5), ray_median = quantile(ray_ms, 0.5), castray_median = quantile(castray_ms, 0.5);
  // the full update, ours and castRay's, on the same updates (same particles, same rays)
  const double castray_update = quantile(castray_update_ms, 0.5), our_timed_update = quantile(our_timed_update_ms, 0.5);
  const double speedup = castray_update / our_timed_update, ray_speedup = castray_median / ray_median;
  const double reference_difference = reference_difference_m.empty()
                                          ? NAN : *std::max_element(reference_difference_m.begin(), reference_difference_m.end());
  const double mean_error = mean(errors);
  std::printf("\n%-50s %10s %10s\n", "", "measured", "target");
  std::printf("%-50s %10.2f %10s\n", "update_ms_median (500 particles x 100 rays, all)", update_median, "<= 10");
  std::printf("%-50s %10.2f\n", "  of it: ray sampling (wall)", quantile(sampling_ms, 0.5));
  std::printf("%-50s %10.2f\n", "  of it: weighting + resampling (wall)", quantile(weighting_ms, 0.5));
  std::printf("%-50s %10.2f\n", "our update on the compared updates", our_timed_update);
  std::printf("%-50s %10.2f\n", "castray_baseline_ms_median (same updates)", castray_update);
  std::printf("%-50s %10.1f\n", "speedup_ratio (castRay update / ours)", speedup);
  std::printf("%-50s %10.2f\n", "ray term: dense grid (ms)", ray_median);
  std::printf("%-50s %10.2f\n", "ray term: castRay per particle and ray (ms)", castray_median);
  std::printf("%-50s %10.1f\n", "ray term speedup", ray_speedup);
  std::printf("%-50s %10.4f\n", "max estimate difference castRay vs ours (m)", reference_difference);
  std::printf("%-50s %10.3f %10s\n", "mean_horizontal_error_m (all updates)", mean_error, "<= 0.05");
  std::printf("%-50s %10.3f %10s\n", "worst run's mean_horizontal_error_m", worst_run_mean, "<= 0.05");
  std::printf("%-50s %10.3f %10s\n", "max_horizontal_error_m", max_error, "<= 0.20");

  std::filesystem::create_directories(std::filesystem::path(output).parent_path().empty() ? "." : std::filesystem::path(output).parent_path());
  const std::string plot = std::filesystem::path(output).replace_extension(".png").string();
  if (!runs.empty()) write_plot(runs.front(), *map, plot, mean(runs.front().errors),
                                runs.front().errors.empty() ? NAN : *std::max_element(runs.front().errors.begin(), runs.front().errors.end()));
  std::ofstream js(output);
  js << "{\n  \"scene\": \"two_level\",\n  \"scenario\": \"thesis Scenario 1: lower level, map matches\",\n"
     << "  \"clock\": \"thread_cpu\",\n  \"particles\": " << loc::LocalizerOptions{}.particles << ",\n  \"rays\": "
     << loc::RaySamplingParams{}.rays << ",\n  \"calibration\": \"" << (o.calibrated ? "true" : "nominal") << "\",\n"
     << "  \"ray_grid_build_ms\": " << grid_ms << ",\n  \"ray_grid_mb\": " << 1e-6 * static_cast<double>(map->bytes()) << ",\n"
     << "  \"update_ms_median\": " << update_median << ",\n  \"update_ms_p90\": " << quantile(update_ms, 0.9) << ",\n"
     << "  \"sampling_wall_ms_median\": " << quantile(sampling_ms, 0.5) << ",\n  \"weighting_wall_ms_median\": " << quantile(weighting_ms, 0.5) << ",\n"
     << "  \"compared_update_ms_median\": " << our_timed_update << ",\n  \"castray_baseline_ms_median\": " << castray_update << ",\n"
     << "  \"speedup_ratio\": " << speedup << ",\n"
     << "  \"ray_term_ms_median\": " << ray_median << ",\n  \"ray_term_castray_ms_median\": " << castray_median << ",\n"
     << "  \"ray_term_speedup_ratio\": " << ray_speedup << ",\n  \"castray_estimate_difference_max_m\": " << reference_difference << ",\n"
     << "  \"timed_updates\": " << update_ms.size() << ",\n  \"castray_timed_updates\": " << castray_update_ms.size() << ",\n"
     << "  \"mean_horizontal_error_m\": " << mean_error << ",\n  \"worst_run_mean_horizontal_error_m\": " << worst_run_mean << ",\n"
     << "  \"max_horizontal_error_m\": " << max_error << ",\n"
     << "  \"targets\": {\"update_ms\": 10, \"mean_horizontal_error_m\": 0.05, \"max_horizontal_error_m\": 0.20},\n"
     << "  \"all_runs_completed\": " << (all_completed ? "true" : "false") << ",\n  \"runs\": [\n";
  for (size_t i = 0; i < runs.size(); ++i) {
    const Run& r = runs[i];
    js << "    {\"seed\": " << r.seed << ", \"distance_m\": " << r.distance << ", \"updates\": " << r.errors.size()
       << ", \"mean_horizontal_error_m\": " << mean(r.errors)
       << ", \"max_horizontal_error_m\": " << (r.errors.empty() ? NAN : *std::max_element(r.errors.begin(), r.errors.end()))
       << ", \"odometry_final_error_m\": " << (r.odometry_errors.empty() ? NAN : r.odometry_errors.back())
       << ", \"update_ms_median\": " << quantile(r.update_ms, 0.5) << ", \"ground_rays_mean\": " << mean(r.ground_rays)
       << ", \"vertical_rays_mean\": " << mean(r.vertical_rays) << ", \"refused_clouds\": " << r.refused
       << ", \"completed\": " << (r.completed ? "true" : "false") << ", \"fallen\": " << (r.fallen ? "true" : "false")
       << ", \"castray_update_ms\": " << json_array(r.castray_update_ms) << ", \"compared_update_ms\": " << json_array(r.our_timed_update_ms)
       << ", \"ray_term_castray_ms\": " << json_array(r.castray_ms) << ", \"ray_term_ms\": " << json_array(r.ray_ms) << "}"
       << (i + 1 < runs.size() ? "," : "") << "\n";
  }
  js << "  ]\n}\n";
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  std::printf("\nwrote %s and %s (%.0f s)\n", output.c_str(), plot.c_str(), seconds);
  const bool pass = update_median <= 10 && worst_run_mean <= 0.05 && max_error <= 0.20 && all_completed;
  return pass ? 0 : 1;
}
