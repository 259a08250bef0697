#pragma once
// The robot-state inputs of a ViewCollector consumer (depth_odometry, heightmap): odometry,
// joint readings and the walk status, validated and handed to `sink` (anything with
// add_odometry / add_joints / add_walk_status returning why it refused), bad samples dropped
// with a log line. Shared by both nodes so that they validate and feed the same way and form
// the same combined clouds. Header-only: nodes link humanav_runtime, the libraries do not.

#include <humanav/msg/eigen.hpp>
#include <humanav/msg/joints.hpp>
#include <humanav/robot/robot_model.hpp>
#include <humanav/runtime/component.hpp>
#include <humanav/topics.hpp>

#include <functional>
#include <string>
#include <vector>

namespace humanav::depth_odometry {

template <class Sink>
class ViewInputs {
 public:
  /// `after_odometry` runs after every accepted odometry sample (e.g. to integrate waiting clouds).
  ViewInputs(runtime::Component& c, const robot::RobotModel& nominal, Sink& sink,
             std::function<void(const humanav_msg_Odometry&)> after_odometry = {})
      : component_(c),
        sink_(sink),
        after_odometry_(std::move(after_odometry)),
        names_(nominal.variable_names()),
        odometry_(c.participant(), topics::odometry, dds::reader_qos(msg::QosProfile::sensor, 64)),
        joints_(c.participant(), topics::joints_state, dds::reader_qos(msg::QosProfile::sensor, 64)),
        walk_status_(c.participant(), topics::control_walk_status) {
    auto& loop = c.loop();
    loop.on_data(odometry_, [this](const humanav_msg_Odometry& m, const dds_sample_info_t&) { on_odometry(m); });
    loop.on_data(joints_, [this](const humanav_msg_JointState& m, const dds_sample_info_t&) { on_joints(m); });
    loop.on_data(walk_status_, [this](const humanav_msg_WalkStatus& m, const dds_sample_info_t&) {
      sink_.add_walk_status(m.header.stamp_ns, m.state == humanav_msg_WALK_WALKING);
      component_.count_in();
    });
  }

 private:
  void on_odometry(const humanav_msg_Odometry& m) {
    if (!msg::is_valid(m.pose) || !msg::is_valid(m.stance_foot_pose))
      return component_.reject(topics::odometry.name, "pose is not finite or its quaternion not unit");
    if (auto why = sink_.add_odometry(m.header.stamp_ns, msg::to_pose3(m.pose), msg::to_pose3(m.stance_foot_pose)); !why.empty())
      return component_.reject(topics::odometry.name, why);
    component_.count_in();
    if (after_odometry_) after_odometry_(m);
  }

  void on_joints(const humanav_msg_JointState& m) {
    if (auto why = msg::read_joint_positions(m, names_, q_); !why.empty()) return component_.reject(topics::joints_state.name, why);
    if (auto why = sink_.add_joints(m.header.stamp_ns, q_); !why.empty()) return component_.reject(topics::joints_state.name, why);
    component_.count_in();
  }

  runtime::Component& component_;
  Sink& sink_;
  std::function<void(const humanav_msg_Odometry&)> after_odometry_;
  std::vector<std::string> names_;
  Eigen::VectorXd q_;
  dds::Reader<humanav_msg_Odometry> odometry_;
  dds::Reader<humanav_msg_JointState> joints_;
  dds::Reader<humanav_msg_WalkStatus> walk_status_;
};

}  // namespace humanav::depth_odometry
