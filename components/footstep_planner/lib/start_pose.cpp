#include <humanav/footstep_planner/start_pose.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace humanav::footstep_planner {

std::optional<StartShift> nearest_standable_centre(const FootstepPlanner& planner, const TerrainMap& map,
                                                  const Pose2& centre, double max_shift, double step) {
  if (!planner.standing_problem(map, centre)) return StartShift{centre, 0.0};
  if (!(step > 0) || !(max_shift >= step)) return std::nullopt;
  struct Offset {
    double dx, dy, distance;
  };
  std::vector<Offset> offsets;
  const int n = static_cast<int>(std::floor(max_shift / step));
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j) {
      const double d = step * std::hypot(i, j);
      if ((i || j) && d <= max_shift + 1e-12) offsets.push_back({i * step, j * step, d});
    }
  std::stable_sort(offsets.begin(), offsets.end(), [](const Offset& a, const Offset& b) { return a.distance < b.distance; });
  for (const auto& o : offsets) {
    const Pose2 c{centre.x + o.dx, centre.y + o.dy, centre.theta};
    if (!planner.standing_problem(map, c)) return StartShift{c, o.distance};
  }
  return std::nullopt;
}

TerrainMap with_ground_under_feet(const FootstepPlanner& planner, const TerrainMap& map,
                                  const StandingFeet& standing, double measured_z) {
  const EngineLimits& l = planner.limits();
  const double grow = planner.options().footprint_grow;
  const std::array<Pose2, 2> soles{standing.right, standing.left};
  const Foot feet[2] = {Foot::right, Foot::left};
  double ground = measured_z, off = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 2; ++k) {
    const auto s = footprint_support(map, soles[k], feet[k], l, grow);
    if (!s.known) continue;
    for (double h : {s.top, s.bottom})
      if (std::abs(h - measured_z) < off) ground = h, off = std::abs(h - measured_z);
  }
  TerrainMap out = map;
  const double reach = std::hypot(0.5 * l.foot.length + grow, 0.5 * l.foot.width + grow);
  for (int k = 0; k < 2; ++k) {
    const Eigen::Vector2d c = l.foot.centre_at(feet[k], soles[k]);
    for (int iy = std::max(0, out.cell_y(c.y() - reach)); iy <= std::min(out.height - 1, out.cell_y(c.y() + reach)); ++iy)
      for (int ix = std::max(0, out.cell_x(c.x() - reach)); ix <= std::min(out.width - 1, out.cell_x(c.x() + reach)); ++ix)
        if (l.foot.contains(feet[k], soles[k], {out.centre_x(ix), out.centre_y(iy)}, grow)) out.at(ix, iy) = static_cast<float>(ground);
  }
  return out;
}

}  // namespace humanav::footstep_planner
