#include <humanav/footstep_planner/heuristic.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <queue>

namespace humanav::footstep_planner {
namespace {

// Per action the heading change of the stance sole (plus half a 5 deg bin per snapped landing)
// over its duration; a T-step only with the special action that must follow it.
double max_turn_rate(const ActionSet& set) {
  const double snap = M_PI / 72;
  double rate = 0;
  const Pose2 stance{};
  for (const auto& a : set.actions())
    if (a.kind == ActionKind::planar) {
      rate = std::max(rate, (std::abs(a.step.theta) + snap) / a.duration);
    } else if (is_macro(a.kind) && set.t_step_index()) {
      const Action& t = set[*set.t_step_index()];
      const Pose2 t_sole = geometry::compose(stance, mirrored_for(Foot::left, t.step));   // the T foot: left
      const Pose2 lead = geometry::compose(t_sole, mirrored_for(Foot::right, a.lead));
      const Pose2 trail = geometry::compose(lead, mirrored_for(Foot::left, a.trail));
      const double turned = std::abs(std::atan2(std::sin(trail.theta), std::cos(trail.theta)));
      rate = std::max(rate, (turned + 3 * snap) / (t.duration + a.duration));
    }
  return rate;
}

}  // namespace

double turn_time(double theta, double goal_theta, double tolerance, const HeuristicParams& params) {
  const double error = std::abs(std::atan2(std::sin(theta - goal_theta), std::cos(theta - goal_theta)));
  return params.turn_rate > 0 ? std::max(0.0, error - tolerance) / params.turn_rate : 0.0;
}

const char* heuristic_name(HeuristicKind k) { return k == HeuristicKind::euclidean ? "euclid" : "dijkstra"; }

HeuristicParams HeuristicParams::for_actions(const ActionSet& set) {
  HeuristicParams p;
  // The centre moves by |centre(s') - centre(s)| per action; successors are snapped to the
  // state grid (<= 7.5 mm), which is added so that t(s) stays a lower bound.
  const double snap = 0.0075;
  double v = 0, min_macro_time = std::numeric_limits<double>::infinity();
  const Pose2 stance{};
  const Pose2 c0 = centre_beside(stance, Foot::right);
  for (const auto& a : set.actions()) {
    if (a.kind == ActionKind::planar || a.kind == ActionKind::t_step) {
      const Pose2 landing = geometry::compose(stance, mirrored_for(Foot::left, a.step));
      const Pose2 c1 = centre_beside(landing, Foot::left);
      v = std::max(v, (std::hypot(c1.x - c0.x, c1.y - c0.y) + snap) / a.duration);
    } else {
      const Pose2 lead = geometry::compose(stance, mirrored_for(Foot::left, a.lead));
      const Pose2 trail = geometry::compose(lead, mirrored_for(Foot::right, a.trail));
      const Pose2 c1 = centre_beside(trail, Foot::right);
      const double moved = std::hypot(c1.x - c0.x, c1.y - c0.y) + 2 * snap;
      v = std::max(v, moved / a.duration);
      if (set.t_step_index()) {
        // Changing height takes a T-step and a special action; a path crosses at most two
        // elevating edges per special action (up and down a bar), hence the half.
        const double t_time = set[*set.t_step_index()].duration;
        min_macro_time = std::min(min_macro_time, t_time + a.duration);
        p.special_time = p.special_time > 0 ? std::min(p.special_time, a.duration) : a.duration;
      }
    }
  }
  p.v_max = v;
  p.turn_rate = max_turn_rate(set);
  p.foot_width = EngineLimits{}.foot.width;
  if (set.t_step_index() && std::isfinite(min_macro_time)) {
    // distance-equivalent excess: time x v_max minus the progress the T-step and macro make
    double max_progress = 0;
    for (const auto& a : set.actions())
      if (is_macro(a.kind)) {
        const Pose2 lead = geometry::compose(stance, mirrored_for(Foot::left, a.lead));
        const Pose2 trail = geometry::compose(lead, mirrored_for(Foot::right, a.trail));
        const Pose2 c1 = centre_beside(trail, Foot::right);
        max_progress = std::max(max_progress, std::hypot(c1.x - c0.x, c1.y - c0.y) + 0.2);   // + the T-step's
      }
    p.level_change_cost = std::max(0.0, min_macro_time * v - max_progress);
    p.jump_length = max_progress + 0.03;
    p.elevation_cost = 0.5 * p.level_change_cost;
  } else {
    p.can_change_height = false;
  }
  return p;
}

double BodyCore::radius() const {
  double r = 0;
  for (const auto& foot : actions)
    for (const auto& ihm : foot)
      for (const auto& p : ihm) r = std::max(r, std::hypot(double(p.x), double(p.y)));
  return r;
}

float BodyCore::min_z() const {
  float z = std::numeric_limits<float>::infinity();
  for (const auto& foot : actions)
    for (const auto& ihm : foot)
      for (const auto& p : ihm) z = std::min(z, p.z);
  return z;
}

BodyCore BodyCore::from(const IhmSet& ihms, const ActionSet& actions, double flatness, double spacing, double min_height) {
  BodyCore core;
  core.flatness = flatness;
  for (const auto& [key, ihm] : ihms.all()) {
    if (key.context == Context::t_posture || key.action < 0 || key.action >= static_cast<int>(actions.size())) continue;
    if (is_macro(actions[key.action].kind)) continue;
    // per 2 cm cell the lowest IHM cell at least min_height above the sole (exact positions)
    std::map<std::pair<int, int>, InverseHeightmap::Cell> lowest;
    for (const auto& c : ihm.cells) {
      if (c.min_z < min_height) continue;
      const auto k = std::make_pair(static_cast<int>(std::floor(c.x / spacing)), static_cast<int>(std::floor(c.y / spacing)));
      auto it = lowest.find(k);
      if (it == lowest.end() || c.min_z < it->second.min_z) lowest[k] = c;
    }
    std::vector<Point> right, left;
    for (const auto& [k, c] : lowest) {
      right.push_back({c.x, static_cast<float>(c.y - kHalfSeparation), c.min_z});   // right stance: centre to the left
      left.push_back({c.x, static_cast<float>(kHalfSeparation - c.y), c.min_z});    // mirrored
    }
    // lowest first: most likely to meet an obstacle
    auto by_z = [](const Point& a, const Point& b) { return a.z < b.z; };
    std::sort(right.begin(), right.end(), by_z);
    std::sort(left.begin(), left.end(), by_z);
    core.actions[0].push_back(std::move(right));
    core.actions[1].push_back(std::move(left));
  }
  return core;
}

namespace {

// Separable min / max filter over a (2w + 1)^2 window of a row-major grid.
std::vector<float> window_filter(const std::vector<float>& in, int nx, int ny, int w, bool take_max) {
  auto better = [&](float a, float b) { return take_max ? std::max(a, b) : std::min(a, b); };
  std::vector<float> rows(in.size()), out(in.size());
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) {
      float v = in[static_cast<size_t>(y) * nx + x];
      for (int k = std::max(0, x - w); k <= std::min(nx - 1, x + w); ++k) v = better(v, in[static_cast<size_t>(y) * nx + k]);
      rows[static_cast<size_t>(y) * nx + x] = v;
    }
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) {
      float v = rows[static_cast<size_t>(y) * nx + x];
      for (int k = std::max(0, y - w); k <= std::min(ny - 1, y + w); ++k) v = better(v, rows[static_cast<size_t>(k) * nx + x]);
      out[static_cast<size_t>(y) * nx + x] = v;
    }
  return out;
}

/// Per coarse cell: whether a foot can stand there at the cell's height - the cell lies in a
/// k x k square of cells (k cells = the foot's width) whose highest points are within the flatness
/// limit (unknown cells match any height). A bar (<= 5 cm wide, the widest the step-over clears)
/// holds no such square, a platform's edge cells and the ground beside it do.
std::vector<uint8_t> standable_cells(const std::vector<float>& top, int nx, int ny, double cell, const HeuristicParams& params) {
  const int k = std::max(1, static_cast<int>(std::floor(params.foot_width / cell)));
  std::vector<uint8_t> out(top.size(), 0);
  for (int y0 = 0; y0 + k <= ny; ++y0)
    for (int x0 = 0; x0 + k <= nx; ++x0) {
      float lo = std::numeric_limits<float>::infinity(), hi = -lo;
      for (int y = y0; y < y0 + k; ++y)
        for (int x = x0; x < x0 + k; ++x) {
          const float h = top[static_cast<size_t>(y) * nx + x];
          if (!std::isnan(h)) lo = std::min(lo, h), hi = std::max(hi, h);
        }
      if (hi - lo > params.flatness) continue;
      for (int y = y0; y < y0 + k; ++y)
        for (int x = x0; x < x0 + k; ++x) out[static_cast<size_t>(y) * nx + x] = 1;
    }
  return out;
}

/// Calls relax(j, step) for each 8-neighbour j of coarse cell i that an edge of the Dijkstra
/// heuristic reaches (5.3.4): step is the centre distance, plus, where the height changes, the
/// cheapest T-step and special action beyond its progress: all of it (level_change_cost) between
/// two cells a foot can stand on (a platform's edge: one onto or down per edge), half of it
/// (elevation_cost) next to a bar (one step-over crosses its two edges); no edge beyond
/// max_step_height (none at all when the set cannot change height). Unknown cells are free.
template <class Relax>
void for_each_edge(int nx, int ny, int i, const std::vector<float>& top, const std::vector<uint8_t>& standable,
                   double cell, const HeuristicParams& params, Relax&& relax) {
  const int cx = i % nx, cy = i / nx;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      if (!dx && !dy) continue;
      const int x = cx + dx, y = cy + dy;
      if (x < 0 || y < 0 || x >= nx || y >= ny) continue;
      const int j = y * nx + x;
      const float a = top[i], b = top[j];
      const double dh = (std::isnan(a) || std::isnan(b)) ? 0.0 : std::abs(a - b);   // unknown: free
      double step = dx && dy ? M_SQRT2 * cell : cell;
      if (dh > params.level) {
        if (!params.can_change_height || dh > params.max_step_height) continue;
        step += standable[i] && standable[j] ? params.level_change_cost : params.elevation_cost;
      }
      relax(j, step);
    }
}

/// Calls seed(i) for each coarse cell whose centre lies within the goal region (grown by half a cell).
template <class Seed>
void for_each_goal_cell(int nx, int ny, double origin_x, double origin_y, double cell, double goal_x, double goal_y,
                        double tolerance, Seed&& seed) {
  for (int cy = 0; cy < ny; ++cy)
    for (int cx = 0; cx < nx; ++cx) {
      const double x = origin_x + (cx + 0.5) * cell, y = origin_y + (cy + 0.5) * cell;
      if (std::hypot(x - goal_x, y - goal_y) <= tolerance + 0.5 * cell) seed(cy * nx + cx);
    }
}

/// Cells where the standing robot fits: the known tops of the (2w + 1)^2 cells around are within
/// the flatness limit (unknown cells never object).
std::vector<uint8_t> walk_cells(const std::vector<float>& top, int nx, int ny, int w, double flatness) {
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<float> hi(top.size()), lo(top.size());
  for (size_t i = 0; i < top.size(); ++i) hi[i] = std::isnan(top[i]) ? -inf : top[i], lo[i] = std::isnan(top[i]) ? inf : top[i];
  hi = window_filter(hi, nx, ny, w, true);
  lo = window_filter(lo, nx, ny, w, false);
  std::vector<uint8_t> out(top.size());
  for (size_t i = 0; i < top.size(); ++i) out[i] = !(hi[i] - lo[i] > flatness);
  return out;
}

using Open = std::priority_queue<std::pair<float, int>, std::vector<std::pair<float, int>>, std::greater<>>;

struct Jump {
  int target = -1;   // -1: none along this ray
  double length = 0, extra = 0;
};

/// The heightmap itself under the coarse cells, for what 2 cm cells do not resolve.
struct FineMap {
  const TerrainMap& map;
  double origin_x, origin_y, cell;   // of the coarse grid
  /// Length along the line between the centres of coarse cells (x0, y0) and (x1, y1) from the
  /// first to the last map cell above `above` (a bar's extent along a jump; unknown cells and
  /// dropouts inside it do not shorten it), sampled every half map cell.
  double bar_extent(int x0, int y0, int x1, int y1, float above) const {
    const double ax = origin_x + (x0 + 0.5) * cell, ay = origin_y + (y0 + 0.5) * cell;
    const double bx = origin_x + (x1 + 0.5) * cell, by = origin_y + (y1 + 0.5) * cell;
    const double length = std::hypot(bx - ax, by - ay);
    const int n = static_cast<int>(std::ceil(length / (0.5 * map.resolution)));
    double first = -1, last = -1;
    for (int k = 0; k <= n; ++k) {
      const double t = n ? static_cast<double>(k) / n : 0.0;
      const int ix = map.cell_x(ax + t * (bx - ax)), iy = map.cell_y(ay + t * (by - ay));
      if (!map.inside(ix, iy)) continue;
      const float h = map.at(ix, iy);
      if (std::isnan(h) || !(h > above)) continue;
      if (first < 0) first = t * length;
      last = t * length;
    }
    return first < 0 ? 0.0 : last - first + map.resolution;
  }
  /// The longest extent a bar a step-over clears can show along a ray: its width seen up to
  /// pi / 16 off its normal (16 rays), plus a map cell either side for the cells it touches.
  double widest_bar(const HeuristicParams& params) const {
    return params.max_high_bar_width / std::cos(M_PI / 16) + 2 * map.resolution;
  }
};

/// Whether the arms hit terrain on a jump from cell (x0, y0) to (x1, y1): the T-step and the
/// special action face along the jump and sweep the arms params.arm_reach beside the robot's
/// centre (both sides) at params.arm_clearance and more above the sole (5.3.3: the lowest points
/// of those IHMs there; heuristic.hpp), in the T posture at the takeoff and at the landing.
/// Terrain that high there collides with every such action, so no jump; unknown cells never
/// block. Only the two ends: between them the robot's path leaves the ray's straight line (the
/// T-step's side step, the 16 rays' headings), and testing the line too refused jumps the planner
/// makes (benchmark seed 1 map 3 problem 4, seed 2 map 4 problem 8). `z` is the higher end.
bool arms_blocked(int nx, int ny, int x0, int y0, int x1, int y1, float z, const std::vector<float>& top,
                  const HeuristicParams& params) {
  if (params.arm_reach <= 0 || std::isnan(z)) return false;
  const double length = std::hypot(x1 - x0, y1 - y0);
  if (length <= 0) return false;
  const double lx = -(y1 - y0) / length * params.arm_reach / params.cell, ly = (x1 - x0) / length * params.arm_reach / params.cell;
  const float high = z + static_cast<float>(params.arm_clearance);
  for (const auto& [px, py] : {std::pair<int, int>{x0, y0}, std::pair<int, int>{x1, y1}})
    for (int side : {-1, 1}) {
      const int ax = static_cast<int>(std::lround(px + side * lx)), ay = static_cast<int>(std::lround(py + side * ly));
      if (ax < 0 || ay < 0 || ax >= nx || ay >= ny) continue;
      if (top[static_cast<size_t>(ay) * nx + ax] >= high) return true;
    }
  return false;
}

/// The cells along one of the 16 rays of the jumps: offsets at 1, 2, ... cells from its start.
struct Ray {
  std::vector<std::pair<int, int>> steps;
};

std::vector<Ray> jump_rays(int reach) {
  std::vector<Ray> rays(16);
  for (int r = 0; r < 16; ++r)
    for (int k = 1; k <= reach; ++k)
      rays[r].steps.emplace_back(static_cast<int>(std::lround(k * std::cos(r * M_PI / 8))),
                                 static_cast<int>(std::lround(k * std::sin(r * M_PI / 8))));
  return rays;
}

/// A jump from walk cell i along `ray`: to the first walk cell beyond a stretch of other cells
/// within the ray's length (jump_length), with at most one rise and one drop (each and the ends
/// within max_step_height) - a T-step and a special action; without any, only with params.squeeze.
Jump jump_along(int nx, int ny, int i, const Ray& ray, const std::vector<float>& top,
                const std::vector<uint8_t>& walk, const HeuristicParams& params, const FineMap& fine) {
  const int cx = i % nx, cy = i / nx;
  float prev = top[i], start = top[i];
  int rises = 0, drops = 0, last = i;
  bool left_walk = false;
  int bar_first = -1, bar_last = -1;   // samples above the start (a bar between a rise and a drop)
  float bar_top = -std::numeric_limits<float>::infinity();
  for (int k = 1; k <= static_cast<int>(ray.steps.size()); ++k) {
    const int x = cx + ray.steps[k - 1].first, y = cy + ray.steps[k - 1].second;
    if (x < 0 || y < 0 || x >= nx || y >= ny) return {};
    const int j = y * nx + x;
    if (j == last) continue;
    last = j;
    const float h = top[j];
    if (!std::isnan(h) && !std::isnan(prev)) {
      const float d = h - prev;
      if (std::abs(d) > params.max_step_height) return {};
      rises += d > params.level, drops += d < -params.level;
    }
    if (!std::isnan(h)) prev = h;
    if (std::isnan(start)) start = h;
    if (rises > 1 || drops > 1) return {};
    if (!std::isnan(h) && !std::isnan(start) && h - start > params.level) {
      if (bar_first < 0) bar_first = k;
      bar_last = k, bar_top = std::max(bar_top, h - start);
    }
    if (!walk[j]) {
      left_walk = true;
      continue;
    }
    const bool elevating = rises || drops;
    if (!elevating && (!left_walk || !params.squeeze)) return {};   // no special action: planar edges or nothing
    if (elevating && !params.can_change_height) return {};
    if (!std::isnan(h) && !std::isnan(start) && std::abs(h - start) > params.max_step_height) return {};
    if (arms_blocked(nx, ny, cx, cy, x, y, std::max(start, h), top, params)) return {};
    // a step-over clears a bar this high only when it fits between the T-step's foot and the
    // landing heel; its extent along the ray is at most the width plus a cell diagonal
    if (rises && drops && bar_top > params.high_bar &&
        ((bar_last - bar_first) * params.cell > params.max_high_bar_width + M_SQRT2 * params.cell ||
         fine.bar_extent(cx, cy, x, y, start + static_cast<float>(params.level)) > fine.widest_bar(params)))
      return {};
    return {j, std::hypot(x - cx, y - cy), elevating ? params.level_change_cost : 0.0};
  }
  return {};
}

/// Dijkstra over the walk cells from the seeded ones (see DijkstraHeuristic): planar edges
/// between walk cells at one height, jumps along 16 rays (symmetric: the robot's move from j to i
/// crosses the same cells).
void walk_search(int nx, int ny, const std::vector<float>& top, const std::vector<uint8_t>& walk, double cell,
                 const HeuristicParams& params, const FineMap& fine, std::vector<float>& cost, Open& open) {
  const std::vector<Ray> rays = jump_rays(static_cast<int>(std::ceil(params.jump_length / cell)));
  auto relax = [&](int j, double next) {
    if (next < cost[j]) cost[j] = static_cast<float>(next), open.push({static_cast<float>(next), j});
  };
  while (!open.empty()) {
    const auto [c, i] = open.top();
    open.pop();
    if (c > cost[i]) continue;
    const int cx = i % nx, cy = i / nx;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int x = cx + dx, y = cy + dy;
        if ((!dx && !dy) || x < 0 || y < 0 || x >= nx || y >= ny) continue;
        const int j = y * nx + x;
        if (walk[j] && !(std::abs(top[i] - top[j]) > params.level)) relax(j, c + (dx && dy ? M_SQRT2 * cell : cell));
      }
    for (int r = 0; r < 16; ++r) {
      const Jump jump = jump_along(nx, ny, i, rays[r], top, walk, params, fine);
      if (jump.target >= 0) relax(jump.target, c + cell * jump.length + jump.extra);
    }
  }
}

}  // namespace

DijkstraHeuristic::DijkstraHeuristic(const TerrainMap& map, double goal_x, double goal_y, double tolerance,
                                     const HeuristicParams& params, double cell)
    : DijkstraHeuristic(map, goal_x, goal_y, tolerance, params, cell, nullptr) {}

DijkstraHeuristic::DijkstraHeuristic(const TerrainMap& map, double goal_x, double goal_y, double tolerance,
                                     const HeuristicParams& params, double cell, const BodyCore* core, int heading_bins)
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
  standable_ = standable_cells(top, nx_, ny_, cell, params);
  const float inf = std::numeric_limits<float>::infinity();
  cost_.assign(top.size(), inf);
  Open open;
  std::vector<uint8_t> keep;   // walk_and_jump: the walk cells the walk search reached keep their costs
  for_each_goal_cell(nx_, ny_, origin_x_, origin_y_, cell, goal_x, goal_y, tolerance, [&](int i) {
    cost_[i] = 0;
    open.push({0.f, i});
  });
  if (params.walk_and_jump) {
    HeuristicParams jump_params = params;
    jump_params.cell = cell;
    std::vector<uint8_t> walk = walk_cells(top, nx_, ny_, static_cast<int>(std::lround(params.walk_margin / cell)), params.flatness);
    for_each_goal_cell(nx_, ny_, origin_x_, origin_y_, cell, goal_x, goal_y, tolerance, [&](int i) { walk[i] = 1; });
    walk_search(nx_, ny_, top, walk, cell, jump_params, FineMap{map, origin_x_, origin_y_, cell}, cost_, open);
    keep.assign(cost_.size(), 0);
    for (size_t i = 0; i < cost_.size(); ++i)
      if (std::isfinite(cost_[i])) keep[i] = walk[i], open.push({cost_[i], static_cast<int>(i)});
  }
  // every other cell (all of them without walk_and_jump) with the plain edges; a walk cell the
  // walk search reached keeps its cost, so the cells between two bars are no short cut
  if (keep.empty()) {
    plain_search(top, cell, params, std::vector<uint8_t>(cost_.size(), 0), open);
  } else {
    fringe_search(top, keep, cell, params, open);
    // cells farther than a jump from every walk cell the walk search reached (inside a region the
    // robot does not fit): from the cells that have a cost, never lowering one
    std::vector<uint8_t> fixed(cost_.size());
    for (size_t i = 0; i < cost_.size(); ++i)
      if (std::isfinite(cost_[i])) fixed[i] = 1, open.push({cost_[i], static_cast<int>(i)});
    plain_search(top, cell, params, fixed, open);
  }
  if (core && !core->empty() && heading_bins > 0 && heading_bins <= 64) {
    bins_ = heading_bins;
    compute_blocked(map, top, *core, goal_x, goal_y, tolerance);
    // Where the body fits at every heading, the (cell, heading) graph is the thesis' 2D graph:
    // the walk-and-jump value is then the better informed one (clutter_steps: first plan after
    // 0.07 s instead of 0.9 s on the same map).
    if (blocked_count_ == 0)
      bins_ = 0;
    else
      search_intervals(top, params, goal_x, goal_y, tolerance);
  }
}

// Dijkstra with the thesis' edges (for_each_edge) from the seeded cells; cells marked `fixed` keep
// their costs.
void DijkstraHeuristic::plain_search(const std::vector<float>& top, double cell, const HeuristicParams& params,
                                     const std::vector<uint8_t>& fixed, Open& open) {
  while (!open.empty()) {
    const auto [c, i] = open.top();
    open.pop();
    if (c > cost_[i]) continue;
    for_each_edge(nx_, ny_, i, top, standable_, cell, params, [&, c = c](int j, double step) {
      const float next = static_cast<float>(c + step);
      if (next < cost_[j] && !fixed[j]) {
        cost_[j] = next;
        open.push({next, j});
      }
    });
  }
}

// Pass 2 of walk_and_jump: from the walk cells the walk search reached (`keep`, costs kept) into
// the other cells with the thesis' edges, but at most params.jump_length away from the walk cell
// a path left and over at most one height change: the robot crosses a stretch where it does not
// fit in one move of at most that length (a T-step and a special action), so a cell farther in is
// no place it passes through, and the far side of a bar (a rise and a drop) is one only where the
// walk search found the jump (a bar too wide to step over: the cells in front of it took the
// goal's cost from behind it, 1.4 m below the walk cells 6 cm further back).
// Without the bound the plain edges carry the goal's cost along a corridor of such cells (a 15 cm
// strip between a platform's edge and a block on it) to its far end, below the way round the
// walk cells there have: a basin of 10^6 states for ARA*'s first search (map 6 problem 0).
void DijkstraHeuristic::fringe_search(const std::vector<float>& top, const std::vector<uint8_t>& keep, double cell,
                                      const HeuristicParams& params, Open& open) {
  std::vector<float> stretch(cost_.size(), 0.f);   // path length since the last kept walk cell
  std::vector<uint8_t> changes(cost_.size(), 0);   // height changes since then
  std::vector<float> known = top;                   // the last known height on the way (unknown hides no change)
  const float limit = static_cast<float>(params.jump_length);
  while (!open.empty()) {
    const auto [c, i] = open.top();
    open.pop();
    if (c > cost_[i]) continue;
    const int cx = i % nx_, cy = i / nx_;
    for_each_edge(nx_, ny_, i, top, standable_, cell, params, [&, c = c, i = i](int j, double step) {
      if (keep[j]) return;
      const float length = static_cast<float>(j % nx_ != cx && j / nx_ != cy ? M_SQRT2 * cell : cell);
      const float far = stretch[i] + length;
      const float before = known[i];
      const int changed = changes[i] + (std::abs(top[j] - before) > params.level ? 1 : 0);   // NaN: none
      const float next = static_cast<float>(c + step);
      if (far <= limit && changed <= 1 && next < cost_[j]) {
        cost_[j] = next;
        stretch[j] = far;
        changes[j] = static_cast<uint8_t>(changed);
        known[j] = std::isnan(top[j]) ? before : top[j];
        open.push({next, j});
      }
    });
  }
}

// A (cell, heading bin) is blocked when for EVERY centre pose in it (anywhere in the cell, any
// heading in the bin) some core point q meets terrain h >= z_s + z_q. z_s is bounded from above
// without knowing the state: its stance footprint is flat (relief <= flatness, 5.3.2), so z_s is
// at most the height of any cell certainly under it plus the flatness - the cells around the
// footprint centre of either foot. The terrain bound is the minimum over every map cell the core
// point can fall into (a window of 2 cm cells). Unknown cells are free: they never block, and an
// unknown cell near a footprint centre leaves z_s unbounded.
void DijkstraHeuristic::compute_blocked(const TerrainMap& map, const std::vector<float>& top, const BodyCore& core,
                                        double goal_x, double goal_y, double tolerance) {
  const float inf = std::numeric_limits<float>::infinity();
  const size_t n = static_cast<size_t>(nx_) * ny_;
  blocked_.assign(n, 0);
  std::vector<float> low(n, inf);        // lowest known height per cell; -inf when a cell is unknown
  for (int iy = 0; iy < map.height; ++iy)
    for (int ix = 0; ix < map.width; ++ix) {
      const float h = map.at(ix, iy);
      const int cx = std::min(nx_ - 1, static_cast<int>(ix * map.resolution / cell_));
      const int cy = std::min(ny_ - 1, static_cast<int>(iy * map.resolution / cell_));
      float& l = low[static_cast<size_t>(cy) * nx_ + cx];
      l = std::isnan(h) ? -inf : std::min(l, h);
    }
  std::vector<float> high(n), known_top(n);
  for (size_t i = 0; i < n; ++i) {
    high[i] = std::isinf(low[i]) && low[i] < 0 ? inf : top[i];       // for z_s bounds: unknown = unbounded
    known_top[i] = std::isnan(top[i]) ? -inf : top[i];                // for what may block: unknown never
  }
  const double half_bin = M_PI / bins_;
  const double position = M_SQRT1_2 * cell_;   // the centre anywhere in its cell
  const double map_cell = 0.006;               // the map cell an IHM cell centre falls into
  const double r_core = core.radius();
  // window (in cells) around a point at distance r from the centre that holds every map cell it
  // can fall into for a centre pose in the node
  auto window_of = [&](double r) { return static_cast<int>(std::ceil((position + r * half_bin + map_cell) / cell_)); };
  const int max_w = window_of(r_core);
  std::vector<std::vector<float>> lowest(max_w + 1);
  for (int w = 1; w <= max_w; ++w) lowest[w] = window_filter(low, nx_, ny_, w, false);
  // z_s bound: the footprint centre of the stance foot moves <= position + 5 cm x half_bin
  // within the node; 2 cells around its cell cover that and the map cell.
  const std::vector<float> stance_top = window_filter(high, nx_, ny_, 2, true);
  // quick rejection: nothing near the cell is high enough above the ground around the centre
  const std::vector<float> near_top = window_filter(known_top, nx_, ny_, static_cast<int>(std::ceil(r_core / cell_)) + max_w, true);
  const std::vector<float> ground = window_filter(low, nx_, ny_, static_cast<int>(std::ceil(0.12 / cell_)), false);
  const float core_min = core.min_z();
  // points with their windows, per foot and IHM
  struct Placed {
    float x, y, z;
    int w;
  };
  std::array<std::vector<std::vector<Placed>>, 2> sets;
  for (int f = 0; f < 2; ++f)
    for (const auto& ihm : core.actions[f]) {
      std::vector<Placed> v;
      for (const auto& p : ihm) v.push_back({p.x, p.y, p.z, window_of(std::hypot(double(p.x), double(p.y)))});
      sets[f].push_back(std::move(v));
    }
  std::vector<double> cos_b(bins_), sin_b(bins_);
  for (int b = 0; b < bins_; ++b) {
    const double t = -M_PI + (b + 0.5) * 2 * half_bin;
    cos_b[b] = std::cos(t), sin_b[b] = std::sin(t);
  }
  auto cell_of = [&](double x, double y, int& cx, int& cy) {
    cx = static_cast<int>(std::floor((x - origin_x_) / cell_)), cy = static_cast<int>(std::floor((y - origin_y_) / cell_));
    return cx >= 0 && cy >= 0 && cx < nx_ && cy < ny_;
  };
  for (int cy = 0; cy < ny_; ++cy)
    for (int cx = 0; cx < nx_; ++cx) {
      const size_t i = static_cast<size_t>(cy) * nx_ + cx;
      const double x = origin_x_ + (cx + 0.5) * cell_, y = origin_y_ + (cy + 0.5) * cell_;
      if (std::hypot(x - goal_x, y - goal_y) <= tolerance + cell_) continue;   // goal states need not expand
      // z_s >= ground (the lowest cell within 12 cm: both footprints lie within it)
      if (!(near_top[i] >= ground[i] + core_min)) continue;
      uint64_t mask = 0;
      for (int b = 0; b < bins_; ++b) {
        const double c = cos_b[b], s = sin_b[b];
        auto collides = [&](const std::vector<Placed>& points, float z_s) {
          for (const auto& p : points) {
            int ix, iy;
            if (!cell_of(x + c * p.x - s * p.y, y + s * p.x + c * p.y, ix, iy)) continue;
            if (lowest[p.w][static_cast<size_t>(iy) * nx_ + ix] >= z_s + p.z) return true;
          }
          return false;
        };
        bool blocked = true;
        for (int f = 0; f < 2 && blocked; ++f) {
          // the footprint centre of this stance foot: 2 cm ahead of the sole, 4.75 cm beside the centre
          const double fx = 0.02, fy = f == 0 ? -kHalfSeparation : kHalfSeparation;
          int ix, iy;
          if (!cell_of(x + c * fx - s * fy, y + s * fx + c * fy, ix, iy)) { blocked = false; break; }
          const float z_s = stance_top[static_cast<size_t>(iy) * nx_ + ix] + static_cast<float>(core.flatness);
          if (!std::isfinite(z_s)) { blocked = false; break; }
          for (const auto& points : sets[f])
            if (!collides(points, z_s)) { blocked = false; break; }
        }
        if (blocked) mask |= uint64_t{1} << b;
      }
      blocked_[i] = mask;
      blocked_count_ += static_cast<size_t>(__builtin_popcountll(mask));
    }
}

// Dijkstra over (cell, interval of passable headings): two nodes of neighbouring cells are joined
// when they share a heading (the robot moves without turning), with the 2D edge costs.
void DijkstraHeuristic::search_intervals(const std::vector<float>& top, const HeuristicParams& params, double goal_x,
                                         double goal_y, double tolerance) {
  const size_t n = static_cast<size_t>(nx_) * ny_;
  const uint64_t all = bins_ == 64 ? ~uint64_t{0} : (uint64_t{1} << bins_) - 1;
  const float inf = std::numeric_limits<float>::infinity();
  first_interval_.assign(n + 1, 0);
  intervals_.clear();
  for (size_t i = 0; i < n; ++i) {
    first_interval_[i] = static_cast<int>(intervals_.size());
    const uint64_t free = all & ~blocked_[i];
    if (free == all) {
      intervals_.push_back({all, inf});
      continue;
    }
    // circular runs of set bits
    for (int b = 0; b < bins_; ++b) {
      const bool set = free >> b & 1, prev = free >> ((b + bins_ - 1) % bins_) & 1;
      if (!set || prev) continue;
      uint64_t run = 0;
      for (int k = b; free >> (k % bins_) & 1 && !(run >> (k % bins_) & 1); ++k) run |= uint64_t{1} << (k % bins_);
      intervals_.push_back({run, inf});
    }
  }
  first_interval_[n] = static_cast<int>(intervals_.size());
  std::vector<int> cell_of_node(intervals_.size());
  for (size_t i = 0; i < n; ++i)
    for (int k = first_interval_[i]; k < first_interval_[i + 1]; ++k) cell_of_node[k] = static_cast<int>(i);
  using Item = std::pair<float, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  for_each_goal_cell(nx_, ny_, origin_x_, origin_y_, cell_, goal_x, goal_y, tolerance, [&](int i) {
    for (int k = first_interval_[i]; k < first_interval_[i + 1]; ++k) {
      intervals_[k].cost = 0;
      open.push({0.f, k});
    }
  });
  while (!open.empty()) {
    const auto [c, k] = open.top();
    open.pop();
    if (c > intervals_[k].cost) continue;
    const uint64_t bins = intervals_[k].bins;
    for_each_edge(nx_, ny_, cell_of_node[k], top, standable_, cell_, params, [&, c = c](int j, double step) {
      const float next = static_cast<float>(c + step);
      for (int m = first_interval_[j]; m < first_interval_[j + 1]; ++m)
        if ((intervals_[m].bins & bins) && next < intervals_[m].cost) {
          intervals_[m].cost = next;
          open.push({next, m});
        }
    });
  }
}

double DijkstraHeuristic::distance(double x, double y) const {
  const int cx = static_cast<int>(std::floor((x - origin_x_) / cell_)), cy = static_cast<int>(std::floor((y - origin_y_) / cell_));
  if (cx < 0 || cy < 0 || cx >= nx_ || cy >= ny_) return std::numeric_limits<double>::infinity();
  // the centre may sit anywhere in its cell: subtract half a diagonal
  return std::max(0.0, cost_[static_cast<size_t>(cy) * nx_ + cx] - 0.71 * cell_);
}

double DijkstraHeuristic::distance(double x, double y, double theta) const {
  if (bins_ == 0) return distance(x, y);
  const int cx = static_cast<int>(std::floor((x - origin_x_) / cell_)), cy = static_cast<int>(std::floor((y - origin_y_) / cell_));
  if (cx < 0 || cy < 0 || cx >= nx_ || cy >= ny_) return std::numeric_limits<double>::infinity();
  const double wrapped = theta - 2 * M_PI * std::floor((theta + M_PI) / (2 * M_PI));   // [-pi, pi)
  const int bin = std::clamp(static_cast<int>(std::floor((wrapped + M_PI) / (2 * M_PI) * bins_)), 0, bins_ - 1);
  const size_t i = static_cast<size_t>(cy) * nx_ + cx;
  for (int k = first_interval_[i]; k < first_interval_[i + 1]; ++k)
    // Not combined with the walk-and-jump cost: that graph has no walk cell in the clutter course's
    // 0.30 m passage (its foot-level gap is narrower than a 14 cm flat square), so the maximum
    // sent the sideways way through it to the cost of a detour, and the scenario's replans timed
    // out at 5 s (reached with 0 collisions on seeds 1 and 2 without it).
    if (intervals_[k].bins >> bin & 1) return std::max(0.0, intervals_[k].cost - 0.71 * cell_);
  return std::numeric_limits<double>::infinity();   // the body does not fit: a dead end
}

double DijkstraHeuristic::distance_any_heading(double x, double y) const {
  if (bins_ == 0) return distance(x, y);
  const int cx = static_cast<int>(std::floor((x - origin_x_) / cell_)), cy = static_cast<int>(std::floor((y - origin_y_) / cell_));
  if (cx < 0 || cy < 0 || cx >= nx_ || cy >= ny_) return std::numeric_limits<double>::infinity();
  const size_t i = static_cast<size_t>(cy) * nx_ + cx;
  double best = std::numeric_limits<double>::infinity();
  for (int k = first_interval_[i]; k < first_interval_[i + 1]; ++k) best = std::min<double>(best, intervals_[k].cost);
  return std::max(0.0, best - 0.71 * cell_);
}

}  // namespace humanav::footstep_planner
