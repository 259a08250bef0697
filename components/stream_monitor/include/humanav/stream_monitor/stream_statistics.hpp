#pragma once
// Rate, latency and sequence gaps of one stream over a sliding window.

#include <cstdint>
#include <deque>
#include <optional>

namespace humanav::stream_monitor {

struct StreamReport {
  uint64_t received = 0;
  uint64_t missed = 0;       // gaps in header sequence numbers since the start
  double rate_hz = 0;        // over the window
  double latency_median_ms = 0;
  double latency_p99_ms = 0;
};

class StreamStatistics {
 public:
  explicit StreamStatistics(int64_t window_ns = 5'000'000'000);

  /// One received sample: producer stamp and sequence, local receive time (same clock).
  void add(int64_t stamp_ns, uint32_t seq, int64_t receive_ns);
  StreamReport report(int64_t now_ns);

 private:
  struct Arrival {
    int64_t receive_ns;
    double latency_ms;
  };
  int64_t window_ns_;
  std::deque<Arrival> window_;
  uint64_t received_ = 0;
  uint64_t missed_ = 0;
  std::optional<uint32_t> last_seq_;
};

}  // namespace humanav::stream_monitor
