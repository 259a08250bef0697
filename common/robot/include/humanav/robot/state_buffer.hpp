#pragma once
// Recent stamped values (joint readings, odometry or localization poses) queried at another
// stamp, e.g. the robot's state when a depth image was taken. Values between two samples are
// interpolated; stamps outside the buffered span are refused.

#include <humanav/geometry/se3.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cstdint>
#include <deque>
#include <iterator>
#include <optional>
#include <utility>

namespace humanav::robot {

template <class T>
struct Interpolate;

template <>
struct Interpolate<geometry::Pose3> {
  static geometry::Pose3 between(const geometry::Pose3& a, const geometry::Pose3& b, double t) {
    return geometry::interpolate(a, b, t);
  }
};

template <>
struct Interpolate<Eigen::VectorXd> {
  static Eigen::VectorXd between(const Eigen::VectorXd& a, const Eigen::VectorXd& b, double t) {
    return (1.0 - t) * a + t * b;
  }
};

template <class T>
class StampedBuffer {
 public:
  /// Keeps samples of the last `span_ns`; `tolerance_ns` lets a query slightly outside the
  /// buffered span use the nearest sample (sensor stamps are not exactly aligned).
  explicit StampedBuffer(int64_t span_ns = 5'000'000'000, int64_t tolerance_ns = 30'000'000)
      : span_ns_(span_ns), tolerance_ns_(tolerance_ns) {}

  /// Adds a sample; false (and ignored) when older than the newest one.
  bool add(int64_t stamp_ns, T value) {
    if (!samples_.empty() && stamp_ns <= samples_.back().first) return false;
    samples_.emplace_back(stamp_ns, std::move(value));
    while (samples_.size() > 2 && samples_.front().first < stamp_ns - span_ns_) samples_.pop_front();
    return true;
  }

  /// The value at `stamp_ns`, or nullopt when it is outside the buffer (plus tolerance).
  std::optional<T> at(int64_t stamp_ns) const {
    if (samples_.empty()) return std::nullopt;
    if (stamp_ns <= samples_.front().first)
      return samples_.front().first - stamp_ns <= tolerance_ns_ ? std::optional<T>(samples_.front().second) : std::nullopt;
    if (stamp_ns >= samples_.back().first)
      return stamp_ns - samples_.back().first <= tolerance_ns_ ? std::optional<T>(samples_.back().second) : std::nullopt;
    auto after = std::lower_bound(samples_.begin(), samples_.end(), stamp_ns,
                                  [](const auto& s, int64_t t) { return s.first < t; });
    auto before = std::prev(after);
    double t = static_cast<double>(stamp_ns - before->first) / static_cast<double>(after->first - before->first);
    return Interpolate<T>::between(before->second, after->second, t);
  }

  bool empty() const { return samples_.empty(); }
  std::optional<int64_t> newest_stamp() const {
    return samples_.empty() ? std::nullopt : std::optional<int64_t>(samples_.back().first);
  }
  const T* newest() const { return samples_.empty() ? nullptr : &samples_.back().second; }
  void clear() { samples_.clear(); }

 private:
  int64_t span_ns_, tolerance_ns_;
  std::deque<std::pair<int64_t, T>> samples_;
};

using PoseBuffer = StampedBuffer<geometry::Pose3>;
using JointBuffer = StampedBuffer<Eigen::VectorXd>;

}  // namespace humanav::robot
