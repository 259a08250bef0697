#include <humanav/footstep_planner/start_pose.hpp>

#include <algorithm>
#include <cmath>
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

}  // namespace humanav::footstep_planner
