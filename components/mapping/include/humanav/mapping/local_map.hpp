#pragma once
// The local 3D obstacle map (thesis 4.1, 4.3): an OctoMap updated from each depth cloud at the
// estimated camera pose with the beam-based inverse sensor model (4.15). Voxels on a beam are
// updated with l_free, the endpoint voxel with l_occ, both as log odds added to the voxel's
// (4.14, prior 0.5). Endpoints on the ground plane (4.2's plane: height pre-filter, RANSAC with an
// upward normal) are not made occupied; their beams still clear free space.

#include <humanav/geometry/se3.hpp>
#include <humanav/pointcloud/ground_plane.hpp>

#include <octomap/OcTree.h>

#include <functional>
#include <memory>

namespace humanav::mapping {

struct LocalMapOptions {
  double resolution = 0.02;        // m; the static map's (docs/simulator.md export)
  double l_occ = 0.85;             // log odds of a hit (4.15): OctoMap's p_hit 0.7 (Hornung et al. 2013)
  double l_free = -0.4;            // log odds of a miss (4.15): p_miss 0.4; l_occ > l_free
  double clamp_min = 0.12;         // clamping thresholds (probabilities) keep the map responsive (4.1)
  double clamp_max = 0.97;
  double max_range = 4.0;          // m: farther endpoints only clear space up to here
  int pixel_stride = 1;            // use every n-th pixel of an organized cloud in both directions (1: all)
  int ground_fit_stride = 4;       // RANSAC on every n-th point; all points are classified against the plane
  bool discretize = true;          // one beam per endpoint voxel (as OctoMap's computeDiscreteUpdate)
  bool skip_clamped_free = true;   // skip free updates of voxels at the lower clamp (exact; false: baseline)
  pointcloud::GroundPlaneOptions ground;   // expected_height is set per cloud from the floor level
};

struct InsertStats {
  size_t points = 0;          // finite points used
  size_t ground_points = 0;   // of which on the ground plane
  bool ground_found = false;
  size_t free_voxels = 0;     // voxels updated as free
  size_t occupied_voxels = 0; // voxels updated as occupied
  size_t clamped_free_skipped = 0;  // of the free ones: already at the lower clamp, tree not touched
  size_t beams = 0;           // beams traced (one per endpoint voxel when discretize)
  double ground_ms = 0, rays_ms = 0, update_ms = 0;   // thread CPU time of the three steps
};

class LocalMap {
 public:
  /// Called for every voxel an insertion updated, with its new log odds.
  using VoxelObserver = std::function<void(const octomap::OcTreeKey&, float log_odds)>;

  explicit LocalMap(const LocalMapOptions& options = {});
  ~LocalMap();

  /// Inserts an organized cloud given in the camera frame. `map_from_camera`: the camera's pose
  /// in the map; `floor_z`: height of the floor under the robot (the ground plane's expected height).
  InsertStats insert(const pcl::PointCloud<pcl::PointXYZ>& cloud_in_camera, const geometry::Pose3& map_from_camera,
                     double floor_z);
  /// Same for a cloud already in the map frame with the sensor at `origin`.
  InsertStats insert_in_map(const pcl::PointCloud<pcl::PointXYZ>& cloud_in_map, const Eigen::Vector3d& origin,
                            double floor_z);

  void set_observer(VoxelObserver observer) { observer_ = std::move(observer); }
  /// Updates inner nodes and prunes (insertions leave that for later): call before serialising
  /// the tree or querying inner nodes. Leaves are always up to date.
  void finish_updates();
  const octomap::OcTree& tree() const;
  const LocalMapOptions& options() const { return options_; }

 private:
  class Tree;
  class KeyBitmap;
  class ClampedFree;
  struct Beam {
    octomap::OcTreeKey end;
    octomap::point3d end_point;   // where the beam ends (the endpoint voxel's centre when discretize)
    bool hit, ground;
  };
  void collect_beams(const pcl::PointCloud<pcl::PointXYZ>& cloud, const octomap::point3d& sensor,
                     const pointcloud::GroundPlane& ground, double floor_z, InsertStats& stats);
  void trace_beams(const octomap::point3d& sensor, const octomap::OcTreeKey& sensor_key, InsertStats& stats);
  void update_voxels(InsertStats& stats);

  LocalMapOptions options_;
  std::unique_ptr<Tree> tree_;
  std::unique_ptr<KeyBitmap> bitmap_;
  std::unique_ptr<ClampedFree> clamped_free_;
  VoxelObserver observer_;
  // Reused between insertions (no per-cloud allocation once they have grown).
  std::vector<Beam> beams_;
  std::vector<uint64_t> far_keys_;
  struct PendingUpdate {
    octomap::OcTreeKey key;
    float update;
    octomap::OcTreeNode* node;
    bool unchanged;
  };
  std::vector<PendingUpdate> batch_;
  pcl::PointCloud<pcl::PointXYZ> in_map_, ground_sample_;
  bool inner_stale_ = false;
};

/// Why the options are unusable (empty when fine).
std::string validate(const LocalMapOptions& options);

}  // namespace humanav::mapping
