// Contract of stream_monitor: from samples of any Header-stamped topic it publishes
// diagnostics/stream_stats with count, gaps, rate and latency; unstamped samples are dropped
// with a log line and the monitor keeps counting the good ones.
#include <humanav/contract/harness.hpp>
#include <humanav/runtime/component.hpp>
#include <humanav/topics.hpp>

#include <gtest/gtest.h>

using namespace std::chrono_literals;
namespace contract = humanav::contract;
namespace topics = humanav::topics;
namespace msg = humanav::msg;

namespace {

void publish(humanav::dds::Writer<humanav_msg_JointState>& writer, uint32_t first, uint32_t last,
             uint32_t skipped = UINT32_MAX, uint32_t unstamped = UINT32_MAX) {
  msg::Owned<humanav_msg_JointState> js;
  msg::assign(js->header.frame_id, "torso");
  for (uint32_t i = first; i < last; ++i) {
    if (i == skipped) continue;
    js->header.seq = i;
    js->header.stamp_ns = i == unstamped ? 0 : humanav::runtime::wall_clock_ns();
    writer.write(*js);
    std::this_thread::sleep_for(10ms);
  }
}

// The latest report once two consecutive ones agree (everything in flight has arrived).
using Report = humanav::dds::Received<humanav_msg_StreamStats>;

std::optional<Report> settled_report(contract::Bus& bus, humanav::dds::Reader<humanav_msg_StreamStats>& stats) {
  std::optional<Report> last;
  for (int i = 0; i < 40; ++i) {
    auto r = bus.wait_for(stats, [](const humanav_msg_StreamStats&) { return true; }, 2s);
    if (!r) return std::nullopt;
    bool settled = last && last->data->received == r->data->received && r->data->received > 0;
    last = std::move(r);
    if (settled) return last;
  }
  return std::nullopt;
}

}  // namespace

TEST(StreamMonitorContract, CountsRateGapsAndRejectsUnstamped) {
  int domain = contract::unique_domain();
  contract::Bus bus(domain);
  auto writer = bus.writer(topics::joints_state);
  auto stats = bus.reader(topics::diagnostics_stream_stats);
  contract::ComponentUnderTest node("stream_monitor", domain, "topic: joints/state\nreport_period_s: 0.2\n");
  ASSERT_TRUE(writer.wait_for_readers(1, 10s)) << node.output_text();
  // Warm-up: a best-effort reader drops samples until it has discovered the writer itself.
  publish(writer, 0, 10);
  auto before = settled_report(bus, *stats);
  ASSERT_TRUE(before) << node.output_text();
  publish(writer, 10, 50, /*skipped=*/30, /*unstamped=*/40);
  auto after = settled_report(bus, *stats);
  ASSERT_TRUE(after) << node.output_text();
  EXPECT_EQ(msg::view(after->data->topic), "joints/state");
  EXPECT_EQ(after->data->received - before->data->received, 38u);  // 40 sent, one skipped, one dropped as unstamped
  EXPECT_EQ(after->data->missed - before->data->missed, 2u);       // the skipped one and the dropped one
  EXPECT_GT(after->data->rate_hz, 20.0);
  EXPECT_GE(after->data->latency_median_ms, 0.0);
  EXPECT_LT(after->data->latency_median_ms, 50.0);
  EXPECT_TRUE(node.wait_for_log("dropped a sample on joints/state: unstamped", 1s)) << node.output_text();
  EXPECT_TRUE(node.running());
}

TEST(StreamMonitorContract, UnknownTopicIsAParameterError) {
  int domain = contract::unique_domain();
  contract::ComponentUnderTest node("stream_monitor", domain, "topic: no/such/topic\n");
  auto status = node.wait_exit(10s);
  ASSERT_TRUE(status);
  EXPECT_EQ(status->code, 2);
  EXPECT_TRUE(node.wait_for_log("parameter 'topic'", 1s)) << node.output_text();
}
