#pragma once
// The event loop of a component: reader callbacks, periodic timers and a thread-safe stop.

#include <humanav/dds/error.hpp>
#include <humanav/dds/participant.hpp>
#include <humanav/dds/reader.hpp>

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <vector>

namespace humanav::dds {

class WaitLoop {
 public:
  using Clock = std::chrono::steady_clock;

  explicit WaitLoop(const Participant& participant);
  ~WaitLoop();
  WaitLoop(const WaitLoop&) = delete;
  WaitLoop& operator=(const WaitLoop&) = delete;

  /// Calls fn(const T&, const dds_sample_info_t&) for every valid sample of `reader`.
  template <msg::IdlType T, class Fn>
  void on_data(Reader<T>& reader, Fn fn) {
    attach(reader.handle(), [&reader, fn = std::move(fn)]() mutable { reader.take_each(fn); });
  }
  /// Calls fn() when `entity` (a reader) has data; fn must take it.
  void attach(dds_entity_t reader, std::function<void()> fn);
  /// Calls fn() every `period`, first after one period.
  void every(std::chrono::nanoseconds period, std::function<void()> fn);

  /// Runs until stop() (from any thread or a signal-handling thread).
  void run();
  /// Runs until stop() or `duration` has passed.
  void run_for(std::chrono::nanoseconds duration);
  /// Handles what is ready, waiting at most `timeout`; false once stopped.
  bool spin_once(std::chrono::nanoseconds timeout);
  void stop();
  bool stopped() const { return stopped_.load(); }

 private:
  struct Timer {
    std::chrono::nanoseconds period;
    Clock::time_point next;
    std::function<void()> fn;
  };
  void fire_due_timers();
  Clock::time_point next_deadline(Clock::time_point limit) const;

  Entity waitset_;
  Entity guard_;
  std::vector<std::pair<dds_entity_t, std::function<void()>>> handlers_;
  std::vector<Entity> conditions_;
  std::vector<Timer> timers_;
  std::atomic<bool> stopped_{false};
};

}  // namespace humanav::dds
