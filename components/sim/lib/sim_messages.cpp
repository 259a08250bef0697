#include <humanav/sim/sim_messages.hpp>

#include <humanav/msg/eigen.hpp>
#include <humanav/msg/footstep.hpp>
#include <humanav/msg/joints.hpp>

#include <cmath>
#include <set>

namespace humanav::sim::messages {
namespace {

constexpr size_t kMaxSteps = 1000;
constexpr size_t kMaxTrajectoryPoints = 10000;

bool finite(double v) { return std::isfinite(v); }

using msg::to_foot;
using msg::to_msg;

humanav_msg_WalkState to_msg(WalkState s) {
  switch (s) {
    case WalkState::idle: return humanav_msg_WALK_IDLE;
    case WalkState::walking: return humanav_msg_WALK_WALKING;
    case WalkState::done: return humanav_msg_WALK_DONE;
    case WalkState::rejected: return humanav_msg_WALK_REJECTED;
    case WalkState::fallen: return humanav_msg_WALK_FALLEN;
    case WalkState::moving_joints: return humanav_msg_WALK_MOVING_JOINTS;
  }
  return humanav_msg_WALK_IDLE;
}

}  // namespace

void stamp_header(humanav_msg_Header& h, int64_t stamp_ns, const char* frame, uint32_t seq) {
  h.stamp_ns = stamp_ns;
  h.seq = seq;
  msg::assign(h.frame_id, frame);
}

Converted<JointTrajectory> to_joint_trajectory(const humanav_msg_JointTrajectory& m, const robot::RobotModel& model) {
  Converted<JointTrajectory> out;
  auto& t = out.value;
  t.id = m.id;
  if (m.joint_names._length == 0) return {t, "trajectory names no joints"};
  if (m.points._length == 0) return {t, "trajectory has no points"};
  if (m.points._length > kMaxTrajectoryPoints) return {t, "trajectory has more than 10000 points"};
  std::set<std::string> seen;
  for (auto name : msg::view(m.joint_names)) {
    std::string n(msg::view(name));
    if (!model.find_joint(n) || !model.joints()[*model.find_joint(n)].movable()) return {t, "unknown joint '" + n + "'"};
    if (!seen.insert(n).second) return {t, "joint '" + n + "' listed twice"};
    t.joint_names.push_back(n);
  }
  int64_t previous = -1;
  for (const auto& p : msg::view(m.points)) {
    if (p.positions._length != m.joint_names._length)
      return {t, "a point has " + std::to_string(p.positions._length) + " positions for " +
                     std::to_string(m.joint_names._length) + " joints"};
    if (p.time_from_start_ns <= previous) return {t, "point times must increase"};
    previous = p.time_from_start_ns;
    JointTrajectoryPoint point;
    point.time_from_start_ns = p.time_from_start_ns;
    for (double v : msg::view(p.positions)) {
      if (!finite(v)) return {t, "a position is not finite"};
      point.positions.push_back(v);
    }
    t.points.push_back(std::move(point));
  }
  return out;
}

Converted<FootstepCommand> to_footstep_command(const humanav_msg_FootstepCommand& m) {
  Converted<FootstepCommand> out;
  auto& c = out.value;
  c.id = m.id;
  c.replace = m.replace;
  if (m.steps._length > kMaxSteps) return {c, "more than 1000 footsteps in one command"};
  for (const auto& s : msg::view(m.steps)) {
    if (s.swing_foot != humanav_msg_FOOT_LEFT && s.swing_foot != humanav_msg_FOOT_RIGHT) return {c, "unknown swing foot"};
    auto action = msg::to_step_action(s.action);
    if (!action) return {c, "unknown footstep action " + std::to_string(static_cast<int>(s.action))};
    if (!finite(s.displacement.x) || !finite(s.displacement.y) || !finite(s.displacement.theta) || !finite(s.height))
      return {c, "a footstep is not finite"};
    c.steps.push_back({to_foot(s.swing_foot), msg::to_pose2(s.displacement), *action, s.height});
  }
  return out;
}

Converted<WalkCommand> to_walk_command(const humanav_msg_WalkCommand& m) {
  Converted<WalkCommand> out{{m.id, m.vx, m.vy, m.vtheta}, ""};
  if (!finite(m.vx) || !finite(m.vy) || !finite(m.vtheta)) out.error = "walk velocity is not finite";
  return out;
}

msg::Owned<humanav_msg_JointState> to_joint_state_msg(const JointReading& r, const robot::RobotModel& model) {
  msg::Owned<humanav_msg_JointState> m;
  stamp_header(m->header, r.stamp_ns, "", 0);
  msg::to_joint_state_msg(model.variable_names(), r.positions, *m);
  return m;
}

msg::Owned<humanav_msg_Imu> to_imu_msg(const ImuSample& s) {
  msg::Owned<humanav_msg_Imu> m;
  stamp_header(m->header, s.stamp_ns, "ImuTorsoAccelerometer", 0);
  m->roll = s.reading.roll;
  m->pitch = s.reading.pitch;
  m->angular_velocity = msg::to_msg(s.reading.angular_velocity);
  m->linear_acceleration = msg::to_msg(s.reading.linear_acceleration);
  return m;
}

msg::Owned<humanav_msg_Odometry> to_odometry_msg(const OdometrySample& s) {
  msg::Owned<humanav_msg_Odometry> m;
  stamp_header(m->header, s.stamp_ns, "odom", 0);
  msg::assign(m->child_frame_id, "torso");
  m->pose = msg::to_pose_msg(s.torso);
  m->stance_foot = to_msg(s.stance);
  m->stance_foot_pose = msg::to_pose_msg(s.stance_sole);
  return m;
}

msg::Owned<humanav_msg_GroundTruth> to_ground_truth_msg(const GroundTruthSample& s, const robot::RobotModel& model) {
  msg::Owned<humanav_msg_GroundTruth> m;
  stamp_header(m->header, s.stamp_ns, "map", 0);
  m->torso = msg::to_pose_msg(s.torso);
  auto names = model.variable_names();
  auto out_names = msg::resize(m->joint_names, names.size());
  for (size_t i = 0; i < names.size(); ++i) msg::assign(out_names[i], names[i]);
  auto q = msg::resize(m->joint_positions, names.size());
  for (size_t i = 0; i < names.size(); ++i) q[i] = s.joints[static_cast<Eigen::Index>(i)];
  auto contacts = msg::resize(m->contacts, s.contacts.size() + s.self_contacts.size());
  size_t k = 0;
  for (const auto& c : s.contacts) {
    msg::assign(contacts[k].robot_link, c.link);
    msg::assign(contacts[k].object, c.object);
    contacts[k].point = msg::to_msg(c.point);
    contacts[k++].depth = c.depth;
  }
  for (const auto& c : s.self_contacts) {
    msg::assign(contacts[k].robot_link, c.link_a);
    msg::assign(contacts[k++].object, "self:" + c.link_b);
  }
  m->fallen = s.fallen;
  m->collisions_total = s.counters.world_collisions;
  m->falls_total = s.counters.falls;
  m->self_collisions_total = s.counters.self_collisions;
  msg::assign(m->last_event, s.last_event);
  return m;
}

msg::Owned<humanav_msg_WalkStatus> to_walk_status_msg(const WalkStatus& s, int64_t stamp_ns) {
  msg::Owned<humanav_msg_WalkStatus> m;
  stamp_header(m->header, stamp_ns, "", 0);
  m->command_id = s.command_id;
  m->state = to_msg(s.state);
  m->steps_done = s.steps_done;
  m->steps_queued = s.steps_queued;
  m->stance_foot = to_msg(s.stance_foot);
  msg::assign(m->reason, s.reason);
  return m;
}

}  // namespace humanav::sim::messages
