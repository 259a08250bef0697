#pragma once
// The numbers of `humanav topic hz`: arrival rate, spread of the intervals, bandwidth and latency
// over a sliding time window, like `ros2 topic hz` plus `ros2 topic bw`.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <iosfwd>
#include <optional>

namespace humanav::topic {

struct Arrival {
  int64_t receive_ns;                      // wall clock when taken
  size_t bytes;                            // serialized size, encapsulation header included
  int64_t source_timestamp_ns;             // the writer's DDS timestamp
  std::optional<int64_t> header_stamp_ns;  // Header.stamp_ns when the type starts with a Header
  std::optional<uint32_t> header_seq;
};

struct LatencySummary {
  double median_ms, p99_ms, max_ms;
};

struct RateReport {
  size_t samples;  // in the window
  double window_s;
  double rate_hz;
  double min_interval_s, max_interval_s, std_interval_s;
  double bytes_per_s, mean_bytes;
  LatencySummary source_latency;                 // receive - source timestamp
  std::optional<LatencySummary> header_latency;  // receive - header.stamp_ns
  uint64_t lost;                                 // header.seq gaps since the start
};

class RateStatistics {
 public:
  explicit RateStatistics(int64_t window_ns) : window_ns_(window_ns) {}

  void add(const Arrival& arrival);
  /// Statistics of the arrivals within the window ending at `now_ns`; nullopt with fewer than two.
  std::optional<RateReport> report(int64_t now_ns);
  size_t total() const { return total_; }

 private:
  int64_t window_ns_;
  std::deque<Arrival> window_;
  size_t total_ = 0;
  uint64_t lost_ = 0;
  std::optional<uint32_t> last_seq_;
};

/// Prints one report as an indented block ("average rate: 30.001 Hz" ...).
void print_report(std::ostream& out, const RateReport& report);

}  // namespace humanav::topic
