#pragma once
// Generalized-ICP (Segal et al. 2009, PCL) between consecutive combined clouds (thesis 5.1):
// the ground plane (4.2) is removed first because it dominates the scene and the alignment, the
// rest is thinned on a voxel grid, and the covariances a cloud got as the source of one
// alignment are reused when it is the target of the next (small_gicp's "reuse what you
// computed"). PCL's GICP templates compile slowly: they live in aligner.cpp alone.

#include <humanav/geometry/se3.hpp>
#include <humanav/pointcloud/ground_plane.hpp>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <memory>
#include <string>
#include <vector>

namespace humanav::depth_odometry {

/// The floor near the stance sole: a window narrower than a 5 cm step, so that a step's tread
/// in view is never taken for the floor (and removed in one cloud but not in the next).
inline pointcloud::GroundPlaneOptions floor_near_stance() {
  pointcloud::GroundPlaneOptions g;
  g.height_window = 0.03;
  return g;
}

struct AlignerOptions {
  bool remove_ground = true;                 // thesis 5.1
  pointcloud::GroundPlaneOptions ground = floor_near_stance();   // expected_height: the stance sole's, per cloud
  double voxel_size = 0.02;                  // m; 0: every point
  // After thinning, at most this many points, drawn at random with a fixed seed (0: all). GICP's
  // time grows with the points: views 35 deg down reach the walls 1-2 m aside and keep 5000-11000
  // at 2 cm, 0.2 s per alignment; 3500 of them fix the pose as well (docs/depth_odometry.md).
  // The raised views of every other stop (the navigator's alternate_raised_views) keep more than
  // 3500; 2500 aligned them in 0.07-0.08 s (median) at the same or less drift (drift bench
  // --alternate-raised-views --max-points 2500).
  size_t max_points = 3500;
  int k_correspondences = 20;                // neighbours per covariance (Segal et al.)
  double max_correspondence_distance = 0.08; // m
  double retry_correspondence_distance = 0.2; // m: a failed alignment runs again from this wide basin (0: off)
  int max_iterations = 40;
  // m: GICP's outer loop stops once an iteration moves the translation less than this (and the
  // rotation matrix less than rotation_epsilon). 1e-6 ran to 14-38 iterations (median per seed
  // of the drift bench) for micrometre moves, 0.08-0.11 s per alignment; 1e-5 stops after 5-7 at
  // the same per-stop errors (docs/depth_odometry.md, "Results").
  double transformation_epsilon = 1e-5;
  double rotation_epsilon = 2e-4;
  double gradient_tolerance = 1e-2;          // PCL's inner BFGS stop (translation and rotation gradient)
  size_t min_points = 150;                   // fewer after filtering: not enough structure to align
  // The result is judged by the overlap it produced, not by PCL's fitness score (the mean squared
  // distance of all correspondences within max_correspondence_distance, which parts of the
  // clouds that do not overlap inflate even when the alignment is right):
  double inlier_distance = 0.02;             // m: an aligned source point this close to the target overlaps
  double min_overlap = 0.3;                  // fraction of source points that must overlap
  double max_inlier_rms = 0.014;             // m: RMS distance of the overlapping points
  // The depth noise grows with the square of the range (sigma = k d^2, Khoshelham and Oude
  // Elberink; the simulator's depth_sensor.hpp): a raised view's points 2-3 m away lie 6-14 mm
  // apart on a right alignment, which the 14 mm RMS refused. A point farther than this from the
  // alignment's centre (the torso) counts its distance in units of (d / noise_reference_range)^2:
  // it overlaps within inlier_distance times that and adds distance / that to the RMS. 0: off.
  // With 1.5 m the drift bench's refused stops fell from 2-3 to 1-2 per run (every other stop raised).
  double noise_reference_range = 1.5;        // m
  // Degeneracy-aware solution remapping (Zhang, Kaess and Singh, ICRA 2016): a scene that does not
  // constrain every direction (a bar or a step edge alone leaves sliding along it free) lets GICP
  // drift in that direction on noise. Planar directions (x, y, yaw) of the point-to-plane
  // information at the solution with an eigenvalue below degeneracy_ratio x the largest keep the
  // odometry guess, and so does z when its information is below that ratio of the largest.
  double degeneracy_ratio = 0.02;            // 0: off
  // Roll and pitch. true (default): PCL's 6-DoF GICP step; the floor levels the result after it.
  // false: the floor levels the guess first and GICP solves x, y, z and yaw only (PCL's BFGS on
  // GICP's cost with two parameters less). Meant against the tilt/yaw coupling on a bar alone;
  // measured on the clutter course it is worse on the steps (docs/depth_odometry.md): default true.
  bool estimate_tilt = true;
};

/// Why the options are unusable (empty when fine).
std::string validate(const AlignerOptions& options);

/// A cloud ready to be aligned: ground removed, thinned; it keeps its GICP covariances.
struct PreparedCloud {
  pcl::PointCloud<pcl::PointXYZ>::Ptr points;
  size_t input_points = 0, ground_points = 0;
  bool ground_found = false;
  Eigen::Vector4d ground_plane = Eigen::Vector4d::Zero();     // of the removed floor, n . p + d = 0 (when found)
  Eigen::Vector3d ground_normal() const { return ground_plane.head<3>().normalized(); }   // (when found)
  std::shared_ptr<void> covariances;         // set once the cloud has been a GICP source
};

struct Alignment {
  bool converged = false;
  std::string failure;                       // why it is not usable (empty when converged and fit)
  geometry::Pose3 transform = geometry::Pose3::Identity();   // maps source coordinates into the target's
  double overlap = 0;                        // fraction of aligned source points within inlier_distance
  double inlier_rms = 0;                     // m, their RMS distance
  double seconds = 0;                        // thread CPU time of the alignment
  int iterations = 0;                        // GICP's outer (correspondence) iterations, all runs of this alignment
  int degenerate_directions = 0;             // of x, y, z, yaw: kept at the guess (degeneracy_ratio)
  bool retried = false;                      // the result of the wide-basin retry (retry_correspondence_distance)
  // The point-to-plane information of x, y and yaw at the solution (left increment about the
  // alignment's centre, target frame); zero when not computed (degeneracy_ratio 0).
  Eigen::Matrix3d planar_information = Eigen::Matrix3d::Zero();
};

class Aligner {
 public:
  explicit Aligner(const AlignerOptions& options = {});
  ~Aligner();
  Aligner(Aligner&&) noexcept;
  Aligner& operator=(Aligner&&) noexcept;

  /// Ground removal (floor near `floor_height`, z up), thinning and at most max_points.
  PreparedCloud prepare(const pcl::PointCloud<pcl::PointXYZ>& cloud, double floor_height) const;
  /// GICP's per-point covariances (k_correspondences neighbours) when the cloud has none yet, so
  /// that it can join a target model (the first cloud, or one that was never a source).
  void ensure_covariances(PreparedCloud& cloud) const;
  /// `cloud` moved by `pose`: points and their covariances (rotated: C' = R C R^T).
  static PreparedCloud transformed(const PreparedCloud& cloud, const geometry::Pose3& pose);
  /// One target from several clouds (each with covariances), e.g. the last clouds in a common frame.
  static PreparedCloud merged(const std::vector<const PreparedCloud*>& clouds);
  /// Aligns `source` to `target` starting from `guess`; stores the source's covariances in it.
  /// GICP runs on both clouds shifted by -centre (a point near the robot): rotations are then
  /// about the robot, not about a distant origin where they couple with translation and make
  /// the optimisation ill-conditioned. A shift leaves the covariances unchanged. `wide_retry`
  /// false: no second run from the wide basin after a failure (a check from a good guess).
  Alignment align(PreparedCloud& source, PreparedCloud& target, const geometry::Pose3& guess,
                  const Eigen::Vector3d& centre = Eigen::Vector3d::Zero(), bool wide_retry = true);

  /// The fraction of `source`'s points, moved by `pose`, that have a point of `target` within
  /// `distance`: whether an alignment from that pose can reach min_overlap at all.
  static double overlap_at(const PreparedCloud& source, const PreparedCloud& target, const geometry::Pose3& pose, double distance);

  const AlignerOptions& options() const { return options_; }
  /// Overrides options().estimate_tilt for the next alignments.
  void set_estimate_tilt(bool on);

 private:
  void measure_overlap(const pcl::PointCloud<pcl::PointXYZ>& aligned, Alignment& a) const;
  void finish(pcl::PointCloud<pcl::PointXYZ>& aligned, const pcl::PointCloud<pcl::PointXYZ>& source_local,
              const geometry::Pose3& local_guess, const geometry::Pose3& to_local, Alignment& a);
  geometry::Pose3 remap_degenerate(const pcl::PointCloud<pcl::PointXYZ>& aligned, const geometry::Pose3& guess,
                                   const geometry::Pose3& result, Alignment& a) const;
  struct Impl;
  AlignerOptions options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace humanav::depth_odometry
