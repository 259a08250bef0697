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

TEST(StreamMonitorContract, CountsRateGapsAndRejectsUnstamped) {
  int domain = contract::unique_domain();
  contract::Bus bus(domain);
  auto writer = bus.writer(topics::joints_state);
  auto stats = bus.reader(topics::diagnostics_stream_stats);
  contract::ComponentUnderTest node("stream_monitor", domain, "topic: joints/state\nreport_period_s: 0.2\n");
  ASSERT_TRUE(writer.wait_for_readers(1, 10s)) << node.output_text();
  msg::Owned<humanav_msg_JointState> js;
  msg::assign(js->header.frame_id, "torso");
  for (uint32_t i = 0; i < 40; ++i) {
    if (i == 20) continue;  // a gap
    js->header.seq = i;
    js->header.stamp_ns = i == 30 ? 0 : humanav::runtime::wall_clock_ns();  // one unstamped sample
    writer.write(*js);
    std::this_thread::sleep_for(10ms);
  }
  auto report = bus.wait_for(*stats, [](const humanav_msg_StreamStats& s) { return s.received >= 38; }, 5s);
  ASSERT_TRUE(report) << node.output_text();
  EXPECT_EQ(msg::view(report->data->topic), "joints/state");
  EXPECT_EQ(report->data->received, 38u);
  EXPECT_EQ(report->data->missed, 2u);  // the skipped one and the dropped unstamped one
  EXPECT_GT(report->data->rate_hz, 20.0);
  EXPECT_GE(report->data->latency_median_ms, 0.0);
  EXPECT_LT(report->data->latency_median_ms, 50.0);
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
