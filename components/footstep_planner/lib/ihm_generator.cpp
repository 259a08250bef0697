#include <humanav/footstep_planner/ihm_generator.hpp>
#include <humanav/robot/collision.hpp>
#include <humanav/sim/walking_engine.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <stdexcept>

namespace humanav::footstep_planner {
namespace {

using Eigen::Vector3d;
using geometry::Pose3;
constexpr float kInf = std::numeric_limits<float>::infinity();

// ---- surface samples of the collision shapes (link frame) ----

void sample_box(const Vector3d& size, double spacing, std::vector<Vector3d>& out) {
  const Vector3d h = 0.5 * size;
  const int nx = std::max(1, static_cast<int>(std::ceil(size.x() / spacing)));
  const int ny = std::max(1, static_cast<int>(std::ceil(size.y() / spacing)));
  const int nz = std::max(1, static_cast<int>(std::ceil(size.z() / spacing)));
  auto lerp = [](double half, int i, int n) { return -half + 2 * half * i / n; };
  for (int i = 0; i <= nx; ++i)
    for (int j = 0; j <= ny; ++j)
      for (int k = 0; k <= nz; ++k)
        if (i == 0 || i == nx || j == 0 || j == ny || k == 0 || k == nz)
          out.emplace_back(lerp(h.x(), i, nx), lerp(h.y(), j, ny), lerp(h.z(), k, nz));
}

void sample_sphere_part(const Vector3d& centre, double r, double spacing, double z_sign, std::vector<Vector3d>& out) {
  const int n_lat = std::max(2, static_cast<int>(std::ceil(M_PI * r / spacing)));
  for (int i = 0; i <= n_lat; ++i) {
    const double polar = M_PI * i / n_lat;
    const double z = r * std::cos(polar), ring = r * std::sin(polar);
    if (z_sign != 0 && z * z_sign < 0) continue;
    const int n = std::max(1, static_cast<int>(std::ceil(2 * M_PI * ring / spacing)));
    for (int k = 0; k < n; ++k) {
      const double a = 2 * M_PI * k / n;
      out.push_back(centre + Vector3d(ring * std::cos(a), ring * std::sin(a), z));
    }
  }
}

void sample_cylinder(double r, double length, double spacing, bool caps, std::vector<Vector3d>& out) {
  const int nz = std::max(1, static_cast<int>(std::ceil(length / spacing)));
  const int na = std::max(6, static_cast<int>(std::ceil(2 * M_PI * r / spacing)));
  for (int i = 0; i <= nz; ++i)
    for (int k = 0; k < na; ++k) {
      const double a = 2 * M_PI * k / na;
      out.emplace_back(r * std::cos(a), r * std::sin(a), -0.5 * length + length * i / nz);
    }
  if (!caps) return;
  const int nr = std::max(1, static_cast<int>(std::ceil(r / spacing)));
  for (double z : {-0.5 * length, 0.5 * length})
    for (int j = 0; j < nr; ++j) {
      const double rr = r * j / nr;
      const int n = std::max(1, static_cast<int>(std::ceil(2 * M_PI * rr / spacing)));
      for (int k = 0; k < n; ++k) out.emplace_back(rr * std::cos(2 * M_PI * k / n), rr * std::sin(2 * M_PI * k / n), z);
    }
}

std::vector<Vector3d> shape_samples(const robot::Shape& shape, double spacing) {
  std::vector<Vector3d> local;
  switch (shape.kind) {
    case robot::Shape::Kind::box: sample_box(shape.size, spacing, local); break;
    case robot::Shape::Kind::sphere: sample_sphere_part(Vector3d::Zero(), shape.size.x(), spacing, 0, local); break;
    case robot::Shape::Kind::cylinder: sample_cylinder(shape.size.x(), shape.size.y(), spacing, true, local); break;
    case robot::Shape::Kind::capsule:
      sample_cylinder(shape.size.x(), shape.size.y(), spacing, false, local);
      sample_sphere_part(Vector3d(0, 0, 0.5 * shape.size.y()), shape.size.x(), spacing, 1, local);
      sample_sphere_part(Vector3d(0, 0, -0.5 * shape.size.y()), shape.size.x(), spacing, -1, local);
      break;
  }
  for (auto& p : local) p = shape.origin * p;
  return local;
}

// ---- the swept grid of one animated action ----

class SweepGrid {
 public:
  explicit SweepGrid(const IhmGeneratorOptions& o)
      : o_(o),
        nx_(static_cast<int>(std::ceil((o.extent_max_x - o.extent_min_x) / o.resolution))),
        ny_(static_cast<int>(std::ceil((o.extent_max_y - o.extent_min_y) / o.resolution))),
        z_(static_cast<size_t>(nx_) * ny_, kInf) {}

  void add(const Vector3d& p) {
    const int ix = static_cast<int>(std::floor((p.x() - o_.extent_min_x) / o_.resolution));
    const int iy = static_cast<int>(std::floor((p.y() - o_.extent_min_y) / o_.resolution));
    if (ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_) return;
    float& cell = z_[static_cast<size_t>(iy) * nx_ + ix];
    cell = std::min(cell, static_cast<float>(p.z()));
  }

  /// Leaves out the cells under a resting foot (grown by mask_grow).
  void mask_footprint(Foot foot, const Pose2& sole, const EngineLimits& l) {
    for (int iy = 0; iy < ny_; ++iy)
      for (int ix = 0; ix < nx_; ++ix)
        if (l.foot.contains(foot, sole, {centre_x(ix), centre_y(iy)}, o_.mask_grow))
          masked_.push_back(static_cast<size_t>(iy) * nx_ + ix);
  }

  /// Min filter of radius safety_cells over the unmasked cells, then the masked cells dropped.
  std::vector<float> finish() const {
    std::vector<char> is_masked(z_.size(), 0);
    for (size_t i : masked_) is_masked[i] = 1;
    std::vector<float> source = z_;
    for (size_t i = 0; i < z_.size(); ++i)
      if (is_masked[i]) source[i] = kInf;
    std::vector<float> out(z_.size(), kInf);
    const int r = o_.safety_cells;
    for (int iy = 0; iy < ny_; ++iy)
      for (int ix = 0; ix < nx_; ++ix) {
        const size_t i = static_cast<size_t>(iy) * nx_ + ix;
        if (is_masked[i]) continue;
        float best = kInf;
        for (int dy = -r; dy <= r; ++dy)
          for (int dx = -r; dx <= r; ++dx) {
            const int x = ix + dx, y = iy + dy;
            if (x >= 0 && y >= 0 && x < nx_ && y < ny_) best = std::min(best, source[static_cast<size_t>(y) * nx_ + x]);
          }
        out[i] = best;
      }
    return out;
  }

  double centre_x(int ix) const { return o_.extent_min_x + (ix + 0.5) * o_.resolution; }
  double centre_y(int iy) const { return o_.extent_min_y + (iy + 0.5) * o_.resolution; }
  int nx() const { return nx_; }
  int ny() const { return ny_; }

 private:
  const IhmGeneratorOptions& o_;
  int nx_, ny_;
  std::vector<float> z_;
  std::vector<size_t> masked_;
};

InverseHeightmap to_ihm(const SweepGrid& grid, const std::vector<float>& z, double resolution) {
  InverseHeightmap ihm;
  ihm.resolution = resolution;
  for (int iy = 0; iy < grid.ny(); ++iy)
    for (int ix = 0; ix < grid.nx(); ++ix) {
      const float v = z[static_cast<size_t>(iy) * grid.nx() + ix];
      if (std::isfinite(v)) ihm.cells.push_back({static_cast<float>(grid.centre_x(ix)), static_cast<float>(grid.centre_y(iy)), v});
    }
  std::sort(ihm.cells.begin(), ihm.cells.end(), [](const auto& a, const auto& b) { return a.min_z < b.min_z; });
  return ihm;
}

sim::RelativeFootstep engine_step(Foot swing, const Pose2& outward, ActionKind kind, double height = 0) {
  sim::RelativeFootstep s;
  s.swing_foot = swing;
  s.displacement = mirrored_for(swing, outward);
  s.action = kind;
  s.height = height;
  return s;
}

/// A walk to animate: `steps`, of which [first, last) form the action swept; the stance sole at
/// `first` is the IHM's frame. `platform` (optional): a walkable box (x0, y0, x1, y1, z) in the
/// frame of the robot's start.
struct Animation {
  std::vector<sim::RelativeFootstep> steps;
  int first = 0, last = 0;
  std::optional<std::array<double, 5>> platform;
  bool start_on_platform = false;
};

class Animator {
 public:
  Animator(const IhmGeneratorOptions& o, const EngineLimits& limits)
      : o_(o), limits_(limits), nominal_(robot::RobotModel::nao()), exact_(sim::TrueRobot::exact(nominal_)) {
    robot::RobotCollisionModel collision(nominal_);
    for (const auto& body : collision.bodies()) {
      const auto& shape = nominal_.links()[body.link].shapes[body.shape];
      samples_.push_back({body.link, shape_samples(shape, o.point_spacing)});
    }
    params_.slip.enabled = false;
    params_.check_collisions = false;
  }

  /// The swept, masked and filtered grid of an animation (z relative to the stance sole).
  std::vector<float> sweep(const Animation& a, SweepGrid& grid) const {
    sim::Scene scene = floor_scene(a);
    sim::WalkingEngine engine(exact_, scene, params_);
    sim::FootstepCommand command;
    command.id = 1;
    command.steps = a.steps;
    const auto result = engine.command(command);
    if (!result.accepted) throw std::runtime_error("walking engine rejected the IHM animation: " + result.reason);
    int landed = 0;
    Pose3 frame = Pose3::Identity();
    auto start_sweep = [&] {
      frame = engine.sole_pose(engine.stance_foot()).inverse();
      for (Foot f : {Foot::left, Foot::right}) grid.mask_footprint(f, geometry::to_pose2(frame * engine.sole_pose(f)), limits_);
    };
    if (a.first == 0) start_sweep();
    const int64_t dt_ns = static_cast<int64_t>(o_.dt * 1e9);
    for (int tick = 0; tick < 200000 && landed < a.last; ++tick) {
      if (landed >= a.first) rasterise(engine, frame, grid);
      engine.step(dt_ns);
      for (const auto& e : engine.take_events()) {
        if (e.kind == sim::MotionEvent::Kind::fall) throw std::runtime_error("the robot fell in an IHM animation: " + e.text);
        if (e.kind != sim::MotionEvent::Kind::step_done) continue;
        ++landed;
        if (landed == a.first) start_sweep();
        if (landed > a.first && landed <= a.last)
          for (Foot f : {Foot::left, Foot::right}) grid.mask_footprint(f, geometry::to_pose2(frame * engine.sole_pose(f)), limits_);
      }
    }
    if (landed < a.last) throw std::runtime_error("an IHM animation did not finish");
    rasterise(engine, frame, grid);
    return grid.finish();
  }

  /// The standing robot (feet together, right sole as frame).
  std::vector<float> standing(SweepGrid& grid) const {
    Animation a;
    sim::Scene scene = floor_scene(a);
    sim::WalkingEngine engine(exact_, scene, params_);
    const Pose3 frame = engine.sole_pose(Foot::right).inverse();
    for (Foot f : {Foot::left, Foot::right}) grid.mask_footprint(f, geometry::to_pose2(frame * engine.sole_pose(f)), limits_);
    rasterise(engine, frame, grid);
    return grid.finish();
  }

  /// The start soles of the robot (right, left) in the frame of its start.
  std::pair<Pose2, Pose2> start_soles() const {
    Animation a;
    sim::Scene scene = floor_scene(a);
    sim::WalkingEngine engine(exact_, scene, params_);
    return {geometry::to_pose2(engine.sole_pose(Foot::right)), geometry::to_pose2(engine.sole_pose(Foot::left))};
  }

 private:
  sim::Scene floor_scene(const Animation& a) const {
    sim::Scene scene;
    scene.name = "ihm";
    sim::SceneObject floor;
    floor.name = "floor";
    floor.type = sim::SceneObject::Type::plane;
    floor.size = {20, 20, 0};
    floor.walkable = true;
    floor.id = 1;
    scene.objects.push_back(floor);
    if (a.platform) {
      const auto& p = *a.platform;
      sim::SceneObject box;
      box.name = "platform";
      box.type = sim::SceneObject::Type::box;
      box.size = {p[2] - p[0], p[3] - p[1], p[4]};
      box.pose = geometry::to_pose3(Pose2{0.5 * (p[0] + p[2]), 0.5 * (p[1] + p[3]), 0});
      box.walkable = true;
      box.id = 2;
      scene.objects.push_back(box);
    }
    return scene;
  }

  void rasterise(const sim::WalkingEngine& engine, const Pose3& frame, SweepGrid& grid) const {
    const auto poses = engine.link_poses();
    for (const auto& [link, points] : samples_) {
      const Pose3 to_frame = frame * poses[link];
      for (const auto& p : points) grid.add(to_frame * p);
    }
  }

  const IhmGeneratorOptions& o_;
  EngineLimits limits_;
  robot::RobotModel nominal_;
  sim::TrueRobot exact_;
  sim::WalkingParams params_;
  std::vector<std::pair<int, std::vector<Vector3d>>> samples_;
};

/// Where the soles of a macro land, in the start frame (right foot = T foot).
struct MacroFeet {
  Pose2 t_foot, lead, trail;
};
MacroFeet macro_feet(const Pose2& right_start, const Pose2& left_start, const Action& t, const Action& m) {
  MacroFeet f;
  f.t_foot = geometry::compose(left_start, mirrored_for(Foot::right, t.step));
  f.lead = geometry::compose(f.t_foot, mirrored_for(Foot::left, m.lead));
  f.trail = geometry::compose(f.lead, mirrored_for(Foot::right, m.trail));
  (void)right_start;
  return f;
}

/// Axis-aligned bounds (x0, y0, x1, y1) of footprints grown by `grow`.
std::array<double, 4> bounds_of(const std::vector<std::pair<Foot, Pose2>>& soles, const EngineLimits& l, double grow) {
  std::array<double, 4> b{1e9, 1e9, -1e9, -1e9};
  for (const auto& [foot, sole] : soles)
    for (const Eigen::Vector2d& p : robot::footprint_corners(l.foot, foot, sole, grow))
      b = {std::min(b[0], p.x()), std::min(b[1], p.y()), std::max(b[2], p.x()), std::max(b[3], p.y())};
  return b;
}

}  // namespace

IhmSet generate_ihms(const ActionSet& full, const IhmGeneratorOptions& o,
                     const std::function<void(const std::string&)>& progress) {
  const EngineLimits limits;
  Animator animator(o, limits);
  IhmSet set;
  auto grid_min = [](std::vector<float>& acc, const std::vector<float>& z) {
    if (acc.empty()) acc = z;
    else
      for (size_t i = 0; i < acc.size(); ++i) acc[i] = std::min(acc[i], z[i]);
  };
  {
    SweepGrid grid(o);
    const auto z = animator.standing(grid);
    set.set_standing(to_ihm(grid, z, o.resolution));
  }
  const auto close = engine_step(Foot::right, {0, kStandingSeparation, 0}, ActionKind::planar);   // feet together after the action
  for (const auto& a : full.actions()) {
    if (a.kind != ActionKind::planar && a.kind != ActionKind::t_step) continue;
    for (Context c : {Context::together, Context::forward, Context::backward}) {
      std::vector<float> acc;
      SweepGrid shape(o);
      // Where the previous step left the swing foot: standing, a planar step, or a special
      // action's trail (which lands from the lead as a planar step would).
      std::vector<std::optional<Pose2>> predecessors;
      if (c == Context::together) predecessors.push_back(std::nullopt);
      for (const auto& p : full.actions()) {
        if (p.kind == ActionKind::t_step || ActionSet::context_after(p) != c) continue;
        const Pose2 landed = p.kind == ActionKind::planar ? p.step : p.trail;
        const bool known = std::any_of(predecessors.begin(), predecessors.end(), [&](const auto& q) {
          return q && q->x == landed.x && q->y == landed.y && q->theta == landed.theta;
        });
        if (!known) predecessors.push_back(landed);
      }
      for (const auto& p : predecessors) {
        Animation anim;
        if (p) anim.steps.push_back(engine_step(Foot::right, *p, ActionKind::planar));
        anim.first = static_cast<int>(anim.steps.size());
        anim.steps.push_back(engine_step(Foot::left, a.step, a.kind));
        anim.last = static_cast<int>(anim.steps.size());
        if (a.kind == ActionKind::planar) anim.steps.push_back(close);
        SweepGrid grid(o);
        grid_min(acc, animator.sweep(anim, grid));
      }
      set.insert({a.index, c, 0}, to_ihm(shape, acc, o.resolution));
      if (progress) progress(a.name + " after " + context_name(c) + ": " + std::to_string(predecessors.size()) + " predecessors");
    }
  }
  const auto t_index = full.t_step_index();
  if (!t_index) return set;
  const Action& t = full[*t_index];
  const auto [right_start, left_start] = animator.start_soles();
  for (const auto& m : full.actions()) {
    if (!is_macro(m.kind)) continue;
    const int bins_first = m.kind == ActionKind::down ? 1 : 0;
    const int bins_last = m.kind == ActionKind::onto ? height_bin(m.kind, m.dz_max)
                          : m.kind == ActionKind::down ? height_bin(m.kind, m.dz_min) : 0;
    for (int bin = bins_first; bin <= bins_last; ++bin) {
      const double h = bin_height(m.kind, bin, full.actions()[0].dz_max);
      const MacroFeet feet = macro_feet(right_start, left_start, t, m);
      Animation anim;
      anim.steps.push_back(engine_step(Foot::right, t.step, ActionKind::t_step));
      anim.first = 1;
      anim.steps.push_back(engine_step(Foot::left, m.lead, m.kind, h));
      anim.steps.push_back(engine_step(Foot::right, m.trail, m.kind, 0));
      anim.last = 3;
      anim.steps.push_back(engine_step(Foot::left, {0, kStandingSeparation, 0}, ActionKind::planar));
      if (m.kind == ActionKind::onto) {
        const auto b = bounds_of({{Foot::left, feet.lead}, {Foot::right, feet.trail}}, limits, 0.015);
        anim.platform = std::array<double, 5>{b[0], b[1], b[2], b[3], h};
      } else if (m.kind == ActionKind::down) {
        const auto b = bounds_of({{Foot::right, right_start}, {Foot::left, left_start}, {Foot::right, feet.t_foot}}, limits, 0.015);
        anim.platform = std::array<double, 5>{b[0], b[1], b[2], b[3], -h};
      }
      SweepGrid grid(o);
      const auto z = animator.sweep(anim, grid);
      set.insert({m.index, Context::t_posture, bin}, to_ihm(grid, z, o.resolution));
      if (progress) progress(m.name + " height " + std::to_string(h));
    }
  }
  set.set_motion(motion_fingerprint(o));
  return set;
}

std::string default_ihm_cache_path() {
  if (const char* p = std::getenv("HUMANAV_IHM_CACHE")) return p;
  if (const char* src = std::getenv("HUMANAV_SOURCE_DIR")) return std::string(src) + "/bench-results/cache/ihm_v3.bin";
  return {};
}

uint64_t motion_fingerprint(const IhmGeneratorOptions& o) {
  uint64_t h = 1469598103934665603ull;   // FNV-1a over rounded numbers
  auto mix = [&h](double v, double unit) {
    const auto q = static_cast<int64_t>(std::llround(v / unit));
    for (int b = 0; b < 8; ++b) h = (h ^ static_cast<uint64_t>((q >> (8 * b)) & 0xff)) * 1099511628211ull;
  };
  for (double v : {o.resolution, o.dt, o.point_spacing, o.mask_grow, o.extent_min_x, o.extent_max_x, o.extent_min_y, o.extent_max_y})
    mix(v, 1e-6);
  mix(o.safety_cells, 1);
  // the body that sweeps: every collision shape of the robot model (a changed URDF box changes the IHMs)
  const robot::RobotModel model = robot::RobotModel::nao();
  for (const robot::Link& link : model.links())
    for (const robot::Shape& shape : link.shapes) {
      mix(static_cast<double>(shape.kind), 1);
      for (int i = 0; i < 3; ++i) mix(shape.size[i], 1e-6), mix(shape.origin.translation()[i], 1e-6);
      for (int i = 0; i < 9; ++i) mix(shape.origin.linear()(i / 3, i % 3), 1e-6);
    }
  const EngineLimits limits;   // the footprint masks the resting feet
  for (double v : {limits.foot.length, limits.foot.width, limits.foot.center_x, limits.foot.outward_y}) mix(v, 1e-6);
  const sim::GaitParams gait = sim::WalkingParams{}.gait;
  const sim::GaitState standing = sim::standing_state(Foot::right, gait);
  const ActionSet actions = ActionSet::nao();
  for (const Action& a : actions.actions()) {
    for (double v : {a.trail.x, a.trail.y, a.trail.theta}) mix(v, 1e-6);   // where special actions leave the feet
    const bool special = a.kind != ActionKind::planar && a.kind != ActionKind::t_step;
    const auto phase = sim::plan_step(standing, engine_step(Foot::left, special ? a.lead : a.step, a.kind, a.dz_max), true, true, gait);
    for (int k = 0; k <= 15; ++k) {
      const auto sample = sim::sample_phase(phase, phase.duration * k / 15.0, gait);
      for (const Pose3* pose : {&sample.swing, &sample.torso}) {
        for (int i = 0; i < 3; ++i) mix(pose->translation()[i], 1e-4);
        for (int i = 0; i < 9; ++i) mix(pose->linear()(i / 3, i % 3), 1e-4);
      }
    }
  }
  return h;
}

IhmSet load_or_generate_ihms(const std::string& cache_path, std::string* note, const IhmGeneratorOptions& options) {
  IhmSet set;
  std::string why;
  const uint64_t motion = motion_fingerprint(options);
  if (!cache_path.empty() && set.load(cache_path, why)) {
    if (set.motion() == motion) {
      if (note) *note = "inverse heightmaps loaded from " + cache_path;
      return set;
    }
    why = cache_path + " was animated from another walking motion";
  }
  set = generate_ihms(ActionSet::nao(), options);
  if (cache_path.empty()) {
    if (note) *note = "inverse heightmaps generated (no cache)";
    return set;
  }
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(cache_path).parent_path(), ec);
  const bool saved = set.save(cache_path);
  if (note) *note = "inverse heightmaps generated (" + why + "); " + (saved ? "cached in " : "could not write ") + cache_path;
  return set;
}

}  // namespace humanav::footstep_planner
