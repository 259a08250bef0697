#pragma once
// SIGINT/SIGTERM as a callback: the signals are blocked in every thread (Cyclone's included,
// which start later — construct this first in main) and handled on a dedicated thread with
// sigwait, so nothing async-signal-unsafe runs in a signal handler.

#include <csignal>
#include <functional>
#include <thread>

namespace humanav::runtime {

class StopSignal {
 public:
  StopSignal();
  ~StopSignal();
  StopSignal(const StopSignal&) = delete;
  StopSignal& operator=(const StopSignal&) = delete;

  /// Calls `on_stop` (on the signal thread) when SIGINT or SIGTERM arrives; once.
  void start(std::function<void()> on_stop);
  /// Ends the waiting thread; on_stop is not called after this returns (the destructor does it too).
  void finish();

 private:
  sigset_t set_;
  std::thread thread_;
};

}  // namespace humanav::runtime
