// navigator: goals in, the planner's paths followed with velocity commands, status out (thesis 4.4).
// In:  nav/goal, plan/path, localization/pose, odometry (carries the estimate forward between
//      corrections, robot::MapPoseTracker), control/walk_status.
// Out: control/walk (WalkCommand), nav/status (NavigationStatus on every change and once a second).
// The planner subscribes nav/goal too and answers on plan/path with the goal's id.
#include <humanav/msg/eigen.hpp>
#include <humanav/msg/plan.hpp>
#include <humanav/navigator/navigator.hpp>
#include <humanav/navigator/pure_pursuit.hpp>
#include <humanav/robot/map_pose.hpp>
#include <humanav/runtime/component.hpp>
#include <humanav/topics.hpp>

namespace {

using humanav::runtime::Component;
namespace dds = humanav::dds;
namespace msg = humanav::msg;
namespace nav = humanav::navigator;
namespace topics = humanav::topics;

nav::PurePursuitOptions read_controller(humanav::runtime::Params& p) {
  nav::PurePursuitOptions o;
  o.max_speed = p.get_in_range("max_speed", o.max_speed, 0.01, 1.0, "m/s forward");
  o.min_speed = p.get_in_range("min_speed", o.min_speed, 0.005, 1.0, "m/s, slowest forward speed while walking");
  o.max_turn_rate = p.get_in_range("max_turn_rate", o.max_turn_rate, 0.01, 3.0, "rad/s");
  o.lookahead = p.get_in_range("lookahead", o.lookahead, 0.05, 3.0, "m, pure pursuit");
  o.turn_in_place_above = p.get_in_range("turn_in_place_above", o.turn_in_place_above, 0.05, 3.2, "rad heading error");
  o.walk_again_below = p.get_in_range("walk_again_below", o.walk_again_below, 0.01, 3.0, "rad heading error");
  o.slowdown_distance = p.get_in_range("slowdown_distance", o.slowdown_distance, 0.0, 3.0, "m before the goal");
  if (auto why = nav::validate(o); !why.empty()) throw humanav::runtime::ParamError("pure_pursuit", why);
  return o;
}

nav::NavigatorOptions read_options(humanav::runtime::Params& p) {
  nav::NavigatorOptions o;
  auto ns = [&](const char* key, int64_t def, const char* what) {
    return static_cast<int64_t>(p.get_in_range(key, 1e-9 * static_cast<double>(def), 0.01, 3600.0, what) * 1e9);
  };
  o.control_period_ns = ns("control_period_s", o.control_period_ns, "s between walk commands");
  o.pose_timeout_ns = ns("pose_timeout_s", o.pose_timeout_ns, "s without an estimate: stop and wait");
  o.plan_timeout_ns = ns("plan_timeout_s", o.plan_timeout_ns, "s without the planner's answer: fail");
  o.blocked_timeout_ns = ns("blocked_timeout_s", o.blocked_timeout_ns, "s without a path: fail");
  return o;
}

humanav_msg_NavigationState to_msg(nav::NavState s) {
  switch (s) {
    case nav::NavState::idle: return humanav_msg_NAV_IDLE;
    case nav::NavState::planning: return humanav_msg_NAV_PLANNING;
    case nav::NavState::executing: return humanav_msg_NAV_EXECUTING;
    case nav::NavState::replanning: return humanav_msg_NAV_REPLANNING;
    case nav::NavState::succeeded: return humanav_msg_NAV_SUCCEEDED;
    case nav::NavState::failed: return humanav_msg_NAV_FAILED;
  }
  return humanav_msg_NAV_IDLE;
}

nav::PlanOutcome to_outcome(humanav_msg_PlanResult r) {
  switch (r) {
    case humanav_msg_PLAN_FOUND: return nav::PlanOutcome::found;
    case humanav_msg_PLAN_GOAL_REJECTED: return nav::PlanOutcome::goal_rejected;
    default: return nav::PlanOutcome::no_path;
  }
}

struct NavigatorNode {
  explicit NavigatorNode(Component& c)
      : component(c),
        navigator(read_options(c.params()), std::make_unique<nav::PurePursuitController>(read_controller(c.params()))),
        goal(c.participant(), topics::nav_goal),
        path(c.participant(), topics::plan_path),
        estimate(c.participant(), topics::localization_pose),
        odometry(c.participant(), topics::odometry, dds::reader_qos(msg::QosProfile::sensor, 64)),
        walk_status(c.participant(), topics::control_walk_status),
        walk_out(c.participant(), topics::control_walk),
        status_out(c.participant(), topics::nav_status) {
    auto& loop = c.loop();
    loop.on_data(estimate, [this](const humanav_msg_PoseEstimate& m, const dds_sample_info_t&) { on_estimate(m); });
    loop.on_data(odometry, [this](const humanav_msg_Odometry& m, const dds_sample_info_t&) { on_odometry(m); });
    loop.on_data(walk_status, [this](const humanav_msg_WalkStatus& m, const dds_sample_info_t&) { on_walk_status(m); });
    loop.on_data(path, [this](const humanav_msg_Path2D& m, const dds_sample_info_t&) { on_path(m); });
    loop.on_data(goal, [this](const humanav_msg_Goal& m, const dds_sample_info_t&) { on_goal(m); });
    c.set_health(humanav_msg_HEALTH_OK, "idle");
  }

  void on_goal(const humanav_msg_Goal& m) {
    component.count_in();
    const std::string why = msg::validate_goal(m);
    if (!why.empty()) component.reject(topics::nav_goal.name, why);
    nav::GoalSpec g;
    g.id = m.id;
    if (why.empty()) {
      g.pose = msg::goal_pose2(m);
      g.position_tolerance = m.position_tolerance;
      g.yaw_tolerance = m.yaw_tolerance;
      component.log().info("goal {}: ({:.2f}, {:.2f}) within {:.2f} m", m.id, g.pose.x, g.pose.y, g.position_tolerance);
    }
    emit(navigator.on_goal(g, why));
  }

  void on_path(const humanav_msg_Path2D& m) {
    if (msg::view(m.header.frame_id) != "map")
      return component.reject(topics::plan_path.name, "frame_id '" + std::string(msg::view(m.header.frame_id)) + "' is not 'map'");
    const auto poses = msg::path_poses(m);
    for (const auto& p : poses)
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.theta))
        return component.reject(topics::plan_path.name, "path pose is not finite");
    if (m.result == humanav_msg_PLAN_FOUND && poses.empty()) return component.reject(topics::plan_path.name, "found path is empty");
    component.count_in();
    emit(navigator.on_plan(m.goal_id, to_outcome(m.result), poses, std::string(msg::view(m.reason))));
  }

  void on_estimate(const humanav_msg_PoseEstimate& m) {
    if (msg::view(m.header.frame_id) != "map") return component.reject(topics::localization_pose.name, "frame_id is not 'map'");
    if (!msg::is_valid(m.pose)) return component.reject(topics::localization_pose.name, "pose is not finite or its quaternion not unit");
    if (!poses.add_estimate(m.header.stamp_ns, msg::to_pose3(m.pose)))
      return component.reject(topics::localization_pose.name, "stamp not newer than the previous estimate");
    component.count_in();
  }

  void on_odometry(const humanav_msg_Odometry& m) {
    if (!msg::is_valid(m.pose)) return component.reject(topics::odometry.name, "pose is not finite or its quaternion not unit");
    if (!poses.add_odometry(m.header.stamp_ns, msg::to_pose3(m.pose)))
      return component.reject(topics::odometry.name, "stamp not newer than the previous odometry");
    component.count_in();
    const auto estimate_stamp = poses.newest_estimate_stamp();
    const auto now = poses.newest();
    if (!estimate_stamp || !now) return;   // nothing to navigate with before the first estimate
    stamp = now->first;
    emit(navigator.on_pose(now->first, humanav::geometry::to_pose2(now->second), *estimate_stamp));
  }

  void on_walk_status(const humanav_msg_WalkStatus& m) {
    component.count_in();
    if (m.state == humanav_msg_WALK_FALLEN) emit(navigator.on_walk_failure("the robot fell"));
    if (m.state == humanav_msg_WALK_REJECTED && m.command_id == command_id && command_id > 0)
      emit(navigator.on_walk_failure("walk command rejected: " + std::string(msg::view(m.reason))));
  }

  void emit(const nav::Output& out) {
    if (out.control.velocity) {
      const auto& v = *out.control.velocity;
      msg::Owned<humanav_msg_WalkCommand> cmd;
      cmd->header.stamp_ns = stamp;
      cmd->header.seq = ++command_id;
      msg::assign(cmd->header.frame_id, "torso");
      cmd->id = command_id;
      cmd->vx = v.vx;
      cmd->vy = v.vy;
      cmd->vtheta = v.vtheta;
      walk_out.write(*cmd);
      component.count_out();
    }
    if (out.status) {
      const auto& s = *out.status;
      msg::Owned<humanav_msg_NavigationStatus> st;
      st->header.stamp_ns = stamp;
      st->header.seq = status_seq++;
      msg::assign(st->header.frame_id, "map");
      st->goal_id = s.goal_id;
      st->state = to_msg(s.state);
      st->replans = s.replans;
      st->distance_to_goal = s.distance_to_goal;
      msg::assign(st->reason, s.reason);
      status_out.write(*st);
      component.count_out();
      if (s.state != last_state || s.reason != last_reason)
        component.log().info("goal {}: {}{}{} (distance {:.2f} m, {} replans)", s.goal_id, nav::nav_state_name(s.state),
                             s.reason.empty() ? "" : ": ", s.reason, s.distance_to_goal, s.replans);
      last_state = s.state;
      last_reason = s.reason;
      component.set_health(humanav_msg_HEALTH_OK, nav::nav_state_name(s.state));
    }
  }

  Component& component;
  nav::Navigator navigator;
  humanav::robot::MapPoseTracker poses;
  int64_t stamp = 0;
  uint32_t command_id = 0, status_seq = 0;
  nav::NavState last_state = nav::NavState::idle;
  std::string last_reason;
  dds::Reader<humanav_msg_Goal> goal;
  dds::Reader<humanav_msg_Path2D> path;
  dds::Reader<humanav_msg_PoseEstimate> estimate;
  dds::Reader<humanav_msg_Odometry> odometry;
  dds::Reader<humanav_msg_WalkStatus> walk_status;
  dds::Writer<humanav_msg_WalkCommand> walk_out;
  dds::Writer<humanav_msg_NavigationStatus> status_out;
};

}  // namespace

int main(int argc, char** argv) {
  return humanav::runtime::run_component(argc, argv, "navigator", [](Component& c) { c.emplace<NavigatorNode>(c); });
}
