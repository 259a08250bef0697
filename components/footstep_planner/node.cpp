// footstep_planner: 3D footstep plans among clutter (thesis 5.3-5.4) on the heightmap.
// In:  map/heightmap (latched), plan/footstep_goal, the robot pose (localization/pose or
//      depth_odometry/pose, parameter pose_source).
// Out: plan/footsteps for the current goal: a plan when the goal comes, and a new one only when
//      a heightmap update invalidates the current plan (thesis 5.5: replan only when affected).
//      A failure (bad goal, start in collision, no path) publishes an empty plan, logs the reason
//      and reports it in the component's health; the planner stays available.
#include <humanav/footstep_planner/ihm_generator.hpp>
#include <humanav/footstep_planner/planner.hpp>
#include <humanav/msg/eigen.hpp>
#include <humanav/msg/heightmap.hpp>
#include <humanav/msg/plan.hpp>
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

fsp::PlannerOptions read_options(humanav::runtime::Params& p) {
  fsp::PlannerOptions o;
  o.time_limit = p.get_in_range("time_limit", 2.0, 0.05, 60.0, "s per plan (ARA* improves until then)");
  o.initial_epsilon = p.get_in_range("initial_epsilon", o.initial_epsilon, 1.0, 100.0, "ARA* first bound (thesis: 8)");
  const auto h = p.get_choice("heuristic", "dijkstra", {"dijkstra", "euclid"}, "thesis 5.3.4");
  o.heuristic = h == "euclid" ? fsp::HeuristicKind::euclidean : fsp::HeuristicKind::dijkstra;
  o.flatness = p.get_in_range("flatness", o.flatness, 0.001, 0.05, "m of relief a footprint may have");
  return o;
}

humanav_msg_FootstepAction to_msg(fsp::ActionKind k) {
  switch (k) {
    case fsp::ActionKind::planar: return humanav_msg_STEP_PLANAR;
    case fsp::ActionKind::t_step: return humanav_msg_STEP_T;
    case fsp::ActionKind::over: return humanav_msg_STEP_OVER;
    case fsp::ActionKind::onto: return humanav_msg_STEP_ONTO;
    case fsp::ActionKind::down: return humanav_msg_STEP_DOWN;
  }
  return humanav_msg_STEP_PLANAR;
}

struct FootstepNode {
  explicit FootstepNode(Component& c)
      : component(c),
        pose_source(c.params().get_choice("pose_source", "localization", {"localization", "depth_odometry"},
                                          "which pose estimate the plans start from")),
        options(read_options(c.params())),
        ihm_cache(c.params().get("ihm_cache", fsp::default_ihm_cache_path(), "IHM cache file (empty: none)")),
        heightmap(c.participant(), topics::map_heightmap),
        goal_in(c.participant(), topics::plan_footstep_goal),
        plan_out(c.participant(), topics::plan_footsteps) {
    std::string note;
    ihms = fsp::load_or_generate_ihms(ihm_cache, &note);
    c.log().info("{}", note);
    planner = std::make_unique<fsp::FootstepPlanner>(fsp::ActionSet::nao(), ihms, options);
    auto& loop = c.loop();
    loop.on_data(heightmap, [this](const humanav_msg_Heightmap& m, const dds_sample_info_t&) { on_heightmap(m); });
    loop.on_data(goal_in, [this](const humanav_msg_Goal& m, const dds_sample_info_t&) { on_goal(m); });
    if (pose_source == "localization") {
      localization = std::make_unique<dds::Reader<humanav_msg_PoseEstimate>>(c.participant(), topics::localization_pose);
      loop.on_data(*localization, [this](const humanav_msg_PoseEstimate& m, const dds_sample_info_t&) {
        on_pose(m.header, m.pose, topics::localization_pose.name);
      });
    } else {
      odometry = std::make_unique<dds::Reader<humanav_msg_Odometry>>(c.participant(), topics::depth_odometry_pose);
      loop.on_data(*odometry, [this](const humanav_msg_Odometry& m, const dds_sample_info_t&) {
        on_pose(m.header, m.pose, topics::depth_odometry_pose.name);
      });
    }
    c.set_health(humanav_msg_HEALTH_OK, "waiting for a goal");
  }

  void on_heightmap(const humanav_msg_Heightmap& m) {
    humanav::grid::HeightGrid grid;
    if (auto why = msg::to_height_grid(m, grid); !why.empty()) return component.reject(topics::map_heightmap.name, why);
    component.count_in();
    frame = std::string(msg::view(m.header.frame_id));
    stamp = std::max(stamp, m.header.stamp_ns);
    terrain = fsp::TerrainMap::from(grid);
    if (plan && plan->ok()) {
      const auto why = planner->check_plan(*terrain, *plan);
      if (!why) return;   // the update does not touch the plan: keep it
      component.log().info("goal {}: the heightmap update invalidates the plan ({}): planning again", goal_id, *why);
    }
    if (goal) replan("heightmap update");
  }

  void on_goal(const humanav_msg_Goal& m) {
    std::string why;
    if (!msg::is_valid(m.pose)) why = "goal pose is not finite or its orientation is not a unit quaternion";
    else if (!std::isfinite(m.position_tolerance) || m.position_tolerance <= 0) why = "position tolerance must be positive";
    else if (!std::isfinite(m.yaw_tolerance) || m.yaw_tolerance < 0) why = "yaw tolerance must be >= 0";
    else if (!frame.empty() && msg::view(m.header.frame_id) != frame)
      why = "goal frame '" + std::string(msg::view(m.header.frame_id)) + "' is not the heightmap's '" + frame + "'";
    if (!why.empty()) {
      component.reject(topics::plan_footstep_goal.name, why);
      goal.reset();
      return publish_failure(m.id, "goal rejected: " + why);
    }
    component.count_in();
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

  void replan(const char* trigger) {
    if (!goal || !terrain || !pose) return;
    plan = planner->plan(*terrain, *pose, *goal);
    if (!plan->ok()) return publish_failure(goal_id, std::string(fsp::status_name(plan->status)) + ": " + plan->reason);
    component.log().info("goal {} ({}): {} footsteps, {:.1f} s of walking, eps {:.2f}, first after {:.3f} s, {} states",
                         goal_id, trigger, plan->steps().size(), plan->cost, plan->epsilon, plan->first_solution_s,
                         plan->expansions);
    component.set_health(humanav_msg_HEALTH_OK, "plan for goal " + std::to_string(goal_id));
    publish(goal_id, plan->steps(), plan->cost, plan->epsilon, plan->planning_time_s);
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
      dst[i].foot = s.foot == fsp::Foot::left ? humanav_msg_FOOT_LEFT : humanav_msg_FOOT_RIGHT;
      dst[i].pose = msg::to_msg(s.pose);
      dst[i].z = s.z;
      dst[i].action = to_msg(s.kind);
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
  fsp::IhmSet ihms;
  std::unique_ptr<fsp::FootstepPlanner> planner;
  std::optional<fsp::TerrainMap> terrain;
  std::optional<Pose2> pose, goal;
  std::optional<fsp::PlanResult> plan;
  uint32_t goal_id = 0, seq = 0;
  std::string frame;
  int64_t stamp = 0;
  dds::Reader<humanav_msg_Heightmap> heightmap;
  dds::Reader<humanav_msg_Goal> goal_in;
  std::unique_ptr<dds::Reader<humanav_msg_PoseEstimate>> localization;
  std::unique_ptr<dds::Reader<humanav_msg_Odometry>> odometry;
  dds::Writer<humanav_msg_FootstepPlan> plan_out;
};

}  // namespace

int main(int argc, char** argv) {
  return humanav::runtime::run_component(argc, argv, "footstep_planner", [](Component& c) { c.emplace<FootstepNode>(c); });
}
