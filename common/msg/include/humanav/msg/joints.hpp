#pragma once
// JointState messages <-> joint vectors ordered by a list of names.

#include <humanav/msg/message.hpp>
#include <humanav/msg/types.hpp>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace humanav::msg {

/// Fills name and position (velocity and effort left empty).
void to_joint_state_msg(const std::vector<std::string>& names, const Eigen::VectorXd& positions,
                        humanav_msg_JointState& state);

/// Positions in the order of `names`, looked up by name in the message. Returns an empty
/// string on success, or why the message cannot be used (sizes, a missing joint, NaN).
std::string read_joint_positions(const humanav_msg_JointState& state, const std::vector<std::string>& names,
                                 Eigen::VectorXd& positions);

/// Like read_joint_positions(), but a joint the message lacks or reports as non-finite reads as
/// NaN instead of refusing the whole message (for a consumer that needs only some joints and
/// decides itself, e.g. skipping a calibration posture whose chain misses a reading). Returns
/// why the message is unusable (name and position counts differ), else empty; `missing` gets
/// the names read as NaN.
std::string read_joint_positions_or_nan(const humanav_msg_JointState& state, const std::vector<std::string>& names,
                                        Eigen::VectorXd& positions, std::vector<std::string>* missing = nullptr);

}  // namespace humanav::msg
