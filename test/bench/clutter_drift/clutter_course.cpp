#include "clutter_course.hpp"

#include <humanav/heightmap/heightmap_builder.hpp>
#include <humanav/process/cpu_time.hpp>
#include <humanav/msg/cloud.hpp>
#include <humanav/msg/pcl.hpp>
#include <humanav/sim/simulator.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <optional>
#include <stdexcept>

namespace humanav::bench {
namespace {

using geometry::Pose2;
using sim::Foot;
using sim::FootstepAction;

constexpr double kCentreY = 1.0;           // the course's centre line (clutter_course.yaml)
constexpr double kBarNear = 1.18, kBarFar = 1.22;   // the bar's faces (clutter_course.yaml)
constexpr double kHalfStance = 0.0475;     // feet 9.5 cm apart (nao.md)
constexpr double kMaxStep = 0.075;         // planar step length (nao.md: 8 cm; margin for the slip's turn)
constexpr double kSlipBack = 0.012;        // a landing foot slides back ~1.5 cm (docs/walking.md): aim beyond
constexpr double kArrived = 0.015;         // both feet this close to the goal: arrived
constexpr int64_t kTick = 10'000'000;

struct CourseFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Course {
 public:
  explicit Course(const ClutterDriftOptions& o)
      : options_(o),
        sim_(sim_options(o)),
        depth_(sim_.nominal_model(), o.depth),
        views_(sim_.nominal_model(), o.depth.views),
        plain_(plain_options(o.depth.aligner)),
        heightmap_(sim_.nominal_model(), heightmap_options(o)),
        odom_in_world_(sim_.walking().sole_pose(sim_.walking().stance_foot())) {   // FK odometry starts at the stance sole
    last_midpoint_ = midpoint();
    // The robot is calibrated (thesis ch. 2; robot/calibration in the running system): FK of the
    // camera uses the true joint offsets. The FK odometry stays the sim's (nominal model).
    const robot::CalibratedRobot calibrated(sim_.nominal_model(), sim_.true_calibration());
    views_.set_robot(calibrated);
  }

  ClutterDriftResult run() {
    try {
      look(0.0, 0.5);
      capture();
      walk_to(1.045);                                      // right toes 3.5 cm before the bar (x 1.18 .. 1.22)
      cross(FootstepAction::over, 0.0, 1.22 + 0.075);      // heels 1.5 cm beyond it
      walk_to(2.0 - 0.135);                                // the first step's riser at x 2.0
      cross(FootstepAction::onto, 0.05, 2.0 + 0.115);
      walk_to(2.3 - 0.135);                                // the second riser
      cross(FootstepAction::onto, 0.05, 2.3 + 0.115);
      walk_to(3.4 - 0.17);                                 // along the landing to the first edge down
      cross(FootstepAction::down, -0.05, 3.4 + 0.07);
      walk_to(3.7 - 0.17);
      cross(FootstepAction::down, -0.05, 3.7 + 0.07);
      walk_to(4.05);                                       // short of the passage at x 4.4
    } catch (const CourseFailure& e) {
      result_.error = e.what();
    }
    result_.heightmap = heightmap_.filter().grid();
    result_.heightmap_error = heightmap_error(result_.heightmap);
    result_.collisions = sim_.walking().counters().world_collisions;
    result_.falls = sim_.walking().counters().falls;
    return std::move(result_);
  }

 private:
  static sim::SimulatorOptions sim_options(const ClutterDriftOptions& o) {
    sim::SimulatorOptions s;
    s.scene = o.world;
    s.seed = o.seed;
    s.render_top_camera = false;
    s.render_labels = false;
    return s;
  }
  static depth_odometry::AlignerOptions plain_options(depth_odometry::AlignerOptions a) {
    a.remove_ground = false;   // "plain PCL GICP on the raw clouds"
    a.voxel_size = 0;
    a.max_points = 0;
    a.min_points = static_cast<size_t>(a.k_correspondences);
    a.min_overlap = 0;
    a.max_inlier_rms = 1.0;
    return a;
  }
  static heightmap::HeightmapOptions heightmap_options(const ClutterDriftOptions& o) {
    heightmap::HeightmapOptions h;
    h.filter.resolution = o.heightmap_resolution;
    if (!o.free_space) h.filter.free_space_band = 0;
    h.views = o.depth.views;
    return h;
  }

  HeightmapError heightmap_error(const grid::HeightGrid& g) {
    // The true top surface per cell, rasterised once with a 2 cm margin for the flatness test.
    const auto& world = sim_.walking().world();
    const int k = std::max(1, static_cast<int>(std::lround(0.02 / g.resolution))), wide = g.width + 2 * k;
    std::vector<double> truth(static_cast<size_t>(wide) * static_cast<size_t>(g.height + 2 * k));
    for (int iy = -k; iy < g.height + k; ++iy)
      for (int ix = -k; ix < g.width + k; ++ix) {
        const Eigen::Vector3d p = odom_in_world_ * Eigen::Vector3d(g.center_x(ix), g.center_y(iy), 0);
        truth[static_cast<size_t>(iy + k) * wide + (ix + k)] =
            std::max(0.0, world.top_height(p.x(), p.y()).value_or(0.0)) - odom_in_world_.translation().z();
      }
    const auto true_at = [&](int ix, int iy) { return truth[static_cast<size_t>(iy + k) * wide + (ix + k)]; };
    std::vector<double> all, floor;
    std::map<int, std::vector<double>> along;   // verbose: floor errors per 0.25 m of x
    std::map<int, std::pair<double, double>> bar_rows;   // per 1 cm strip of world y: the bar's first and last x
    size_t too_high = 0;
    for (int iy = 0; iy < g.height; ++iy)
      for (int ix = 0; ix < g.width; ++ix) {
        const float h = g.heights[g.index(ix, iy)];
        if (std::isnan(h)) continue;
        const double t = true_at(ix, iy), e = 1e3 * (h - t);
        all.push_back(std::abs(e));
        if (e > 20) ++too_high;
        const Eigen::Vector3d w = odom_in_world_ * Eigen::Vector3d(g.center_x(ix), g.center_y(iy), h);
        if (w.x() > kBarNear - 0.13 && w.x() < kBarFar + 0.13 && w.y() > kCentreY - 0.5 && w.y() < kCentreY + 0.5 && w.z() > 0.03) {
          const auto it = bar_rows.try_emplace(static_cast<int>(std::floor(w.y() * 100)), w.x(), w.x()).first;
          it->second = {std::min(it->second.first, w.x()), std::max(it->second.second, w.x())};
        }
        bool flat = true;
        for (auto [dx, dy] : {std::pair{k, 0}, {-k, 0}, {0, k}, {0, -k}}) flat = flat && std::abs(true_at(ix + dx, iy + dy) - t) < 1e-3;
        if (flat) floor.push_back(e);
        if (flat && verbose_) along[static_cast<int>(std::floor(g.center_x(ix) * 4))].push_back(e);
      }
    for (auto& [bin, errors] : along) std::fprintf(stderr, "floor x %.2f: median %.1f mm (%zu cells)\n", 0.25 * bin, quantile(errors, 0.5), errors.size());
    HeightmapError r;
    r.cells = all.size();
    r.floor_cells = floor.size();
    if (all.empty()) return r;
    r.median_abs_mm = quantile(all, 0.5);
    r.too_high_pct = 100.0 * static_cast<double>(too_high) / static_cast<double>(all.size());
    std::vector<double> widths;
    for (const auto& [row, x] : bar_rows) widths.push_back(1e3 * (x.second - x.first + g.resolution));
    if (!widths.empty()) r.bar_width_mm = quantile(widths, 0.5);
    r.p95_abs_mm = quantile(all, 0.95);
    if (floor.empty()) return r;
    r.floor_median_mm = quantile(floor, 0.5);
    for (auto& e : floor) e = std::abs(e);
    r.floor_median_abs_mm = quantile(floor, 0.5);
    r.floor_p95_abs_mm = quantile(floor, 0.95);
    return r;
  }
  static double quantile(std::vector<double> v, double q) {
    const auto k = v.begin() + static_cast<std::ptrdiff_t>(q * static_cast<double>(v.size() - 1));
    std::nth_element(v.begin(), k, v.end());
    return *k;
  }

  Eigen::Vector2d midpoint() {
    return 0.5 * (sim_.walking().sole_pose(Foot::left).translation().head<2>() +
                  sim_.walking().sole_pose(Foot::right).translation().head<2>());
  }
  Pose2 sole(Foot f) { return geometry::to_pose2(sim_.walking().sole_pose(f)); }

  // ---- the simulation loop: every output goes to the estimators ----
  void tick() {
    const auto& out = sim_.step();
    if (out.joints) views_.add_joints(out.joints->stamp_ns, out.joints->positions);
    if (out.odometry) views_.add_odometry(out.odometry->stamp_ns, out.odometry->torso, out.odometry->stance_sole);
    if (out.status) views_.add_walk_status(sim_.now_ns(), out.status->state == sim::WalkState::walking);
    if (out.rgbd) on_cloud(*out.rgbd);
    if (sim_.walking().fallen()) throw CourseFailure("the robot fell: " + sim_.walking().status().reason);
  }
  void run_for(double seconds) {
    for (int64_t t = 0; t < static_cast<int64_t>(seconds * 1e9); t += kTick) tick();
  }
  void run_until_still(double limit_s) {
    for (int64_t t = 0; sim_.walking().walking() || sim_.walking().status().state == sim::WalkState::moving_joints; t += kTick) {
      if (t > static_cast<int64_t>(limit_s * 1e9)) throw CourseFailure("motion did not finish within " + std::to_string(limit_s) + " s");
      tick();
    }
    for (int i = 0; i < 3; ++i) tick();
  }

  void on_cloud(const sim::RgbdFrame& f) {
    msg::Owned<humanav_msg_PointCloud> m;
    msg::to_cloud_msg(f.points, cv::Mat(), *m);
    const auto cloud = msg::to_pcl(*m);
    auto r = views_.add_cloud(f.stamp_ns, "RgbdCamera_optical", *cloud);
    if (!r.error.empty()) throw CourseFailure("cloud refused: " + r.error);
    if (verbose_ && r.not_used != last_not_used_) std::fprintf(stderr, "%.2f s: %s\n", 1e-9 * f.stamp_ns, r.not_used.c_str());
    last_not_used_ = r.not_used;
    if (r.combined) on_combined(*r.combined);
  }

  void on_combined(const depth_odometry::CombinedCloud& c) {
    const auto step = depth_.process(c);
    if (const char* dump = std::getenv("HUMANAV_BENCH_DUMP")) {   // debugging: the clouds GICP saw
      const auto prepared = depth_odometry::Aligner(options_.depth.aligner).prepare(*c.points, c.stance_sole_in_odom.translation().z());
      FILE* f = std::fopen((std::string(dump) + "/stop_" + std::to_string(result_.stops.size()) + ".xyz").c_str(), "w");
      for (const auto& p : *prepared.points) std::fprintf(f, "%.4f %.4f %.4f\n", p.x, p.y, p.z);
      std::fclose(f);
      f = std::fopen((std::string(dump) + "/stop_" + std::to_string(result_.stops.size()) + "_raw.xyz").c_str(), "w");
      for (size_t i = 0; i < c.points->size(); i += 7) std::fprintf(f, "%.4f %.4f %.4f\n", (*c.points)[i].x, (*c.points)[i].y, (*c.points)[i].z);
      std::fclose(f);
    }
    Stop s;
    s.stamp_ns = c.stamp_ns;
    const Eigen::Vector2d mid = midpoint();
    walked_ += (mid - last_midpoint_).norm();
    last_midpoint_ = mid;
    s.walked = walked_;
    const geometry::Pose3 truth = sim_.walking().torso_pose();
    if (!first_) first_ = {truth, step.odometry, step.estimate};
    s.truth = first_->truth.inverse() * truth;
    s.odometry = first_->odometry.inverse() * step.odometry;
    s.estimate = first_->estimate.inverse() * step.estimate;
    const double true_sole_z = sim_.walking().sole_pose(sim_.walking().stance_foot()).translation().z() - odom_in_world_.translation().z();
    s.sole_z_error = step.stance_sole.translation().z() - true_sole_z;
    s.odometry_sole_z_error = c.stance_sole_in_odom.translation().z() - true_sole_z;
    s.aligned = step.aligned;
    s.same_place = step.same_place;
    s.fallback = step.fallback;
    s.prepare_s = step.prepare_seconds;
    s.gicp_s = step.alignment.seconds + step.other_alignment_seconds;
    s.edges_s = step.edges.seconds;
    s.gicp_iterations = step.alignment.iterations;
    s.alignment_s = s.prepare_s + s.gicp_s + s.edges_s;
    s.edge_refined = !step.edge_refinement.isZero();
    s.retried = step.aligned && step.alignment.retried;
    s.reanchored = step.reanchored;
    s.points = step.points;
    s.aligned_points = step.aligned_points;
    s.heightmap_ms = 1e3 * heightmap_.insert(c, step.correction).insert.seconds;
    if (options_.plain_gicp) s.plain_alignment_s = plain_alignment(c);
    result_.stops.push_back(s);
  }

  double plain_alignment(const depth_odometry::CombinedCloud& c) {
    const double t0 = process::thread_cpu_seconds();
    auto raw = plain_.prepare(*c.points, 0.0);
    double seconds = 0;
    if (previous_raw_) {
      plain_.align(raw, *previous_raw_, geometry::Pose3::Identity(), c.torso_in_odom.translation());
      seconds = process::thread_cpu_seconds() - t0;
    }
    previous_raw_ = std::move(raw);
    return seconds;
  }

  // ---- motions ----
  void look(double yaw, double seconds) { look(yaw, options_.views.head_pitch, seconds); }
  void look(double yaw, double pitch, double seconds) {
    sim::JointTrajectory t;
    t.id = ++command_id_;
    t.joint_names = {"HeadYaw", "HeadPitch"};
    t.points = {{{yaw, pitch}, static_cast<int64_t>(seconds * 1e9)}};
    if (auto r = sim_.command(t); !r.accepted) throw CourseFailure("head trajectory rejected: " + r.reason);
    run_until_still(seconds + 2);
  }

  /// Thesis 5.5: the navigator's stop (navigator::look_motions): wait, look left, look right
  /// (then right and left again at a second pitch), look ahead again, each motion held.
  void capture() {
    const auto& o = options_.views;
    // The feet's heading, as the navigator's (FootstepExecutor::start_looking).
    const double heading = navigator::Feet{sole(Foot::left), sole(Foot::right)}.centre().theta;
    const auto motions = navigator::look_motions(o, 0.0, schedule_.next(false, heading));
    run_for(o.settle_s);
    for (size_t i = 0; i < motions.size(); ++i) {
      look(motions[i].yaw, motions[i].pitch, motions[i].seconds);
      if (i + 1 < motions.size()) run_for(o.hold_s);
    }
  }

  /// The target on the course line, clipped to the planar step limits (docs/walking.md) relative
  /// to where the stance foot really is (it slips).
  static Pose2 reachable(Foot swing, const Pose2& stance, const Pose2& target) {
    Pose2 rel = geometry::relative(stance, target);
    const double side = swing == Foot::left ? 1 : -1;
    rel.x = std::clamp(rel.x, -0.035, kMaxStep);
    rel.y = side * std::clamp(side * rel.y, 0.092, 0.155);
    rel.theta = std::clamp(rel.theta, -0.3, 0.3);
    return geometry::compose(stance, rel);
  }

  static sim::RelativeFootstep step_between(Foot swing, const Pose2& stance, const Pose2& target, FootstepAction a,
                                            double height = 0) {
    return {swing, geometry::relative(stance, target), a, height};
  }

  void execute(std::vector<sim::RelativeFootstep> steps) {
    sim::FootstepCommand c;
    c.id = ++command_id_;
    c.steps = std::move(steps);
    if (auto r = sim_.command(c); !r.accepted) throw CourseFailure("footsteps rejected: " + r.reason);
    run_until_still(60);
  }

  Pose2 on_line(Foot f, double x) const { return {x, kCentreY + (f == Foot::left ? kHalfStance : -kHalfStance), 0}; }

  /// Pairs of planar steps (the rear foot first) until both feet stand at x; a stop after each pair.
  void walk_to(double x) {
    for (int pairs = 0; pairs < 40; ++pairs) {
      const Pose2 l = sole(Foot::left), r = sole(Foot::right);
      if (std::abs(l.x - x) < kArrived && std::abs(r.x - x) < kArrived) return;
      const Foot first = l.x <= r.x ? Foot::left : Foot::right, second = sim::other_foot(first);
      const Pose2 stance = first == Foot::left ? r : l;
      const double aim = x + kSlipBack;
      const Pose2 a = reachable(first, stance, on_line(first, std::min(stance.x + kMaxStep, aim)));
      const Pose2 b = reachable(second, a, on_line(second, std::min(a.x + kMaxStep, aim)));
      if (verbose_)
        std::fprintf(stderr, "walk_to %.3f: left (%.3f %.3f %.2f) right (%.3f %.3f %.2f) -> %s (%.3f %.3f) then (%.3f %.3f)\n", x, l.x, l.y,
                     l.theta, r.x, r.y, r.theta, sim::foot_name(first), a.x, a.y, b.x, b.y);
      execute({step_between(first, stance, a, FootstepAction::planar), step_between(second, a, b, FootstepAction::planar)});
      capture();
    }
    throw CourseFailure("walk_to(" + std::to_string(x) + ") did not arrive");
  }

  /// T-step of the left foot, the right foot crosses to x (over / onto / down), the left follows
  /// (docs/walking.md "Step-over and step-onto/down"); then a stop.
  void cross(FootstepAction action, double height, double x) {
    const Pose2 right0 = sole(Foot::right);
    const Pose2 left_t = geometry::compose(right0, Pose2{0.05, 0.11, M_PI / 2});
    const Pose2 right1 = on_line(Foot::right, x), left1 = geometry::compose(right1, Pose2{0, 2 * kHalfStance, 0});
    execute({step_between(Foot::left, right0, left_t, FootstepAction::t_step),
             step_between(Foot::right, left_t, right1, action, height), step_between(Foot::left, right1, left1, action, 0.0)});
    capture();
  }

  struct First {
    geometry::Pose3 truth, odometry, estimate;
  };

  ClutterDriftOptions options_;
  sim::Simulator sim_;
  depth_odometry::DepthOdometry depth_;
  depth_odometry::ViewCollector views_;
  depth_odometry::Aligner plain_;
  heightmap::HeightmapBuilder heightmap_;
  geometry::Pose3 odom_in_world_;
  std::optional<depth_odometry::PreparedCloud> previous_raw_;
  std::optional<First> first_;
  ClutterDriftResult result_;
  Eigen::Vector2d last_midpoint_;
  double walked_ = 0;
  uint32_t command_id_ = 0;
  navigator::ViewSchedule schedule_{options_.views};
  bool verbose_ = std::getenv("HUMANAV_BENCH_VERBOSE") != nullptr;
  std::string last_not_used_;
};

}  // namespace

ClutterDriftResult run_clutter_drift(const ClutterDriftOptions& options) { return Course(options).run(); }

double xy_error(const Stop& s, const geometry::Pose3& estimate) {
  return (s.truth.translation().head<2>() - estimate.translation().head<2>()).norm();
}

double yaw_error(const Stop& s, const geometry::Pose3& estimate) {
  return std::abs(geometry::normalize_angle(geometry::yaw_of(s.truth) - geometry::yaw_of(estimate)));
}

}  // namespace humanav::bench
