#include "measurements.hpp"

#include <algorithm>
#include <cstdio>
#include <regex>

namespace humanav::bench {
namespace {

// The first window includes discovery and warm-up, the last may be cut short by the end of the
// run; both are dropped when enough windows remain.
template <class T>
std::vector<T> steady(std::vector<T> windows) {
  if (windows.size() >= 3) {
    windows.erase(windows.begin());
    windows.pop_back();
  }
  return windows;
}

}  // namespace

double ddsperf_percentile(const std::vector<int64_t>& sorted, int pct) {
  if (sorted.empty()) return 0;
  size_t n = sorted.size();
  size_t k = static_cast<size_t>(100 / (100 - pct));  // 50 -> 2, 90 -> 10, 99 -> 100
  return static_cast<double>(sorted[n - (n + k - 1) / k]);
}

std::string format_line(const LatencyWindow& w) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "latency t=%.3f count=%llu median_us=%.3f p99_us=%.3f", w.t_s,
                static_cast<unsigned long long>(w.count), w.median_us, w.p99_us);
  return buf;
}

std::string format_line(const ReceivedSoFar& r) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "received t=%.3f total=%llu", r.t_s, static_cast<unsigned long long>(r.total));
  return buf;
}

std::optional<LatencyWindow> parse_latency_line(const std::string& line) {
  static const std::regex re(R"(^latency t=([0-9.]+) count=(\d+) median_us=([0-9.]+) p99_us=([0-9.]+))");
  std::smatch m;
  if (!std::regex_search(line, m, re)) return std::nullopt;
  return LatencyWindow{std::stod(m[1]), std::stoull(m[2]), std::stod(m[3]), std::stod(m[4])};
}

std::optional<ReceivedSoFar> parse_received_line(const std::string& line) {
  static const std::regex re(R"(^received t=([0-9.]+) total=(\d+))");
  std::smatch m;
  if (!std::regex_search(line, m, re)) return std::nullopt;
  return ReceivedSoFar{std::stod(m[1]), std::stoull(m[2])};
}

std::optional<LatencyWindow> parse_ddsperf_ping_line(const std::string& line) {
  static const std::regex re(
      R"(^\[\d+\] ([0-9.]+) +\S+ size \d+ mean [0-9.]+us min [0-9.]+us 50% ([0-9.]+)us 90% [0-9.]+us 99% ([0-9.]+)us max [0-9.]+us cnt (\d+))");
  std::smatch m;
  if (!std::regex_search(line, m, re)) return std::nullopt;
  return LatencyWindow{std::stod(m[1]), std::stoull(m[4]), std::stod(m[2]), std::stod(m[3])};
}

std::optional<ReceivedSoFar> parse_ddsperf_sub_line(const std::string& line) {
  static const std::regex re(R"(^\[\d+\] ([0-9.]+) +size \d+ total (\d+) lost \d+ delta)");
  std::smatch m;
  if (!std::regex_search(line, m, re)) return std::nullopt;
  return ReceivedSoFar{std::stod(m[1]), std::stoull(m[2])};
}

double median(std::vector<double> values) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  size_t n = values.size();
  return n % 2 ? values[n / 2] : (values[n / 2 - 1] + values[n / 2]) / 2;
}

std::optional<LatencySummary> summarize_latency(std::vector<LatencyWindow> windows) {
  std::erase_if(windows, [](const LatencyWindow& w) { return w.count == 0; });
  windows = steady(std::move(windows));
  if (windows.empty()) return std::nullopt;
  std::vector<double> medians, p99s;
  for (const auto& w : windows) {
    medians.push_back(w.median_us);
    p99s.push_back(w.p99_us);
  }
  return LatencySummary{median(medians), median(p99s), windows.size()};
}

std::optional<double> summarize_throughput(const std::vector<ReceivedSoFar>& progress) {
  std::vector<double> rates;
  for (size_t i = 1; i < progress.size(); ++i) {
    double dt = progress[i].t_s - progress[i - 1].t_s;
    uint64_t delta = progress[i].total - progress[i - 1].total;
    if (dt > 0 && delta > 0) rates.push_back(static_cast<double>(delta) / dt);  // seconds without data do not count
  }
  rates = steady(std::move(rates));
  if (rates.empty()) return std::nullopt;
  return median(rates);
}

}  // namespace humanav::bench
