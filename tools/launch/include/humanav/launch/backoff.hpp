#pragma once
// The delay before restarting a crashed component: exponential, capped, and forgiven after a
// stable run, so a component that crashes in a loop does not burn the CPU while one that
// crashes once a day restarts at once.

#include <algorithm>
#include <chrono>

namespace humanav::launch {

struct BackoffPolicy {
  std::chrono::milliseconds initial{500};        // delay after the first crash
  std::chrono::milliseconds max{10'000};         // doubling stops here
  std::chrono::milliseconds stable_after{10'000};  // a run this long resets the delay to `initial`
};

class RestartBackoff {
 public:
  explicit RestartBackoff(BackoffPolicy policy = {}) : policy_(policy) {}

  /// The delay before the next start, given how long the run that just ended lasted.
  std::chrono::milliseconds next_delay(std::chrono::milliseconds uptime) {
    if (current_.count() == 0 || uptime >= policy_.stable_after) current_ = policy_.initial;
    else current_ = std::min(current_ * 2, policy_.max);
    return current_;
  }

 private:
  BackoffPolicy policy_;
  std::chrono::milliseconds current_{0};
};

}  // namespace humanav::launch
