// footstep_planner: 3D footstep plans among clutter (thesis 5.3-5.4) on the heightmap.
// In:  map/heightmap (latched), plan/footstep_goal, the robot pose (localization/pose or
//      depth_odometry/pose, parameter pose_source; with depth_odometry also odometry, which
//      carries the corrected stance sole forward: plans start from the stance sole, the other
//      foot beside it).
// Out: plan/footsteps for the current goal: a plan when the goal comes, and, when a heightmap
//      update invalidates the current plan (thesis 5.5: only when affected), a new one
//      (on_invalid_plan: replan) or an empty plan that tells the executor to ask again from
//      where its feet are (on_invalid_plan: report; the navigator's footstep mode).
//      A failure (bad goal, start in collision, no path) publishes an empty plan with epsilon 0
//      (a found plan has epsilon >= 1; found and empty: the start is within the goal), logs the reason
//      and reports it in the component's health; the planner stays available.
#include <humanav/footstep_planner/ihm_generator.hpp>
#include <humanav/footstep_planner/planner.hpp>
#include <humanav/footstep_planner/problem_dump.hpp>
#include <humanav/footstep_planner/start_pose.hpp>
#include <humanav/msg/eigen.hpp>
#include <humanav/msg/footstep.hpp>
#include <humanav/msg/heightmap.hpp>
#include <humanav/msg/plan.hpp>
#include <humanav/robot/map_pose.hpp>
#include <humanav/runtime/component.hpp>
#include <humanav/topics.hpp>

#include <cmath>
#include <memory>
#include <optional>

namespace {

using humanav::runtime::Component;
namespace dds = humanav::dds;
namespace msg = humanav::msg;
namespace fsp = humanav::footstep_planner;
namespace topics = humanav::topics;
using humanav::geometry::Pose2;
using humanav::robot::Foot;
namespace robot = humanav::robot;

/// Where the first swing of a start state comes from, for the log.
const char* swing_from(fsp::Context c) {
  switch (c) {
    case fsp::Context::forward: return "from behind";
    case fsp::Context::backward: return "from ahead of";
    case fsp::Context::together: return "from beside";
    case fsp::Context::t_posture: return "out of the T beside";
  }
  return "?";
}

fsp::PlannerOptions read_options(humanav::runtime::Params& p) {
  fsp::PlannerOptions o;
  o.time_limit = p.get_in_range("time_limit", 2.0, 0.05, 60.0, "s per plan (ARA* improves until then)");
  o.initial_epsilon = p.get_in_range("initial_epsilon", o.initial_epsilon, 1.0, 100.0, "ARA* first bound (thesis: 8)");
  const auto h = p.get_choice("heuristic", "dijkstra", {"dijkstra", "euclid"}, "thesis 5.3.4");
  o.heuristic = h == "euclid" ? fsp::HeuristicKind::euclidean : fsp::HeuristicKind::dijkstra;
  o.body_aware_heuristic = p.get("body_aware_heuristic", o.body_aware_heuristic,
                                 "Dijkstra over (cell, heading) where the body fits: finds a narrow passage's sideways way (~0.2 s more per plan)");
  o.flatness = p.get_in_range("flatness", o.flatness, 0.001, 0.05, "m of relief a footprint may have");
  o.footprint_grow = p.get_in_range("footprint_margin", o.footprint_grow, 0.0, 0.03,
                                    "m around each sole that must be as flat as under it: the clearance a landing keeps from a bar or riser");
  o.planar_toe_heel_grow = p.get_in_range("planar_toe_heel_margin", o.planar_toe_heel_grow, 0.0, 0.05,
                                          "m: footprint_margin beyond the toe and heel of a planar step (the slip of a landing)");
  o.special_footprint_grow = p.get_in_range("special_footprint_margin", o.special_footprint_grow, 0.0, 0.03,
                                            "m: footprint_margin for the lead and trail of a step-over");
  o.height_change_footprint_grow = p.get_in_range("height_change_footprint_margin", o.height_change_footprint_grow, 0.0, 0.05,
                                                  "m: footprint_margin for the lead and trail of a step-onto / step-down");
  o.min_known_share = p.get_in_range("min_known_share", o.min_known_share, 0.0, 1.0,
                                     "a footprint with fewer known cells than this share is judged as unknown (free, level)");
  o.height_change_min_known_share = p.get_in_range("height_change_min_known_share", o.height_change_min_known_share, 0.0, 1.0,
                                                   "share of a step-onto / step-down footprint the map must know (0: off)");
  return o;
}

struct FootstepNode {
  explicit FootstepNode(Component& c)
      : component(c),
        pose_source(c.params().get_choice("pose_source", "localization", {"localization", "depth_odometry"},
                                          "which pose estimate the plans start from")),
        options(read_options(c.params())),
        ihm_cache(c.params().get("ihm_cache", fsp::default_ihm_cache_path(), "IHM cache file (empty: none)")),
        max_start_shift(c.params().get_in_range("max_start_shift", 0.03, 0.0, 0.1,
                                                "m a refused stance may move to where the map lets the robot stand (the pose error)")),
        median_radius(c.params().get_in_range("median_radius", 2, 0, 5,
                                              "cells: the heightmap is median-filtered over (2r+1)^2 before planning (0: off)")),
        failure_dump_dir(c.params().get("failure_dump_dir", std::string(),
                                        "directory a failed plan's map and problem are written to (empty: off)")),
        replan_when_invalid(c.params().get_choice("on_invalid_plan", "replan", {"replan", "report"},
                                                  "a heightmap update invalidates the plan: plan again, or publish an empty plan") == "replan"),
        heightmap(c.participant(), topics::map_heightmap),
        goal_in(c.participant(), topics::plan_footstep_goal),
        plan_out(c.participant(), topics::plan_footsteps) {
    std::string note;
    ihms = fsp::load_or_generate_ihms(ihm_cache, &note);
    c.log().info("{}", note);
    fsp::ActionSet::Options actions;
    // The controller takes |height| <= 5 mm as level (sim::ControllerLimits::height_tolerance:
    // map noise); a heightmap built on the robot is that noisy behind edges.
    actions.level_tolerance = level_tolerance =
        c.params().get_in_range("level_tolerance", fsp::kCameraMapLevelTolerance, 0.0, 0.02, "m of height difference a level step accepts");
    planner = std::make_unique<fsp::FootstepPlanner>(fsp::ActionSet::nao(actions), ihms, options);
    // Hysteresis: a plan found on one map is kept unless a newer map makes one of its footprints
    // check_tolerance less flat than the planner allows. Each map update moves a footprint's relief by a millimetre or two
    // of noise, and without it plans on the steps were invalidated at 8.1-9.3 mm against the 8 mm
    // limit, stop after stop. The body (IHM) check is not relaxed.
    const double check_tolerance = c.params().get_in_range("check_tolerance", 0.002, 0.0, 0.01,
                                                           "m a kept plan's footprints may exceed the flatness limit on a newer map");
    fsp::PlannerOptions check_options = options;
    check_options.flatness += check_tolerance;
    checker = std::make_unique<fsp::FootstepPlanner>(fsp::ActionSet::nao(actions), ihms, check_options);
    auto& loop = c.loop();
    loop.on_data(heightmap, [this](const humanav_msg_Heightmap& m, const dds_sample_info_t&) { on_heightmap(m); });
    loop.on_data(goal_in, [this](const humanav_msg_Goal& m, const dds_sample_info_t&) { on_goal(m); });
    if (pose_source == "localization") {
      localization = std::make_unique<dds::Reader<humanav_msg_PoseEstimate>>(c.participant(), topics::localization_pose);
      loop.on_data(*localization, [this](const humanav_msg_PoseEstimate& m, const dds_sample_info_t&) {
        on_pose(m.header, m.pose, topics::localization_pose.name);
      });
    } else {
      corrected = std::make_unique<dds::Reader<humanav_msg_Odometry>>(c.participant(), topics::depth_odometry_pose);
      loop.on_data(*corrected, [this](const humanav_msg_Odometry& m, const dds_sample_info_t&) { on_corrected(m); });
      odometry = std::make_unique<dds::Reader<humanav_msg_Odometry>>(c.participant(), topics::odometry,
                                                                      dds::reader_qos(msg::QosProfile::sensor, 64));
      loop.on_data(*odometry, [this](const humanav_msg_Odometry& m, const dds_sample_info_t&) { on_odometry(m); });
    }
    c.set_health(humanav_msg_HEALTH_OK, "waiting for a goal");
  }

  void on_heightmap(const humanav_msg_Heightmap& m) {
    humanav::grid::HeightGrid grid;
    if (auto why = msg::to_height_grid(m, grid); !why.empty()) return component.reject(topics::map_heightmap.name, why);
    component.count_in();
    frame = std::string(msg::view(m.header.frame_id));
    stamp = std::max(stamp, m.header.stamp_ns);
    // The per-cell maxima of a depth camera are noisy far away (sigma ~ k d^2: 3 mm at 1.4 m);
    // the footprint's flatness test (max - min <= 8 mm) would take that for relief. A median
    // over 2 cm removes it and keeps the edges of bars and steps.
    terrain = fsp::TerrainMap::from(median_radius > 0 ? humanav::grid::median_filtered(grid, median_radius, 2 * median_radius + 1) : grid);
    if (plan && plan->ok()) {
      const auto why = checker->check_plan(planning_map(*terrain), *plan);
      if (!why) return;   // the update does not touch the plan: keep it
      if (!replan_when_invalid) {
        component.log().info("goal {}: the heightmap update invalidates the plan ({}): reported", goal_id, *why);
        plan.reset();
        goal.reset();   // the request is answered: the executor asks again from where its feet are
        return publish(goal_id, {}, 0, 0, 0);
      }
      component.log().info("goal {}: the heightmap update invalidates the plan ({}): planning again", goal_id, *why);
    }
    if (goal && (replan_when_invalid || !plan)) replan("heightmap update");
  }

  void on_goal(const humanav_msg_Goal& m) {
    // Before the first heightmap any frame is accepted; the plan is checked against the map's later.
    const std::string why = msg::validate_goal(m, frame.empty() ? msg::view(m.header.frame_id) : std::string_view(frame));
    if (!why.empty()) {
      component.reject(topics::plan_footstep_goal.name, why);
      goal.reset();
      return publish_failure(m.id, "goal rejected: " + why);
    }
    component.count_in();
    if (goal && m.id == goal_id && plan && plan->ok()) {   // asked again: the answer was missed
      component.log().info("goal {}: asked again; the plan is sent again", goal_id);
      return publish(goal_id, plan->steps(), plan->cost, plan->epsilon, plan->planning_time_s);
    }
    goal_id = m.id;
    goal = humanav::geometry::to_pose2(msg::to_pose3(m.pose));
    planner->options().goal_position_tolerance = m.position_tolerance;
    planner->options().goal_yaw_tolerance = m.yaw_tolerance > 0 ? m.yaw_tolerance : M_PI;
    stamp = std::max(stamp, m.header.stamp_ns);
    replan("new goal");
  }

  void on_pose(const humanav_msg_Header& header, const humanav_msg_Pose& p, std::string_view topic) {
    if (!msg::is_valid(p)) return component.reject(topic, "pose is not finite or its quaternion not unit");
    component.count_in();
    pose = humanav::geometry::to_pose2(msg::to_pose3(p));
    stamp = std::max(stamp, header.stamp_ns);
    if (goal && !plan) replan("first pose");
  }

  /// depth_odometry's pose of a stop: the correction of the odometry frame from then on.
  void on_corrected(const humanav_msg_Odometry& m) {
    if (!msg::is_valid(m.pose)) return component.reject(topics::depth_odometry_pose.name, "pose is not finite or its quaternion not unit");
    if (!poses.add_estimate(m.header.stamp_ns, msg::to_pose3(m.pose)))
      return component.reject(topics::depth_odometry_pose.name, "stamp not newer than the previous pose (or no odometry at it)");
    component.count_in();
    stamp = std::max(stamp, m.header.stamp_ns);
    update_start();
    if (goal && !plan) replan("first pose");
  }

  void on_odometry(const humanav_msg_Odometry& m) {
    if (!msg::is_valid(m.pose) || !msg::is_valid(m.stance_foot_pose))
      return component.reject(topics::odometry.name, "pose is not finite or its quaternion not unit");
    if (!poses.add_odometry(m.header.stamp_ns, msg::to_pose3(m.pose))) return;   // out of order: the newer one counts
    feet.add_odometry(msg::to_foot(m.stance_foot), msg::to_pose3(m.stance_foot_pose));
    update_start();
  }

  std::string pose_topic() const {
    return pose_source == "localization" ? std::string(topics::localization_pose.name)
                                         : std::string(topics::depth_odometry_pose.name) + " with odometry";
  }

  /// The robot's centre for planning: beside the corrected stance sole (thesis 5.3.1: plans start
  /// from the stance foot). Feet side by side or apart, either may swing first; apart, the plan
  /// starts from both soles where they stand (no unplanned squaring step before it).
  void update_start() {
    const auto sole = feet.sole_in_map(feet.stance(), poses);
    if (!sole) return;
    fsp::FootState standing;
    standing.sole = humanav::geometry::to_pose2(*sole);
    standing.stance = feet.stance();
    pose = fsp::FootstepPlanner::centre_of(standing);
    stance_z = sole->translation().z();
    start_feet.reset();
    const Foot other = robot::other_foot(feet.stance());
    const auto other_sole = feet.sole_in_map(other, poses);
    if (!other_sole) return;
    const Pose2 at = humanav::geometry::to_pose2(*other_sole);
    const Pose2 beside = fsp::FootstepPlanner::side_by_side(*pose).sole(other);
    if (std::hypot(at.x - beside.x, at.y - beside.y) <= fsp::kTogetherTolerance &&
        std::abs(humanav::geometry::normalize_angle(at.theta - beside.theta)) <= fsp::kTogetherYawTolerance)
      return;
    fsp::StandingFeet apart;
    apart.stance = feet.stance();
    (other == Foot::right ? apart.right : apart.left) = at;
    (other == Foot::right ? apart.left : apart.right) = standing.sole;
    start_feet = apart;
  }

  void replan(const char* trigger) {
    if (!goal) return;
    if (!terrain || !pose) {
      if (waiting_noted_for != goal_id)
        component.log().info("goal {}: waiting for {} before planning", goal_id,
                             !terrain ? "a heightmap" : "a pose (" + pose_topic() + ")");
      waiting_noted_for = goal_id;
      return;
    }
    // Unknown is free (thesis 5.5): a start or goal beyond the cells seen so far gets unknown cells.
    const double margin = 0.5;
    const double x0 = std::min(pose->x, goal->x) - margin, x1 = std::max(pose->x, goal->x) + margin;
    const double y0 = std::min(pose->y, goal->y) - margin, y1 = std::max(pose->y, goal->y) + margin;
    if (x0 < terrain->origin_x || y0 < terrain->origin_y || x1 > terrain->origin_x + terrain->width * terrain->resolution ||
        y1 > terrain->origin_y + terrain->height * terrain->resolution)
      terrain = fsp::TerrainMap::from(humanav::grid::covering(*terrain, x0, y0, x1, y1));
    Pose2 start = *pose;
    std::optional<fsp::StandingFeet> feet_apart = start_feet;
    const fsp::StandingFeet standing = feet_apart ? *feet_apart : fsp::FootstepPlanner::side_by_side(start);
    plan_feet.reset();
    auto refused = planner->standing_problem(*terrain, standing);
    if (refused && stance_z) {
      component.log().info("goal {}: the map refuses the stance ({}); the ground under the feet is taken where they stand",
                           goal_id, *refused);
      plan_feet = GroundUnderFeet{standing, *stance_z};
    }
    const fsp::TerrainMap& map = planning_map(*terrain);
    // The ground under the feet does not clear the body: standing within the IHMs' safety cells
    // of a wall (a passage) the standing body collides with the map although the robot stands
    // there. The nearest stance the map accepts is then the start (the executor aims the first
    // step from the measured sole); feet apart move with it.
    if (refused && plan_feet) refused = planner->standing_problem(map, standing);
    if (refused) {
      if (const auto shifted = fsp::nearest_standable_centre(*planner, map, start, max_start_shift)) {
        component.log().info("goal {}: the map refuses the stance ({}); planning from {:.1f} cm beside it", goal_id,
                             *refused, 100 * shifted->distance);
        if (feet_apart)
          for (Pose2* sole : {&feet_apart->right, &feet_apart->left})
            sole->x += shifted->centre.x - start.x, sole->y += shifted->centre.y - start.y;
        start = shifted->centre;
      }
    }
    if (feet_apart) {
      const Foot s = feet_apart->stance, o = robot::other_foot(s);
      component.log().info("goal {}: the feet stand apart: the plan starts from both soles (the {} foot swings {} the {} one, or the {} foot {} the {} one)",
                           goal_id, robot::foot_name(o), swing_from(fsp::context_of_feet(feet_apart->sole(s), feet_apart->sole(o))),
                           robot::foot_name(s), robot::foot_name(s),
                           swing_from(fsp::context_of_feet(feet_apart->sole(o), feet_apart->sole(s))), robot::foot_name(o));
    }
    plan = planner->plan(map, start, *goal, feet_apart);
    if (!plan->ok()) {
      const std::string why = std::string(fsp::status_name(plan->status)) + ": " + plan->reason;
      write_down_failure(map, start, feet_apart, why);
      return publish_failure(goal_id, why);
    }
    component.log().info("goal {} ({}): {} footsteps, {:.1f} s of walking, eps {:.2f}, first after {:.3f} s, {} states",
                         goal_id, trigger, plan->steps().size(), plan->cost, plan->epsilon, plan->first_solution_s,
                         plan->expansions);
    component.set_health(humanav_msg_HEALTH_OK, "plan for goal " + std::to_string(goal_id));
    publish(goal_id, plan->steps(), plan->cost, plan->epsilon, plan->planning_time_s);
  }

  /// The map a plan is made and checked on: where the plan started with the ground under the
  /// feet set to where they stood (with_ground_under_feet), that stays so; else `map` itself.
  const fsp::TerrainMap& planning_map(const fsp::TerrainMap& map) {
    if (!plan_feet) return map;
    ground_under_feet = fsp::with_ground_under_feet(*planner, map, plan_feet->soles, plan_feet->z);
    return *ground_under_feet;
  }

  /// The failed problem on `map` as files for humanav_fsp_plan_on_dump (`failure_dump_dir`; empty: off).
  void write_down_failure(const fsp::TerrainMap& map, const Pose2& start, const std::optional<fsp::StandingFeet>& feet,
                          const std::string& why) {
    if (failure_dump_dir.empty()) return;
    fsp::PlanningProblem problem{start, *goal, feet, planner->options(), level_tolerance, why};
    const std::string base = failure_dump_dir + "/footstep_goal_" + std::to_string(goal_id);
    std::string error;
    if (fsp::write_problem(base, map, problem, &error))
      component.log().info("goal {}: the problem is in {}_problem.txt (humanav_fsp_plan_on_dump replays it)", goal_id, base);
    else
      component.log().warn("goal {}: cannot write the failed problem down: {}", goal_id, error);
  }

  void publish_failure(uint32_t id, const std::string& why) {
    component.log().warn("goal {}: {}", id, why);
    component.set_health(humanav_msg_HEALTH_DEGRADED, "goal " + std::to_string(id) + ": " + why);
    publish(id, {}, 0, 0, plan ? plan->planning_time_s : 0);
  }

  void publish(uint32_t id, const std::vector<fsp::PlannedStep>& steps, double cost, double eps, double seconds) {
    msg::Owned<humanav_msg_FootstepPlan> out;
    out->header.stamp_ns = stamp;
    out->header.seq = seq++;
    msg::assign(out->header.frame_id, frame.empty() ? "map" : frame);
    out->goal_id = id;
    auto dst = msg::resize(out->steps, steps.size());
    for (size_t i = 0; i < steps.size(); ++i) {
      const auto& s = steps[i];
      dst[i].foot = msg::to_msg(s.foot);
      dst[i].pose = msg::to_msg(s.pose);
      dst[i].z = s.z;
      dst[i].action = msg::to_msg(s.kind);
      dst[i].action_index = static_cast<uint32_t>(s.action_index);
      dst[i].height = s.height;
    }
    out->cost = cost;
    out->epsilon = eps;
    out->planning_time_s = seconds;
    plan_out.write(*out);
    component.count_out();
  }

  Component& component;
  std::string pose_source;
  fsp::PlannerOptions options;
  std::string ihm_cache;
  double max_start_shift = 0.03;
  int median_radius = 2;
  std::string failure_dump_dir;
  bool replan_when_invalid = true;
  double level_tolerance = fsp::kCameraMapLevelTolerance;
  uint32_t waiting_noted_for = 0;   // the goal whose wait for a map or pose was logged
  fsp::IhmSet ihms;
  std::unique_ptr<fsp::FootstepPlanner> planner, checker;   // checker: planner's checks with check_tolerance
  std::optional<fsp::TerrainMap> terrain;
  std::optional<Pose2> pose, goal;
  std::optional<double> stance_z;   // the corrected stance sole's height (pose_source: depth_odometry)
  std::optional<fsp::StandingFeet> start_feet;   // feet apart: the plan starts from both soles
  struct GroundUnderFeet {
    fsp::StandingFeet soles;
    double z;
  };
  std::optional<GroundUnderFeet> plan_feet;   // the plan started from feet the map refused
  std::optional<fsp::TerrainMap> ground_under_feet;   // planning_map's result while plan_feet is set
  std::optional<fsp::PlanResult> plan;
  uint32_t goal_id = 0, seq = 0;
  std::string frame;
  int64_t stamp = 0;
  dds::Reader<humanav_msg_Heightmap> heightmap;
  dds::Reader<humanav_msg_Goal> goal_in;
  std::unique_ptr<dds::Reader<humanav_msg_PoseEstimate>> localization;
  std::unique_ptr<dds::Reader<humanav_msg_Odometry>> corrected, odometry;
  dds::Writer<humanav_msg_FootstepPlan> plan_out;
  humanav::robot::MapPoseTracker poses;
  humanav::robot::FeetTracker feet;
};

}  // namespace

int main(int argc, char** argv) {
  return humanav::runtime::run_component(argc, argv, "footstep_planner", [](Component& c) { c.emplace<FootstepNode>(c); });
}
