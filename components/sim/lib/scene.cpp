// Scene files: YAML parsing with strict validation (every error names the file and line),
// and the scripted motion of non-static objects.

#include <humanav/sim/scene.hpp>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace humanav::sim {

namespace fs = std::filesystem;

SceneError::SceneError(const std::string& file, int line, const std::string& message)
    : std::runtime_error(file + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + message),
      file_(file),
      line_(line) {}

namespace {

constexpr int kMaxExtendsDepth = 8;
const char* const kDefaultMaterial = "default";

int line_of(const YAML::Node& node) { return node.Mark().line + 1; }

std::string joined(const std::vector<std::string>& words) {
  std::string out;
  for (const auto& w : words) out += (out.empty() ? "" : ", ") + w;
  return out;
}

/// A YAML map whose keys must all be known: typed access with errors at the offending line.
class MapReader {
 public:
  MapReader(const YAML::Node& node, const std::string& file, int parent_line, std::string what,
            std::vector<std::string> allowed)
      : node_(node), file_(file), what_(std::move(what)) {
    line_ = node.IsDefined() && !node.IsNull() ? line_of(node) : parent_line;
    if (!node.IsMap()) throw SceneError(file_, line_, what_ + " must be a map of key: value");
    for (auto it = node.begin(); it != node.end(); ++it) {
      std::string key = it->first.as<std::string>();
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
        throw SceneError(file_, line_of(it->first),
                         "unknown key '" + key + "' in " + what_ + " (known: " + joined(allowed) + ")");
    }
  }

  int line() const { return line_; }
  const std::string& file() const { return file_; }
  bool has(const std::string& key) const { return static_cast<bool>(node_[key]); }
  YAML::Node get(const std::string& key) const { return node_[key]; }
  int line(const std::string& key) const { return has(key) ? line_of(node_[key]) : line_; }

  [[noreturn]] void fail(const std::string& key, const std::string& message) const {
    throw SceneError(file_, line(key), what_ + ": " + message);
  }

  template <class T>
  T as(const std::string& key, const char* expected) const {
    try {
      return node_[key].as<T>();
    } catch (const YAML::Exception&) {
      fail(key, "'" + key + "' must be " + expected);
    }
  }

  double number(const std::string& key, double fallback) const {
    return has(key) ? as<double>(key, "a number") : fallback;
  }
  double positive(const std::string& key, double fallback) const {
    double v = number(key, fallback);
    if (!(v > 0)) fail(key, "'" + key + "' must be positive");
    return v;
  }
  double non_negative(const std::string& key, double fallback) const {
    double v = number(key, fallback);
    if (!(v >= 0)) fail(key, "'" + key + "' must not be negative");
    return v;
  }
  bool flag(const std::string& key, bool fallback) const { return has(key) ? as<bool>(key, "true or false") : fallback; }
  std::string text(const std::string& key, const std::string& fallback) const {
    return has(key) ? as<std::string>(key, "a string") : fallback;
  }
  std::string required_text(const std::string& key) const {
    if (!has(key)) fail(key, "'" + key + "' is required");
    return text(key, "");
  }
  Eigen::Vector3d vec3(const std::string& key, const Eigen::Vector3d& fallback) const {
    return has(key) ? vector3(get(key), key) : fallback;
  }
  Eigen::Vector3d vector3(const YAML::Node& n, const std::string& key) const {
    std::vector<double> v;
    try {
      v = n.as<std::vector<double>>();
    } catch (const YAML::Exception&) {
      throw SceneError(file_, line_of(n), what_ + ": '" + key + "' must be a list of 3 numbers");
    }
    if (v.size() != 3) throw SceneError(file_, line_of(n), what_ + ": '" + key + "' must be a list of 3 numbers");
    return {v[0], v[1], v[2]};
  }
  Eigen::Vector3d color(const std::string& key, const Eigen::Vector3d& fallback) const {
    Eigen::Vector3d c = vec3(key, fallback);
    if ((c.array() < 0).any() || (c.array() > 1).any()) fail(key, "'" + key + "' components must be in [0, 1]");
    return c;
  }

 private:
  YAML::Node node_;
  std::string file_;
  std::string what_;
  int line_ = 0;
};

Material::Kind material_kind(const MapReader& r) {
  static const std::vector<std::pair<std::string, Material::Kind>> kinds{
      {"solid", Material::Kind::solid},   {"checker", Material::Kind::checker}, {"wood", Material::Kind::wood},
      {"parquet", Material::Kind::parquet}, {"carpet", Material::Kind::carpet}, {"tiles", Material::Kind::tiles},
      {"noise", Material::Kind::noise},   {"image", Material::Kind::image}};
  std::string name = r.required_text("kind");
  std::vector<std::string> names;
  for (const auto& [n, k] : kinds) {
    if (n == name) return k;
    names.push_back(n);
  }
  r.fail("kind", "unknown material kind '" + name + "' (known: " + joined(names) + ")");
}

Material parse_material(const std::string& name, const YAML::Node& node, const std::string& file, int line,
                        const fs::path& scene_dir) {
  MapReader r(node, file, line, "material '" + name + "'",
              {"kind", "color", "color2", "scale", "contrast", "image", "image_size"});
  Material m;
  m.name = name;
  m.file = file;
  m.line = r.line();
  m.kind = material_kind(r);
  m.color = r.color("color", m.color);
  m.color2 = r.color("color2", m.color2);
  m.scale = r.positive("scale", m.scale);
  m.contrast = r.non_negative("contrast", m.contrast);
  if (m.kind == Material::Kind::image) {
    std::string image = r.required_text("image");
    fs::path path = fs::path(image).is_absolute() ? fs::path(image) : scene_dir / image;
    if (!fs::is_regular_file(path)) r.fail("image", "texture '" + image + "' not found (looked for " + path.string() + ")");
    m.image_path = path.lexically_normal().string();
    m.image_size = r.positive("image_size", m.image_size);
  } else if (r.has("image") || r.has("image_size")) {
    r.fail(r.has("image") ? "image" : "image_size", "'image' and 'image_size' need kind: image");
  }
  return m;
}

Pose3 parse_pose(const YAML::Node& node, const std::string& file, int line) {
  MapReader r(node, file, line, "pose", {"xyz", "rpy", "rpy_deg", "yaw_deg"});
  int angle_keys = r.has("rpy") + r.has("rpy_deg") + r.has("yaw_deg");
  if (angle_keys > 1) r.fail("rpy", "give only one of rpy, rpy_deg, yaw_deg");
  Eigen::Vector3d xyz = r.vec3("xyz", Eigen::Vector3d::Zero());
  Eigen::Vector3d rpy = r.vec3("rpy", Eigen::Vector3d::Zero());
  if (r.has("rpy_deg")) rpy = r.vec3("rpy_deg", rpy) * M_PI / 180;
  if (r.has("yaw_deg")) rpy = {0, 0, r.number("yaw_deg", 0) * M_PI / 180};
  return geometry::pose_from_xyz_rpy(xyz.x(), xyz.y(), xyz.z(), rpy.x(), rpy.y(), rpy.z());
}

Motion parse_motion(const YAML::Node& node, const std::string& file, int line) {
  MapReader r(node, file, line, "motion", {"kind", "waypoints", "speed", "start_time", "loop"});
  Motion m;
  std::string kind = r.required_text("kind");
  if (kind == "walk") m.kind = Motion::Kind::walk;
  else if (kind == "roll") m.kind = Motion::Kind::roll;
  else r.fail("kind", "unknown motion kind '" + kind + "' (known: walk, roll)");
  if (!r.has("waypoints") || !r.get("waypoints").IsSequence() || r.get("waypoints").size() < 2)
    r.fail("waypoints", "'waypoints' must be a list of at least 2 positions [x, y, z]");
  for (const auto& w : r.get("waypoints")) m.waypoints.push_back(r.vector3(w, "waypoints"));
  m.speed = r.positive("speed", m.speed);
  m.start_time = r.non_negative("start_time", m.start_time);
  m.loop = r.flag("loop", m.loop);
  return m;
}

/// The object's type, read before its keys are checked (the type decides which keys it may have).
SceneObject::Type object_type(const YAML::Node& object, const std::string& file, int line) {
  static const std::vector<std::pair<std::string, SceneObject::Type>> types{
      {"plane", SceneObject::Type::plane},   {"box", SceneObject::Type::box},       {"cylinder", SceneObject::Type::cylinder},
      {"sphere", SceneObject::Type::sphere}, {"stairs", SceneObject::Type::stairs}, {"ramp", SceneObject::Type::ramp},
      {"person", SceneObject::Type::person}};
  const YAML::Node type = object["type"];
  if (!type) throw SceneError(file, line, "object: 'type' is required");
  const int type_line = line_of(type);
  std::string name;
  try {
    name = type.as<std::string>();
  } catch (const YAML::Exception&) {
    throw SceneError(file, type_line, "object: 'type' must be a string");
  }
  std::vector<std::string> names;
  for (const auto& [n, t] : types) {
    if (n == name) return t;
    names.push_back(n);
  }
  throw SceneError(file, type_line, "unknown object type '" + name + "' (known: " + joined(names) + ")");
}

/// Keys that describe the shape, per type (the rest are common to every object).
std::vector<std::string> shape_keys(SceneObject::Type type) {
  switch (type) {
    case SceneObject::Type::cylinder: return {"radius", "height"};
    case SceneObject::Type::sphere: return {"radius"};
    case SceneObject::Type::stairs: return {"steps", "step_height", "step_depth", "width"};
    default: return {"size"};
  }
}

void parse_shape(const MapReader& r, SceneObject& o) {
  using T = SceneObject::Type;
  switch (o.type) {
    case T::plane: {
      if (!r.has("size")) r.fail("size", "a plane needs 'size: [x, y]'");
      std::vector<double> v;
      try {
        v = r.get("size").as<std::vector<double>>();
      } catch (const YAML::Exception&) {
      }
      if (v.size() < 2 || v.size() > 3 || !(v[0] > 0 && v[1] > 0)) r.fail("size", "'size' of a plane must be [x, y] > 0");
      o.size = {v[0], v[1], 0.0};
      return;
    }
    case T::box:
    case T::ramp: {
      if (!r.has("size")) r.fail("size", "'size: [x, y, z]' is required");
      o.size = r.vec3("size", o.size);
      if ((o.size.array() <= 0).any()) r.fail("size", "'size' components must be positive");
      return;
    }
    case T::person: {
      o.size = r.vec3("size", Eigen::Vector3d(0.3, 0.45, 1.75));
      if ((o.size.array() <= 0).any()) r.fail("size", "'size' components must be positive");
      return;
    }
    case T::cylinder:
      o.size = {r.positive("radius", 0.0), 0.0, r.positive("height", 0.0)};
      return;
    case T::sphere:
      o.size = {r.positive("radius", 0.0), 0.0, 0.0};
      return;
    case T::stairs: {
      if (!r.has("steps")) r.fail("steps", "stairs need 'steps'");
      o.steps = r.as<int>("steps", "a whole number");
      if (o.steps < 1) r.fail("steps", "'steps' must be at least 1");
      o.step_height = r.positive("step_height", 0.0);
      o.step_depth = r.positive("step_depth", 0.0);
      o.size = {o.steps * o.step_depth, r.positive("width", 0.0), o.steps * o.step_height};
      return;
    }
  }
}

SceneObject parse_object(const YAML::Node& node, const std::string& file, int line, size_t index) {
  if (!node.IsMap()) throw SceneError(file, node.IsDefined() ? line_of(node) : line, "an object must be a map of key: value");
  line = line_of(node);
  SceneObject o;
  o.type = object_type(node, file, line);
  std::vector<std::string> allowed{"name", "type", "pose", "material", "static", "walkable", "motion"};
  for (const auto& k : shape_keys(o.type)) allowed.push_back(k);
  std::string name = "object" + std::to_string(index + 1);
  if (node["name"] && node["name"].IsScalar()) name = node["name"].as<std::string>();
  MapReader r(node, file, line, "object '" + name + "' (" + node["type"].as<std::string>() + ")", allowed);
  o.name = r.text("name", name);
  o.file = file;
  o.line = r.line();
  parse_shape(r, o);
  if (r.has("pose")) o.pose = parse_pose(r.get("pose"), file, r.line("pose"));
  o.material = r.text("material", kDefaultMaterial);
  o.walkable = r.flag("walkable", false);
  if (r.has("motion")) {
    if (r.flag("static", false)) r.fail("static", "an object with 'motion' cannot be static");
    o.is_static = false;
    o.motion = parse_motion(r.get("motion"), file, r.line("motion"));
  } else {
    o.is_static = r.flag("static", true);
  }
  return o;
}

RobotStart parse_robot(const YAML::Node& node, const std::string& file, int line) {
  MapReader r(node, file, line, "robot", {"x", "y", "theta", "theta_deg", "fixed_base", "fixed_base_height"});
  if (r.has("theta") && r.has("theta_deg")) r.fail("theta", "give only one of theta, theta_deg");
  RobotStart s;
  s.pose.x = r.number("x", 0.0);
  s.pose.y = r.number("y", 0.0);
  s.pose.theta = r.has("theta_deg") ? r.number("theta_deg", 0.0) * M_PI / 180 : r.number("theta", 0.0);
  s.fixed_base = r.flag("fixed_base", false);
  if (s.fixed_base && !r.has("fixed_base_height")) r.fail("fixed_base", "fixed_base needs 'fixed_base_height' (torso z in m)");
  if (!s.fixed_base && r.has("fixed_base_height")) r.fail("fixed_base_height", "'fixed_base_height' needs fixed_base: true");
  s.fixed_base_height = r.positive("fixed_base_height", 1.0);
  if (!s.fixed_base) s.fixed_base_height = 0.0;
  return s;
}

Light parse_light(const YAML::Node& node, const std::string& file, int line) {
  MapReader r(node, file, line, "light", {"direction", "intensity", "ambient"});
  Light l;
  l.direction = r.vec3("direction", l.direction);
  if (l.direction.norm() < 1e-9) r.fail("direction", "'direction' must not be zero");
  l.direction.normalize();
  l.intensity = r.non_negative("intensity", l.intensity);
  l.ambient = r.non_negative("ambient", l.ambient);
  return l;
}

void parse_bounds(const YAML::Node& node, const std::string& file, int line, Scene& scene) {
  MapReader r(node, file, line, "bounds", {"min", "max"});
  scene.bounds_min = r.vec3("min", scene.bounds_min);
  scene.bounds_max = r.vec3("max", scene.bounds_max);
  if ((scene.bounds_min.array() >= scene.bounds_max.array()).any()) r.fail("min", "'min' must be below 'max' in x, y and z");
}

void add_default_material_if_used(Scene& scene) {
  bool used = std::any_of(scene.objects.begin(), scene.objects.end(), [](const SceneObject& o) { return o.material == kDefaultMaterial; });
  bool defined = std::any_of(scene.materials.begin(), scene.materials.end(), [](const Material& m) { return m.name == kDefaultMaterial; });
  if (used && !defined) {
    Material m;
    m.name = kDefaultMaterial;
    scene.materials.push_back(m);
  }
}

void validate_references(const Scene& scene) {
  std::set<std::string> names;
  for (const auto& o : scene.objects) {
    if (!names.insert(o.name).second) throw SceneError(o.file, o.line, "object name '" + o.name + "' is used twice");
    bool known = std::any_of(scene.materials.begin(), scene.materials.end(), [&](const Material& m) { return m.name == o.material; });
    if (!known) {
      std::vector<std::string> materials;
      for (const auto& m : scene.materials) materials.push_back(m.name);
      throw SceneError(o.file, o.line, "object '" + o.name + "' uses unknown material '" + o.material + "' (known: " + joined(materials) + ")");
    }
  }
}

Scene load_scene_at_depth(const std::string& path, int depth);

Scene parse_scene_at_depth(const std::string& yaml, const std::string& file, int depth) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::ParserException& e) {
    throw SceneError(file, e.mark.line + 1, "YAML syntax: " + e.msg);
  }
  if (!root.IsMap()) throw SceneError(file, 1, "a scene must be a map (name, materials, objects, ...)");
  MapReader top(root, file, 1, "scene", {"name", "extends", "bounds", "background", "light", "robot", "materials", "objects"});
  fs::path scene_dir = fs::path(file).parent_path();

  Scene scene;
  if (top.has("extends")) {
    if (depth >= kMaxExtendsDepth) top.fail("extends", "scenes extend each other too deeply (a cycle?)");
    fs::path base = top.required_text("extends");
    if (base.is_relative()) base = scene_dir / base;
    if (!fs::is_regular_file(base)) top.fail("extends", "base scene '" + base.string() + "' not found");
    scene = load_scene_at_depth(base.string(), depth + 1);
  }
  scene.file = file;
  scene.name = top.text("name", fs::path(file).stem().string());
  if (top.has("bounds")) parse_bounds(top.get("bounds"), file, top.line("bounds"), scene);
  scene.background = top.color("background", scene.background);
  if (top.has("light")) scene.light = parse_light(top.get("light"), file, top.line("light"));
  if (top.has("robot")) scene.robot = parse_robot(top.get("robot"), file, top.line("robot"));

  if (top.has("materials")) {
    YAML::Node materials = top.get("materials");
    if (!materials.IsMap()) top.fail("materials", "'materials' must be a map of name: {kind: ..., ...}");
    for (auto it = materials.begin(); it != materials.end(); ++it) {
      Material m = parse_material(it->first.as<std::string>(), it->second, file, line_of(it->first), scene_dir);
      auto same = std::find_if(scene.materials.begin(), scene.materials.end(), [&](const Material& x) { return x.name == m.name; });
      if (same != scene.materials.end()) *same = m;  // a derived scene may restyle its base
      else scene.materials.push_back(m);
    }
  }
  if (top.has("objects")) {
    YAML::Node objects = top.get("objects");
    if (!objects.IsSequence()) top.fail("objects", "'objects' must be a list");
    for (const auto& node : objects) scene.objects.push_back(parse_object(node, file, top.line("objects"), scene.objects.size()));
  }
  for (size_t i = 0; i < scene.objects.size(); ++i) scene.objects[i].id = static_cast<int>(i) + 1;
  if (scene.objects.size() >= 4096) throw SceneError(file, top.line("objects"), "at most 4095 objects (label images keep 12 bits of id)");
  add_default_material_if_used(scene);
  validate_references(scene);
  return scene;
}

Scene load_scene_at_depth(const std::string& path, int depth) {
  std::ifstream in(path);
  if (!in) throw SceneError(path, 0, "cannot open scene file");
  std::stringstream text;
  text << in.rdbuf();
  return parse_scene_at_depth(text.str(), path, depth);
}

// ---- scripted motion ----

/// Segments of a motion path (closing back to the start when looping).
std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> path_segments(const Motion& m) {
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> segments;
  for (size_t i = 0; i + 1 < m.waypoints.size(); ++i) segments.emplace_back(m.waypoints[i], m.waypoints[i + 1]);
  if (m.loop) segments.emplace_back(m.waypoints.back(), m.waypoints.front());
  return segments;
}

/// Rotation of a ball of `radius` rolling without slipping along `segment` for `distance`.
Eigen::Matrix3d rolling_rotation(const Eigen::Vector3d& direction, double distance, double radius) {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ().cross(direction);
  if (axis.norm() < 1e-9) return Eigen::Matrix3d::Identity();  // vertical travel: no rolling
  return Eigen::AngleAxisd(distance / radius, axis.normalized()).toRotationMatrix();
}

double rolling_radius(const SceneObject& o) {
  return o.type == SceneObject::Type::sphere ? o.size.x() : std::max(0.5 * o.size.z(), 1e-3);
}

}  // namespace

const Material& Scene::material(const std::string& name) const {
  for (const auto& m : materials)
    if (m.name == name) return m;
  throw std::out_of_range("scene '" + this->name + "' has no material '" + name + "'");
}

const SceneObject& Scene::object(const std::string& name) const {
  for (const auto& o : objects)
    if (o.name == name) return o;
  throw std::out_of_range("scene '" + this->name + "' has no object '" + name + "'");
}

Pose3 Scene::object_pose(const SceneObject& object, double t) const {
  if (!object.motion) return object.pose;
  const Motion& m = *object.motion;
  auto segments = path_segments(m);
  double total = 0;
  for (const auto& [a, b] : segments) total += (b - a).norm();
  double travelled = std::max(0.0, t - m.start_time) * m.speed;
  int full_loops = 0;
  if (m.loop && total > 0) {
    full_loops = static_cast<int>(std::floor(travelled / total));
    travelled -= full_loops * total;
  }
  travelled = std::min(travelled, total);

  // Walk the segments up to `travelled`, accumulating the rolling rotation on the way.
  const double radius = rolling_radius(object);
  Eigen::Matrix3d rolled = Eigen::Matrix3d::Identity(), one_loop = Eigen::Matrix3d::Identity();
  Eigen::Vector3d position = m.waypoints.front(), heading = Eigen::Vector3d::UnitX();
  bool heading_set = false;
  double remaining = travelled;
  for (const auto& [a, b] : segments) {
    double length = (b - a).norm();
    if (length < 1e-12) continue;
    Eigen::Vector3d dir = (b - a) / length;
    one_loop = rolling_rotation(dir, length, radius) * one_loop;
    if (remaining < 0) continue;
    double along = std::min(remaining, length);
    if (!heading_set || along > 0) heading = dir, heading_set = true;
    position = a + dir * along;
    rolled = rolling_rotation(dir, along, radius) * rolled;
    remaining -= length;
    if (remaining <= 0) remaining = -1;  // stop moving, keep summing the loop rotation
  }
  for (int i = 0; i < full_loops; ++i) rolled = rolled * one_loop;

  Pose3 pose = Pose3::Identity();
  pose.translation() = position;
  if (m.kind == Motion::Kind::walk) {
    double yaw = std::atan2(heading.y(), heading.x());
    pose.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * object.pose.linear();
  } else {
    pose.linear() = rolled * object.pose.linear();
  }
  return pose;
}

Scene parse_scene(const std::string& yaml, const std::string& file) { return parse_scene_at_depth(yaml, file, 0); }

Scene load_scene(const std::string& path) { return load_scene_at_depth(path, 0); }

std::string worlds_dir() {
  if (const char* src = std::getenv("HUMANAV_SOURCE_DIR")) {
    fs::path dir = fs::path(src) / "components/sim/worlds";
    if (fs::is_directory(dir)) return dir.string();
  }
  return HUMANAV_SIM_WORLDS_DIR;
}

std::string world_path(const std::string& name_or_path) {
  if (fs::is_regular_file(name_or_path)) return name_or_path;
  fs::path p = fs::path(worlds_dir()) / name_or_path;
  if (p.extension() != ".yaml") p += ".yaml";
  return p.string();
}

}  // namespace humanav::sim
