#include <humanav/footstep_planner/planner.hpp>
#include <humanav/footstep_planner/start_pose.hpp>
#include <humanav/process/cpu_time.hpp>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <ctime>
#include <cmath>
#include <limits>
#include <memory>
#include <tuple>
#include <sstream>

namespace humanav::footstep_planner {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

std::string fmt_cm(double m) {
  std::ostringstream s;
  s.precision(3);
  s << m * 100 << " cm";
  return s.str();
}

using Clock = std::chrono::steady_clock;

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
    : actions_(std::move(actions)), ihms_(ihms), options_(options), heuristic_(HeuristicParams::for_actions(actions_)),
      body_core_(BodyCore::from(ihms_, actions_, options_.flatness)) {
  heuristic_.flatness = options_.flatness;
  heuristic_.walk_and_jump = options_.walk_and_jump_heuristic;
}

Pose2 FootstepPlanner::centre_of(const FootState& s) { return centre_beside(s.sole, s.stance); }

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

std::array<Pose2, 2> FootstepPlanner::standing_soles(const Pose2& centre) {
  return {geometry::compose(centre, {0, -kHalfSeparation, 0}), geometry::compose(centre, {0, kHalfSeparation, 0})};
}

double FootstepPlanner::known_share(const FootprintSupport& s, FootprintMargin grow, double resolution) const {
  const double cells = (limits_.foot.length + 2 * grow.along) * (limits_.foot.width + 2 * grow.across) / (resolution * resolution);
  return static_cast<double>(s.known) / cells;
}

bool FootstepPlanner::too_sparse(const FootprintSupport& s, FootprintMargin grow, double resolution) const {
  if (!(options_.min_known_share > 0) || s.known == 0) return false;
  return known_share(s, grow, resolution) < options_.min_known_share;
}

StandingFeet FootstepPlanner::side_by_side(const Pose2& centre, Foot stance) {
  const auto [right, left] = standing_soles(centre);
  return {right, left, stance};
}

std::optional<std::string> FootstepPlanner::standing_problem(const TerrainMap& map, const Pose2& centre, double* z) const {
  return standing_problem(map, side_by_side(centre), z);
}

std::optional<std::string> FootstepPlanner::standing_problem(const TerrainMap& map, const StandingFeet& feet, double* z) const {
  const Pose2 &right = feet.right, &left = feet.left;
  auto r = footprint_support(map, right, Foot::right, limits_, options_.footprint_grow);
  auto l = footprint_support(map, left, Foot::left, limits_, options_.footprint_grow);
  if (too_sparse(r, options_.footprint_grow, map.resolution)) r.known = 0;
  if (too_sparse(l, options_.footprint_grow, map.resolution)) l.known = 0;
  if (!r.flat(options_.flatness)) return "right footprint not flat (" + fmt_cm(r.top - r.bottom) + " of relief)";
  if (!l.flat(options_.flatness)) return "left footprint not flat (" + fmt_cm(l.top - l.bottom) + " of relief)";
  const double zr = r.known ? r.top : (l.known ? l.top : 0.0), zl = l.known ? l.top : zr;
  if (std::abs(zr - zl) > actions_[0].dz_max) return "feet at different heights (" + fmt_cm(zl - zr) + ")";
  // The standing body's IHM is relative to the right sole of feet side by side: the body stands
  // centred between the soles (the settled torso), feet apart too.
  const double heading = right.theta + 0.5 * geometry::normalize_angle(left.theta - right.theta);
  const Pose2 centre{0.5 * (right.x + left.x), 0.5 * (right.y + left.y), heading};
  if (auto hit = ihms_.standing().first_collision(map, standing_soles(centre)[0], zr, false))
    return "body collides with the terrain at (" + std::to_string(hit->x()) + ", " + std::to_string(hit->y()) + ")";
  if (z) *z = zr;
  return std::nullopt;
}

// Per heading bin (theta_k = (k - bins / 2 + 0.5) * step, the bins the search snaps to): cos / sin
// and, for a stance on the state grid, where every action lands after snapping (the nearest grid
// point within the controller's limits, snap_within_limits). A state on the grid has its sole at
// (ix, iy) * cell, so the landing is (ix + dx, iy + dy) * cell: the search looks it up.
struct FootstepPlanner::Tables {
  struct Landing {
    int dx = 0, dy = 0, bin = 0;
    bool ok = false;
  };
  double cell = 0, step = 0;
  int bins = 0, actions = 0;
  std::vector<double> cos_t, sin_t, theta;
  std::vector<Landing> landing;   // [(bin * 2 + swing is left) * actions + action]: planar / T landing, special lead
  std::vector<Landing> trail;     // special: the trail foot from a lead sole in `bin`, the same layout
  const Landing& at(const std::vector<Landing>& v, int bin, Foot swing, int action) const {
    return v[(static_cast<size_t>(bin) * 2 + (swing == Foot::left)) * actions + action];
  }
  int bin_of(double theta_snapped) const {
    const int b = static_cast<int>(std::lround(theta_snapped / step - 0.5));
    return ((b + bins / 2) % bins + bins) % bins;
  }
};

struct FootstepPlanner::GridPose {
  int ix = 0, iy = 0, bin = 0;
};

struct FootstepPlanner::Move {
  FootState to;
  Pose2 lead;               // special actions: the lead sole
  double z_lead = 0, dz = 0;
  GridPose grid;            // of `to` (always on the grid: every landing is snapped)
};

// The support under a landing depends on the landing pose and the foot (the foot box lies 6 mm
// outward of the sole), and the search reaches each landing from many states: computed once per
// plan. A dense array over the state grid and both feet, allocated zeroed by calloc (untouched
// pages cost nothing); none for huge maps.
struct FootstepPlanner::SupportCache {
  struct Entry {
    float top, bottom;
    int32_t known_plus_one;   // 0: not computed yet
  };
  SupportCache(const TerrainMap& map, double cell, int bins) : bins_(bins) {
    x0_ = static_cast<int>(std::floor(map.origin_x / cell)) - 2, y0_ = static_cast<int>(std::floor(map.origin_y / cell)) - 2;
    nx_ = static_cast<int>(std::ceil(map.max_x() / cell)) + 2 - x0_, ny_ = static_cast<int>(std::ceil(map.max_y() / cell)) + 2 - y0_;
    const size_t n = static_cast<size_t>(nx_) * ny_ * bins_ * 2;
    if (n * sizeof(Entry) <= (size_t{256} << 20)) entries_.reset(static_cast<Entry*>(std::calloc(n, sizeof(Entry))));
  }
  Entry* find(int ix, int iy, int bin, Foot foot) {
    if (!entries_ || ix < x0_ || iy < y0_ || ix >= x0_ + nx_ || iy >= y0_ + ny_) return nullptr;
    const size_t cell = static_cast<size_t>(iy - y0_) * nx_ + (ix - x0_);
    return &entries_.get()[(cell * bins_ + bin) * 2 + (foot == Foot::left ? 1 : 0)];
  }

 private:
  struct Free {
    void operator()(Entry* p) const { std::free(p); }
  };
  std::unique_ptr<Entry, Free> entries_;
  int x0_ = 0, y0_ = 0, nx_ = 0, ny_ = 0, bins_ = 0;
};

std::shared_ptr<const FootstepPlanner::Tables> FootstepPlanner::tables() const {
  std::lock_guard<std::mutex> lock(tables_mutex_);
  if (tables_ && tables_->cell == options_.cell && tables_->bins == options_.angle_bins) return tables_;
  auto t = std::make_shared<Tables>();
  t->cell = options_.cell, t->bins = options_.angle_bins, t->step = 2 * M_PI / options_.angle_bins;
  t->actions = static_cast<int>(actions_.size());
  for (int k = 0; k < t->bins; ++k) {
    t->theta.push_back((k - t->bins / 2 + 0.5) * t->step);
    t->cos_t.push_back(std::cos(t->theta.back()));
    t->sin_t.push_back(std::sin(t->theta.back()));
  }
  t->landing.resize(static_cast<size_t>(t->bins) * 2 * t->actions);
  t->trail.resize(t->landing.size());
  auto landing = [&](const Pose2& stance, Foot swing, const Pose2& outward, ActionKind kind) {
    Tables::Landing l;
    if (auto c = snap_within_limits(stance, swing, outward, kind)) {
      l.ok = true;
      l.dx = static_cast<int>(std::lround(c->x / t->cell)), l.dy = static_cast<int>(std::lround(c->y / t->cell));
      l.bin = t->bin_of(c->theta);
    }
    return l;
  };
  for (int k = 0; k < t->bins; ++k)
    for (Foot swing : {Foot::right, Foot::left})
      for (const Action& a : actions_.actions()) {
        const Pose2 origin{0, 0, t->theta[k]};
        const size_t i = (static_cast<size_t>(k) * 2 + (swing == Foot::left)) * t->actions + a.index;
        t->landing[i] = landing(origin, swing, is_macro(a.kind) ? a.lead : a.step, a.kind);
        if (is_macro(a.kind)) t->trail[i] = landing(origin, swing, a.trail, a.kind);
      }
  tables_ = t;
  return t;
}

namespace {

// The state grid coordinates of a sole that lies on it (the start states usually do not).
bool on_grid(const FootState& s, double cell, double step, int bins, int& ix, int& iy, int& bin) {
  const double gx = s.sole.x / cell, gy = s.sole.y / cell, gb = wrap(s.sole.theta) / step - 0.5;
  if (std::abs(gx - std::round(gx)) > 1e-6 || std::abs(gy - std::round(gy)) > 1e-6 || std::abs(gb - std::round(gb)) > 1e-6)
    return false;
  ix = static_cast<int>(std::lround(gx)), iy = static_cast<int>(std::lround(gy));
  bin = ((static_cast<int>(std::lround(gb)) + bins / 2) % bins + bins) % bins;
  return true;
}

}  // namespace

bool FootstepPlanner::try_move(const Tables& tables, const TerrainMap& map, const TerrainIndex& summary,
                               const FootState& from, const GridPose* grid, int index, Move& out, std::string* why,
                               SupportCache* cache, bool check_body) const {
  const Action& a = actions_[index];
  const Foot swing = other_foot(from.stance);
  // Explanations are only built when asked for: the search rejects most successors.
  auto fail = [&](auto&& reason) {
    if (why) *why = a.name + ": " + reason();
    return false;
  };
  // Where the foot lands: the tabulated landing from a grid state, else snapped here.
  auto place = [&](const std::vector<Tables::Landing>& table, const GridPose* g, const Pose2& stance, Foot foot,
                   const Pose2& outward, GridPose& landed, Pose2& pose) {
    if (g) {
      const auto& l = tables.at(table, g->bin, foot, index);
      if (!l.ok) return false;
      landed = {g->ix + l.dx, g->iy + l.dy, l.bin};
    } else {
      const auto c = snap_within_limits(stance, foot, outward, a.kind);
      if (!c) return false;
      landed = {static_cast<int>(std::lround(c->x / tables.cell)), static_cast<int>(std::lround(c->y / tables.cell)), tables.bin_of(c->theta)};
    }
    pose = {landed.ix * tables.cell, landed.iy * tables.cell, tables.theta[landed.bin]};
    return true;
  };
  auto support_at = [&](const Pose2& sole, Foot foot, const GridPose& at, double reference_z, double& z,
                        std::string& bad, FootprintMargin grow, double required_share = 0) {
    FootprintSupport s;
    auto* cached = cache && grow == options_.planar_margin() ? cache->find(at.ix, at.iy, at.bin, foot) : nullptr;
    if (cached && cached->known_plus_one > 0) {
      s.top = cached->top, s.bottom = cached->bottom, s.known = cached->known_plus_one - 1;
    } else {
      s = footprint_support(map, sole, foot, limits_, grow, &summary);
      if (cached) *cached = {static_cast<float>(s.top), static_cast<float>(s.bottom), s.known + 1};
    }
    if (required_share > 0) {   // a height change: the map must know most of the footprint
      const double share = known_share(s, grow, map.resolution);
      if (share < required_share) {
        if (why)
          bad = "footprint " + std::to_string(static_cast<int>(100 * share)) + " % known (a height change needs " +
                std::to_string(static_cast<int>(std::lround(100 * required_share))) + " %)";
        return false;
      }
    }
    if (too_sparse(s, grow, map.resolution)) s.known = 0;   // unknown: free, level
    if (!s.flat(options_.flatness)) {
      if (why) bad = "footprint not flat (" + fmt_cm(s.top - s.bottom) + ")";
      return false;
    }
    z = s.known ? s.top : reference_z;   // unknown: free, level
    return true;
  };
  const double c = grid ? tables.cos_t[grid->bin] : std::cos(from.sole.theta);
  const double s = grid ? tables.sin_t[grid->bin] : std::sin(from.sole.theta);
  auto body_collides = [&](const InverseHeightmap& ihm) {   // (5.5), blocks above the terrain skipped
    return ihm.collides(map, summary, from.sole, c, s, from.z, from.stance == Foot::left);
  };
  std::string bad;
  if (!is_macro(a.kind)) {
    Pose2 landing;
    if (!place(tables.landing, grid, from.sole, swing, a.step, out.grid, landing))
      return fail([] { return std::string("outside the controller's limits on the state grid"); });
    double z = 0;
    if (!support_at(landing, swing, out.grid, from.z, z, bad, options_.planar_margin())) return fail([&] { return bad; });
    const double dz = z - from.z;
    if (dz < a.dz_min || dz > a.dz_max) return fail([&] { return "height difference " + fmt_cm(dz) + " (eq. 5.4)"; });
    const InverseHeightmap* ihm = ihms_.find({index, from.context, 0});
    if (!ihm) return fail([] { return std::string("no inverse heightmap"); });
    if (check_body && body_collides(*ihm)) return fail([] { return std::string("body collides (eq. 5.5)"); });
    out.to = {landing, swing, ActionSet::context_after(a), z};
    out.dz = dz;
    return true;
  }
  const double grow = changes_height(a.kind) ? options_.height_change_footprint_grow : options_.special_footprint_grow;
  const double known = changes_height(a.kind) ? options_.height_change_min_known_share : 0.0;
  GridPose lead_grid;
  if (!place(tables.landing, grid, from.sole, swing, a.lead, lead_grid, out.lead))
    return fail([] { return std::string("lead step outside the controller's limits on the state grid"); });
  if (!support_at(out.lead, swing, lead_grid, from.z, out.z_lead, bad, grow, known))
    return fail([&] { return "lead " + bad; });
  const double dz = out.z_lead - from.z;
  if (dz < a.dz_min || dz > a.dz_max) return fail([&] { return "lead height difference " + fmt_cm(dz) + " (eq. 5.4)"; });
  Pose2 trail;
  if (!place(tables.trail, &lead_grid, out.lead, from.stance, a.trail, out.grid, trail))
    return fail([] { return std::string("trail step outside the controller's limits on the state grid"); });
  double z_trail = 0;
  if (!support_at(trail, from.stance, out.grid, out.z_lead, z_trail, bad, grow, known))
    return fail([&] { return "trail " + bad; });
  if (std::abs(z_trail - out.z_lead) > actions_[0].dz_max)
    return fail([&] { return "trail lands " + fmt_cm(z_trail - out.z_lead) + " off the lead"; });
  const InverseHeightmap* ihm = ihms_.find({index, Context::t_posture, height_bin(a.kind, dz)});
  if (!ihm) return fail([] { return std::string("no inverse heightmap"); });
  if (check_body && body_collides(*ihm)) return fail([] { return std::string("body collides (eq. 5.5)"); });
  out.to = {trail, from.stance, ActionSet::context_after(a), z_trail};
  out.dz = dz;
  return true;
}

std::optional<Transition> FootstepPlanner::expand(const Tables& tables, const TerrainMap& map, const TerrainIndex& summary,
                                                  const FootState& from, int index, std::string* why) const {
  GridPose g;
  const bool grid = on_grid(from, tables.cell, tables.step, tables.bins, g.ix, g.iy, g.bin);
  Move m;
  if (!try_move(tables, map, summary, from, grid ? &g : nullptr, index, m, why)) return std::nullopt;
  const Action& a = actions_[index];
  Transition t;
  t.from = from;
  t.to = m.to;
  t.action = index;
  if (is_macro(a.kind)) {
    t.steps.push_back({other_foot(from.stance), m.lead, m.z_lead, a.kind, index, a.kind == ActionKind::over ? 0.0 : m.dz});
    t.steps.push_back({from.stance, m.to.sole, m.to.z, a.kind, index, 0.0});
  } else {
    t.steps.push_back({m.to.stance, m.to.sole, m.to.z, a.kind, index, 0.0});
  }
  return t;
}

std::optional<Transition> FootstepPlanner::successor(const TerrainMap& map, const TerrainIndex& summary,
                                                     const FootState& from, int index, std::string* why) const {
  return expand(*tables(), map, summary, from, index, why);
}

namespace {

struct Node {
  FootState state;
  int ix = 0, iy = 0, bin = 0;
  bool grid = false;
  double g = kInf, h = 0;
  int parent = -1, action = -1;
  int edges_begin = -1, edges_count = 0;   // its successors, once expanded
  double offered = kInf;   // the lowest g of a candidate edge into it in OPEN (lazy checks)
  int pending = -1;        // candidate edges not in OPEN (a better one is): a list through edge_pending
  int closed_in = -1;      // ARA* iteration that expanded it
  bool open = false, incons = false;
};

uint64_t key_of(int ix, int iy, int bin, Foot stance, Context context) {
  return (static_cast<uint64_t>((ix + 32768) & 0xffff) << 32) | (static_cast<uint64_t>((iy + 32768) & 0xffff) << 16) |
         (static_cast<uint64_t>(bin & 0xff) << 8) | (static_cast<uint64_t>(stance == Foot::left) << 4) |
         static_cast<uint64_t>(context);
}

/// Open-addressing hash from packed state keys to node indices (the search's visited set).
class StateIndex {
 public:
  explicit StateIndex(size_t capacity = 1 << 16) { rehash(capacity); }
  /// Empty, keeping the table (up to a few MB) for the next search.
  void clear() {
    if (keys_.size() > (size_t{1} << 20)) {
      keys_.clear(), keys_.shrink_to_fit(), values_.clear(), values_.shrink_to_fit();
      rehash(1 << 16);
      return;
    }
    std::fill(keys_.begin(), keys_.end(), kEmpty);
    size_ = 0;
  }
  /// The node of `key`, inserting `fresh` when it is new; second: inserted.
  std::pair<int, bool> find_or_insert(uint64_t key, int fresh) {
    if (2 * (size_ + 1) > keys_.size()) rehash(2 * keys_.size());
    for (size_t i = slot(key);; i = (i + 1) & mask_) {
      if (keys_[i] == kEmpty) {
        keys_[i] = key, values_[i] = fresh, ++size_;
        return {fresh, true};
      }
      if (keys_[i] == key) return {values_[i], false};
    }
  }

 private:
  static constexpr uint64_t kEmpty = ~0ull;
  size_t slot(uint64_t key) const { return (key * 0x9E3779B97F4A7C15ull) >> shift_; }
  void rehash(size_t capacity) {
    std::vector<uint64_t> keys(capacity, kEmpty);
    std::vector<int> values(capacity, -1);
    keys.swap(keys_), values.swap(values_);
    mask_ = capacity - 1;
    shift_ = 64 - static_cast<int>(std::log2(static_cast<double>(capacity)));
    size_ = 0;
    for (size_t i = 0; i < keys.size(); ++i)
      if (keys[i] != kEmpty) find_or_insert(keys[i], values[i]);
  }
  std::vector<uint64_t> keys_;
  std::vector<int> values_;
  size_t mask_ = 0, size_ = 0;
  int shift_ = 48;
};

// OPEN: (f, g, node, edge); edge -1: the node itself with its accepted g.
using Entry = std::tuple<double, double, int, int>;

/// A binary min-heap on a vector the caller keeps.
struct MinHeap {
  std::vector<Entry>& v;
  bool empty() const { return v.empty(); }
  const Entry& top() const { return v.front(); }
  void push(const Entry& e) {
    v.push_back(e);
    std::push_heap(v.begin(), v.end(), std::greater<>());
  }
  void pop() {
    std::pop_heap(v.begin(), v.end(), std::greater<>());
    v.pop_back();
  }
  void rebuild() { std::make_heap(v.begin(), v.end(), std::greater<>()); }
};

/// The buffers of one search, kept per thread between plan() calls: on a virtual machine the
/// fresh pages of a new map's index and of the node / edge arrays cost more than the whole
/// search of an easy problem (~35 ms for the 2.5 m maps' TerrainIndex alone).
struct Workspace {
  std::unique_ptr<TerrainIndex> terrain;
  std::vector<Node> nodes;
  StateIndex index;
  std::vector<Entry> heap, rekeyed;
  std::vector<int> edge_target, edge_source, edge_pending, held_scratch;
  std::vector<uint8_t> edge_action, edge_state, edge_held;
  const TerrainIndex& index_of(const TerrainMap& map) {
    if (!terrain) terrain = std::make_unique<TerrainIndex>(map);
    else terrain->rebuild(map);
    return *terrain;
  }
  void clear() {
    // the memory of a long search (10 s: ~0.5 GB) is returned; that of a usual one (<= 1 M
    // states, ~150 MB) is kept for the next
    const bool release = nodes.capacity() > (size_t{1} << 20);
    auto empty = [&](auto& v) {
      v.clear();
      if (release) v.shrink_to_fit();
    };
    empty(nodes), empty(heap), empty(rekeyed);
    index.clear();
    for (auto* v : {&edge_target, &edge_source, &edge_pending, &held_scratch}) empty(*v);
    for (auto* v : {&edge_action, &edge_state, &edge_held}) empty(*v);
  }
};

}  // namespace

PlanResult FootstepPlanner::plan(const TerrainMap& map, const Pose2& start, const Pose2& goal,
                                 const std::optional<StandingFeet>& feet) const {
  // Wall time (the node's deadline), or the thread's CPU time for benchmarks on a shared machine.
  const auto cpu_now = process::thread_cpu_seconds;
  const bool cpu = options_.cpu_time_limit;
  const auto t0 = Clock::now();
  const double cpu0 = cpu ? cpu_now() : 0.0;
  auto wall = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  auto elapsed = [&] { return cpu ? cpu_now() - cpu0 : wall(); };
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
  const StandingFeet standing = feet ? *feet : side_by_side(start);
  if (auto bad = standing_problem(map, standing, &start_z)) return finish(PlanStatus::start_invalid, "start in collision: " + *bad);
  // The goal is a region (its position tolerance): it is unusable only if the robot can stand
  // nowhere in it - a far goal seen through a noisy depth camera often fails at its exact pose.
  const double tol = options_.goal_position_tolerance;
  if (auto bad = standing_problem(map, goal); bad && !nearest_standable_centre(*this, map, goal, tol, tol / 2))
    return finish(PlanStatus::goal_invalid, "goal unusable: " + *bad + " (and nowhere within its tolerance)");
  const bool body_aware = options_.heuristic == HeuristicKind::dijkstra && options_.body_aware_heuristic;
  const DijkstraHeuristic dijkstra(map, goal.x, goal.y, tol, heuristic_, options_.dijkstra_cell,
                                   body_aware ? &body_core_ : nullptr, options_.heuristic_heading_bins);
  if (!std::isfinite(dijkstra.distance(start.x, start.y)))
    return finish(PlanStatus::goal_invalid, "goal unreachable: no traversable connection from the start in the heightmap");
  thread_local Workspace workspace;
  workspace.clear();
  const TerrainIndex& summary = workspace.index_of(map);
  const auto table_ptr = tables();
  const Tables& tables = *table_ptr;
  // the robot centre beside the stance sole
  auto centre = [&](const Node& n) -> Pose2 {
    if (!n.grid) return centre_of(n.state);
    const double o = n.state.stance == Foot::right ? kHalfSeparation : -kHalfSeparation;
    return {n.state.sole.x - tables.sin_t[n.bin] * o, n.state.sole.y + tables.cos_t[n.bin] * o, n.state.sole.theta};
  };
  auto h_of = [&](const Node& n) {
    const Pose2 c = centre(n);
    // the body core applies to states that take planar / T steps, not to the T posture
    if (options_.heuristic == HeuristicKind::euclidean) return std::max(0.0, std::hypot(c.x - goal.x, c.y - goal.y) - tol) / heuristic_.v_max;
    // a T posture is followed by a special action, the slowest kind (6-8 s)
    // (on the body-aware graph too: rated on the walk-and-jump graph while the others were on the
    // thesis' edges, every T posture looked 0.8 m farther in front of the steps, and the search
    // walked round through unknown cells until it timed out)
    if (n.state.context == Context::t_posture)
      return std::max(dijkstra.distance_any_heading(c.x, c.y) / heuristic_.v_max, heuristic_.special_time);
    // the way there, or the turn to the goal's heading when that takes longer (near the goal,
    // where the distance says nothing: without it the search expands every heading there)
    const double turn = options_.goal_heading_heuristic ? turn_time(c.theta, goal.theta, options_.goal_yaw_tolerance, heuristic_) : 0.0;
    return std::max(dijkstra.distance(c.x, c.y, c.theta) / heuristic_.v_max, turn);
  };
  auto is_goal = [&](const Node& n) {
    if (n.state.context == Context::t_posture) return false;
    const Pose2 c = centre(n);
    return std::hypot(c.x - goal.x, c.y - goal.y) <= tol && std::abs(wrap(c.theta - goal.theta)) <= options_.goal_yaw_tolerance;
  };

  std::vector<Node>& nodes = workspace.nodes;
  StateIndex& index = workspace.index;
  for (Foot f : {Foot::right, Foot::left}) {
    // Side by side the context is `together`; apart it says where the other foot swings from.
    const Context context = context_of_feet(standing.sole(f), standing.sole(other_foot(f)));
    if (context == Context::t_posture && f != standing.stance) continue;   // only the T foot's special action follows
    Node n;
    n.state = {standing.sole(f), f, context, start_z};
    n.grid = on_grid(n.state, tables.cell, tables.step, tables.bins, n.ix, n.iy, n.bin);
    n.g = 0;
    n.h = h_of(n);
    result.start_states.push_back(n.state);
    if (n.grid) index.find_or_insert(key_of(n.ix, n.iy, n.bin, n.state.stance, n.state.context), static_cast<int>(nodes.size()));
    nodes.push_back(n);
  }
  // OPEN holds candidate edges: (f, g through the edge, target node, edge; -1: the node itself
  // with its accepted g - the start states and OPEN u INCONS after re-keying). With lazy
  // collision checks the edge's IHM test (5.5, the costly part) runs when the candidate is taken
  // from OPEN, so the many successors that are generated but never expanded are never tested
  // ("lazy weighted A*", Cohen et al. 2014); every candidate below the target's accepted g stays
  // in OPEN, so an edge that fails leaves the next best one: the search expands the same states
  // in the same order as with eager tests, only fewer IHM tests run.
  MinHeap open{workspace.heap};
  double eps = std::max(1.0, options_.initial_epsilon);
  auto push_node = [&](int i) {
    nodes[i].open = true;
    open.push({nodes[i].g + eps * nodes[i].h, nodes[i].g, i, -1});
  };
  for (int i = 0; i < static_cast<int>(nodes.size()); ++i) push_node(i);
  int best_goal = -1;
  for (int i = 0; i < static_cast<int>(nodes.size()); ++i)
    if (is_goal(nodes[i])) best_goal = i;
  bool timed_out = false;
  const double limit = options_.time_limit;
  Move move;
  SupportCache supports(map, tables.cell, tables.bins);
  // successors of expanded states, reused by the later ARA* iterations (the map does not change)
  std::vector<int>& edge_target = workspace.edge_target;
  std::vector<int>& edge_source = workspace.edge_source;
  std::vector<uint8_t>& edge_action = workspace.edge_action;
  std::vector<uint8_t>& edge_state = workspace.edge_state;   // 0 untested, 1 collision-free, 2 collides
  enum : uint8_t { kUntested = 0, kFree = 1, kCollides = 2 };
  // the full test of edge e (footprints from the cache, then the IHM); sets the target's state
  auto test_edge = [&](int e, FootState& to) {
    const Node& u = nodes[edge_source[e]];
    const GridPose from_grid{u.ix, u.iy, u.bin};
    const bool ok = try_move(tables, map, summary, u.state, u.grid ? &from_grid : nullptr, edge_action[e], move, nullptr, &supports);
    edge_state[e] = ok ? kFree : kCollides;
    if (ok) to = move.to;
    return ok;
  };
  std::vector<int>& edge_pending = workspace.edge_pending;
  std::vector<uint8_t>& edge_held = workspace.edge_held;
  std::vector<int>& held_scratch = workspace.held_scratch;
  // A candidate edge into j with cost g_new: into OPEN when it is the best one so far, else held
  // back on j's list (OPEN stays small; the held-back ones return when the best one collides).
  auto offer = [&](int j, int e, double g_new) {
    Node& s = nodes[j];
    if (g_new >= s.g || !std::isfinite(s.h)) return;
    if (g_new < s.offered) {
      s.offered = g_new;
      open.push({g_new + eps * s.h, g_new, j, e});
    } else if (!edge_held[e]) {   // (a later ARA* iteration may offer the same edge again)
      edge_held[e] = 1;
      edge_pending[e] = s.pending;
      s.pending = e;
    }
  };
  auto release_held = [&](Node& s) {   // empties s's list; returns its first edge
    const int first = s.pending;
    for (int e = first; e >= 0; e = edge_pending[e]) edge_held[e] = 0;
    s.pending = -1;
    return first;
  };
  for (int iteration = 0;; ++iteration) {
    // ImprovePath (Likhachev et al. 2004)
    while (!open.empty()) {
      const auto [f, g_push, i, via] = open.top();
      if (best_goal >= 0 && nodes[best_goal].g <= f) break;
      open.pop();
      if (via < 0) {   // the node itself
        if (!nodes[i].open || g_push != nodes[i].g) continue;   // stale entry
      } else {         // a candidate edge into node i
        if (g_push >= nodes[i].g || edge_state[via] == kCollides) continue;
        FootState to = nodes[i].state;
        if (edge_state[via] == kUntested && !test_edge(via, to)) {
          // the best candidate into i collides: the ones held back compete again
          Node& t = nodes[i];
          if (g_push <= t.offered) {
            t.offered = kInf;
            std::vector<int>& back = held_scratch;
            back.clear();
            for (int e = release_held(t); e >= 0; e = edge_pending[e]) back.push_back(e);
            for (int e : back) offer(i, e, nodes[edge_source[e]].g + actions_[edge_action[e]].duration);
          }
          continue;
        }
        Node& s = nodes[i];   // the edge holds: the target's g improves
        release_held(s);      // the held-back candidates are no better
        s.g = g_push;
        s.parent = edge_source[via];
        s.action = edge_action[via];
        s.state = to;
        if (is_goal(s) && (best_goal < 0 || s.g < nodes[best_goal].g)) best_goal = i;
        if (s.closed_in == iteration) {   // ARA*: improved after its expansion this iteration: INCONS
          s.incons = true;
          continue;
        }
        if (best_goal >= 0 && nodes[best_goal].g <= f) {   // the goal reached: it stays in OPEN for the next iteration
          push_node(i);
          break;
        }
      }
      nodes[i].open = false;
      nodes[i].closed_in = iteration;
      if ((++result.expansions & 31) == 0 && limit > 0 && elapsed() > limit) {
        timed_out = true;
        break;
      }
      const double g = nodes[i].g;
      auto offer_from_here = [&](int j, int e) { offer(j, e, g + actions_[edge_action[e]].duration); };
      if (nodes[i].edges_begin >= 0) {   // expanded in an earlier ARA* iteration: its successors are known
        for (int e = nodes[i].edges_begin; e < nodes[i].edges_begin + nodes[i].edges_count; ++e)
          if (edge_state[e] != kCollides) offer_from_here(edge_target[e], e);
        continue;
      }
      const FootState from = nodes[i].state;
      const GridPose from_grid{nodes[i].ix, nodes[i].iy, nodes[i].bin};
      const bool grid = nodes[i].grid;
      nodes[i].edges_begin = static_cast<int>(edge_target.size());
      const bool lazy = options_.lazy_collision_checks;
      for (int a : actions_.allowed(from.context)) {
        if (!try_move(tables, map, summary, from, grid ? &from_grid : nullptr, a, move, nullptr, &supports, !lazy)) continue;
        const auto [j, inserted] = index.find_or_insert(
            key_of(move.grid.ix, move.grid.iy, move.grid.bin, move.to.stance, move.to.context), static_cast<int>(nodes.size()));
        if (inserted) {
          Node m;
          m.state = move.to;
          m.ix = move.grid.ix, m.iy = move.grid.iy, m.bin = move.grid.bin;
          m.grid = true;
          m.h = h_of(m);
          nodes.push_back(m);
        }
        edge_target.push_back(j);
        edge_source.push_back(i);
        edge_action.push_back(static_cast<uint8_t>(a));
        edge_state.push_back(lazy ? kUntested : kFree);
        edge_pending.push_back(-1);
        edge_held.push_back(0);
        offer_from_here(j, static_cast<int>(edge_target.size()) - 1);
      }
      nodes[i].edges_count = static_cast<int>(edge_target.size()) - nodes[i].edges_begin;
    }
    if (best_goal >= 0 && !timed_out) {
      const double cost = nodes[best_goal].g;
      if (result.solutions.empty() || cost < result.solutions.back().cost - 1e-9 || eps < result.solutions.back().epsilon) {
        if (result.first_solution_s < 0) result.first_solution_s = elapsed(), result.first_solution_expansions = result.expansions;
        result.solutions.push_back({elapsed(), eps, cost, wall()});
      }
      result.epsilon = eps;
    }
    if (timed_out || eps <= 1.0 || open.empty() || options_.stop_after_first) break;
    // next bound; OPEN u INCONS re-keyed, CLOSED emptied (by the iteration counter)
    eps = eps > 2.0 ? eps - 2.0 : eps > 1.5 ? 1.5 : eps > 1.2 ? 1.2 : eps > 1.1 ? 1.1 : 1.0;
    std::vector<Entry>& rekeyed = workspace.rekeyed;
    rekeyed.clear();
    for (int i = 0; i < static_cast<int>(nodes.size()); ++i)
      if (nodes[i].open || nodes[i].incons) {
        nodes[i].open = true;
        nodes[i].incons = false;
        rekeyed.push_back({nodes[i].g + eps * nodes[i].h, nodes[i].g, i, -1});
      }
    // candidate edges still below their target's g (untested or collision-free) stay candidates
    for (const auto& [f_old, g_c, j, e] : workspace.heap)
      if (e >= 0 && g_c < nodes[j].g && edge_state[e] != kCollides) rekeyed.push_back({g_c + eps * nodes[j].h, g_c, j, e});
    workspace.heap.swap(rekeyed);
    open.rebuild();
  }
  if (best_goal < 0) {
    if (timed_out) return finish(PlanStatus::timeout, "no plan within " + std::to_string(limit) + " s");
    return finish(PlanStatus::no_path, "no collision-free footstep sequence to the goal (" + std::to_string(result.expansions) + " states expanded)");
  }
  if (result.solutions.empty()) {   // a goal reached in the interrupted first search: still valid, bound unknown
    result.first_solution_s = elapsed();
    result.solutions.push_back({elapsed(), eps, nodes[best_goal].g, wall()});
    result.epsilon = eps;
  }
  // the path, replayed from the parents (the same deterministic checks)
  std::vector<int> chain;
  for (int i = best_goal; nodes[i].parent >= 0; i = nodes[i].parent) chain.push_back(i);
  FootState from = chain.empty() ? nodes[best_goal].state : nodes[nodes[chain.back()].parent].state;
  for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
    // forward from the start; a state merged from parents at other heights (footprints with no
    // known cell take the height of the stance) replays from the state the search kept
    auto t = expand(tables, map, summary, from, nodes[*it].action, nullptr);
    if (!t) t = expand(tables, map, summary, nodes[nodes[*it].parent].state, nodes[*it].action, nullptr);
    if (!t) return finish(PlanStatus::no_path, "internal error: a transition of the plan does not replay");
    from = t->to;
    result.transitions.push_back(std::move(*t));
  }
  result.cost = nodes[best_goal].g;
  return finish(PlanStatus::found, "");
}

std::optional<std::string> FootstepPlanner::check_plan(const TerrainMap& map, const PlanResult& plan) const {
  if (!plan.ok()) return "there is no plan";
  if (auto bad = validate_terrain(map, {}); !bad.empty()) return "heightmap: " + bad;
  const TerrainIndex summary(map);
  const auto tables_now = tables();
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
    auto t = expand(*tables_now, map, summary, from, expected.action, &why);
    if (!t) return "step " + std::to_string(i) + ": " + why;
    if (std::hypot(t->to.sole.x - expected.to.sole.x, t->to.sole.y - expected.to.sole.y) > 1e-6)
      return "step " + std::to_string(i) + ": the footstep moved";
    if (std::abs(t->to.z - expected.to.z) > 0.01) return "step " + std::to_string(i) + ": the ground under the foot changed height";
    from = t->to;
  }
  return std::nullopt;
}

}  // namespace humanav::footstep_planner
