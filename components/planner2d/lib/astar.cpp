#include <humanav/planner2d/astar.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace humanav::planner2d {

std::string validate(const AStarOptions& o) {
  if (!(o.robot_radius > 0)) return "robot_radius must be positive";
  if (!(o.preferred_clearance >= o.robot_radius)) return "preferred_clearance must be >= robot_radius";
  if (!(o.clearance_weight >= 0)) return "clearance_weight must be >= 0";
  if (!(o.start_escape_radius >= 0)) return "start_escape_radius must be >= 0";
  return "";
}

double clearance_cost(double clearance, const AStarOptions& o) {
  if (clearance >= o.preferred_clearance || o.preferred_clearance <= o.robot_radius) return 1.0;
  const double s = std::clamp((o.preferred_clearance - clearance) / (o.preferred_clearance - o.robot_radius), 0.0, 1.0);
  return 1.0 + o.clearance_weight * s * s;
}

AStarResult plan(const grid::DistanceField& field, const Eigen::Vector2d& start, const Eigen::Vector2d& goal,
                 const AStarOptions& o) {
  AStarResult result;
  const grid::Grid2D& g = field.grid();
  const auto s = g.cell_of(start.x(), start.y());
  const auto t = g.cell_of(goal.x(), goal.y());
  if (!s) return result.reason = "the start is off the map", result;
  if (!t) return result.reason = "the goal is off the map", result;
  if (field.clearance(*t) < o.robot_radius) return result.reason = "the goal is in collision", result;

  const int w = g.width, h = g.height;
  const size_t n = g.cells.size();
  const double res = g.resolution;
  const double escape2 = o.start_escape_radius * o.start_escape_radius;
  auto traversable = [&](grid::Cell c) {
    if (field.clearance(c) >= o.robot_radius) return true;
    const Eigen::Vector2d d = g.center(c) - start;
    return d.squaredNorm() <= escape2 && !field.is_obstacle(c);
  };
  auto heuristic = [&](grid::Cell c) { return res * std::hypot(c.x - t->x, c.y - t->y); };

  std::vector<float> cost(n, std::numeric_limits<float>::infinity());
  std::vector<int32_t> parent(n, -1);
  std::vector<uint8_t> closed(n, 0);
  using Entry = std::pair<float, uint32_t>;   // f, cell index
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  const size_t si = g.index(*s), ti = g.index(*t);
  cost[si] = 0;
  open.emplace(static_cast<float>(heuristic(*s)), static_cast<uint32_t>(si));
  static constexpr int dx[8] = {1, -1, 0, 0, 1, 1, -1, -1}, dy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  const double diagonal = std::sqrt(2.0);
  while (!open.empty()) {
    const uint32_t i = open.top().second;
    open.pop();
    if (closed[i]) continue;
    closed[i] = 1;
    ++result.expanded;
    if (i == ti) break;
    if (o.max_expansions && result.expanded >= o.max_expansions) break;
    const grid::Cell c{static_cast<int>(i % w), static_cast<int>(i / w)};
    for (int k = 0; k < 8; ++k) {
      const grid::Cell nb{c.x + dx[k], c.y + dy[k]};
      if (nb.x < 0 || nb.y < 0 || nb.x >= w || nb.y >= h) continue;
      const size_t j = g.index(nb);
      if (closed[j] || !traversable(nb)) continue;
      const double step = res * (k < 4 ? 1.0 : diagonal) * clearance_cost(field.clearance(nb), o);
      const float candidate = static_cast<float>(cost[i] + step);
      if (candidate < cost[j]) {
        cost[j] = candidate;
        parent[j] = static_cast<int32_t>(i);
        open.emplace(static_cast<float>(candidate + heuristic(nb)), static_cast<uint32_t>(j));
      }
    }
  }
  if (!closed[ti]) {
    result.reason = o.max_expansions && result.expanded >= o.max_expansions ? "no path within the expansion limit"
                                                                              : "no collision-free path to the goal";
    return result;
  }
  std::vector<size_t> cells;
  for (int32_t i = static_cast<int32_t>(ti); i >= 0; i = parent[i]) cells.push_back(static_cast<size_t>(i));
  std::reverse(cells.begin(), cells.end());
  result.points.push_back(start);
  for (size_t k = 1; k + 1 < cells.size(); ++k)
    result.points.push_back(g.center({static_cast<int>(cells[k] % w), static_cast<int>(cells[k] / w)}));
  result.points.push_back(goal);
  result.cost = cost[ti];
  result.found = true;
  return result;
}

std::optional<size_t> first_collision(const grid::DistanceField& field, const std::vector<Eigen::Vector2d>& points,
                                      size_t from, double radius, const Eigen::Vector2d& position, double skip_radius) {
  const double skip2 = skip_radius * skip_radius;
  for (size_t i = from; i < points.size(); ++i) {
    if ((points[i] - position).squaredNorm() <= skip2) continue;
    if (!field.disc_free(points[i].x(), points[i].y(), radius)) return i;
  }
  return std::nullopt;
}

}  // namespace humanav::planner2d
