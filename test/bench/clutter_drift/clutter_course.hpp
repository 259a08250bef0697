#pragma once
// The localization-and-mapping experiment of thesis 5.5.2 on the simulated clutter_course: the
// Nao walks a scripted 3.65 m course (over the 6 cm bar, up the two 5 cm steps, along the
// landing, down the two steps), pausing every second step (and after every step-over / onto /
// down sequence) to record the two head views (yaw +-17 deg, camera 50 deg down, thesis 5.5).
// The course is scripted from the true sole poses, like a perfect footstep planner: the
// evaluation is about the pose estimate, not about planning.
//
// Every combined cloud is aligned by depth_odometry (ground removed, thinned GICP) and, side by
// side on the same clouds, by plain PCL GICP on the raw clouds; the heightmap integrates it at
// the corrected pose. Drift is measured at every stop relative to the first one, against
// ground truth, for depth odometry and for raw FK odometry.

#include <humanav/depth_odometry/depth_odometry.hpp>
#include <humanav/grid/height_grid.hpp>
#include <humanav/navigator/footstep_executor.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace humanav::bench {

struct ClutterDriftOptions {
  uint64_t seed = 1;
  bool free_space = true;                  // the heightmap clears cells rays pass under (HeightFilterOptions::free_space_band)
  std::string world = "clutter_course";
  // The navigator's stop views (head_pitch, alternate_raised_views, raised_head_pitch, near_views,
  // view and hold times): each stop looks as navigator::look_motions says, with the pitches of
  // navigator::ViewSchedule (no tall obstacle is checked: the course is scripted).
  navigator::FootstepExecutorOptions views;   // alternate_raised_views: off, as the navigator's
  double heightmap_resolution = 0.004;     // thesis 5.5.1
  bool plain_gicp = true;                  // the side-by-side baseline
  depth_odometry::DepthOdometryOptions depth;
};

struct Stop {
  int64_t stamp_ns = 0;
  double walked = 0;                       // true distance walked up to this stop (m, sole midpoint)
  geometry::Pose3 truth, odometry, estimate;   // relative to the first stop
  double sole_z_error = 0, odometry_sole_z_error = 0;   // m: the stance sole's height in the odom frame, estimate / FK odometry - truth
  bool aligned = false;
  bool same_place = false;                 // views again where the last stop was: no alignment
  std::string fallback;
  double alignment_s = 0;                  // ground removal + thinning + GICP (+ height edges)
  double prepare_s = 0, gicp_s = 0, edges_s = 0;   // its parts: ground removal and thinning, GICP runs with their checks, height edges
  int gicp_iterations = 0;                 // GICP's outer iterations of the kept alignment (0: none ran)
  bool edge_refined = false;               // the height edges moved the estimate
  bool retried = false;                    // aligned by the wide-basin retry (AlignerOptions::retry_correspondence_distance)
  bool reanchored = false;                 // aligned to the last cloud before a fallback (DepthOdometryOptions::reanchor_stops)
  double plain_alignment_s = 0;            // plain GICP on the raw clouds (0: not run)
  double heightmap_ms = 0;
  size_t points = 0, aligned_points = 0;
};

/// The final heightmap against the world's true top surfaces, over its known cells (mm). Floor
/// cells are those whose true surface is flat 2 cm around: the xy drift moves edges, not floors.
struct HeightmapError {
  size_t cells = 0, floor_cells = 0;
  double median_abs_mm = 0, p95_abs_mm = 0;
  double floor_median_mm = 0, floor_median_abs_mm = 0, floor_p95_abs_mm = 0;   // signed median: high (+) or low (-)
  double too_high_pct = 0;     // known cells more than 2 cm above the true surface (obstacles mapped too wide)
  double bar_width_mm = 0;     // the bar (4 cm, x 1.18-1.22) as mapped: extent above 3 cm, median over 1 cm strips of y 0.5-1.5
};

struct ClutterDriftResult {
  std::vector<Stop> stops;
  grid::HeightGrid heightmap;
  HeightmapError heightmap_error;
  uint32_t collisions = 0, falls = 0;
  std::string error;                       // the course could not be completed (and why)
  double walked() const { return stops.empty() ? 0 : stops.back().walked; }
};

ClutterDriftResult run_clutter_drift(const ClutterDriftOptions& options);

/// Planar xy and yaw error of an estimate against the truth (both relative to the first stop).
double xy_error(const Stop& s, const geometry::Pose3& estimate);
double yaw_error(const Stop& s, const geometry::Pose3& estimate);

}  // namespace humanav::bench
