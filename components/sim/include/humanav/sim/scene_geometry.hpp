#pragma once
// Collision geometry and foot support of a scene for the walking engine.
//
// Every scene object is the union of convex solids that mesh.hpp's solids_of() defines (the same
// solids the renderer draws, so what the robot bumps into is what the cameras see). Each solid
// becomes one FCL collision object; moving objects are placed at Scene::object_pose(object, t).
// surface_height() answers where a foot can stand: analytically per solid, by intersecting the
// vertical line through (x, y) with the solid (ramp slopes and stair treads included).

#include <humanav/sim/mesh.hpp>
#include <humanav/sim/scene.hpp>

#include <fcl/fcl.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace humanav::sim {

/// One convex piece of a scene object as an FCL object, placed in the world.
struct WorldBody {
  int object = -1;                  // index in Scene::objects
  std::string name;                 // the object's name
  bool walkable = false;
  Solid solid;                      // in the object's frame
  std::shared_ptr<fcl::CollisionObjectd> collision;
  Pose3 world_from_solid = Pose3::Identity();
};

/// FCL geometry of a solid, centred like the Solid (a rectangle becomes a 2 cm slab below its face).
std::shared_ptr<fcl::CollisionGeometryd> make_fcl_geometry(const Solid& solid);
/// Offset of the FCL geometry's frame in the solid's frame (non-identity for rectangles only).
Pose3 fcl_frame_in_solid(const Solid& solid);

/// The interval [enter, leave] of world heights z where the vertical line through (x, y) is
/// inside the solid placed at world_from_solid; nullopt if the line misses it.
std::optional<std::pair<double, double>> vertical_extent(const Solid& solid, const Pose3& world_from_solid, double x,
                                                         double y);

class SceneGeometry {
 public:
  /// Keeps a reference to `scene`: it must outlive this object.
  explicit SceneGeometry(const Scene& scene);

  /// Moves the non-static objects to their pose at sim time t (s).
  void update(double t);
  double time() const { return time_; }

  /// Height of the highest upward surface of a walkable object at (x, y) that is not above
  /// below_z, at sim time t; nullopt where there is none (off the floor, a hole).
  std::optional<double> surface_height(double x, double y, double below_z, double t) const;
  /// The same at the time of the last update().
  std::optional<double> surface_height(double x, double y, double below_z) const {
    return surface_height(x, y, below_z, time_);
  }

  /// Top of the highest solid of any object above (x, y) at the last update(), walkable or not
  /// (what a perfect heightmap holds, thesis 5.2); nullopt where there is none.
  std::optional<double> top_height(double x, double y) const;

  const std::vector<WorldBody>& bodies() const { return bodies_; }
  const Scene& scene() const { return scene_; }

 private:
  Pose3 object_pose(int object, double t) const;

  const Scene& scene_;
  std::vector<WorldBody> bodies_;
  double time_ = 0.0;
  bool placed_ = false;
};

}  // namespace humanav::sim
