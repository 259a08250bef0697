// humanav_bench_nav_timing: the per-update costs of the navigation stack on one core (thesis 4.5
// ran at ~6 Hz on 320x240 depth): inserting a depth cloud into the local OctoMap (4.3), the 2D
// projection (4.4) plus the distance transform, and A* across the lab (4.4). The clouds are the
// simulator's RGB-D camera while the robot walks and turns in two_level_cluttered, inserted at the
// camera's true pose (the pose source does not change the cost). Times are thread CPU time.
// Side by side in the same run: OctoMap's own insertPointCloud (discretize, lazy_eval; every voxel
// through updateNode) on the same points as the baseline, and the local map without its
// clamped-free skip to show the skip is exact. --insert-only: just the insertion (quick).

#include <humanav/grid/distance_field.hpp>
#include <humanav/mapping/local_map.hpp>
#include <humanav/mapping/projection.hpp>
#include <humanav/planner2d/astar.hpp>
#include <humanav/sim/octomap_export.hpp>
#include <humanav/sim/simulator.hpp>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <vector>

namespace {

using namespace humanav;

double cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
double p90(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, v.size() * 9 / 10)];
}

/// The finite points of every stride-th pixel in the map frame, for OctoMap's insertPointCloud.
octomap::Pointcloud in_map(const pcl::PointCloud<pcl::PointXYZ>& cloud, const geometry::Pose3& map_from_camera,
                           int stride) {
  octomap::Pointcloud pc;
  const Eigen::Matrix3f R = map_from_camera.linear().cast<float>();
  const Eigen::Vector3f t = map_from_camera.translation().cast<float>();
  for (uint32_t v = 0; v < cloud.height; v += static_cast<uint32_t>(stride))
    for (uint32_t u = 0; u < cloud.width; u += static_cast<uint32_t>(stride)) {
      const auto& p = cloud.at(u, v);
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
      const Eigen::Vector3f q = R * p.getVector3fMap() + t;
      pc.push_back(q.x(), q.y(), q.z());
    }
  return pc;
}

pcl::PointCloud<pcl::PointXYZ> to_cloud(const cv::Mat& xyz) {
  pcl::PointCloud<pcl::PointXYZ> c(static_cast<uint32_t>(xyz.cols), static_cast<uint32_t>(xyz.rows));
  for (int v = 0; v < xyz.rows; ++v)
    for (int u = 0; u < xyz.cols; ++u) {
      const auto& p = xyz.at<cv::Vec3f>(v, u);
      c.at(u, v) = pcl::PointXYZ(p[0], p[1], p[2]);
    }
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"humanav_bench_nav_timing: mapping and planning costs per update on one core"};
  std::string scene = "two_level_cluttered", json;
  int clouds = 60, stride = 1, astar_runs = 15;
  bool insert_only = false;
  double resolution = 0.02, max_range = 4.0;
  app.add_option("--scene", scene, "world");
  app.add_option("--clouds", clouds, "depth clouds to insert");
  app.add_option("--stride", stride, "pixel stride of the inserted clouds");
  app.add_option("--resolution", resolution, "voxel size (m)");
  app.add_option("--max-range", max_range, "beam length (m)");
  app.add_option("--astar-runs", astar_runs, "A* repetitions");
  app.add_option("--json", json, "write the results here");
  app.add_flag("--insert-only", insert_only, "time only the insertion (no baselines, projection, A*)");
  CLI11_PARSE(app, argc, argv);
  if (insert_only) astar_runs = 0;

  sim::SimulatorOptions so;
  so.scene = scene;
  so.render_top_camera = false;
  so.render_labels = false;
  so.rates.rgbd_hz = 6.0;   // thesis 4.5: map updates at about 6 Hz
  sim::Simulator simulator(so);
  auto static_map = std::shared_ptr<const octomap::OcTree>(
      sim::static_octree(simulator.scene(), sim::OctomapExportOptions{resolution, true}).release());

  mapping::LocalMapOptions lo;
  lo.resolution = resolution;
  lo.pixel_stride = stride;
  lo.max_range = max_range;
  mapping::LocalMap local(lo);
  // The clamped-free skip is exact: the same map without it must hold the same leaves.
  mapping::LocalMapOptions no_skip_options = lo;
  no_skip_options.skip_clamped_free = false;
  mapping::LocalMap no_skip(no_skip_options);
  // Baseline: OctoMap's insertPointCloud with the same model parameters.
  octomap::OcTree baseline(resolution);
  baseline.setProbHit(local.tree().getProbHit());
  baseline.setProbMiss(local.tree().getProbMiss());
  baseline.setClampingThresMin(lo.clamp_min);
  baseline.setClampingThresMax(lo.clamp_max);
  double x0, y0, z0, x1, y1, z1;
  static_map->getMetricMin(x0, y0, z0);
  static_map->getMetricMax(x1, y1, z1);
  mapping::ProjectedMap projection(grid::Grid2D::covering({x0, y0}, {x1, y1}, resolution), resolution);
  projection.set_static_map(static_map);
  local.set_observer([&](const octomap::OcTreeKey& k, float l) { projection.on_local_voxel(k, l); });
  projection.set_floor(0.0, local.tree());

  // Walk forward turning slowly: the camera sweeps the lab.
  simulator.command(sim::WalkCommand{1, 0.08, 0.0, 0.15});
  std::vector<double> insert_ms, baseline_ms, project_ms, dt_ms, points, free_voxels, skipped, beams, ground_ms, rays_ms,
      update_ms;
  int inserted = 0;
  while (inserted < clouds) {
    const auto& out = simulator.step();
    if (!out.rgbd) continue;
    const auto cloud = to_cloud(out.rgbd->points);
    double t = cpu_ms();
    const auto s = local.insert(cloud, out.rgbd->world_from_optical, 0.0);
    insert_ms.push_back(cpu_ms() - t);
    ++inserted;
    points.push_back(static_cast<double>(s.points));
    free_voxels.push_back(static_cast<double>(s.free_voxels));
    skipped.push_back(static_cast<double>(s.clamped_free_skipped));
    beams.push_back(static_cast<double>(s.beams));
    ground_ms.push_back(s.ground_ms);
    rays_ms.push_back(s.rays_ms);
    update_ms.push_back(s.update_ms);
    if (insert_only) continue;
    no_skip.insert(cloud, out.rgbd->world_from_optical, 0.0);
    const octomap::Pointcloud pc = in_map(cloud, out.rgbd->world_from_optical, stride);
    const Eigen::Vector3d o = out.rgbd->world_from_optical.translation();
    t = cpu_ms();
    baseline.insertPointCloud(pc, octomap::point3d(o.x(), o.y(), o.z()), max_range, true, true);
    baseline_ms.push_back(cpu_ms() - t);
    t = cpu_ms();
    const grid::Grid2D& g = projection.update();
    project_ms.push_back(cpu_ms() - t);
    t = cpu_ms();
    grid::DistanceField field(g);
    dt_ms.push_back(cpu_ms() - t);
  }
  // The skip is exact: both trees hold the same leaves with the same log odds.
  size_t leaves = 0, mismatches = 0;
  for (auto it = no_skip.tree().begin_leafs(), end = no_skip.tree().end_leafs(); it != end; ++it, ++leaves) {
    const octomap::OcTreeNode* n = local.tree().search(it.getKey());
    if (!n || std::abs(n->getLogOdds() - it->getLogOdds()) > 1e-6f) ++mismatches;
  }
  if (mismatches) std::cerr << "clamped-free skip changed " << mismatches << " of " << leaves << " leaves\n";
  std::vector<double> projection_dt_ms(project_ms.size());
  for (size_t i = 0; i < project_ms.size(); ++i) projection_dt_ms[i] = project_ms[i] + dt_ms[i];

  // A* across the lab on the final projected map: from the start to the far corner of the
  // lower level through the hallway.
  const grid::DistanceField field(projection.grid());
  planner2d::AStarOptions ao;
  std::vector<double> astar_ms;
  size_t expanded = 0, path_cells = 0;
  for (int i = 0; i < astar_runs; ++i) {
    const double t = cpu_ms();
    const auto r = planner2d::plan(field, {0.6, 2.0}, {3.9, 0.4}, ao);
    astar_ms.push_back(cpu_ms() - t);
    expanded = r.expanded;
    path_cells = r.points.size();
    if (!r.found) std::cerr << "A* found no path: " << r.reason << "\n";
  }

  std::map<std::string, double> results{
      {"cloud_insert_ms_median", median(insert_ms)},
      {"cloud_insert_ms_p90", p90(insert_ms)},
      {"cloud_insert_baseline_ms_median", median(baseline_ms)},
      {"cloud_insert_speedup_vs_baseline", median(baseline_ms) / median(insert_ms)},
      {"leaves_differing_without_clamped_free_skip", static_cast<double>(mismatches)},
      {"cloud_points_used_median", median(points)},
      {"cloud_free_voxels_median", median(free_voxels)},
      {"cloud_clamped_free_skipped_median", median(skipped)},
      {"cloud_beams_median", median(beams)},
      {"cloud_insert_ground_plane_ms_median", median(ground_ms)},
      {"cloud_insert_rays_ms_median", median(rays_ms)},
      {"cloud_insert_voxel_updates_ms_median", median(update_ms)},
      {"projection_ms_median", median(project_ms)},
      {"distance_transform_ms_median", median(dt_ms)},
      {"projection_and_distance_transform_ms_median", median(projection_dt_ms)},
      {"projection_and_distance_transform_ms_p90", p90(projection_dt_ms)},
      {"astar_lab_ms_median", median(astar_ms)},
      {"astar_lab_ms_p90", p90(astar_ms)},
      {"astar_expanded", static_cast<double>(expanded)},
      {"astar_path_cells", static_cast<double>(path_cells)},
      {"grid_cells", static_cast<double>(projection.grid().cells.size())},
      {"clouds", static_cast<double>(clouds)},
      {"pixel_stride", static_cast<double>(stride)},
      {"resolution_m", resolution},
      {"max_range_m", max_range},
      {"target_cloud_insert_ms", 30.0},
      {"target_projection_and_distance_transform_ms", 10.0},
      {"target_astar_lab_ms", 50.0}};
  for (auto it = results.begin(); it != results.end();) it = std::isfinite(it->second) ? std::next(it) : results.erase(it);
  std::cout << std::fixed << std::setprecision(2);
  for (const auto& [k, v] : results) std::cout << std::setw(48) << std::left << k << v << "\n";
  if (!json.empty()) {
    std::ofstream f(json);
    f << "{\n";
    size_t i = 0;
    for (const auto& [k, v] : results) f << "  \"" << k << "\": " << v << (++i < results.size() ? ",\n" : "\n");
    f << "}\n";
  }
  return 0;
}
