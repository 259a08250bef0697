// Scene objects as unions of convex solids, and their tessellation into triangle meshes.

#include <humanav/sim/mesh.hpp>

#include <cmath>
#include <limits>

namespace humanav::sim {

using Eigen::Vector2d;
using Eigen::Vector3d;
using geometry::Pose3;

namespace {

constexpr int kRoundSegments = 32;      // around cylinders, spheres, capsules
constexpr int kSphereStacks = 16;       // pole to pole
constexpr int kCapStacks = 6;           // per capsule hemisphere

/// Builds a mesh in `frame` from geometry given in the solid's own coordinates.
class MeshBuilder {
 public:
  MeshBuilder(const Pose3& frame_from_solid, TextureAnchor anchor) : pose_(frame_from_solid), anchor_(anchor) {}

  /// A flat convex polygon (corners counter-clockwise seen from outside) with texture coordinates
  /// taken from the corners' positions in the frame, along the face (see surface_axes).
  void flat(const std::vector<Vector3d>& corners, const Vector3d& outward_normal) {
    Vector3d n = (pose_.linear() * outward_normal).normalized();
    auto [tu, tv] = surface_axes(n);
    uint32_t first = static_cast<uint32_t>(mesh_.positions.size());
    Vector2d origin(0, 0);
    if (anchor_ == TextureAnchor::face) {
      origin = Vector2d::Constant(std::numeric_limits<double>::infinity());
      for (const auto& c : corners) origin = origin.cwiseMin(Vector2d((pose_ * c).dot(tu), (pose_ * c).dot(tv)));
    }
    for (const auto& c : corners) {
      Vector3d p = pose_ * c;
      push_vertex(p, n, Vector2d(p.dot(tu), p.dot(tv)) - origin);
    }
    for (uint32_t i = 1; i + 1 < corners.size(); ++i) mesh_.triangles.push_back({first, first + i, first + i + 1});
  }

  /// A surface of revolution about the solid's z axis through rings (radius, z) from bottom to top,
  /// with their outward normals in the (radial, z) plane. u = angle x largest radius, v = arc length.
  void lathe(const std::vector<Vector2d>& rings, const std::vector<Vector2d>& ring_normals) {
    double max_radius = 0;
    for (const auto& r : rings) max_radius = std::max(max_radius, r.x());
    std::vector<double> arc(rings.size(), 0.0);
    for (size_t k = 1; k < rings.size(); ++k) arc[k] = arc[k - 1] + (rings[k] - rings[k - 1]).norm();
    uint32_t first = static_cast<uint32_t>(mesh_.positions.size());
    const uint32_t columns = kRoundSegments + 1;   // the seam is duplicated so u does not wrap
    for (size_t k = 0; k < rings.size(); ++k) {
      for (uint32_t i = 0; i < columns; ++i) {
        double angle = 2 * M_PI * i / kRoundSegments;
        Vector3d radial(std::cos(angle), std::sin(angle), 0);
        Vector3d p = rings[k].x() * radial + Vector3d(0, 0, rings[k].y());
        Vector3d n = ring_normals[k].x() * radial + Vector3d(0, 0, ring_normals[k].y());
        push_vertex(pose_ * p, (pose_.linear() * n).normalized(), {angle * max_radius, arc[k]});
      }
    }
    for (uint32_t k = 0; k + 1 < rings.size(); ++k) {
      if (rings[k].x() < 1e-12 && rings[k + 1].x() < 1e-12) continue;
      for (uint32_t i = 0; i < kRoundSegments; ++i) {
        uint32_t a = first + k * columns + i, b = a + 1, c = a + columns, d = c + 1;
        if (rings[k].x() > 1e-12) mesh_.triangles.push_back({a, b, d});
        if (rings[k + 1].x() > 1e-12) mesh_.triangles.push_back({a, d, c});
      }
    }
  }

  TriangleMesh finish(SurfaceClass c) {
    mesh_.set_class(c);
    return std::move(mesh_);
  }

 private:
  /// Texture axes of a flat face: for walls u runs to the right as seen from outside and v up, so
  /// image textures stand upright; for floors and ceilings u = x and v completes the frame.
  static std::pair<Vector3d, Vector3d> surface_axes(const Vector3d& n) {
    Vector3d tu = std::abs(n.z()) < 0.99 ? Vector3d(Vector3d::UnitZ().cross(n).normalized()) : Vector3d::UnitX();
    return {tu, n.cross(tu)};
  }

  void push_vertex(const Vector3d& p, const Vector3d& n, const Vector2d& uv) {
    mesh_.positions.push_back(p.cast<float>());
    mesh_.normals.push_back(n.cast<float>());
    mesh_.uvs.push_back(uv.cast<float>());
  }

  Pose3 pose_;
  TextureAnchor anchor_;
  TriangleMesh mesh_;
};

void box_faces(MeshBuilder& b, const Vector3d& size) {
  const Vector3d h = 0.5 * size;
  auto corner = [&](int sx, int sy, int sz) { return Vector3d(sx * h.x(), sy * h.y(), sz * h.z()); };
  b.flat({corner(1, -1, -1), corner(1, 1, -1), corner(1, 1, 1), corner(1, -1, 1)}, Vector3d::UnitX());
  b.flat({corner(-1, 1, -1), corner(-1, -1, -1), corner(-1, -1, 1), corner(-1, 1, 1)}, -Vector3d::UnitX());
  b.flat({corner(1, 1, -1), corner(-1, 1, -1), corner(-1, 1, 1), corner(1, 1, 1)}, Vector3d::UnitY());
  b.flat({corner(-1, -1, -1), corner(1, -1, -1), corner(1, -1, 1), corner(-1, -1, 1)}, -Vector3d::UnitY());
  b.flat({corner(-1, -1, 1), corner(1, -1, 1), corner(1, 1, 1), corner(-1, 1, 1)}, Vector3d::UnitZ());
  b.flat({corner(-1, 1, -1), corner(1, 1, -1), corner(1, -1, -1), corner(-1, -1, -1)}, -Vector3d::UnitZ());
}

std::vector<Vector3d> circle(double radius, double z, bool counter_clockwise) {
  std::vector<Vector3d> points;
  for (int i = 0; i < kRoundSegments; ++i) {
    double angle = 2 * M_PI * (counter_clockwise ? i : kRoundSegments - i) / kRoundSegments;
    points.emplace_back(radius * std::cos(angle), radius * std::sin(angle), z);
  }
  return points;
}

void cylinder_faces(MeshBuilder& b, double radius, double height) {
  const double h = 0.5 * height;
  b.lathe({{radius, -h}, {radius, h}}, {{1, 0}, {1, 0}});
  b.flat(circle(radius, h, true), Vector3d::UnitZ());
  b.flat(circle(radius, -h, false), -Vector3d::UnitZ());
}

/// Sphere (straight = 0) or capsule: hemispheres joined by a straight part of that length.
void rounded_faces(MeshBuilder& b, double radius, double straight) {
  std::vector<Vector2d> rings, normals;
  const int stacks = straight > 0 ? kCapStacks : kSphereStacks / 2;
  auto cap = [&](double centre_z, double from, double to) {
    // A sphere's two caps share their equator ring; keep it once.
    for (int k = rings.empty() || straight > 0 ? 0 : 1; k <= stacks; ++k) {
      double polar = from + (to - from) * k / stacks;   // angle from the +z axis
      Vector2d n(std::sin(polar), std::cos(polar));
      rings.emplace_back(radius * n.x(), centre_z + radius * n.y());
      normals.push_back(n);
    }
  };
  cap(-0.5 * straight, M_PI, M_PI / 2);
  cap(0.5 * straight, M_PI / 2, 0.0);
  b.lathe(rings, normals);
}

void wedge_faces(MeshBuilder& b, const Vector3d& size) {
  const double a = 0.5 * size.x(), w = 0.5 * size.y(), h = size.z();
  const Vector3d p0(-a, -w, 0), p1(a, -w, 0), p2(a, w, 0), p3(-a, w, 0), top0(a, -w, h), top1(a, w, h);
  b.flat({p3, p2, p1, p0}, -Vector3d::UnitZ());
  b.flat({p1, p2, top1, top0}, Vector3d::UnitX());
  b.flat({p0, top0, top1, p3}, Vector3d(-h, 0, 2 * a).normalized());
  b.flat({p0, p1, top0}, -Vector3d::UnitY());
  b.flat({p2, p3, top1}, Vector3d::UnitY());
}

Solid make_solid(Solid::Kind kind, const Vector3d& size, const Vector3d& position) {
  Solid s;
  s.kind = kind;
  s.size = size;
  s.pose.translation() = position;
  return s;
}

/// A standing figure: legs, torso, arms, neck and head in proportion to height and shoulder width.
std::vector<Solid> person_solids(const Vector3d& size) {
  using K = Solid::Kind;
  const double depth = size.x(), width = size.y(), height = size.z();
  const double leg_radius = std::min(0.17 * width, 0.4 * depth), leg_top = 0.48 * height;
  const double arm_radius = 0.1 * width, torso_bottom = 0.46 * height, torso_top = 0.78 * height;
  const double head_radius = 0.065 * height;
  std::vector<Solid> s;
  for (double side : {-1.0, 1.0}) {
    s.push_back(make_solid(K::capsule, {leg_radius, 0, leg_top - 2 * leg_radius}, {0, side * 0.23 * width, 0.5 * leg_top}));
    s.push_back(make_solid(K::capsule, {arm_radius, 0, torso_top - torso_bottom - 2 * arm_radius},
                           {0, side * (0.5 * width - arm_radius), 0.5 * (torso_bottom + torso_top)}));
  }
  s.push_back(make_solid(K::box, {0.8 * depth, width - 4 * arm_radius, torso_top - torso_bottom},
                         {0, 0, 0.5 * (torso_bottom + torso_top)}));
  const double neck_top = height - 1.8 * head_radius;
  s.push_back(make_solid(K::cylinder, {0.45 * head_radius, 0, neck_top - torso_top + 0.01}, {0, 0, 0.5 * (torso_top + neck_top)}));
  s.push_back(make_solid(K::sphere, {head_radius, 0, 0}, {0, 0, height - head_radius}));
  return s;
}

}  // namespace

void TriangleMesh::append(const TriangleMesh& other) {
  uint32_t offset = static_cast<uint32_t>(positions.size());
  positions.insert(positions.end(), other.positions.begin(), other.positions.end());
  normals.insert(normals.end(), other.normals.begin(), other.normals.end());
  uvs.insert(uvs.end(), other.uvs.begin(), other.uvs.end());
  for (const auto& t : other.triangles) triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  classes.insert(classes.end(), other.classes.begin(), other.classes.end());
}

void TriangleMesh::transform(const Pose3& pose) {
  const Eigen::Matrix3f R = pose.linear().cast<float>();
  const Eigen::Vector3f t = pose.translation().cast<float>();
  for (auto& p : positions) p = R * p + t;
  for (auto& n : normals) n = R * n;
}

bool Solid::contains(const Vector3d& point, double margin) const {
  const Vector3d p = pose.inverse() * point;
  switch (kind) {
    case Kind::box: return (p.cwiseAbs().array() <= (0.5 * size).array() + margin).all();
    case Kind::rectangle:
      return std::abs(p.x()) <= 0.5 * size.x() + margin && std::abs(p.y()) <= 0.5 * size.y() + margin &&
             std::abs(p.z()) <= margin;
    case Kind::cylinder: return p.head<2>().norm() <= size.x() + margin && std::abs(p.z()) <= 0.5 * size.z() + margin;
    case Kind::sphere: return p.norm() <= size.x() + margin;
    case Kind::capsule: {
      double along = std::clamp(p.z(), -0.5 * size.z(), 0.5 * size.z());
      return (p - Vector3d(0, 0, along)).norm() <= size.x() + margin;
    }
    case Kind::wedge: {
      const double a = 0.5 * size.x();
      if (std::abs(p.x()) > a + margin || std::abs(p.y()) > 0.5 * size.y() + margin || p.z() < -margin) return false;
      // Distance below the sloped face, measured along its normal.
      Vector3d n = Vector3d(-size.z(), 0, 2 * a).normalized();
      return n.dot(p - Vector3d(-a, 0, 0)) <= margin;
    }
  }
  return false;
}

Eigen::AlignedBox3d Solid::bounds(const Pose3& frame_from_object, double margin) const {
  Vector3d lo, hi;
  switch (kind) {
    case Kind::box: lo = -0.5 * size, hi = 0.5 * size; break;
    case Kind::rectangle: lo = Vector3d(-0.5 * size.x(), -0.5 * size.y(), 0), hi = -lo; break;
    case Kind::cylinder: hi = Vector3d(size.x(), size.x(), 0.5 * size.z()), lo = -hi; break;
    case Kind::sphere: hi = Vector3d::Constant(size.x()), lo = -hi; break;
    case Kind::capsule: hi = Vector3d(size.x(), size.x(), 0.5 * size.z() + size.x()), lo = -hi; break;
    case Kind::wedge: lo = Vector3d(-0.5 * size.x(), -0.5 * size.y(), 0), hi = Vector3d(0.5 * size.x(), 0.5 * size.y(), size.z()); break;
  }
  Eigen::AlignedBox3d box;
  const Pose3 frame_from_solid = frame_from_object * pose;
  for (int i = 0; i < 8; ++i) {
    Vector3d c((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(), (i & 4) ? hi.z() : lo.z());
    box.extend(frame_from_solid * c);
  }
  box.min().array() -= margin;
  box.max().array() += margin;
  return box;
}

std::vector<Solid> solids_of(const SceneObject& o) {
  using K = Solid::Kind;
  using T = SceneObject::Type;
  const Vector3d& s = o.size;
  switch (o.type) {
    case T::plane: return {make_solid(K::rectangle, s, Vector3d::Zero())};
    case T::box: return {make_solid(K::box, s, {0, 0, 0.5 * s.z()})};
    case T::cylinder: return {make_solid(K::cylinder, s, {0, 0, 0.5 * s.z()})};
    case T::sphere: return {make_solid(K::sphere, s, Vector3d::Zero())};
    case T::ramp: return {make_solid(K::wedge, s, {0.5 * s.x(), 0, 0})};
    case T::stairs: {
      // One column per step from the floor up to its tread: solid, so maps see no hollow space.
      std::vector<Solid> columns;
      for (int i = 0; i < o.steps; ++i) {
        double top = (i + 1) * o.step_height;
        columns.push_back(make_solid(K::box, {o.step_depth, s.y(), top}, {(i + 0.5) * o.step_depth, 0, 0.5 * top}));
      }
      return columns;
    }
    case T::person: return person_solids(s);
  }
  return {};
}

TriangleMesh solid_mesh(const Solid& solid, const Pose3& frame_from_object, TextureAnchor anchor) {
  MeshBuilder b(frame_from_object * solid.pose, anchor);
  switch (solid.kind) {
    case Solid::Kind::box: box_faces(b, solid.size); break;
    case Solid::Kind::rectangle: {
      const double x = 0.5 * solid.size.x(), y = 0.5 * solid.size.y();
      b.flat({{-x, -y, 0}, {x, -y, 0}, {x, y, 0}, {-x, y, 0}}, Vector3d::UnitZ());
      break;
    }
    case Solid::Kind::cylinder: cylinder_faces(b, solid.size.x(), solid.size.z()); break;
    case Solid::Kind::sphere: rounded_faces(b, solid.size.x(), 0.0); break;
    case Solid::Kind::capsule: rounded_faces(b, solid.size.x(), solid.size.z()); break;
    case Solid::Kind::wedge: wedge_faces(b, solid.size); break;
  }
  return b.finish(SurfaceClass::obstacle);
}

TriangleMesh object_mesh(const SceneObject& object, const Pose3& frame_from_object, TextureAnchor anchor) {
  TriangleMesh mesh;
  for (const auto& solid : solids_of(object)) mesh.append(solid_mesh(solid, frame_from_object, anchor));
  if (object.walkable) {
    const double min_up = std::cos(kFloorMaxTiltDeg * M_PI / 180);
    for (size_t i = 0; i < mesh.triangles.size(); ++i) {
      const auto& t = mesh.triangles[i];
      Eigen::Vector3f n = (mesh.positions[t[1]] - mesh.positions[t[0]]).cross(mesh.positions[t[2]] - mesh.positions[t[0]]);
      if (n.norm() > 0 && n.normalized().z() >= min_up) mesh.classes[i] = SurfaceClass::floor;
    }
  }
  return mesh;
}

TriangleMesh shape_mesh(const robot::Shape& shape) {
  using K = robot::Shape::Kind;
  Solid s;
  switch (shape.kind) {
    case K::box: s = make_solid(Solid::Kind::box, shape.size, Vector3d::Zero()); break;
    case K::cylinder: s = make_solid(Solid::Kind::cylinder, {shape.size.x(), 0, shape.size.y()}, Vector3d::Zero()); break;
    case K::capsule: s = make_solid(Solid::Kind::capsule, {shape.size.x(), 0, shape.size.y()}, Vector3d::Zero()); break;
    case K::sphere: s = make_solid(Solid::Kind::sphere, {shape.size.x(), 0, 0}, Vector3d::Zero()); break;
  }
  s.pose = shape.origin;
  TriangleMesh mesh = solid_mesh(s, Pose3::Identity());
  mesh.set_class(SurfaceClass::robot);
  return mesh;
}

Eigen::Vector2d MarkerBoard::plate_size() {
  return {(squares_x + 2 * border_squares) * square, (squares_y + 2 * border_squares) * square};
}

std::vector<Vector3d> MarkerBoard::inner_corners() {
  std::vector<Vector3d> corners;
  for (int j = 0; j < corners_y; ++j)
    for (int i = 0; i < corners_x; ++i)
      corners.emplace_back((i + 1 - 0.5 * squares_x) * square, (j + 1 - 0.5 * squares_y) * square, 0.0);
  return corners;
}

bool MarkerBoard::is_black(double x, double y) {
  const double u = x / square + 0.5 * squares_x, v = y / square + 0.5 * squares_y;
  if (u < 0 || v < 0 || u >= squares_x || v >= squares_y) return false;  // quiet zone
  return ((static_cast<int>(u) + static_cast<int>(v)) & 1) == 0;
}

TriangleMesh marker_plate_mesh() {
  const Vector2d size = MarkerBoard::plate_size();
  TriangleMesh mesh = solid_mesh(make_solid(Solid::Kind::rectangle, {size.x(), size.y(), 0}, Vector3d::Zero()), Pose3::Identity());
  mesh.set_class(SurfaceClass::robot);
  return mesh;
}

}  // namespace humanav::sim
