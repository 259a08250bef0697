#include <humanav/footstep_planner/planner.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <queue>
#include <sstream>
#include <unordered_map>

namespace humanav::footstep_planner {
namespace {

constexpr double kHalfSeparation = 0.0475;
constexpr double kInf = std::numeric_limits<double>::infinity();

double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

std::string fmt_cm(double m) {
  std::ostringstream s;
  s.precision(3);
  s << m * 100 << " cm";
  return s.str();
}

using Clock = std::chrono::steady_clock;

// (5.5) with the highest terrain near the IHM as the early stop: on flat ground nothing is read.
bool collides(const InverseHeightmap& ihm, const TerrainMap& map, const TerrainIndex& summary, const FootState& from) {
  const bool left = from.stance == Foot::left;
  return ihm.collides(map, summary, from.sole, from.z, left);
}

}  // namespace

const char* status_name(PlanStatus s) {
  switch (s) {
    case PlanStatus::found: return "found";
    case PlanStatus::no_path: return "no path";
    case PlanStatus::timeout: return "timeout";
    case PlanStatus::map_invalid: return "map invalid";
    case PlanStatus::start_invalid: return "start invalid";
    case PlanStatus::goal_invalid: return "goal invalid";
  }
  return "?";
}

std::vector<PlannedStep> PlanResult::steps() const {
  std::vector<PlannedStep> out;
  for (const auto& t : transitions) out.insert(out.end(), t.steps.begin(), t.steps.end());
  return out;
}

FootstepPlanner::FootstepPlanner(ActionSet actions, const IhmSet& ihms, PlannerOptions options)
    : actions_(std::move(actions)), ihms_(ihms), options_(options), heuristic_(HeuristicParams::for_actions(actions_)) {}

Pose2 FootstepPlanner::centre_of(const FootState& s) {
  return geometry::compose(s.sole, {0, s.stance == Foot::right ? kHalfSeparation : -kHalfSeparation, 0});
}

std::optional<Pose2> FootstepPlanner::snap_within_limits(const Pose2& stance, Foot swing, const Pose2& outward,
                                                         ActionKind kind) const {
  const Pose2 target = geometry::compose(stance, mirrored_for(swing, outward));
  const double step = 2 * M_PI / options_.angle_bins;
  const double theta = (std::floor(wrap(target.theta) / step) + 0.5) * step;
  const double fx = std::floor(target.x / options_.cell), fy = std::floor(target.y / options_.cell);
  // The nearest grid point first, then its neighbours: some may leave the controller's limits.
  std::array<Pose2, 4> candidates;
  int n = 0;
  for (double ox : {0.0, 1.0})
    for (double oy : {0.0, 1.0}) candidates[n++] = {(fx + ox) * options_.cell, (fy + oy) * options_.cell, theta};
  std::sort(candidates.begin(), candidates.end(), [&](const Pose2& a, const Pose2& b) {
    return std::hypot(a.x - target.x, a.y - target.y) < std::hypot(b.x - target.x, b.y - target.y);
  });
  for (const auto& c : candidates) {
    const Pose2 rel = mirrored_for(swing, geometry::relative(stance, c));   // back to the outward convention
    if (within_limits(kind, rel, limits_)) return c;
  }
  return std::nullopt;
}

std::optional<std::string> FootstepPlanner::standing_problem(const TerrainMap& map, const Pose2& centre, double* z) const {
  const Pose2 right = geometry::compose(centre, {0, -kHalfSeparation, 0});
  const Pose2 left = geometry::compose(centre, {0, kHalfSeparation, 0});
  const auto r = footprint_support(map, right, limits_, options_.footprint_grow);
  const auto l = footprint_support(map, left, limits_, options_.footprint_grow);
  if (!r.flat(options_.flatness)) return "right footprint not flat (" + fmt_cm(r.top - r.bottom) + " of relief)";
  if (!l.flat(options_.flatness)) return "left footprint not flat (" + fmt_cm(l.top - l.bottom) + " of relief)";
  const double zr = r.known ? r.top : (l.known ? l.top : 0.0), zl = l.known ? l.top : zr;
  if (std::abs(zr - zl) > actions_[0].dz_max) return "feet at different heights (" + fmt_cm(zl - zr) + ")";
  if (auto hit = ihms_.standing().first_collision(map, right, zr, false))
    return "body collides with the terrain at (" + std::to_string(hit->x()) + ", " + std::to_string(hit->y()) + ")";
  if (z) *z = zr;
  return std::nullopt;
}

std::optional<Transition> FootstepPlanner::successor(const TerrainMap& map, const TerrainIndex& summary,
                                                     const FootState& from, int index, std::string* why) const {
  const Action& a = actions_[index];
  const Foot swing = other_foot(from.stance);
  auto fail = [&](const std::string& reason) -> std::optional<Transition> {
    if (why) *why = a.name + ": " + reason;
    return std::nullopt;
  };
  auto support_at = [&](const Pose2& sole, double reference_z, double& z) -> std::optional<std::string> {
    const auto s = footprint_support(map, sole, limits_, options_.footprint_grow, &summary);
    if (!s.flat(options_.flatness)) return "footprint not flat (" + fmt_cm(s.top - s.bottom) + ")";
    z = s.known ? s.top : reference_z;   // unknown: free, level
    return std::nullopt;
  };
  Transition t;
  t.from = from;
  t.action = index;
  if (!is_macro(a.kind)) {
    const auto landing = snap_within_limits(from.sole, swing, a.step, a.kind);
    if (!landing) return fail("outside the controller's limits on the state grid");
    double z = 0;
    if (auto bad = support_at(*landing, from.z, z)) return fail(*bad);
    const double dz = z - from.z;
    if (dz < a.dz_min || dz > a.dz_max) return fail("height difference " + fmt_cm(dz) + " (eq. 5.4)");
    const InverseHeightmap* ihm = ihms_.find({index, from.context, 0});
    if (!ihm) return fail("no inverse heightmap");
    if (collides(*ihm, map, summary, from)) return fail("body collides (eq. 5.5)");
    t.to = {*landing, swing, ActionSet::context_after(a), z};
    t.steps.push_back({swing, *landing, z, a.kind, index, 0.0});
    return t;
  }
  const auto lead = snap_within_limits(from.sole, swing, a.lead, a.kind);
  if (!lead) return fail("lead step outside the controller's limits on the state grid");
  double z_lead = 0;
  if (auto bad = support_at(*lead, from.z, z_lead)) return fail("lead " + *bad);
  const double dz = z_lead - from.z;
  if (dz < a.dz_min || dz > a.dz_max) return fail("lead height difference " + fmt_cm(dz) + " (eq. 5.4)");
  const auto trail = snap_within_limits(*lead, from.stance, a.trail, a.kind);
  if (!trail) return fail("trail step outside the controller's limits on the state grid");
  double z_trail = 0;
  if (auto bad = support_at(*trail, z_lead, z_trail)) return fail("trail " + *bad);
  if (std::abs(z_trail - z_lead) > actions_[0].dz_max) return fail("trail lands " + fmt_cm(z_trail - z_lead) + " off the lead");
  const InverseHeightmap* ihm = ihms_.find({index, Context::t_posture, height_bin(a.kind, dz)});
  if (!ihm) return fail("no inverse heightmap");
  if (collides(*ihm, map, summary, from)) return fail("body collides (eq. 5.5)");
  t.to = {*trail, from.stance, Context::together, z_trail};
  t.steps.push_back({swing, *lead, z_lead, a.kind, index, a.kind == ActionKind::over ? 0.0 : dz});
  t.steps.push_back({from.stance, *trail, z_trail, a.kind, index, 0.0});
  return t;
}

namespace {

struct Node {
  FootState state;
  double g = kInf, h = 0;
  int parent = -1;
  int closed_in = -1;      // ARA* iteration that expanded it
  bool open = false, incons = false;
  Transition via;          // how it was reached (parent -> this)
};

uint64_t key_of(const FootState& s, const PlannerOptions& o) {
  const int64_t ix = static_cast<int64_t>(std::floor(s.sole.x / o.cell)) + 32768;
  const int64_t iy = static_cast<int64_t>(std::floor(s.sole.y / o.cell)) + 32768;
  const double step = 2 * M_PI / o.angle_bins;
  const int64_t it = (static_cast<int64_t>(std::floor(wrap(s.sole.theta) / step)) + o.angle_bins) % o.angle_bins;
  return (static_cast<uint64_t>(ix & 0xffff) << 32) | (static_cast<uint64_t>(iy & 0xffff) << 16) |
         (static_cast<uint64_t>(it & 0xff) << 8) | (static_cast<uint64_t>(s.stance == Foot::left) << 4) |
         static_cast<uint64_t>(s.context);
}

}  // namespace

PlanResult FootstepPlanner::plan(const TerrainMap& map, const Pose2& start, const Pose2& goal) const {
  const auto t0 = Clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  PlanResult result;
  auto finish = [&](PlanStatus s, const std::string& why) {
    result.status = s;
    result.reason = why;
    result.planning_time_s = elapsed();
    return result;
  };
  if (auto bad = validate_terrain(map, {}); !bad.empty()) return finish(PlanStatus::map_invalid, "heightmap: " + bad);
  for (double v : {start.x, start.y, start.theta, goal.x, goal.y, goal.theta})
    if (!std::isfinite(v)) return finish(PlanStatus::goal_invalid, "start or goal pose is not finite");
  if (!map.contains(start.x, start.y)) return finish(PlanStatus::start_invalid, "start is off the heightmap");
  if (!map.contains(goal.x, goal.y)) return finish(PlanStatus::goal_invalid, "goal is off the heightmap");
  double start_z = 0;
  if (auto bad = standing_problem(map, start, &start_z)) return finish(PlanStatus::start_invalid, "start in collision: " + *bad);
  if (auto bad = standing_problem(map, goal)) return finish(PlanStatus::goal_invalid, "goal unusable: " + *bad);
  const double tol = options_.goal_position_tolerance;
  const DijkstraHeuristic dijkstra(map, goal.x, goal.y, tol, heuristic_, options_.dijkstra_cell);
  if (!std::isfinite(dijkstra.distance(start.x, start.y)))
    return finish(PlanStatus::goal_invalid, "goal unreachable: no traversable connection from the start in the heightmap");
  const TerrainIndex summary(map);
  auto h_of = [&](const FootState& s) {
    const Pose2 c = centre_of(s);
    const double d = options_.heuristic == HeuristicKind::euclidean
                         ? std::max(0.0, std::hypot(c.x - goal.x, c.y - goal.y) - tol)
                         : dijkstra.distance(c.x, c.y);
    return d / heuristic_.v_max;
  };
  auto is_goal = [&](const FootState& s) {
    if (s.context == Context::t_posture) return false;
    const Pose2 c = centre_of(s);
    return std::hypot(c.x - goal.x, c.y - goal.y) <= tol && std::abs(wrap(c.theta - goal.theta)) <= options_.goal_yaw_tolerance;
  };

  std::vector<Node> nodes;
  std::unordered_map<uint64_t, int> index;
  nodes.reserve(1 << 16);
  index.reserve(1 << 16);
  for (Foot f : {Foot::right, Foot::left}) {
    Node n;
    n.state = {geometry::compose(start, {0, f == Foot::right ? -kHalfSeparation : kHalfSeparation, 0}), f, Context::together, start_z};
    n.g = 0;
    n.h = h_of(n.state);
    result.start_states.push_back(n.state);
    index[key_of(n.state, options_)] = static_cast<int>(nodes.size());
    nodes.push_back(n);
  }
  using Entry = std::tuple<double, double, int>;   // f, g at push, node
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  double eps = std::max(1.0, options_.initial_epsilon);
  auto push = [&](int i) {
    nodes[i].open = true;
    open.push({nodes[i].g + eps * nodes[i].h, nodes[i].g, i});
  };
  for (int i = 0; i < static_cast<int>(nodes.size()); ++i) push(i);
  int best_goal = -1;
  for (int i = 0; i < static_cast<int>(nodes.size()); ++i)
    if (is_goal(nodes[i].state)) best_goal = i;
  bool timed_out = false;
  const double limit = options_.time_limit;
  for (int iteration = 0;; ++iteration) {
    // ImprovePath (Likhachev et al. 2004)
    while (!open.empty()) {
      const auto [f, g_push, i] = open.top();
      if (best_goal >= 0 && nodes[best_goal].g <= f) break;
      open.pop();
      Node& n = nodes[i];
      if (!n.open || g_push != n.g) continue;   // stale entry
      n.open = false;
      n.closed_in = iteration;
      if ((++result.expansions & 31) == 0 && limit > 0 && elapsed() > limit) {
        timed_out = true;
        break;
      }
      const FootState from = n.state;
      const double g = n.g;
      for (int a : actions_.allowed(from.context)) {
        auto t = successor(map, summary, from, a);
        if (!t) continue;
        const double g_new = g + actions_[a].duration;
        const uint64_t k = key_of(t->to, options_);
        auto [it, inserted] = index.try_emplace(k, static_cast<int>(nodes.size()));
        if (inserted) {
          Node m;
          m.state = t->to;
          m.h = h_of(m.state);
          nodes.push_back(std::move(m));
        }
        const int j = it->second;
        Node& s = nodes[j];
        if (g_new >= s.g || !std::isfinite(s.h)) continue;
        s.g = g_new;
        s.parent = i;
        s.state = t->to;
        s.via = std::move(*t);
        if (is_goal(s.state) && (best_goal < 0 || s.g < nodes[best_goal].g)) best_goal = j;
        if (s.closed_in != iteration) push(j);
        else if (!s.incons) s.incons = true;
      }
    }
    if (best_goal >= 0 && !timed_out) {
      const double cost = nodes[best_goal].g;
      if (result.solutions.empty() || cost < result.solutions.back().cost - 1e-9 || eps < result.solutions.back().epsilon) {
        if (result.first_solution_s < 0) result.first_solution_s = elapsed();
        result.solutions.push_back({elapsed(), eps, cost});
      }
      result.epsilon = eps;
    }
    if (timed_out || eps <= 1.0 || open.empty() || options_.stop_after_first) break;
    // next bound; OPEN u INCONS re-keyed, CLOSED emptied (by the iteration counter)
    eps = eps > 2.0 ? eps - 2.0 : eps > 1.5 ? 1.5 : eps > 1.2 ? 1.2 : eps > 1.1 ? 1.1 : 1.0;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> rekeyed;
    for (int i = 0; i < static_cast<int>(nodes.size()); ++i)
      if (nodes[i].open || nodes[i].incons) {
        nodes[i].open = true;
        nodes[i].incons = false;
        rekeyed.push({nodes[i].g + eps * nodes[i].h, nodes[i].g, i});
      }
    open.swap(rekeyed);
  }
  if (best_goal < 0) {
    if (timed_out) return finish(PlanStatus::timeout, "no plan within " + std::to_string(limit) + " s");
    return finish(PlanStatus::no_path, "no collision-free footstep sequence to the goal (" + std::to_string(result.expansions) + " states expanded)");
  }
  if (result.solutions.empty()) {   // a goal reached in the interrupted first search: still valid, bound unknown
    result.first_solution_s = elapsed();
    result.solutions.push_back({elapsed(), eps, nodes[best_goal].g});
    result.epsilon = eps;
  }
  for (int i = best_goal; nodes[i].parent >= 0; i = nodes[i].parent) result.transitions.push_back(nodes[i].via);
  std::reverse(result.transitions.begin(), result.transitions.end());
  result.cost = nodes[best_goal].g;
  return finish(PlanStatus::found, "");
}

std::optional<std::string> FootstepPlanner::check_plan(const TerrainMap& map, const PlanResult& plan) const {
  if (!plan.ok()) return "there is no plan";
  if (auto bad = validate_terrain(map, {}); !bad.empty()) return "heightmap: " + bad;
  const TerrainIndex summary(map);
  if (plan.transitions.empty()) return std::nullopt;
  FootState from = plan.transitions.front().from;
  double z = 0;
  const Pose2 centre = centre_of(from);
  if (auto bad = standing_problem(map, centre, &z); bad && plan.transitions.front().from.context == Context::together)
    return "start: " + *bad;
  from.z = z;
  for (size_t i = 0; i < plan.transitions.size(); ++i) {
    const auto& expected = plan.transitions[i];
    std::string why;
    auto t = successor(map, summary, from, expected.action, &why);
    if (!t) return "step " + std::to_string(i) + ": " + why;
    if (std::hypot(t->to.sole.x - expected.to.sole.x, t->to.sole.y - expected.to.sole.y) > 1e-6)
      return "step " + std::to_string(i) + ": the footstep moved";
    if (std::abs(t->to.z - expected.to.z) > 0.01) return "step " + std::to_string(i) + ": the ground under the foot changed height";
    from = t->to;
  }
  return std::nullopt;
}

}  // namespace humanav::footstep_planner
