// planner2d: A* on the projected 2D map with the disc robot (thesis 4.4).
// In:  nav/goal, map/grid, localization/pose.
// Out: plan/path (Path2D) for the current goal: a path (PLAN_FOUND) when the goal comes, and a
//      new one only when a map update made the current path invalid or the robot left it;
//      PLAN_NO_PATH (retried at every map update) or PLAN_GOAL_REJECTED with the reason.
#include <humanav/msg/eigen.hpp>
#include <humanav/msg/grid.hpp>
#include <humanav/msg/plan.hpp>
#include <humanav/planner2d/planner.hpp>
#include <humanav/runtime/component.hpp>
#include <humanav/topics.hpp>

namespace {

using humanav::runtime::Component;
namespace dds = humanav::dds;
namespace msg = humanav::msg;
namespace planner2d = humanav::planner2d;
namespace topics = humanav::topics;

planner2d::PlannerOptions read_options(humanav::runtime::Params& p) {
  planner2d::PlannerOptions o;
  auto& a = o.astar;
  a.robot_radius = p.get_in_range("robot_radius", a.robot_radius, 0.01, 2.0, "m, the robot as a disc (4.4)");
  a.preferred_clearance = p.get_in_range("preferred_clearance", a.preferred_clearance, 0.01, 5.0, "m without cost penalty");
  a.clearance_weight = p.get_in_range("clearance_weight", a.clearance_weight, 0.0, 100.0, "cost factor near obstacles");
  a.start_escape_radius = p.get_in_range("start_escape_radius", a.start_escape_radius, 0.0, 2.0,
                                         "m around the robot where it may leave a region in collision");
  o.field.occupied_threshold = p.get_in_range("occupied_threshold", o.field.occupied_threshold, 1, 100, "percent: obstacle");
  o.field.unknown_is_obstacle = p.get("unknown_is_obstacle", o.field.unknown_is_obstacle, "unknown cells block");
  o.deviation_replan = p.get_in_range("deviation_replan", o.deviation_replan, 0.01, 10.0, "m off the path: plan again");
  if (auto why = planner2d::validate(o); !why.empty()) throw humanav::runtime::ParamError("planner2d", why);
  return o;
}

humanav_msg_PlanResult to_msg(planner2d::PlanResult r) {
  switch (r) {
    case planner2d::PlanResult::found: return humanav_msg_PLAN_FOUND;
    case planner2d::PlanResult::no_path: return humanav_msg_PLAN_NO_PATH;
    case planner2d::PlanResult::goal_rejected: return humanav_msg_PLAN_GOAL_REJECTED;
  }
  return humanav_msg_PLAN_NO_PATH;
}

struct PlannerNode {
  explicit PlannerNode(Component& c)
      : component(c),
        planner(read_options(c.params())),
        goal(c.participant(), topics::nav_goal),
        grid(c.participant(), topics::map_grid),
        pose(c.participant(), topics::localization_pose),
        path_out(c.participant(), topics::plan_path) {
    auto& loop = c.loop();
    loop.on_data(grid, [this](const humanav_msg_OccupancyGrid& m, const dds_sample_info_t&) { on_grid(m); });
    loop.on_data(pose, [this](const humanav_msg_PoseEstimate& m, const dds_sample_info_t&) { on_pose(m); });
    loop.on_data(goal, [this](const humanav_msg_Goal& m, const dds_sample_info_t&) { on_goal(m); });
    c.set_health(humanav_msg_HEALTH_OK, "waiting for a goal");
  }

  void on_goal(const humanav_msg_Goal& m) {
    component.count_in();
    if (auto why = msg::validate_goal(m); !why.empty()) {
      component.reject(topics::nav_goal.name, why);
      planner2d::PlanAnswer a;
      a.goal_id = m.id;
      a.result = planner2d::PlanResult::goal_rejected;
      a.reason = why;
      planner.cancel();
      return publish(a);
    }
    const auto p = msg::goal_pose2(m);
    component.log().info("goal {} at ({:.2f}, {:.2f})", m.id, p.x, p.y);
    stamp = std::max(stamp, m.header.stamp_ns);
    answer(planner.set_goal(m.id, p, m.position_tolerance));
  }

  void on_grid(const humanav_msg_OccupancyGrid& m) {
    if (msg::view(m.header.frame_id) != "map")
      return component.reject(topics::map_grid.name, "frame_id '" + std::string(msg::view(m.header.frame_id)) + "' is not 'map'");
    if (auto why = msg::to_grid(m, map); !why.empty()) return component.reject(topics::map_grid.name, why);
    component.count_in();
    stamp = std::max(stamp, m.header.stamp_ns);
    answer(planner.set_map(map));
  }

  void on_pose(const humanav_msg_PoseEstimate& m) {
    if (msg::view(m.header.frame_id) != "map")
      return component.reject(topics::localization_pose.name, "frame_id is not 'map'");
    if (!msg::is_valid(m.pose)) return component.reject(topics::localization_pose.name, "pose is not finite or its quaternion not unit");
    if (m.header.stamp_ns < stamp - 5'000'000'000LL)
      return component.reject(topics::localization_pose.name, "stamp more than 5 s older than the newest input");
    component.count_in();
    stamp = std::max(stamp, m.header.stamp_ns);
    answer(planner.set_pose(humanav::geometry::to_pose2(msg::to_pose3(m.pose))));
  }

  void answer(const std::optional<planner2d::PlanAnswer>& a) {
    if (!a) return;
    if (a->result == planner2d::PlanResult::found)
      component.log().info("goal {}: path of {} poses, cost {:.2f} m, {} cells expanded in {:.1f} ms ({})", a->goal_id,
                           a->poses.size(), a->cost, a->expanded, a->planning_ms, a->trigger);
    else
      component.log().warn("goal {}: {}: {} ({})", a->goal_id, planner2d::plan_result_name(a->result), a->reason, a->trigger);
    publish(*a);
  }

  void publish(const planner2d::PlanAnswer& a) {
    msg::Owned<humanav_msg_Path2D> out;
    out->header.stamp_ns = stamp;
    out->header.seq = seq++;
    msg::assign(out->header.frame_id, "map");
    out->goal_id = a.goal_id;
    msg::assign_path(*out, a.poses);
    out->cost = a.cost;
    out->result = to_msg(a.result);
    msg::assign(out->reason, a.reason);
    path_out.write(*out);
    component.count_out();
  }

  Component& component;
  planner2d::Planner planner;
  humanav::grid::Grid2D map;
  int64_t stamp = 0;
  uint32_t seq = 0;
  dds::Reader<humanav_msg_Goal> goal;
  dds::Reader<humanav_msg_OccupancyGrid> grid;
  dds::Reader<humanav_msg_PoseEstimate> pose;
  dds::Writer<humanav_msg_Path2D> path_out;
};

}  // namespace

int main(int argc, char** argv) {
  return humanav::runtime::run_component(argc, argv, "planner2d", [](Component& c) { c.emplace<PlannerNode>(c); });
}
