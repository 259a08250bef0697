#include <humanav/stream_monitor/stream_statistics.hpp>

#include <algorithm>
#include <vector>

namespace humanav::stream_monitor {

StreamStatistics::StreamStatistics(int64_t window_ns) : window_ns_(window_ns) {}

void StreamStatistics::add(int64_t stamp_ns, uint32_t seq, int64_t receive_ns) {
  ++received_;
  // A restarted producer begins again at 0: not a gap.
  if (last_seq_ && seq > *last_seq_) missed_ += seq - *last_seq_ - 1;
  last_seq_ = seq;
  window_.push_back({receive_ns, static_cast<double>(receive_ns - stamp_ns) * 1e-6});
}

StreamReport StreamStatistics::report(int64_t now_ns) {
  while (!window_.empty() && window_.front().receive_ns < now_ns - window_ns_) window_.pop_front();
  StreamReport r;
  r.received = received_;
  r.missed = missed_;
  if (window_.empty()) return r;
  std::vector<double> latencies;
  latencies.reserve(window_.size());
  for (auto& a : window_) latencies.push_back(a.latency_ms);
  std::sort(latencies.begin(), latencies.end());
  r.latency_median_ms = latencies[latencies.size() / 2];
  r.latency_p99_ms = latencies[std::min(latencies.size() - 1, latencies.size() * 99 / 100)];
  double span_s = static_cast<double>(window_.back().receive_ns - window_.front().receive_ns) * 1e-9;
  r.rate_hz = window_.size() > 1 && span_s > 0 ? static_cast<double>(window_.size() - 1) / span_s : 0.0;
  return r;
}

}  // namespace humanav::stream_monitor
