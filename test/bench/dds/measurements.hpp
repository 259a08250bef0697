#pragma once
// What one benchmark process reports, read the same way from our roles and from ddsperf, and
// summarised the same way for both: per-second windows, warm-up and wind-down windows dropped,
// the median of the rest.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace humanav::bench {

/// One second of round trips: one-way latency (half the round trip) percentiles.
struct LatencyWindow {
  double t_s = 0;
  uint64_t count = 0;
  double median_us = 0;
  double p99_us = 0;
};

/// Samples received by a subscriber so far, at time t_s.
struct ReceivedSoFar {
  double t_s = 0;
  uint64_t total = 0;
};

/// Percentile of sorted values picked as ddsperf does (raw[n - ceil(n * (100 - pct) / 100)]).
double ddsperf_percentile(const std::vector<int64_t>& sorted, int pct);

// Lines of our ping and sub roles.
std::string format_line(const LatencyWindow& w);   // "latency t=1.000 count=1700 median_us=282.1 p99_us=466.3"
std::string format_line(const ReceivedSoFar& r);   // "received t=1.000 total=3231"
std::optional<LatencyWindow> parse_latency_line(const std::string& line);
std::optional<ReceivedSoFar> parse_received_line(const std::string& line);

// Lines of `ddsperf ping` ("[pid] 2.000  host:pid size 921612 mean ... 50% 282.7us ... 99% 766.3us ... cnt 1493")
// and `ddsperf sub` ("[pid] 3.000  size 921612 total 7018 lost 0 delta 3231 ...").
std::optional<LatencyWindow> parse_ddsperf_ping_line(const std::string& line);
std::optional<ReceivedSoFar> parse_ddsperf_sub_line(const std::string& line);

struct LatencySummary {
  double median_us;
  double p99_us;
  size_t windows;  // used for the summary
};

/// Median over the steady windows of the window medians and of the window p99s.
std::optional<LatencySummary> summarize_latency(std::vector<LatencyWindow> windows);
/// Median over the steady windows of samples per second.
std::optional<double> summarize_throughput(const std::vector<ReceivedSoFar>& progress);

double median(std::vector<double> values);

}  // namespace humanav::bench
