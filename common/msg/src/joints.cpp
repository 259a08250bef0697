#include <humanav/msg/joints.hpp>

#include <cmath>
#include <unordered_map>

namespace humanav::msg {

void to_joint_state_msg(const std::vector<std::string>& names, const Eigen::VectorXd& positions,
                        humanav_msg_JointState& state) {
  auto out_names = resize(state.name, names.size());
  for (size_t i = 0; i < names.size(); ++i) assign(out_names[i], names[i]);
  auto q = resize(state.position, names.size());
  for (size_t i = 0; i < names.size(); ++i) q[i] = positions[static_cast<Eigen::Index>(i)];
  resize(state.velocity, 0);
  resize(state.effort, 0);
}

std::string read_joint_positions(const humanav_msg_JointState& state, const std::vector<std::string>& names,
                                 Eigen::VectorXd& positions) {
  if (state.name._length != state.position._length)
    return std::to_string(state.name._length) + " names but " + std::to_string(state.position._length) + " positions";
  std::unordered_map<std::string_view, double> by_name;
  for (uint32_t i = 0; i < state.name._length; ++i) by_name[view(state.name._buffer[i])] = state.position._buffer[i];
  positions.resize(static_cast<Eigen::Index>(names.size()));
  for (size_t i = 0; i < names.size(); ++i) {
    auto it = by_name.find(names[i]);
    if (it == by_name.end()) return "joint " + names[i] + " missing";
    if (!std::isfinite(it->second)) return "joint " + names[i] + " is not finite";
    positions[static_cast<Eigen::Index>(i)] = it->second;
  }
  return "";
}

std::string read_joint_positions_or_nan(const humanav_msg_JointState& state, const std::vector<std::string>& names,
                                        Eigen::VectorXd& positions, std::vector<std::string>* missing) {
  if (state.name._length != state.position._length)
    return std::to_string(state.name._length) + " names but " + std::to_string(state.position._length) + " positions";
  std::unordered_map<std::string_view, double> by_name;
  for (uint32_t i = 0; i < state.name._length; ++i) by_name[view(state.name._buffer[i])] = state.position._buffer[i];
  positions.resize(static_cast<Eigen::Index>(names.size()));
  if (missing) missing->clear();
  for (size_t i = 0; i < names.size(); ++i) {
    auto it = by_name.find(names[i]);
    const bool usable = it != by_name.end() && std::isfinite(it->second);
    positions[static_cast<Eigen::Index>(i)] = usable ? it->second : std::nan("");
    if (!usable && missing) missing->push_back(names[i]);
  }
  return "";
}

}  // namespace humanav::msg
