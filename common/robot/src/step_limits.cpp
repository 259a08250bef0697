#include <humanav/robot/step_limits.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace humanav::robot {
namespace {

using Eigen::Vector2d;

std::string with_unit(double value, const char* unit) {
  std::ostringstream s;
  s.precision(3);
  s << value << unit;
  return s.str();
}

std::optional<std::string> outside(const char* what, double value, double lo, double hi, std::string (*unit)(double)) {
  if (value >= lo - 1e-9 && value <= hi + 1e-9) return std::nullopt;
  return std::string(what) + " " + unit(value) + " outside [" + unit(lo) + ", " + unit(hi) + "]";
}

/// Separating axis test of two convex quadrilaterals.
bool quads_overlap(const std::array<Vector2d, 4>& a, const std::array<Vector2d, 4>& b) {
  for (const auto* quad : {&a, &b})
    for (int i = 0; i < 4; ++i) {
      const Vector2d edge = (*quad)[(i + 1) % 4] - (*quad)[i];
      const Vector2d axis(-edge.y(), edge.x());
      double a_min = 1e9, a_max = -1e9, b_min = 1e9, b_max = -1e9;
      for (const auto& p : a) a_min = std::min(a_min, axis.dot(p)), a_max = std::max(a_max, axis.dot(p));
      for (const auto& p : b) b_min = std::min(b_min, axis.dot(p)), b_max = std::max(b_max, axis.dot(p));
      if (a_max < b_min || b_max < a_min) return false;
    }
  return true;
}

}  // namespace

std::string format_cm(double metres) { return with_unit(metres * 100, " cm"); }
std::string format_rad(double radians) { return with_unit(radians, " rad"); }

std::optional<std::string> step_range_violation(const StepRange& r, const geometry::Pose2& d) {
  if (auto v = outside("forward displacement", d.x, r.x_min, r.x_max, format_cm)) return v;
  if (auto v = outside("lateral separation", d.y, r.y_min, r.y_max, format_cm)) return v;
  const double theta = r.mirror_theta ? std::abs(d.theta) : d.theta;
  return outside(r.mirror_theta ? "|rotation|" : "rotation", theta, r.theta_min, r.theta_max, format_rad);
}

bool within_step_range(const StepRange& r, const geometry::Pose2& d) {
  const double theta = r.mirror_theta ? std::abs(d.theta) : d.theta, e = 1e-9;
  return d.x >= r.x_min - e && d.x <= r.x_max + e && d.y >= r.y_min - e && d.y <= r.y_max + e &&
         theta >= r.theta_min - e && theta <= r.theta_max + e;
}

std::optional<std::string> height_range_violation(const StepRange& r, double height) {
  return outside("height", height, r.height_min, r.height_max, format_cm);
}

Vector2d Footprint::centre_at(Foot foot, const geometry::Pose2& sole) const {
  const Vector2d c = centre(foot);
  const double cs = std::cos(sole.theta), sn = std::sin(sole.theta);
  return {sole.x + cs * c.x() - sn * c.y(), sole.y + sn * c.x() + cs * c.y()};
}

bool Footprint::contains(Foot foot, const geometry::Pose2& sole, const Vector2d& point, double grow) const {
  // the point in the sole frame, relative to the footprint's centre there
  const double cs = std::cos(sole.theta), sn = std::sin(sole.theta);
  const double dx = point.x() - sole.x, dy = point.y() - sole.y;
  const Vector2d c = centre(foot);
  const double along = cs * dx + sn * dy - c.x(), across = -sn * dx + cs * dy - c.y();
  return std::abs(along) <= 0.5 * length + grow && std::abs(across) <= 0.5 * width + grow;
}

std::array<Vector2d, 4> footprint_corners(const Footprint& f, Foot which, const geometry::Pose2& at, double grow) {
  const double hx = 0.5 * f.length + grow, hy = 0.5 * f.width + grow;
  const Vector2d centre = f.centre(which);
  const double c = std::cos(at.theta), s = std::sin(at.theta);
  const double local[4][2] = {{-hx, -hy}, {hx, -hy}, {hx, hy}, {-hx, hy}};
  std::array<Vector2d, 4> out;
  for (int i = 0; i < 4; ++i) {
    const double u = centre.x() + local[i][0], v = centre.y() + local[i][1];
    out[i] = Vector2d(at.x + c * u - s * v, at.y + s * u + c * v);
  }
  return out;
}

bool footprints_overlap(const geometry::Pose2& outward, const Footprint& foot, double clearance) {
  const double half = 0.5 * clearance;
  return quads_overlap(footprint_corners(foot, Foot::right, {}, half), footprint_corners(foot, Foot::left, outward, half));
}

}  // namespace humanav::robot
