#pragma once
// A simulated world: static and scripted objects with materials, light and the robot's start.
// Scenes are YAML files (components/sim/worlds/*.yaml); see docs/simulator.md for the format.
// A scene may `extend` another one (its objects and materials come first, ids included).

#include <humanav/geometry/se3.hpp>

#include <Eigen/Core>

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace humanav::sim {

using geometry::Pose3;

/// An error in a scene file, naming the file and line.
class SceneError : public std::runtime_error {
 public:
  SceneError(const std::string& file, int line, const std::string& message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }

 private:
  std::string file_;
  int line_;
};

struct Material {
  enum class Kind { solid, checker, wood, parquet, carpet, tiles, noise, image };
  std::string name;
  Kind kind = Kind::solid;
  Eigen::Vector3d color{0.7, 0.7, 0.7};    // base albedo, linear RGB in [0, 1]
  Eigen::Vector3d color2{0.3, 0.3, 0.3};   // second colour (checker, tiles' grout, wood grain)
  double scale = 0.1;                      // pattern period in metres (tile size, plank width, ...)
  double contrast = 0.2;                   // strength of procedural variation
  std::string image_path;                  // Kind::image: texture file (made absolute against the scene file)
  double image_size = 1.0;                 // Kind::image: metres covered by one texture repeat
  std::string file;                        // scene file and line that defined it, for error messages
  int line = 0;
};

/// Scripted motion of a non-static object: along waypoints at constant speed. The object's `pose`
/// then only gives its orientation relative to the motion (walk: relative to the heading, roll: at
/// the start); its position comes from the waypoints.
struct Motion {
  enum class Kind { walk, roll };          // walk: faces its direction of travel; roll: spins like a ball
  Kind kind = Kind::walk;
  std::vector<Eigen::Vector3d> waypoints;  // positions of the object's origin in the world (>= 2)
  double speed = 0.5;                      // m/s
  double start_time = 0.0;                 // s of sim time before it starts moving
  bool loop = false;                       // back to the first waypoint, or stop at the last
};

struct SceneObject {
  enum class Type { plane, box, cylinder, sphere, stairs, ramp, person };
  std::string name;
  Type type = Type::box;
  Pose3 pose = Pose3::Identity();          // the object's frame in the world; geometry conventions below
  // plane: size.x, size.y extents, normal +z, origin at its centre
  // box: size = x y z extents, origin at the centre of its bottom face
  // cylinder: size.x = radius, size.z = height, axis +z, origin at the centre of its bottom face
  // sphere: size.x = radius, origin at its centre
  // stairs: `steps` steps of step_height rising along +x, each step_depth deep and size.y wide,
  //         origin at the centre of the bottom front edge
  // ramp: wedge rising along +x from 0 to size.z over size.x, width size.y, origin as stairs
  // person: a standing figure of height size.z and shoulder width size.y, origin between the feet
  Eigen::Vector3d size{1, 1, 1};
  int steps = 0;
  double step_height = 0, step_depth = 0;
  std::string material;                    // name in Scene::materials
  bool is_static = true;                   // part of the static map (exported to OctoMap)
  bool walkable = false;                   // its upward faces are floor (labels; support for feet)
  std::optional<Motion> motion;            // only for non-static objects
  int id = 0;                              // index + 1 (0 = no object in label images)
  std::string file;                        // scene file and line that defined it, for error messages
  int line = 0;
};

struct Light {
  Eigen::Vector3d direction{-0.3, -0.2, -1.0};   // direction the light travels
  double intensity = 0.75;
  double ambient = 0.35;
};

struct RobotStart {
  geometry::Pose2 pose;                    // where the robot stands (soles on the floor below)
  bool fixed_base = false;                 // torso held in place (calibration stage): no walking
  double fixed_base_height = 0.0;          // torso height when fixed_base
};

struct Scene {
  std::string name;
  std::string file;
  std::vector<Material> materials;
  std::vector<SceneObject> objects;
  Light light;
  RobotStart robot;
  Eigen::Vector3d bounds_min{-5, -5, -0.1}, bounds_max{5, 5, 2.5};   // extent of the world (maps, top view)
  Eigen::Vector3d background{0.55, 0.6, 0.68};                       // colour of rays that hit nothing

  const Material& material(const std::string& name) const;
  const SceneObject& object(const std::string& name) const;
  /// The object's pose at sim time t (scripted motion for non-static objects).
  Pose3 object_pose(const SceneObject& object, double t) const;
};

/// Loads and validates a scene file; throws SceneError naming the file and line.
Scene load_scene(const std::string& path);
/// Parses scene YAML text; `file` names it in errors and resolves relative texture paths.
Scene parse_scene(const std::string& yaml, const std::string& file);
/// Directory of the shipped worlds (components/sim/worlds) and the path of one by name.
std::string worlds_dir();
std::string world_path(const std::string& name_or_path);

}  // namespace humanav::sim
