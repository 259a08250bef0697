// Contract of test_pattern: rgb8 images of the configured size at the configured rate on
// demo/test_pattern (best effort) or demo/test_pattern_reliable, with increasing stamps.
#include <humanav/contract/harness.hpp>
#include <humanav/test_pattern/test_pattern.hpp>
#include <humanav/topics.hpp>

#include <gtest/gtest.h>

using namespace std::chrono_literals;
namespace contract = humanav::contract;
namespace topics = humanav::topics;

TEST(TestPatternContract, PublishesImagesAtRate) {
  int domain = contract::unique_domain();
  contract::Bus bus(domain);
  auto reader = bus.reader(topics::demo_test_pattern_reliable);
  contract::ComponentUnderTest node("test_pattern", domain, "rate_hz: 20\nwidth: 320\nheight: 240\nreliable: true\n");
  ASSERT_TRUE(reader->wait_for_writers(1, 10s)) << node.output_text();
  auto samples = bus.collect(*reader, 2000ms);
  ASSERT_GE(samples.size(), 30u) << node.output_text();
  ASSERT_LE(samples.size(), 50u);
  int64_t last_stamp = 0;
  for (auto& s : samples) {
    EXPECT_EQ(s.data->width, 320u);
    EXPECT_EQ(s.data->height, 240u);
    EXPECT_EQ(humanav::msg::view(s.data->encoding), "rgb8");
    EXPECT_EQ(s.data->step, 320u * 3);
    uint64_t frame;
    ASSERT_TRUE(humanav::test_pattern::decode_frame(*s.data, frame));
    EXPECT_EQ(frame, s.data->header.seq);
    EXPECT_GT(s.data->header.stamp_ns, last_stamp);
    last_stamp = s.data->header.stamp_ns;
  }
  auto status = node.stop();
  EXPECT_TRUE(status.success()) << status.describe() << node.output_text();
}

TEST(TestPatternContract, ReportsHealth) {
  int domain = contract::unique_domain();
  contract::Bus bus(domain);
  auto health = bus.reader(topics::system_health);
  contract::ComponentUnderTest node("test_pattern", domain, "rate_hz: 5\n");
  auto ok = bus.wait_for(*health, [](const humanav_msg_Health& h) {
    return humanav::msg::view(h.component) == "test_pattern" && h.state == humanav_msg_HEALTH_OK && h.samples_out > 0;
  }, 10s);
  ASSERT_TRUE(ok) << node.output_text();
  EXPECT_GT(ok->data->pid, 0);
}
