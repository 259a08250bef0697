#pragma once
// The simulator's data as IDL messages and the motion commands from IDL messages, validated:
// the adapter between the sim library and its node (generic conversions are in common/msg).

#include <humanav/msg/message.hpp>
#include <humanav/msg/types.hpp>
#include <humanav/robot/robot_model.hpp>
#include <humanav/sim/simulator.hpp>

#include <string>

namespace humanav::sim::messages {

template <class T>
struct Converted {
  T value;
  std::string error;   // empty when the message was valid
};

Converted<JointTrajectory> to_joint_trajectory(const humanav_msg_JointTrajectory& m, const robot::RobotModel& model);
Converted<FootstepCommand> to_footstep_command(const humanav_msg_FootstepCommand& m);
Converted<WalkCommand> to_walk_command(const humanav_msg_WalkCommand& m);

void stamp_header(humanav_msg_Header& h, int64_t stamp_ns, const char* frame, uint32_t seq);

msg::Owned<humanav_msg_JointState> to_joint_state_msg(const JointReading& r, const robot::RobotModel& model);
msg::Owned<humanav_msg_Imu> to_imu_msg(const ImuSample& s);
msg::Owned<humanav_msg_Odometry> to_odometry_msg(const OdometrySample& s);
msg::Owned<humanav_msg_GroundTruth> to_ground_truth_msg(const GroundTruthSample& s, const robot::RobotModel& model);
msg::Owned<humanav_msg_WalkStatus> to_walk_status_msg(const WalkStatus& s, int64_t stamp_ns);

}  // namespace humanav::sim::messages
