#include <humanav/topic/rate_statistics.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <vector>

namespace humanav::topic {
namespace {

LatencySummary summarize_ms(std::vector<int64_t> latencies_ns) {
  std::sort(latencies_ns.begin(), latencies_ns.end());
  auto at = [&](double q) {
    size_t i = static_cast<size_t>(std::ceil(q * static_cast<double>(latencies_ns.size()))) - 1;
    return static_cast<double>(latencies_ns[std::min(i, latencies_ns.size() - 1)]) * 1e-6;
  };
  return {at(0.5), at(0.99), static_cast<double>(latencies_ns.back()) * 1e-6};
}

std::string human_bytes(double bytes) {
  char buf[32];
  if (bytes >= 1e6) std::snprintf(buf, sizeof buf, "%.2f MB", bytes / 1e6);
  else if (bytes >= 1e3) std::snprintf(buf, sizeof buf, "%.2f kB", bytes / 1e3);
  else std::snprintf(buf, sizeof buf, "%.0f B", bytes);
  return buf;
}

}  // namespace

void RateStatistics::add(const Arrival& arrival) {
  ++total_;
  if (arrival.header_seq) {
    // Gaps count as lost; a smaller seq is a restarted (or second) writer, not loss.
    if (last_seq_ && *arrival.header_seq > *last_seq_) lost_ += *arrival.header_seq - *last_seq_ - 1;
    last_seq_ = arrival.header_seq;
  }
  window_.push_back(arrival);
}

std::optional<RateReport> RateStatistics::report(int64_t now_ns) {
  while (!window_.empty() && window_.front().receive_ns < now_ns - window_ns_) window_.pop_front();
  if (window_.size() < 2) return std::nullopt;

  std::vector<double> intervals;
  std::vector<int64_t> source_latency, header_latency;
  double bytes_after_first = 0, bytes_total = 0;
  for (size_t i = 0; i < window_.size(); ++i) {
    const Arrival& a = window_[i];
    bytes_total += static_cast<double>(a.bytes);
    if (i > 0) {
      intervals.push_back(static_cast<double>(a.receive_ns - window_[i - 1].receive_ns) * 1e-9);
      bytes_after_first += static_cast<double>(a.bytes);
    }
    source_latency.push_back(a.receive_ns - a.source_timestamp_ns);
    if (a.header_stamp_ns) header_latency.push_back(a.receive_ns - *a.header_stamp_ns);
  }
  double span_s = static_cast<double>(window_.back().receive_ns - window_.front().receive_ns) * 1e-9;
  double mean = span_s / static_cast<double>(intervals.size());
  double variance = 0;
  for (double d : intervals) variance += (d - mean) * (d - mean);
  variance /= static_cast<double>(intervals.size());

  RateReport r{};
  r.samples = window_.size();
  r.window_s = span_s;
  r.rate_hz = span_s > 0 ? static_cast<double>(intervals.size()) / span_s : 0;
  r.min_interval_s = *std::min_element(intervals.begin(), intervals.end());
  r.max_interval_s = *std::max_element(intervals.begin(), intervals.end());
  r.std_interval_s = std::sqrt(variance);
  r.bytes_per_s = span_s > 0 ? bytes_after_first / span_s : 0;
  r.mean_bytes = bytes_total / static_cast<double>(window_.size());
  r.source_latency = summarize_ms(std::move(source_latency));
  if (!header_latency.empty()) r.header_latency = summarize_ms(std::move(header_latency));
  r.lost = lost_;
  return r;
}

void print_report(std::ostream& out, const RateReport& r) {
  char line[256];
  std::snprintf(line, sizeof line, "average rate: %.3f Hz\n", r.rate_hz);
  out << line;
  std::snprintf(line, sizeof line, "  min: %.6fs max: %.6fs std dev: %.6fs window: %zu samples (%.1f s)\n",
                r.min_interval_s, r.max_interval_s, r.std_interval_s, r.samples, r.window_s);
  out << line;
  out << "  bandwidth: " << human_bytes(r.bytes_per_s) << "/s (mean size " << human_bytes(r.mean_bytes) << ")\n";
  auto latency_line = [&](const char* what, const LatencySummary& l) {
    std::snprintf(line, sizeof line, "  latency (%s): median %.3f ms, p99 %.3f ms, max %.3f ms\n", what, l.median_ms,
                  l.p99_ms, l.max_ms);
    out << line;
  };
  if (r.header_latency) latency_line("receive - header.stamp_ns", *r.header_latency);
  latency_line("receive - source timestamp", r.source_latency);
  if (r.header_latency) out << "  lost: " << r.lost << " (gaps in header.seq)\n";
}

}  // namespace humanav::topic
