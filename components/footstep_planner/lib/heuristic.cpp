#include <humanav/footstep_planner/heuristic.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace humanav::footstep_planner {
namespace {

constexpr double kHalfSeparation = 0.0475;   // standing soles are 0.095 m apart (nao.md)

// The robot centre a state stands for: beside its stance sole (right stance: to the left).
Pose2 centre_of(const Pose2& sole, Foot stance) {
  return geometry::compose(sole, {0, stance == Foot::right ? kHalfSeparation : -kHalfSeparation, 0});
}

}  // namespace

const char* heuristic_name(HeuristicKind k) { return k == HeuristicKind::euclidean ? "euclid" : "dijkstra"; }

HeuristicParams HeuristicParams::for_actions(const ActionSet& set) {
  HeuristicParams p;
  // The centre moves by |centre(s') - centre(s)| per action; successors are snapped to the
  // state grid (<= 7.5 mm), which is added so that t(s) stays a lower bound.
  const double snap = 0.0075;
  double v = 0, min_macro_time = std::numeric_limits<double>::infinity();
  const Pose2 stance{};
  const Pose2 c0 = centre_of(stance, Foot::right);
  for (const auto& a : set.actions()) {
    if (a.kind == ActionKind::planar || a.kind == ActionKind::t_step) {
      const Pose2 landing = geometry::compose(stance, mirrored_for(Foot::left, a.step));
      const Pose2 c1 = centre_of(landing, Foot::left);
      v = std::max(v, (std::hypot(c1.x - c0.x, c1.y - c0.y) + snap) / a.duration);
    } else {
      const Pose2 lead = geometry::compose(stance, mirrored_for(Foot::left, a.lead));
      const Pose2 trail = geometry::compose(lead, mirrored_for(Foot::right, a.trail));
      const Pose2 c1 = centre_of(trail, Foot::right);
      const double moved = std::hypot(c1.x - c0.x, c1.y - c0.y) + 2 * snap;
      v = std::max(v, moved / a.duration);
      if (set.t_step_index()) {
        // Changing height takes a T-step and a special action; a path crosses at most two
        // elevating edges per special action (up and down a bar), hence the half.
        const double t_time = set[*set.t_step_index()].duration;
        min_macro_time = std::min(min_macro_time, t_time + a.duration);
      }
    }
  }
  p.v_max = v;
  if (set.t_step_index() && std::isfinite(min_macro_time)) {
    // distance-equivalent excess: time x v_max minus the progress the T-step and macro make
    double max_progress = 0;
    for (const auto& a : set.actions())
      if (is_macro(a.kind)) {
        const Pose2 lead = geometry::compose(stance, mirrored_for(Foot::left, a.lead));
        const Pose2 trail = geometry::compose(lead, mirrored_for(Foot::right, a.trail));
        const Pose2 c1 = centre_of(trail, Foot::right);
        max_progress = std::max(max_progress, std::hypot(c1.x - c0.x, c1.y - c0.y) + 0.2);   // + the T-step's
      }
    p.elevation_cost = std::max(0.0, 0.5 * (min_macro_time * v - max_progress));
  } else {
    p.can_change_height = false;
  }
  return p;
}

DijkstraHeuristic::DijkstraHeuristic(const TerrainMap& map, double goal_x, double goal_y, double tolerance,
                                     const HeuristicParams& params, double cell)
    : cell_(cell), origin_x_(map.origin_x), origin_y_(map.origin_y) {
  nx_ = static_cast<int>(std::ceil(map.width * map.resolution / cell));
  ny_ = static_cast<int>(std::ceil(map.height * map.resolution / cell));
  std::vector<float> top(static_cast<size_t>(nx_) * ny_, std::numeric_limits<float>::quiet_NaN());
  for (int iy = 0; iy < map.height; ++iy)
    for (int ix = 0; ix < map.width; ++ix) {
      const float h = map.at(ix, iy);
      if (std::isnan(h)) continue;
      const int cx = std::min(nx_ - 1, static_cast<int>(ix * map.resolution / cell));
      const int cy = std::min(ny_ - 1, static_cast<int>(iy * map.resolution / cell));
      float& t = top[static_cast<size_t>(cy) * nx_ + cx];
      t = std::isnan(t) ? h : std::max(t, h);
    }
  const float inf = std::numeric_limits<float>::infinity();
  cost_.assign(top.size(), inf);
  using Item = std::pair<float, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  for (int cy = 0; cy < ny_; ++cy)
    for (int cx = 0; cx < nx_; ++cx) {
      const double x = origin_x_ + (cx + 0.5) * cell, y = origin_y_ + (cy + 0.5) * cell;
      if (std::hypot(x - goal_x, y - goal_y) <= tolerance + 0.5 * cell) {
        cost_[static_cast<size_t>(cy) * nx_ + cx] = 0;
        open.push({0.f, cy * nx_ + cx});
      }
    }
  while (!open.empty()) {
    const auto [c, i] = open.top();
    open.pop();
    if (c > cost_[i]) continue;
    const int cx = i % nx_, cy = i / nx_;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (!dx && !dy) continue;
        const int x = cx + dx, y = cy + dy;
        if (x < 0 || y < 0 || x >= nx_ || y >= ny_) continue;
        const int j = y * nx_ + x;
        const float a = top[i], b = top[j];
        const double dh = (std::isnan(a) || std::isnan(b)) ? 0.0 : std::abs(a - b);   // unknown: free
        double step = cell * std::hypot(dx, dy);
        if (dh > params.level) {
          if (!params.can_change_height || dh > params.max_step_height) continue;
          step += params.elevation_cost;
        }
        const float next = static_cast<float>(c + step);
        if (next < cost_[j]) {
          cost_[j] = next;
          open.push({next, j});
        }
      }
  }
}

double DijkstraHeuristic::distance(double x, double y) const {
  const int cx = static_cast<int>(std::floor((x - origin_x_) / cell_)), cy = static_cast<int>(std::floor((y - origin_y_) / cell_));
  if (cx < 0 || cy < 0 || cx >= nx_ || cy >= ny_) return std::numeric_limits<double>::infinity();
  // the centre may sit anywhere in its cell: subtract half a diagonal
  return std::max(0.0, cost_[static_cast<size_t>(cy) * nx_ + cx] - 0.71 * cell_);
}

}  // namespace humanav::footstep_planner
