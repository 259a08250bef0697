#pragma once
// Geometry of the simulated world for rendering and map export. Every scene object is a union of
// convex solids (box, cylinder, sphere, capsule, wedge, rectangle) in its own frame; the renderer
// tessellates them into triangle meshes, the OctoMap export asks them whether a point is inside.
// Robot links are meshed from their URDF shapes, plus the end-effector checkerboard plates.

#include <humanav/robot/robot_model.hpp>
#include <humanav/sim/scene.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <vector>

namespace humanav::sim {

/// Classes of the per-pixel label images used to evaluate floor/obstacle segmentation.
enum class SurfaceClass : uint8_t { none = 0, floor = 1, obstacle = 2, robot = 3 };

/// Label image value: (class << 12) | id, where id is SceneObject::id for the world and the
/// robot link index + 1 for class robot; 0 means nothing was hit (background).
constexpr uint16_t make_label(SurfaceClass c, int id) {
  return static_cast<uint16_t>((static_cast<unsigned>(c) << 12) | (static_cast<unsigned>(id) & 0xFFFu));
}
constexpr SurfaceClass label_class(uint16_t label) { return static_cast<SurfaceClass>(label >> 12); }
constexpr int label_id(uint16_t label) { return label & 0xFFF; }

/// An indexed triangle mesh with per-vertex normals and texture coordinates.
struct TriangleMesh {
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3f> normals;           // unit, pointing out of the solid
  std::vector<Eigen::Vector2f> uvs;               // metres along the surface (materials are periodic in metres)
  std::vector<std::array<uint32_t, 3>> triangles;
  std::vector<SurfaceClass> classes;              // one per triangle

  size_t num_triangles() const { return triangles.size(); }
  void append(const TriangleMesh& other);
  /// Moves positions and normals by `pose` (texture coordinates stay attached to the surface).
  void transform(const geometry::Pose3& pose);
  void set_class(SurfaceClass c) { classes.assign(triangles.size(), c); }
};

/// A convex piece of an object's geometry, placed by `pose` in the object's frame.
struct Solid {
  enum class Kind { box, cylinder, sphere, capsule, wedge, rectangle };
  Kind kind = Kind::box;
  // box: x y z extents, centred | cylinder: size.x radius, size.z height, axis z, centred
  // sphere: size.x radius | capsule: size.x radius, size.z length of the straight part, axis z, centred
  // wedge: size.x run, size.y width, size.z rise; bottom face centred on the origin, the top slopes
  //        from z = 0 at x = -run/2 up to z = rise at x = +run/2
  // rectangle: size.x, size.y extents in its z = 0 plane (no volume)
  Eigen::Vector3d size{1, 1, 1};
  geometry::Pose3 pose = geometry::Pose3::Identity();

  /// Whether the point (in the object's frame) is inside the solid grown by `margin` (approximately:
  /// flat faces move out by margin, edges and corners stay square).
  bool contains(const Eigen::Vector3d& point, double margin = 0.0) const;
  /// Bounds of the solid grown by `margin`, in the frame `frame_from_object` maps to.
  Eigen::AlignedBox3d bounds(const geometry::Pose3& frame_from_object, double margin = 0.0) const;
};

/// The solids making up a scene object, in the object's frame (SceneObject documents the origins).
std::vector<Solid> solids_of(const SceneObject& object);

/// Where the texture of a flat face starts. world: texture coordinates are the position in the
/// mesh's frame along the face, so neighbouring static objects meshed in the world frame continue
/// each other's pattern. face: at the face's lower-left corner seen from outside, so an image
/// texture as wide as the face fits it exactly (posters, pictures).
enum class TextureAnchor { world, face };

/// Tessellation of one solid into `frame` (frame_from_object * solid.pose places it). On walls u
/// runs to the right seen from outside and v up. Class: obstacle.
TriangleMesh solid_mesh(const Solid& solid, const geometry::Pose3& frame_from_object,
                        TextureAnchor anchor = TextureAnchor::world);

/// The whole object in `frame`: world for static objects, the object's own frame for moving ones.
/// Faces of walkable objects whose normal in `frame` points up (within kFloorMaxTilt) are floor,
/// everything else obstacle.
TriangleMesh object_mesh(const SceneObject& object, const geometry::Pose3& frame_from_object,
                         TextureAnchor anchor = TextureAnchor::world);
constexpr double kFloorMaxTiltDeg = 35.0;

/// A robot link shape (box, cylinder, capsule, sphere) in its link's frame. Class: robot.
TriangleMesh shape_mesh(const robot::Shape& shape);

/// The checkerboard plate on each end effector (thesis 2.2: markers the top camera detects).
/// It lies in the marker link's xy-plane facing +z, centred on the link origin, with the board's
/// long side along x. OpenCV's findChessboardCorners finds it with patternSize(4, 3).
struct MarkerBoard {
  static constexpr int squares_x = 5;         // squares along x (inner corners: squares - 1)
  static constexpr int squares_y = 4;
  static constexpr double square = 0.006;     // m
  static constexpr int border_squares = 1;    // white quiet zone around the board
  static constexpr int corners_x = squares_x - 1, corners_y = squares_y - 1;

  /// Plate extents (board plus quiet zone): 0.042 x 0.036 m.
  static Eigen::Vector2d plate_size();
  /// The inner corners in the marker frame, x fastest (row j = 0 has the smallest y).
  static std::vector<Eigen::Vector3d> inner_corners();
  /// Colour at (x, y) in the marker frame: true for a black square. The square at the board's
  /// -x/-y corner is black; with 5 x 4 squares the board is not symmetric under a half turn.
  static bool is_black(double x, double y);
};

/// The plate as a rectangle in the marker frame's z = 0 plane; uv = (x, y) in that frame. Class: robot.
TriangleMesh marker_plate_mesh();

}  // namespace humanav::sim
