// stream_monitor: measures rate, latency and sequence gaps of any topic whose type starts
// with a Header (example deployment); publishes diagnostics/stream_stats and logs them.
#include <humanav/dds/raw.hpp>
#include <humanav/msg/cdr_header.hpp>
#include <humanav/runtime/component.hpp>
#include <humanav/stream_monitor/stream_statistics.hpp>
#include <humanav/topics.hpp>

namespace {

using humanav::runtime::Component;
using humanav::runtime::ParamError;

const humanav::msg::TopicInfo& lookup_topic(const std::string& name) {
  const auto* topic = humanav::topics::find(name);
  if (!topic) throw ParamError("topic", "'" + name + "' is not a topic of idl/topics.yaml");
  return *topic;
}

// A deeper history than the producer's keep-last-1 so the monitor counts every sample that
// reaches it, even when its thread is briefly busy.
humanav::dds::RawReader make_reader(Component& c) {
  const auto& topic = lookup_topic(c.params().get<std::string>("topic", "demo/test_pattern", "topic to monitor"));
  int depth = c.params().get_in_range("history_depth", 64, 1, 100000, "reader history depth");
  return humanav::dds::RawReader(c.participant(), topic, humanav::dds::reader_qos(topic.qos, depth));
}

struct StreamMonitorNode {
  explicit StreamMonitorNode(Component& c)
      : reader(make_reader(c)),
        stats(static_cast<int64_t>(c.params().get_in_range("window_s", 5.0, 0.1, 600.0, "averaging window") * 1e9)),
        writer(c.participant(), humanav::topics::diagnostics_stream_stats) {
    double period = c.params().get_in_range("report_period_s", 1.0, 0.05, 3600.0, "report interval");
    c.loop().attach(reader.handle(), [this, &c] { receive(c); });
    c.loop().every(std::chrono::nanoseconds(static_cast<int64_t>(period * 1e9)), [this, &c] { report(c); });
  }

  void receive(Component& c) {
    samples.clear();
    reader.take(samples);
    for (auto& s : samples) {
      auto header = humanav::msg::parse_cdr_header(s.cdr);
      if (!header) {
        c.reject(reader.topic().name, "no readable Header at the start of the sample");
        continue;
      }
      if (header->stamp_ns <= 0) {
        c.reject(reader.topic().name, "unstamped sample (header.stamp_ns <= 0)");
        continue;
      }
      c.count_in();
      stats.add(header->stamp_ns, header->seq, s.receive_time_ns);
    }
  }

  void report(Component& c) {
    auto r = stats.report(humanav::runtime::wall_clock_ns());
    humanav::msg::Owned<humanav_msg_StreamStats> m;
    m->header.stamp_ns = humanav::runtime::wall_clock_ns();
    m->header.seq = seq++;
    humanav::msg::assign(m->header.frame_id, "");
    humanav::msg::assign(m->topic, reader.topic().name);
    m->received = r.received;
    m->missed = r.missed;
    m->rate_hz = r.rate_hz;
    m->latency_median_ms = r.latency_median_ms;
    m->latency_p99_ms = r.latency_p99_ms;
    writer.write(*m);
    c.count_out();
    c.log().info("{}: {:.1f} Hz, latency median {:.2f} ms p99 {:.2f} ms, {} received, {} missed", reader.topic().name,
                 r.rate_hz, r.latency_median_ms, r.latency_p99_ms, r.received, r.missed);
  }

  humanav::dds::RawReader reader;
  humanav::stream_monitor::StreamStatistics stats;
  humanav::dds::Writer<humanav_msg_StreamStats> writer;
  std::vector<humanav::dds::RawSample> samples;
  uint32_t seq = 0;
};

}  // namespace

int main(int argc, char** argv) {
  return humanav::runtime::run_component(argc, argv, "stream_monitor",
                                         [](Component& c) { c.emplace<StreamMonitorNode>(c); });
}
