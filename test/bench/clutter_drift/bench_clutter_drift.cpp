// ./humanav bench clutter_drift: depth-camera odometry (thesis 5.1) against raw FK odometry on the
// simulated clutter_course (thesis 5.5.2: 5.9 cm and 0.99 deg per metre vs 15.3 cm and 1.76 deg),
// the time per alignment next to plain PCL GICP on the raw clouds in the same run, and the
// heightmap update time per combined cloud (thesis 0.07 s). Prints a table per stop, writes a
// JSON summary, a plot of the trajectories and an image of the heightmap.

#include "clutter_course.hpp"

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>

namespace {

using humanav::bench::ClutterDriftResult;
using humanav::bench::Stop;

constexpr double kDeg = 180 / M_PI;

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double step_yaw_error(const ClutterDriftResult& r, size_t i, humanav::geometry::Pose3 Stop::*estimate);
Eigen::Vector3d step_position_error(const ClutterDriftResult& r, size_t i, humanav::geometry::Pose3 Stop::*estimate);

struct Summary {
  double depth_cm = NAN, depth_deg = NAN, odometry_cm = NAN, odometry_deg = NAN;
  double alignment_s = NAN, plain_s = NAN, heightmap_ms = NAN;
  double prepare_s = NAN, gicp_s = NAN, edges_s = NAN;   // medians of the alignment's parts
  double gicp_iterations = NAN;                           // median of GICP's outer iterations per aligned stop
  double gicp_points = NAN;                               // median of the points GICP aligned (ground removed, thinned)
  int aligned = 0, fallbacks = 0, same_place = 0, edge_refined = 0, retried = 0, reanchored = 0;
  // RMS over the stops of the error of the motion since the previous stop: less at the mercy of
  // errors cancelling than the endpoint drift.
  double step_yaw_rms_deg = NAN, step_xy_rms_cm = NAN;
  double ratio() const { return plain_s / alignment_s; }
};

Summary summarise(const ClutterDriftResult& r) {
  Summary s;
  if (r.stops.size() < 2 || !(r.walked() > 0)) return s;
  const Stop& last = r.stops.back();
  const double metres = r.walked();
  s.depth_cm = 100 * humanav::bench::xy_error(last, last.estimate) / metres;
  s.depth_deg = kDeg * humanav::bench::yaw_error(last, last.estimate) / metres;
  s.odometry_cm = 100 * humanav::bench::xy_error(last, last.odometry) / metres;
  s.odometry_deg = kDeg * humanav::bench::yaw_error(last, last.odometry) / metres;
  std::vector<double> align, plain, map, prepare, gicp, edges, iterations, points;
  for (size_t i = 1; i < r.stops.size(); ++i) {
    const auto& st = r.stops[i];
    if (st.same_place) {   // nothing aligned: neither a fallback nor an alignment time
      ++s.same_place;
      continue;
    }
    align.push_back(st.alignment_s);
    prepare.push_back(st.prepare_s);
    gicp.push_back(st.gicp_s);
    edges.push_back(st.edges_s);
    if (st.gicp_iterations > 0) iterations.push_back(st.gicp_iterations);
    points.push_back(static_cast<double>(st.aligned_points));
    if (st.plain_alignment_s > 0) plain.push_back(st.plain_alignment_s);
    st.aligned ? ++s.aligned : ++s.fallbacks;
    s.edge_refined += st.edge_refined;
    s.retried += st.retried;
    s.reanchored += st.reanchored;
  }
  for (const auto& st : r.stops) map.push_back(st.heightmap_ms);
  // Over the stops that moved: a same-place stop (the near views, a look again) adds a zero.
  double yaw2 = 0, xy2 = 0;
  size_t moved = 0;
  for (size_t i = 1; i < r.stops.size(); ++i) {
    if (r.stops[i].same_place) continue;
    yaw2 += std::pow(step_yaw_error(r, i, &Stop::estimate), 2);
    xy2 += step_position_error(r, i, &Stop::estimate).head<2>().squaredNorm();
    ++moved;
  }
  s.step_yaw_rms_deg = std::sqrt(yaw2 / static_cast<double>(std::max<size_t>(moved, 1)));
  s.step_xy_rms_cm = std::sqrt(xy2 / static_cast<double>(std::max<size_t>(moved, 1)));
  s.alignment_s = median(align);
  s.prepare_s = median(prepare);
  s.gicp_s = median(gicp);
  s.edges_s = median(edges);
  s.gicp_iterations = median(iterations);
  s.gicp_points = median(points);
  s.plain_s = median(plain);
  s.heightmap_ms = median(map);
  return s;
}

/// Signed yaw error (deg) of the motion from the previous stop: where the yaw drift comes from.
double step_yaw_error(const ClutterDriftResult& r, size_t i, humanav::geometry::Pose3 Stop::*estimate) {
  if (i == 0) return 0;
  using humanav::geometry::relative, humanav::geometry::yaw_of;
  const auto& a = r.stops[i - 1];
  const auto& b = r.stops[i];
  return kDeg * humanav::geometry::normalize_angle(yaw_of(relative(a.*estimate, b.*estimate)) - yaw_of(relative(a.truth, b.truth)));
}

/// Signed position error (cm) of the motion from the previous stop, in the previous stop's frame.
Eigen::Vector3d step_position_error(const ClutterDriftResult& r, size_t i, humanav::geometry::Pose3 Stop::*estimate) {
  if (i == 0) return Eigen::Vector3d::Zero();
  using humanav::geometry::relative;
  const auto& a = r.stops[i - 1];
  const auto& b = r.stops[i];
  return 100 * (relative(a.*estimate, b.*estimate).translation() - relative(a.truth, b.truth).translation());
}

void print_table(const ClutterDriftResult& r, const Summary& s) {
  std::printf("%4s %7s %8s %8s %8s %9s %7s %7s %7s %7s %7s %7s %8s %6s %8s %9s %s\n", "stop", "walked", "odo cm", "odo deg", "depth cm",
              "depth deg", "odo dψ", "dep dψ", "dep dx", "dep dy", "odo z", "dep z", "align s", "points", "plain s", "map ms", "alignment");
  for (size_t i = 0; i < r.stops.size(); ++i) {
    const auto& st = r.stops[i];
    const Eigen::Vector3d dp = step_position_error(r, i, &Stop::estimate);
    std::printf("%4zu %7.3f %8.2f %8.2f %8.2f %9.2f %7.2f %7.2f %7.2f %7.2f %7.2f %7.2f %8.3f %6zu %8.3f %9.2f %s\n", i, st.walked,
                100 * humanav::bench::xy_error(st, st.odometry), kDeg * humanav::bench::yaw_error(st, st.odometry),
                100 * humanav::bench::xy_error(st, st.estimate), kDeg * humanav::bench::yaw_error(st, st.estimate),
                step_yaw_error(r, i, &Stop::odometry), step_yaw_error(r, i, &Stop::estimate), dp.x(), dp.y(),
                100 * st.odometry_sole_z_error, 100 * st.sole_z_error,
                st.alignment_s, st.aligned_points, st.plain_alignment_s, st.heightmap_ms,
                i == 0 ? "first" : st.reanchored ? "GICP, re-anchored" : st.aligned ? "GICP" : st.same_place ? "same place" : ("fallback: " + st.fallback).c_str());
  }
  std::printf("\n%-34s %10s %10s %10s\n", "", "measured", "target", "thesis");
  std::printf("%-34s %10.2f %10s %10.1f\n", "depth_odometry drift cm/m", s.depth_cm, "<= 3", 5.9);
  std::printf("%-34s %10.2f %10s %10.2f\n", "depth_odometry drift deg/m", s.depth_deg, "<= 0.5", 0.99);
  std::printf("%-34s %10.2f %10s %10.1f\n", "odometry drift cm/m", s.odometry_cm, "", 15.3);
  std::printf("%-34s %10.2f %10s %10.2f\n", "odometry drift deg/m", s.odometry_deg, "", 1.76);
  std::printf("%-34s %10.2f\n", "depth step yaw error RMS deg", s.step_yaw_rms_deg);
  std::printf("%-34s %10.2f\n", "depth step xy error RMS cm", s.step_xy_rms_cm);
  std::printf("%-34s %10.3f %10s %10.2f\n", "alignment s (median)", s.alignment_s, "<= 0.1", 0.41);
  std::printf("%-34s %10.3f / %.3f / %.3f\n", "  of it: prepare / GICP / edges s", s.prepare_s, s.gicp_s, s.edges_s);
  std::printf("%-34s %10.1f\n", "  GICP iterations (median)", s.gicp_iterations);
  std::printf("%-34s %10.0f\n", "  GICP points (median)", s.gicp_points);
  std::printf("%-34s %10.3f\n", "plain GICP on raw clouds s (median)", s.plain_s);
  std::printf("%-34s %10.1f\n", "speed-up over plain GICP (ratio)", s.ratio());
  std::printf("%-34s %10.2f %10s %10.0f\n", "heightmap update ms (median)", s.heightmap_ms, "<= 20", 70.0);
  const auto& e = r.heightmap_error;
  std::printf("%-34s %10.1f\n", "heightmap error mm (median |e|)", e.median_abs_mm);
  std::printf("%-34s %10.1f\n", "heightmap floor error mm (median)", e.floor_median_mm);
  std::printf("%-34s %10.1f\n", "heightmap floor error mm (p95 |e|)", e.floor_p95_abs_mm);
  std::printf("%-34s %10.2f\n", "heightmap cells > 2 cm too high %", e.too_high_pct);
  std::printf("%-34s %10.1f %10s\n", "bar width as mapped mm (median)", e.bar_width_mm, "40");
  std::printf("walked %.2f m in %zu stops; %d aligned (%d by the wide-basin retry, %d re-anchored), %d fell back to odometry, %d at the previous stop's place, %d refined by height edges; %u collisions, %u falls%s%s\n",
              r.walked(), r.stops.size(), s.aligned, s.retried, s.reanchored, s.fallbacks, s.same_place, s.edge_refined, r.collisions, r.falls, r.error.empty() ? "" : "; COURSE FAILED: ",
              r.error.c_str());
}

void write_json(const ClutterDriftResult& r, const Summary& s, const humanav::bench::ClutterDriftOptions& o, double wall,
                const std::string& path) {
  auto num = [](double v) {
    std::ostringstream o;
    if (std::isfinite(v)) o << std::setprecision(6) << v; else o << "null";
    return o.str();
  };
  std::ofstream out(path);
  out << "{\n  \"benchmark\": \"clutter_drift\",\n  \"seed\": " << o.seed << ",\n"
      << "  \"walked_m\": " << num(r.walked()) << ",\n  \"stops\": " << r.stops.size() << ",\n"
      << "  \"depth_odometry_drift_cm_per_m\": " << num(s.depth_cm) << ",\n"
      << "  \"depth_odometry_drift_deg_per_m\": " << num(s.depth_deg) << ",\n"
      << "  \"odometry_drift_cm_per_m\": " << num(s.odometry_cm) << ",\n"
      << "  \"odometry_drift_deg_per_m\": " << num(s.odometry_deg) << ",\n"
      << "  \"depth_step_yaw_error_rms_deg\": " << num(s.step_yaw_rms_deg) << ",\n"
      << "  \"depth_step_xy_error_rms_cm\": " << num(s.step_xy_rms_cm) << ",\n"
      << "  \"alignment_s_median\": " << num(s.alignment_s) << ",\n"
      << "  \"alignment_prepare_s_median\": " << num(s.prepare_s) << ",\n"
      << "  \"alignment_gicp_s_median\": " << num(s.gicp_s) << ",\n"
      << "  \"alignment_height_edges_s_median\": " << num(s.edges_s) << ",\n"
      << "  \"gicp_iterations_median\": " << num(s.gicp_iterations) << ",\n"
      << "  \"gicp_points_median\": " << num(s.gicp_points) << ",\n"
      << "  \"plain_gicp_alignment_s_median\": " << num(s.plain_s) << ",\n"
      << "  \"alignment_speed_ratio\": " << num(s.ratio()) << ",\n"
      << "  \"heightmap_update_ms_median\": " << num(s.heightmap_ms) << ",\n"
      << "  \"heightmap_error_median_abs_mm\": " << num(r.heightmap_error.median_abs_mm) << ",\n"
      << "  \"heightmap_error_p95_abs_mm\": " << num(r.heightmap_error.p95_abs_mm) << ",\n"
      << "  \"heightmap_floor_error_median_mm\": " << num(r.heightmap_error.floor_median_mm) << ",\n"
      << "  \"heightmap_floor_error_median_abs_mm\": " << num(r.heightmap_error.floor_median_abs_mm) << ",\n"
      << "  \"heightmap_floor_error_p95_abs_mm\": " << num(r.heightmap_error.floor_p95_abs_mm) << ",\n"
      << "  \"heightmap_too_high_pct\": " << num(r.heightmap_error.too_high_pct) << ",\n"
      << "  \"heightmap_bar_width_mm\": " << num(r.heightmap_error.bar_width_mm) << ",\n"
      << "  \"free_space\": " << (o.free_space ? "true" : "false") << ",\n"
      << "  \"hold_floor_height\": " << (o.depth.hold_floor_height ? "true" : "false") << ",\n"
      << "  \"model_clouds\": " << o.depth.model_clouds << ",\n  \"estimate_tilt\": " << (o.depth.aligner.estimate_tilt ? "true" : "false") << ",\n"
      << "  \"aligned_stops\": " << s.aligned << ",\n  \"fallback_stops\": " << s.fallbacks << ",\n"
      << "  \"same_place_stops\": " << s.same_place << ",\n"
      << "  \"height_edges\": " << (o.depth.height_edges.enabled ? "true" : "false") << ",\n"
      << "  \"alternate_raised_views\": " << (o.views.alternate_raised_views ? "true" : "false") << ",\n"
      << "  \"max_inlier_rms\": " << o.depth.aligner.max_inlier_rms << ",\n"
      << "  \"noise_reference_range\": " << o.depth.aligner.noise_reference_range << ",\n"
      << "  \"align_stop_pairs\": " << (o.depth.align_stop_pairs ? "true" : "false") << ",\n"
      << "  \"head_pitch_deg\": " << o.views.head_pitch * 180 / M_PI << ",\n  \"near_views\": " << (o.views.near_views ? "true" : "false") << ",\n"
      << "  \"height_edge_refined_stops\": " << s.edge_refined << ",\n"
      << "  \"retry_correspondence_distance\": " << o.depth.aligner.retry_correspondence_distance << ",\n"
      << "  \"retried_stops\": " << s.retried << ",\n"
      << "  \"reanchor_stops\": " << o.depth.reanchor_stops << ",\n  \"reanchored_stops\": " << s.reanchored << ",\n"
      << "  \"collisions\": " << r.collisions << ",\n  \"falls\": " << r.falls << ",\n"
      << "  \"course_error\": \"" << r.error << "\",\n"
      << "  \"thesis\": {\"depth_cm_per_m\": 5.9, \"depth_deg_per_m\": 0.99, \"odometry_cm_per_m\": 15.3, "
         "\"odometry_deg_per_m\": 1.76, \"alignment_s\": 0.41, \"heightmap_update_s\": 0.07},\n"
      << "  \"targets\": {\"depth_cm_per_m\": 3, \"depth_deg_per_m\": 0.5, \"alignment_s\": 0.1, \"heightmap_update_ms\": 20},\n"
      << "  \"wall_time_s\": " << num(wall) << "\n}\n";
}

/// Truth (black), FK odometry (red) and depth odometry (blue) torso paths, relative to the first stop.
void write_trajectories(const ClutterDriftResult& r, const Summary& s, const std::string& path) {
  const double scale = 250, margin = 0.3;
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  for (const auto& st : r.stops)
    for (const auto* p : {&st.truth, &st.odometry, &st.estimate}) {
      x0 = std::min(x0, p->translation().x()), x1 = std::max(x1, p->translation().x());
      y0 = std::min(y0, p->translation().y()), y1 = std::max(y1, p->translation().y());
    }
  x0 -= margin, x1 += margin, y0 -= margin, y1 += margin;
  const int w = static_cast<int>((x1 - x0) * scale), h = static_cast<int>((y1 - y0) * scale) + 50;
  cv::Mat image(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  auto px = [&](const Eigen::Vector3d& p) { return cv::Point(static_cast<int>((p.x() - x0) * scale), static_cast<int>((y1 - p.y()) * scale)); };
  for (double g = std::ceil(x0 * 2) / 2; g <= x1; g += 0.5)
    cv::line(image, px({g, y0, 0}), px({g, y1, 0}), cv::Scalar(225, 225, 225), 1);
  for (double g = std::ceil(y0 * 2) / 2; g <= y1; g += 0.5)
    cv::line(image, px({x0, g, 0}), px({x1, g, 0}), cv::Scalar(225, 225, 225), 1);
  auto draw = [&](auto member, const cv::Scalar& colour) {
    for (size_t i = 1; i < r.stops.size(); ++i)
      cv::line(image, px((r.stops[i - 1].*member).translation()), px((r.stops[i].*member).translation()), colour, 2, cv::LINE_AA);
    for (const auto& st : r.stops) cv::circle(image, px((st.*member).translation()), 3, colour, cv::FILLED);
  };
  draw(&Stop::truth, cv::Scalar(0, 0, 0));
  draw(&Stop::odometry, cv::Scalar(0, 0, 220));
  draw(&Stop::estimate, cv::Scalar(220, 80, 0));
  char caption[240];
  std::snprintf(caption, sizeof caption, "black: truth, red: FK odometry %.1f cm/m %.2f deg/m, blue: depth odometry %.1f cm/m %.2f deg/m; grid 0.5 m",
                s.odometry_cm, s.odometry_deg, s.depth_cm, s.depth_deg);
  cv::putText(image, caption, cv::Point(8, h - 18), cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::imwrite(path, image);
}

/// The heightmap: grey levels from low (dark) to high (light) over 0 .. 12 cm, unknown cells blue.
void write_heightmap(const humanav::grid::HeightGrid& g, const std::string& path) {
  if (g.width == 0) return;
  cv::Mat image(g.height, g.width, CV_8UC3);
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      const size_t i = g.index(x, y);
      auto& px = image.at<cv::Vec3b>(g.height - 1 - y, x);
      if (!g.known(i)) { px = cv::Vec3b(90, 40, 20); continue; }
      const double level = std::clamp((g.heights[i] + 0.02) / 0.16, 0.0, 1.0);
      const auto v = static_cast<uint8_t>(30 + 225 * level);
      px = cv::Vec3b(v, v, v);
    }
  cv::imwrite(path, image);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Depth-camera odometry and heightmap on the clutter course (thesis 5.5.2)"};
  humanav::bench::ClutterDriftOptions options;
  std::string output = "bench-results/clutter_drift.json";
  bool no_plain = false;
  app.add_option("--seed", options.seed, "simulation seed (robot errors, slip, sensor noise)");
  app.add_option("--output", output, "JSON path; the PNGs go beside it");
  app.add_option("--voxel", options.depth.aligner.voxel_size, "depth_odometry voxel size (m)");
  app.add_option("--max-points", options.depth.aligner.max_points, "GICP's points at most, drawn at random after thinning (0: all)");
  app.add_option("--transformation-epsilon", options.depth.aligner.transformation_epsilon,
                 "GICP stops when an iteration moves the translation less than this (m; AlignerOptions::transformation_epsilon)");
  app.add_option("--max-iterations", options.depth.aligner.max_iterations, "GICP's outer iterations at most (AlignerOptions::max_iterations)");
  double head_pitch_deg = options.views.head_pitch * 180 / M_PI;
  app.add_option("--head-pitch", head_pitch_deg, "HeadPitch of the views (deg; 20 + the mount's 30 = 50 down, thesis 5.5 and the navigator's; 5: 35 down; -10: raised views)");
  app.add_flag("--alternate-raised-views", options.views.alternate_raised_views,
               "every other stop's views 20 deg down, the first stop both (the navigator's footsteps.alternate_raised_views)");
  app.add_flag("--align-stop-pairs", options.depth.align_stop_pairs,
               "with --near-views: both pairs of a stop aligned as one to the last stop's (DepthOdometryOptions::align_stop_pairs)");
  app.add_flag("--near-views", options.views.near_views, "a second pair of views 50 deg down per stop, for the heightmap (the navigator's footsteps.near_views)");
  app.add_option("--resolution", options.heightmap_resolution, "heightmap resolution (m)");
  app.add_flag("--no-plain", no_plain, "skip the plain-GICP baseline");
  app.add_option("--max-inlier-rms", options.depth.aligner.max_inlier_rms, "m: RMS of the overlapping points, worse: odometry (AlignerOptions::max_inlier_rms)");
  app.add_option("--noise-reference-range", options.depth.aligner.noise_reference_range,
                 "m: farther points' distances count in units of (d / this)^2 in the fit test (0: off)");
  app.add_option("--degeneracy-ratio", options.depth.aligner.degeneracy_ratio, "degeneracy-aware remapping threshold (0: off)");
  app.add_option("--model-clouds", options.depth.model_clouds, "clouds in the local target model (1: previous cloud only, thesis 5.1)");
  bool planar = false;
  app.add_flag("--planar", planar, "GICP solves x, y, z, yaw only, the floor levels the guess first (AlignerOptions::estimate_tilt off)");
  bool no_level = false;
  app.add_flag("--no-level", no_level, "do not level the estimate with the floor");
  bool tilt_from_floor = false;
  app.add_flag("--tilt-from-floor", tilt_from_floor, "where the robot's floor is found GICP keeps its tilt (DepthOdometryOptions::tilt_from_floor)");
  bool no_hold_floor = false;
  app.add_flag("--no-hold-floor", no_hold_floor, "leave the height to GICP and odometry (DepthOdometryOptions::hold_floor_height off)");
  app.add_option("--min-floor-points", options.depth.min_floor_points,
                 "ground plane inliers needed to level and hold the floor (DepthOdometryOptions::min_floor_points; 0: any plane)");
  bool no_height_edges = false;
  app.add_flag("--no-height-edges", no_height_edges, "x, y and yaw that GICP leaves free stay odometry's (DepthOdometryOptions::height_edges off)");
  app.add_option("--retry-distance", options.depth.aligner.retry_correspondence_distance,
                 "a failed alignment runs again with this correspondence distance (AlignerOptions::retry_correspondence_distance; 0: off)");
  app.add_option("--jump-share", options.depth.max_jump_share_of_motion,
                 "the jump bounds grow by this share of odometry's motion (DepthOdometryOptions::max_jump_share_of_motion; 0: fixed)");
  app.add_option("--reanchor-stops", options.depth.reanchor_stops,
                 "clouds after a fallback also aligned to the last cloud before it (DepthOdometryOptions::reanchor_stops; 0: off)");
  bool no_free_space = false;
  app.add_flag("--no-free-space", no_free_space, "the heightmap keeps cells that rays pass under (HeightFilterOptions::free_space_band 0)");
  CLI11_PARSE(app, argc, argv);
  options.views.head_pitch = head_pitch_deg * M_PI / 180;
  options.free_space = !no_free_space;
  options.depth.hold_floor_height = !no_hold_floor;
  options.depth.height_edges.enabled = !no_height_edges;
  options.depth.tilt_from_floor = tilt_from_floor;
  options.plain_gicp = !no_plain;
  options.depth.level_with_floor = !no_level;
  if (planar) options.depth.aligner.estimate_tilt = false;

  const auto t0 = std::chrono::steady_clock::now();
  const auto result = humanav::bench::run_clutter_drift(options);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto summary = summarise(result);
  print_table(result, summary);
  std::filesystem::path json(output);
  if (json.has_parent_path()) std::filesystem::create_directories(json.parent_path());
  write_json(result, summary, options, wall, output);
  const auto stem = (json.parent_path() / json.stem()).string();
  write_trajectories(result, summary, stem + ".png");
  write_heightmap(result.heightmap, stem + "_heightmap.png");
  std::printf("wrote %s, %s.png, %s_heightmap.png (%.0f s)\n", output.c_str(), stem.c_str(), stem.c_str(), wall);
  return result.error.empty() ? 0 : 1;
}
