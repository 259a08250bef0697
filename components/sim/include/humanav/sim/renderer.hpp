#pragma once
// CPU ray-casting renderer (Embree 3) of a scene and the robot in it: colour with Lambertian and
// ambient light, depth, per-pixel ground-truth labels, surface normals and incidence angles.
// The static world is one BVH; robot links and scripted objects are instances whose transforms
// change per frame. Rays come from camera::CameraModel (thesis A.10/A.11), so the images carry
// exactly the distortion the algorithms assume. One thread, packets of 16 rays.

#include <humanav/camera/camera_model.hpp>
#include <humanav/robot/robot_model.hpp>
#include <humanav/sim/mesh.hpp>
#include <humanav/sim/scene.hpp>

#include <opencv2/core.hpp>

#include <limits>
#include <memory>
#include <optional>
#include <vector>

namespace humanav::sim {

/// Unit viewing ray of every pixel in the camera's optical frame (z forward, x right, y down),
/// from CameraModel::unproject at the pixel centre (OpenCV convention: integer coordinates).
struct CameraRays {
  int width = 0, height = 0;
  std::vector<float> x, y, z;     // row-major
  float pixel_angle = 0;          // rad covered by one pixel near the centre (texture filtering)

  static CameraRays of(const camera::CameraModel& camera);
};

/// Images a render produces; pass a bit set of them to Renderer::render.
enum RenderChannel : unsigned { kColor = 1u, kDepth = 2u, kLabels = 4u, kIncidence = 8u, kNormals = 16u, kAllChannels = 31u };

struct RenderImages {
  cv::Mat rgb;          // CV_8UC3, RGB order, sRGB-encoded
  cv::Mat depth;        // CV_32FC1, metres along the optical axis (z); NaN where nothing is hit
  cv::Mat labels;       // CV_16UC1, make_label(class, id) (mesh.hpp); 0 where nothing is hit
  cv::Mat incidence;    // CV_32FC1, cosine of the angle between ray and surface normal; NaN no hit
  cv::Mat normals;      // CV_32FC3, unit surface normal in the world frame, facing the camera; NaN no hit
};

struct RendererOptions {
  bool shadows = false;               // a shadow ray per lit pixel toward the light (slower)
  int marker_supersampling = 4;       // n x n samples per pixel on the checkerboard plates
  // The true robot's marker mounts carry placement errors (true_robot.hpp) that can sink a plate a
  // few millimetres into its own link; plates then still show through that link's surface.
  double marker_decal_depth = 0.015;  // m
};

struct RayHit {
  double distance = 0;                // along the (unit) ray
  uint16_t label = 0;
  Eigen::Vector3d normal;             // world frame, facing the ray's origin
};

class Renderer {
 public:
  /// The scene's world only.
  explicit Renderer(const Scene& scene, RendererOptions options = {});
  /// The world and a robot: every link's URDF shapes and a checkerboard plate on each marker link
  /// (children of marker_mount_joints()). Pass the true robot's model so plates sit where the
  /// true mounts put them.
  Renderer(const Scene& scene, const robot::RobotModel& robot, RendererOptions options = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Moves the scripted objects to their poses at sim time t (Scene::object_pose).
  void set_time(double t);
  /// Places the robot: the world pose of every link (RobotModel::link_poses, times world_from_root).
  void set_robot(const std::vector<geometry::Pose3>& world_from_link);
  void set_robot_visible(bool visible);

  /// What a camera at `world_from_optical` sees; writes only the requested channels of `out`
  /// (reusing its buffers when their size fits).
  void render(const CameraRays& rays, const geometry::Pose3& world_from_optical, unsigned channels, RenderImages& out);
  RenderImages render(const CameraRays& rays, const geometry::Pose3& world_from_optical, unsigned channels = kAllChannels);

  /// Orthographic view straight down on the region [min_xy, max_xy]; image row 0 is at max y
  /// (north up), column 0 at min x. Depth is the distance below `from_height`.
  RenderImages render_top_view(const Eigen::Vector2d& min_xy, const Eigen::Vector2d& max_xy, double metres_per_pixel,
                               double from_height, unsigned channels = kColor | kLabels);

  /// The nearest surface along a world ray (direction need not be unit; distance is in metres).
  std::optional<RayHit> cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                             double max_distance = std::numeric_limits<double>::infinity());

  const Scene& scene() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace humanav::sim
