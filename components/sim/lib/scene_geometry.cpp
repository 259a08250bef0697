#include <humanav/sim/scene_geometry.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace humanav::sim {
namespace {

using Eigen::Vector3d;
using Interval = std::pair<double, double>;
constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr double kSlabThickness = 0.02;   // rectangles (floors) collide as a slab below their face

fcl::Transform3d to_fcl(const Pose3& p) {
  fcl::Transform3d t = fcl::Transform3d::Identity();
  t.linear() = p.linear();
  t.translation() = p.translation();
  return t;
}

std::shared_ptr<fcl::CollisionGeometryd> wedge_geometry(const Vector3d& size) {
  const double a = 0.5 * size.x(), w = 0.5 * size.y(), h = size.z();
  auto vertices = std::make_shared<std::vector<fcl::Vector3d>>(std::vector<fcl::Vector3d>{
      {-a, -w, 0}, {a, -w, 0}, {a, w, 0}, {-a, w, 0}, {a, -w, h}, {a, w, h}});
  // Faces as [count, indices...], counter-clockwise seen from outside.
  auto faces = std::make_shared<std::vector<int>>(std::vector<int>{
      4, 0, 3, 2, 1,    // bottom
      4, 1, 2, 5, 4,    // high end (x = +a)
      4, 0, 4, 5, 3,    // slope
      3, 0, 1, 4,       // side y = -w
      3, 3, 5, 2});     // side y = +w
  return std::make_shared<fcl::Convexd>(vertices, 5, faces);
}

/// Clips [lo, hi] by the slab |o + s d| <= half along one axis; false if it becomes empty.
bool clip_slab(double o, double d, double half, Interval& range) {
  if (std::abs(d) < 1e-12) return std::abs(o) <= half;
  double s0 = (-half - o) / d, s1 = (half - o) / d;
  if (s0 > s1) std::swap(s0, s1);
  range.first = std::max(range.first, s0);
  range.second = std::min(range.second, s1);
  return range.first <= range.second;
}

/// Clips by the half space n . (o + s d) <= c.
bool clip_half_space(const Vector3d& n, double c, const Vector3d& o, const Vector3d& d, Interval& range) {
  const double nd = n.dot(d), no = n.dot(o);
  if (std::abs(nd) < 1e-12) return no <= c;
  const double s = (c - no) / nd;
  if (nd > 0) range.second = std::min(range.second, s);
  else range.first = std::max(range.first, s);
  return range.first <= range.second;
}

/// Where |o_xy + s d_xy|^2 <= r^2 (or the full 3D distance for a sphere) along the line.
bool clip_quadric(const Vector3d& o, const Vector3d& d, double r, Interval& range) {
  const double a = d.squaredNorm(), b = 2 * o.dot(d), c = o.squaredNorm() - r * r;
  if (a < 1e-12) return c <= 0;
  const double disc = b * b - 4 * a * c;
  if (disc < 0) return false;
  const double root = std::sqrt(disc);
  range.first = std::max(range.first, (-b - root) / (2 * a));
  range.second = std::min(range.second, (-b + root) / (2 * a));
  return range.first <= range.second;
}

std::optional<Interval> line_in_solid(const Solid& solid, const Vector3d& o, const Vector3d& d) {
  Interval range{-kInfinity, kInfinity};
  const Vector3d& s = solid.size;
  auto result = [&](bool inside) { return inside ? std::optional<Interval>(range) : std::nullopt; };
  switch (solid.kind) {
    case Solid::Kind::box:
      return result(clip_slab(o.x(), d.x(), 0.5 * s.x(), range) && clip_slab(o.y(), d.y(), 0.5 * s.y(), range) &&
                    clip_slab(o.z(), d.z(), 0.5 * s.z(), range));
    case Solid::Kind::rectangle: {
      if (std::abs(d.z()) < 1e-12) return std::nullopt;
      const double at = -o.z() / d.z();
      const Vector3d p = o + at * d;
      if (std::abs(p.x()) > 0.5 * s.x() || std::abs(p.y()) > 0.5 * s.y()) return std::nullopt;
      return Interval{at, at};
    }
    case Solid::Kind::cylinder: {
      const Vector3d oxy(o.x(), o.y(), 0), dxy(d.x(), d.y(), 0);
      return result(clip_slab(o.z(), d.z(), 0.5 * s.z(), range) && clip_quadric(oxy, dxy, s.x(), range));
    }
    case Solid::Kind::sphere: return result(clip_quadric(o, d, s.x(), range));
    case Solid::Kind::capsule: {
      // Convex: the hull of the intervals through its cylinder and its two end spheres.
      std::optional<Interval> hull;
      auto merge = [&](const std::optional<Interval>& part) {
        if (!part) return;
        hull = hull ? Interval{std::min(hull->first, part->first), std::max(hull->second, part->second)} : *part;
      };
      Solid piece = solid;
      piece.kind = Solid::Kind::cylinder;
      piece.size = {s.x(), s.x(), s.z()};
      merge(line_in_solid(piece, o, d));
      piece.kind = Solid::Kind::sphere;
      for (double end : {-0.5 * s.z(), 0.5 * s.z()}) merge(line_in_solid(piece, o - Vector3d(0, 0, end), d));
      return hull;
    }
    case Solid::Kind::wedge: {
      const double a = 0.5 * s.x();
      const Vector3d slope_normal = Vector3d(-s.z(), 0, 2 * a).normalized();
      return result(clip_slab(o.x(), d.x(), a, range) && clip_slab(o.y(), d.y(), 0.5 * s.y(), range) &&
                    clip_half_space(-Vector3d::UnitZ(), 0.0, o, d, range) &&
                    clip_half_space(slope_normal, slope_normal.dot(Vector3d(-a, 0, 0)), o, d, range));
    }
  }
  return std::nullopt;
}

}  // namespace

std::shared_ptr<fcl::CollisionGeometryd> make_fcl_geometry(const Solid& solid) {
  const Vector3d& s = solid.size;
  switch (solid.kind) {
    case Solid::Kind::box: return std::make_shared<fcl::Boxd>(s.x(), s.y(), s.z());
    case Solid::Kind::rectangle: return std::make_shared<fcl::Boxd>(s.x(), s.y(), kSlabThickness);
    case Solid::Kind::cylinder: return std::make_shared<fcl::Cylinderd>(s.x(), s.z());
    case Solid::Kind::sphere: return std::make_shared<fcl::Sphered>(s.x());
    case Solid::Kind::capsule: return std::make_shared<fcl::Capsuled>(s.x(), s.z());
    case Solid::Kind::wedge: return wedge_geometry(s);
  }
  return nullptr;
}

Pose3 fcl_frame_in_solid(const Solid& solid) {
  Pose3 p = Pose3::Identity();
  if (solid.kind == Solid::Kind::rectangle) p.translation().z() = -0.5 * kSlabThickness;
  return p;
}

std::optional<std::pair<double, double>> vertical_extent(const Solid& solid, const Pose3& world_from_solid, double x,
                                                         double y) {
  // The world line (x, y, z) in the solid's frame: o + z d, so the line parameter is world z.
  const Pose3 solid_from_world = world_from_solid.inverse();
  const Vector3d o = solid_from_world * Vector3d(x, y, 0);
  const Vector3d d = solid_from_world.linear() * Vector3d::UnitZ();
  return line_in_solid(solid, o, d);
}

SceneGeometry::SceneGeometry(const Scene& scene) : scene_(scene) {
  for (int i = 0; i < static_cast<int>(scene.objects.size()); ++i) {
    const SceneObject& object = scene.objects[i];
    for (const Solid& solid : solids_of(object)) {
      WorldBody body;
      body.object = i;
      body.name = object.name;
      body.walkable = object.walkable;
      body.solid = solid;
      body.collision = std::make_shared<fcl::CollisionObjectd>(make_fcl_geometry(solid));
      bodies_.push_back(std::move(body));
    }
  }
  update(0.0);
}

Pose3 SceneGeometry::object_pose(int object, double t) const {
  const SceneObject& o = scene_.objects[object];
  return o.motion ? scene_.object_pose(o, t) : o.pose;
}

void SceneGeometry::update(double t) {
  time_ = t;
  for (auto& body : bodies_) {
    if (placed_ && !scene_.objects[body.object].motion) continue;  // static: placed once
    body.world_from_solid = object_pose(body.object, t) * body.solid.pose;
    body.collision->setTransform(to_fcl(body.world_from_solid * fcl_frame_in_solid(body.solid)));
    body.collision->computeAABB();
  }
  placed_ = true;
}

std::optional<double> SceneGeometry::surface_height(double x, double y, double below_z, double t) const {
  std::optional<double> best;
  for (const auto& body : bodies_) {
    if (!body.walkable) continue;
    const Pose3 world_from_solid = object_pose(body.object, t) * body.solid.pose;
    auto extent = vertical_extent(body.solid, world_from_solid, x, y);
    if (!extent) continue;
    const double top = extent->second;  // the upper end of a convex solid's chord faces up
    if (top <= below_z + 1e-9 && (!best || top > *best)) best = top;
  }
  return best;
}

std::optional<double> SceneGeometry::top_height(double x, double y) const {
  std::optional<double> best;
  for (const auto& body : bodies_)
    if (auto extent = vertical_extent(body.solid, body.world_from_solid, x, y); extent && (!best || extent->second > *best))
      best = extent->second;
  return best;
}

}  // namespace humanav::sim
