#include <humanav/cdr/schema.hpp>
#include <humanav/msg/cdr_header.hpp>
#include <humanav/topic/commands.hpp>
#include <humanav/topic/rate_statistics.hpp>
#include <humanav/topic/subscription.hpp>

#include <ostream>

namespace humanav::topic {
namespace {

// Deeper than the keep-last-1 of sensor topics, so samples arriving between two wake-ups are
// counted instead of overwritten. History depth does not take part in QoS matching.
constexpr int32_t kReaderDepth = 64;

std::chrono::nanoseconds seconds(double s) {
  return std::chrono::nanoseconds(static_cast<int64_t>(s * 1e9));
}

}  // namespace

int run_hz(const HzOptions& options, std::ostream& out) {
  const msg::TopicInfo& topic = lookup_topic(options.topic);
  if (options.window_s <= 0) throw UsageError("--window must be positive");
  cdr::Schema schema = cdr::Schema::parse(topic.type->schema);
  bool has_header = starts_with_header(schema.get_struct(topic.type_name));

  RateStatistics stats(seconds(options.window_s).count());
  Subscription subscription(options.bus, topic, dds::reader_qos(topic.qos, kReaderDepth));
  subscription.loop().every(std::chrono::seconds(1), [&] {
    if (auto report = stats.report(dds_time())) print_report(out, *report);
    else if (stats.total() > 0) out << "no samples in the last " << options.window_s << " s\n";
    out << std::flush;
  });
  if (options.duration_s > 0) subscription.loop().every(seconds(options.duration_s), [&] { subscription.stop(); });

  subscription.run([&](const dds::RawSample& sample) {
    Arrival arrival{sample.receive_time_ns, sample.cdr.size(), sample.source_timestamp_ns, std::nullopt, std::nullopt};
    if (has_header) {
      if (auto header = msg::parse_cdr_header(sample.cdr)) {
        arrival.header_stamp_ns = header->stamp_ns;
        arrival.header_seq = header->seq;
      }
    }
    stats.add(arrival);
  });
  return 0;
}

}  // namespace humanav::topic
