#include <humanav/dds/wait_loop.hpp>

#include <algorithm>

namespace humanav::dds {

WaitLoop::WaitLoop(const Participant& participant)
    : waitset_(check(dds_create_waitset(participant.handle()), "dds_create_waitset")),
      guard_(check(dds_create_guardcondition(participant.handle()), "dds_create_guardcondition")) {
  check(dds_waitset_attach(waitset_.handle(), guard_.handle(), 0), "dds_waitset_attach guard");
}

WaitLoop::~WaitLoop() {
  conditions_.clear();
  guard_.reset();
  waitset_.reset();
}

void WaitLoop::attach(dds_entity_t reader, std::function<void()> fn) {
  Entity condition(check(dds_create_readcondition(reader, DDS_ANY_STATE), "dds_create_readcondition"));
  handlers_.emplace_back(condition.handle(), std::move(fn));
  check(dds_waitset_attach(waitset_.handle(), condition.handle(), static_cast<dds_attach_t>(handlers_.size())),
        "dds_waitset_attach");
  conditions_.push_back(std::move(condition));
}

void WaitLoop::every(std::chrono::nanoseconds period, std::function<void()> fn) {
  timers_.push_back(Timer{period, Clock::now() + period, std::move(fn)});
}

void WaitLoop::stop() {
  stopped_ = true;
  dds_set_guardcondition(guard_.handle(), true);
}

void WaitLoop::fire_due_timers() {
  auto now = Clock::now();
  for (auto& t : timers_) {
    if (now < t.next) continue;
    t.next += t.period;
    if (t.next < now) t.next = now + t.period;  // fell behind: skip missed ticks
    t.fn();
  }
}

WaitLoop::Clock::time_point WaitLoop::next_deadline(Clock::time_point limit) const {
  for (auto& t : timers_) limit = std::min(limit, t.next);
  return limit;
}

bool WaitLoop::spin_once(std::chrono::nanoseconds timeout) {
  if (stopped_) return false;
  auto deadline = next_deadline(Clock::now() + timeout);
  auto wait = std::max<std::chrono::nanoseconds>(deadline - Clock::now(), std::chrono::nanoseconds(0));
  std::vector<dds_attach_t> triggered(handlers_.size() + 1);
  int n = check(dds_waitset_wait(waitset_.handle(), triggered.data(), triggered.size(), wait.count()),
                "dds_waitset_wait");
  for (int i = 0; i < n && !stopped_; ++i) {
    if (triggered[i] == 0) continue;  // guard
    handlers_[triggered[i] - 1].second();
  }
  if (!stopped_) fire_due_timers();
  return !stopped_;
}

void WaitLoop::run() {
  while (spin_once(std::chrono::seconds(1))) {
  }
}

void WaitLoop::run_for(std::chrono::nanoseconds duration) {
  auto end = Clock::now() + duration;
  while (!stopped_ && Clock::now() < end) {
    spin_once(std::min<std::chrono::nanoseconds>(end - Clock::now(), std::chrono::seconds(1)));
  }
}

}  // namespace humanav::dds
