// navigator: goals in, the robot driven to them, status out. Parameter `control`:
//  velocity  (thesis 4.4) In: nav/goal, plan/path, localization/pose, odometry (carries the
//            estimate forward between corrections, robot::MapPoseTracker), control/walk_status.
//            Out: control/walk (WalkCommand), nav/status. The planner subscribes nav/goal too and
//            answers on plan/path with the goal's id.
//  footsteps (thesis 5.5) In: nav/goal (in the heightmap's frame), plan/footsteps,
//            depth_odometry/pose (the stops' corrected poses), odometry, control/walk_status,
//            map/heightmap. Out: plan/footstep_goal (plan requests), control/footsteps,
//            control/joint_trajectory (the head's views), nav/status. FootstepExecutor.
// nav/status goes out on every change and once a second.
#include <humanav/msg/eigen.hpp>
#include <humanav/msg/footstep.hpp>
#include <humanav/msg/heightmap.hpp>
#include <humanav/msg/plan.hpp>
#include <humanav/navigator/footstep_executor.hpp>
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

/// nav/status: every change is logged; also the component's health.
class StatusPublisher {
 public:
  explicit StatusPublisher(Component& c) : component_(c), out_(c.participant(), topics::nav_status) {}

  void publish(const nav::Status& s, int64_t stamp, const char* frame) {
    msg::Owned<humanav_msg_NavigationStatus> st;
    st->header.stamp_ns = stamp;
    st->header.seq = seq_++;
    msg::assign(st->header.frame_id, frame);
    st->goal_id = s.goal_id;
    st->state = to_msg(s.state);
    st->replans = s.replans;
    st->distance_to_goal = s.distance_to_goal;
    msg::assign(st->reason, s.reason);
    out_.write(*st);
    component_.count_out();
    if (s.state != last_state_ || s.reason != last_reason_ || s.goal_id != last_goal_)
      component_.log().info("goal {}: {}{}{} (distance {:.2f} m, {} replans)", s.goal_id, nav::nav_state_name(s.state),
                            s.reason.empty() ? "" : ": ", s.reason, s.distance_to_goal, s.replans);
    last_state_ = s.state;
    last_reason_ = s.reason;
    last_goal_ = s.goal_id;
    component_.set_health(humanav_msg_HEALTH_OK, nav::nav_state_name(s.state));
  }

 private:
  Component& component_;
  dds::Writer<humanav_msg_NavigationStatus> out_;
  uint32_t seq_ = 0, last_goal_ = 0;
  nav::NavState last_state_ = nav::NavState::idle;
  std::string last_reason_;
};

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
        status_out(c) {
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
    if (out.status) status_out.publish(*out.status, stamp, "map");
  }

  Component& component;
  nav::Navigator navigator;
  humanav::robot::MapPoseTracker poses;
  int64_t stamp = 0;
  uint32_t command_id = 0;
  dds::Reader<humanav_msg_Goal> goal;
  dds::Reader<humanav_msg_Path2D> path;
  dds::Reader<humanav_msg_PoseEstimate> estimate;
  dds::Reader<humanav_msg_Odometry> odometry;
  dds::Reader<humanav_msg_WalkStatus> walk_status;
  dds::Writer<humanav_msg_WalkCommand> walk_out;
  StatusPublisher status_out;
};


nav::FootstepExecutorOptions read_footstep_options(humanav::runtime::Params& p) {
  constexpr double deg = M_PI / 180;
  nav::FootstepExecutorOptions o;
  o.steps_per_stop = p.get_in_range("footsteps.steps_per_stop", o.steps_per_stop, 1, 20, "footsteps between two stops with views (thesis 5.5: 2)");
  o.max_turn_per_stop = deg * p.get_in_range("footsteps.max_turn_per_stop_deg", o.max_turn_per_stop / deg, 1.0, 180.0,
                                             "a chunk ends before a step that turns the body more than this since the last stop");
  o.view_yaw = deg * p.get_in_range("footsteps.view_yaw_deg", o.view_yaw / deg, 1.0, 80.0, "head yaw of the two views, +- (thesis 5.5: 17)");
  o.head_pitch = deg * p.get_in_range("footsteps.head_pitch_deg", o.head_pitch / deg, -38.0, 29.0,
                                      "HeadPitch of the views (the RGB-D mount adds 30: thesis 5.5 50 down)");
  o.near_views = p.get("footsteps.near_views", o.near_views,
                        "a second pair of views at near_head_pitch_deg at every stop, for the heightmap near the feet");
  o.near_head_pitch = deg * p.get_in_range("footsteps.near_head_pitch_deg", o.near_head_pitch / deg, -38.0, 29.0,
                                           "HeadPitch of the near views (+ 30: 50 down, thesis 5.5)");
  o.max_look_yaw = deg * p.get_in_range("footsteps.max_look_yaw_deg", o.max_look_yaw / deg, 0.0, 80.0,
                                        "the views' centre turns this far toward the next unknown area");
  o.max_travel_look_yaw = deg * p.get_in_range("footsteps.max_travel_look_yaw_deg", o.max_travel_look_yaw / deg, 0.0, 100.0,
                                               "walking sideways, the views' centre turns this far along the way");
  o.raised_head_pitch = deg * p.get_in_range("footsteps.raised_head_pitch_deg", o.raised_head_pitch / deg, -38.0, 29.0,
                                             "HeadPitch of the raised views beside tall obstacles");
  o.raise_every_stop = p.get("footsteps.raise_every_stop", o.raise_every_stop,
                             "raise the views at every stop beside a tall obstacle (false: every other one)");
  o.alternate_raised_views = p.get("footsteps.alternate_raised_views", o.alternate_raised_views,
                                   "raise the views at every other stop wherever the robot walks (walls fix the heading)");
  o.max_view_turn_per_stop = deg * p.get_in_range("footsteps.max_view_turn_per_stop_deg", o.max_view_turn_per_stop / deg, 1.0, 180.0,
                                                  "the views' centre turns at most this far (plan frame) from one stop to the next");
  o.alternate_max_turn = deg * p.get_in_range("footsteps.alternate_max_turn_deg", o.alternate_max_turn / deg, 0.0, 180.0,
                                              "alternating, a stop turned more than this since the last keeps its head pitch");
  o.max_rejections = p.get_in_range("footsteps.max_rejections", o.max_rejections, 1, 10,
                                    "consecutive chunks the walking controller rejects before the goal fails (the others are planned again)");
  o.waypoint_distance = p.get_in_range("footsteps.waypoint_distance", o.waypoint_distance, 0.0, 5.0,
                                       "m: no plan to a farther goal plans to a waypoint this far toward it first (0: off)");
  o.raise_above = p.get_in_range("footsteps.raise_above", o.raise_above, 0.01, 1.0,
                                 "m above the plan's landings: a cell this high near the path asks for raised views");
  o.settle_s = p.get_in_range("footsteps.settle_s", o.settle_s, 0.01, 5.0, "s standing before the head turns");
  o.hold_s = p.get_in_range("footsteps.hold_s", o.hold_s, 0.01, 5.0, "s the head holds each view");
  o.update_timeout_s = p.get_in_range("footsteps.update_timeout_s", o.update_timeout_s, 0.1, 60.0,
                                      "s to wait for depth_odometry and the heightmap after the views");
  o.plan_timeout_s = p.get_in_range("footsteps.plan_timeout_s", o.plan_timeout_s, 0.5, 600.0, "s to wait for a footstep plan");
  o.plan_retry_s = p.get_in_range("footsteps.plan_retry_s", o.plan_retry_s, 0.5, 600.0,
                                  "s without the planner's answer before the request is sent again");
  o.max_deviation = p.get_in_range("footsteps.max_deviation", o.max_deviation, 0.001, 0.5, "m a stance sole may be off its plan (planar)");
  o.max_special_deviation = p.get_in_range("footsteps.max_special_deviation", o.max_special_deviation, 0.001, 0.5,
                                           "m before a T-step, or a step-over / onto / down from a planar stance");
  if (auto why = nav::validate(o); !why.empty()) throw humanav::runtime::ParamError("footsteps", why);
  return o;
}

nav::FootstepExecutor::Walk to_walk(humanav_msg_WalkState s) {
  using W = nav::FootstepExecutor::Walk;
  switch (s) {
    case humanav_msg_WALK_IDLE: return W::idle;
    case humanav_msg_WALK_WALKING: return W::walking;
    case humanav_msg_WALK_DONE: return W::done;
    case humanav_msg_WALK_REJECTED: return W::rejected;
    case humanav_msg_WALK_FALLEN: return W::fallen;
    case humanav_msg_WALK_MOVING_JOINTS: return W::moving_joints;
  }
  return W::idle;
}

/// The plan's footsteps, or why they are unusable.
std::string read_plan(const humanav_msg_FootstepPlan& m, std::vector<nav::PlanStep>& steps) {
  steps.clear();
  for (uint32_t i = 0; i < m.steps._length; ++i) {
    const auto& f = m.steps._buffer[i];
    const auto action = msg::to_step_action(f.action);
    if (!action) return "step " + std::to_string(i) + " has an unknown action";
    nav::PlanStep s;
    s.foot = msg::to_foot(f.foot);
    s.pose = msg::to_pose2(f.pose);
    s.z = f.z;
    s.action = *action;
    s.height = f.height;
    if (!std::isfinite(s.pose.x) || !std::isfinite(s.pose.y) || !std::isfinite(s.pose.theta) || !std::isfinite(s.z) ||
        !std::isfinite(s.height))
      return "step " + std::to_string(i) + " is not finite";
    steps.push_back(s);
  }
  return "";
}

/// Chapter 5: footstep plans executed with stops, views and replanning (FootstepExecutor).
struct FootstepNavigatorNode {
  explicit FootstepNavigatorNode(Component& c)
      : component(c),
        executor(read_footstep_options(c.params())),
        frame(c.params().get("frame", std::string("odom"), "the heightmap's frame: goals and plans are in it")),
        goal(c.participant(), topics::nav_goal),
        plans(c.participant(), topics::plan_footsteps),
        estimate(c.participant(), topics::depth_odometry_pose),
        odometry(c.participant(), topics::odometry, dds::reader_qos(msg::QosProfile::sensor, 64)),
        walk_status(c.participant(), topics::control_walk_status),
        heightmap(c.participant(), topics::map_heightmap),
        request_out(c.participant(), topics::plan_footstep_goal),
        footsteps_out(c.participant(), topics::control_footsteps),
        head_out(c.participant(), topics::control_joint_trajectory),
        status_out(c) {
    auto& loop = c.loop();
    loop.on_data(estimate, [this](const humanav_msg_Odometry& m, const dds_sample_info_t&) { on_estimate(m); });
    loop.on_data(odometry, [this](const humanav_msg_Odometry& m, const dds_sample_info_t&) { on_odometry(m); });
    loop.on_data(walk_status, [this](const humanav_msg_WalkStatus& m, const dds_sample_info_t&) {
      component.count_in();
      emit(executor.on_walk_status(m.command_id, to_walk(m.state), m.steps_done, std::string(msg::view(m.reason))));
    });
    loop.on_data(heightmap, [this](const humanav_msg_Heightmap& m, const dds_sample_info_t&) { on_heightmap(m); });
    loop.on_data(plans, [this](const humanav_msg_FootstepPlan& m, const dds_sample_info_t&) { on_plan(m); });
    loop.on_data(goal, [this](const humanav_msg_Goal& m, const dds_sample_info_t&) { on_goal(m); });
    c.set_health(humanav_msg_HEALTH_OK, "idle");
  }

  void on_goal(const humanav_msg_Goal& m) {
    component.count_in();
    std::string why = msg::validate_goal(m, frame);
    if (why.empty() && !executor_feet()) why = "the feet's poses are not known yet (no odometry)";
    if (!why.empty()) component.reject(topics::nav_goal.name, why);
    nav::GoalSpec g;
    g.id = m.id;
    if (why.empty()) {
      g.pose = msg::goal_pose2(m);
      g.position_tolerance = m.position_tolerance;
      g.yaw_tolerance = m.yaw_tolerance > 0 ? m.yaw_tolerance : M_PI;
      component.log().info("goal {}: ({:.2f}, {:.2f}) in {} within {:.2f} m", m.id, g.pose.x, g.pose.y, frame, g.position_tolerance);
    }
    emit(executor.on_goal(g, why));
  }

  bool executor_feet() const { return feet.complete() && poses.newest_odometry_stamp().has_value(); }

  void on_plan(const humanav_msg_FootstepPlan& m) {
    if (msg::view(m.header.frame_id) != frame)
      return component.reject(topics::plan_footsteps.name, "frame_id '" + std::string(msg::view(m.header.frame_id)) + "' is not '" + frame + "'");
    std::vector<nav::PlanStep> steps;
    if (auto why = read_plan(m, steps); !why.empty()) return component.reject(topics::plan_footsteps.name, why);
    component.count_in();
    // The planner publishes a failure as an empty plan with epsilon 0 (a found plan has epsilon >= 1).
    const bool found = m.epsilon >= 1.0;
    emit(executor.on_plan(m.goal_id, std::move(steps), found ? "" : "see the footstep_planner's log", found));
  }

  void on_estimate(const humanav_msg_Odometry& m) {
    if (msg::view(m.header.frame_id) != frame) return component.reject(topics::depth_odometry_pose.name, "frame_id is not '" + frame + "'");
    if (!msg::is_valid(m.pose)) return component.reject(topics::depth_odometry_pose.name, "pose is not finite or its quaternion not unit");
    if (!poses.add_estimate(m.header.stamp_ns, msg::to_pose3(m.pose)))
      return component.reject(topics::depth_odometry_pose.name, "stamp not newer than the previous estimate (or no odometry at it)");
    component.count_in();
    update_feet();
    executor.on_measurement(m.header.stamp_ns);
  }

  void on_odometry(const humanav_msg_Odometry& m) {
    if (!msg::is_valid(m.pose) || !msg::is_valid(m.stance_foot_pose))
      return component.reject(topics::odometry.name, "pose is not finite or its quaternion not unit");
    if (!poses.add_odometry(m.header.stamp_ns, msg::to_pose3(m.pose)))
      return component.reject(topics::odometry.name, "stamp not newer than the previous odometry");
    component.count_in();
    const bool first = !feet.sole_in_odom(humanav::robot::Foot::left) && !feet.sole_in_odom(humanav::robot::Foot::right);
    feet.add_odometry(msg::to_foot(m.stance_foot),
                      msg::to_pose3(m.stance_foot_pose));
    if (first) feet.assume_together(nav::FootstepExecutorOptions{}.separation);   // it starts standing (sim, robot driver)
    stamp = m.header.stamp_ns;
    update_feet();
    emit(executor.tick(stamp));
  }

  /// Both soles in the plan frame: odometry's soles, corrected as depth_odometry corrected the torso.
  void update_feet() {
    if (!feet.complete()) return;
    using humanav::robot::Foot;
    // Before depth_odometry's first pose the odom frame is the corrected one (it anchors there).
    auto corrected = [&](Foot foot) { return humanav::geometry::to_pose2(feet.sole_in_map(foot, poses).value_or(*feet.sole_in_odom(foot))); };
    nav::Feet f;
    f.left = corrected(Foot::left);
    f.right = corrected(Foot::right);
    f.stance = feet.stance();
    executor.on_feet(f);
  }

  void on_heightmap(const humanav_msg_Heightmap& m) {
    if (msg::view(m.header.frame_id) != frame) return component.reject(topics::map_heightmap.name, "frame_id is not '" + frame + "'");
    auto grid = std::make_shared<humanav::grid::HeightGrid>();
    if (auto why = msg::to_height_grid(m, *grid); !why.empty()) return component.reject(topics::map_heightmap.name, why);
    component.count_in();
    executor.on_heightmap(m.header.stamp_ns, std::move(grid));
  }

  void emit(const nav::ExecutorOutput& out) {
    for (const auto& note : out.notes) component.log().info("goal {}: {}", executor.status().goal_id, note);
    if (out.request) send_request(*out.request);
    if (out.footsteps) send_footsteps(*out.footsteps);
    if (out.head) send_head(*out.head);
    if (out.status) status_out.publish(*out.status, stamp, frame.c_str());
    else if (stamp - last_status >= 1'000'000'000) status_out.publish(executor.status(), stamp, frame.c_str());
    else return;
    last_status = stamp;
  }

  void send_request(const nav::PlanRequest& r) {
    msg::Owned<humanav_msg_Goal> g;
    g->header.stamp_ns = stamp;
    msg::assign(g->header.frame_id, frame);
    g->id = r.id;
    g->pose = msg::to_pose_msg(humanav::geometry::to_pose3(r.goal));
    g->position_tolerance = r.position_tolerance;
    g->yaw_tolerance = r.yaw_tolerance >= M_PI ? 0.0 : r.yaw_tolerance;   // 0: any heading (planner convention)
    request_out.write(*g);
    component.count_out();
  }

  void send_footsteps(const nav::FootstepCommandOut& c) {
    msg::Owned<humanav_msg_FootstepCommand> m;
    m->header.stamp_ns = stamp;
    msg::assign(m->header.frame_id, "stance_sole");
    m->id = c.id;
    m->replace = true;
    auto dst = msg::resize(m->steps, c.steps.size());
    for (size_t i = 0; i < c.steps.size(); ++i) {
      dst[i].swing_foot = msg::to_msg(c.steps[i].swing);
      dst[i].displacement = msg::to_msg(c.steps[i].displacement);
      dst[i].action = msg::to_msg(c.steps[i].action);
      dst[i].height = c.steps[i].height;
    }
    footsteps_out.write(*m);
    component.count_out();
  }

  void send_head(const nav::HeadCommand& h) {
    msg::Owned<humanav_msg_JointTrajectory> t;
    t->header.stamp_ns = stamp;
    t->id = h.id;
    auto names = msg::resize(t->joint_names, 2);
    msg::assign(names[0], "HeadYaw");
    msg::assign(names[1], "HeadPitch");
    auto points = msg::resize(t->points, 1);
    auto positions = msg::resize(points[0].positions, 2);
    positions[0] = h.yaw;
    positions[1] = h.pitch;
    points[0].time_from_start_ns = static_cast<int64_t>(h.seconds * 1e9);
    head_out.write(*t);
    component.count_out();
  }

  Component& component;
  nav::FootstepExecutor executor;
  std::string frame;
  humanav::robot::MapPoseTracker poses;
  humanav::robot::FeetTracker feet;
  int64_t stamp = 0, last_status = 0;
  dds::Reader<humanav_msg_Goal> goal;
  dds::Reader<humanav_msg_FootstepPlan> plans;
  dds::Reader<humanav_msg_Odometry> estimate;
  dds::Reader<humanav_msg_Odometry> odometry;
  dds::Reader<humanav_msg_WalkStatus> walk_status;
  dds::Reader<humanav_msg_Heightmap> heightmap;
  dds::Writer<humanav_msg_Goal> request_out;
  dds::Writer<humanav_msg_FootstepCommand> footsteps_out;
  dds::Writer<humanav_msg_JointTrajectory> head_out;
  StatusPublisher status_out;
};

}  // namespace

int main(int argc, char** argv) {
  return humanav::runtime::run_component(argc, argv, "navigator", [](Component& c) {
    const auto mode = c.params().get_choice("control", "velocity", {"velocity", "footsteps"},
                                            "velocity: 2D paths (chapter 4); footsteps: footstep plans in clutter (chapter 5)");
    if (mode == "footsteps") c.emplace<FootstepNavigatorNode>(c);
    else c.emplace<NavigatorNode>(c);
  });
}
