#pragma once
// The hand-over between the take thread and the writer thread: unbounded in count, bounded in
// bytes (internal to humanav_recorder).

#include <humanav/dds/raw.hpp>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>

namespace humanav::record {

struct QueuedSample {
  size_t topic_index;
  dds::RawSample sample;
};

class SampleQueue {
 public:
  explicit SampleQueue(uint64_t max_bytes) : max_bytes_(max_bytes) {}

  /// False (and the sample is not queued) when the queue already holds max_bytes.
  bool push(QueuedSample&& item) {
    {
      std::lock_guard lock(mutex_);
      if (bytes_ + item.sample.cdr.size() > max_bytes_ && !items_.empty()) return false;
      bytes_ += item.sample.cdr.size();
      items_.push_back(std::move(item));
    }
    ready_.notify_one();
    return true;
  }

  /// Moves everything queued into `out` (empty), waiting up to `timeout` for something to
  /// arrive. False once the queue is closed and empty.
  bool pop_all(std::deque<QueuedSample>& out, std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    ready_.wait_for(lock, timeout, [this] { return !items_.empty() || closed_; });
    out.swap(items_);
    items_.clear();
    bytes_ = 0;
    return !(closed_ && out.empty());
  }

  /// Wakes the consumer; it gets what is still queued, then pop_all() returns false.
  void close() {
    {
      std::lock_guard lock(mutex_);
      closed_ = true;
    }
    ready_.notify_all();
  }

  uint64_t bytes() const {
    std::lock_guard lock(mutex_);
    return bytes_;
  }

 private:
  const uint64_t max_bytes_;
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<QueuedSample> items_;
  uint64_t bytes_ = 0;
  bool closed_ = false;
};

}  // namespace humanav::record
