// The parts of humanav_topic that need no bus: the list table, rate statistics, topic lookup.
#include <humanav/topic/options.hpp>
#include <humanav/topic/rate_statistics.hpp>
#include <humanav/topic/topic_list.hpp>
#include <humanav/topics.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

namespace topic = humanav::topic;
namespace msg = humanav::msg;

namespace {

constexpr int64_t kMs = 1'000'000;

const std::array<msg::TopicInfo, 2> kTable{{
    {"camera/top/image", "humanav::msg::Image", msg::QosProfile::sensor, "sim", nullptr},
    {"nav/goal", "humanav::msg::Goal", msg::QosProfile::command, "user", nullptr},
}};

}  // namespace

TEST(TopicList, ShowsTableTopicsWithWriterCountsAndUnlistedLiveTopics) {
  std::vector<topic::LiveTopic> live{{"camera/top/image", {"humanav::msg::Image"}, 2},
                                     {"private/debug", {"humanav::msg::Path2D"}, 1}};
  std::ostringstream out;
  topic::print_topic_list(out, kTable, live, false);
  EXPECT_EQ(out.str(),
            "TOPIC             TYPE                 QOS      PRODUCER  WRITERS\n"
            "camera/top/image  humanav::msg::Image  sensor   sim       2\n"
            "nav/goal          humanav::msg::Goal   command  user      -\n"
            "\n"
            "2 topics in idl/topics.yaml, 1 live\n"
            "\n"
            "live topics not in idl/topics.yaml:\n"
            "TOPIC          TYPE                  WRITERS\n"
            "private/debug  humanav::msg::Path2D  1\n");
}

TEST(TopicList, LiveOnlyHidesSilentTopicsAndTypeMismatchesAreFlagged) {
  std::vector<topic::LiveTopic> live{{"camera/top/image", {"other::Image"}, 1}};
  std::ostringstream out;
  topic::print_topic_list(out, kTable, live, true);
  EXPECT_EQ(out.str().find("nav/goal"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("1  (live type: other::Image)"), std::string::npos) << out.str();
}

TEST(RateStatistics, RateIntervalsBandwidthAndLatency) {
  topic::RateStatistics stats(10'000 * kMs);
  // 11 samples 100 ms apart, except one interval of 120 ms and one of 80 ms; 1000 bytes each.
  int64_t t = 0;
  for (uint32_t i = 0; i <= 10; ++i) {
    t += i == 0 ? 0 : i == 4 ? 120 * kMs : i == 5 ? 80 * kMs : 100 * kMs;
    stats.add({t, 1000, t - 2 * kMs, t - 3 * kMs, i});
  }
  auto r = stats.report(t);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->samples, 11u);
  EXPECT_NEAR(r->rate_hz, 10.0, 1e-9);
  EXPECT_NEAR(r->min_interval_s, 0.08, 1e-12);
  EXPECT_NEAR(r->max_interval_s, 0.12, 1e-12);
  EXPECT_NEAR(r->std_interval_s, std::sqrt(2 * 0.02 * 0.02 / 10), 1e-12);
  EXPECT_NEAR(r->bytes_per_s, 10'000.0, 1e-6);
  EXPECT_NEAR(r->mean_bytes, 1000.0, 1e-9);
  EXPECT_NEAR(r->source_latency.median_ms, 2.0, 1e-9);
  ASSERT_TRUE(r->header_latency);
  EXPECT_NEAR(r->header_latency->median_ms, 3.0, 1e-9);
  EXPECT_EQ(r->lost, 0u);
}

TEST(RateStatistics, ForgetsArrivalsOutsideTheWindowAndCountsSeqGaps) {
  topic::RateStatistics stats(1'000 * kMs);
  for (uint32_t seq : {0u, 1u, 2u, 5u, 6u}) stats.add({seq * 100 * kMs, 10, 0, std::nullopt, seq});
  stats.add({3'000 * kMs, 10, 0, std::nullopt, 0u});  // a restarted writer: not loss
  EXPECT_FALSE(stats.report(3'000 * kMs));            // only one arrival left in the window
  stats.add({3'100 * kMs, 10, 0, std::nullopt, 1u});
  auto r = stats.report(3'100 * kMs);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->samples, 2u);
  EXPECT_EQ(r->lost, 2u);  // 3 and 4
  EXPECT_FALSE(r->header_latency);
  EXPECT_EQ(stats.total(), 7u);
}

TEST(RateStatistics, PrintsLikeRosTopicHz) {
  topic::RateStatistics stats(10'000 * kMs);
  for (int i = 0; i < 5; ++i) stats.add({i * 50 * kMs, 921'660, i * 50 * kMs - kMs, i * 50 * kMs - kMs, uint32_t(i)});
  std::ostringstream out;
  topic::print_report(out, *stats.report(200 * kMs));
  EXPECT_EQ(out.str(),
            "average rate: 20.000 Hz\n"
            "  min: 0.050000s max: 0.050000s std dev: 0.000000s window: 5 samples (0.2 s)\n"
            "  bandwidth: 18.43 MB/s (mean size 921.66 kB)\n"
            "  latency (receive - header.stamp_ns): median 1.000 ms, p99 1.000 ms, max 1.000 ms\n"
            "  latency (receive - source timestamp): median 1.000 ms, p99 1.000 ms, max 1.000 ms\n"
            "  lost: 0 (gaps in header.seq)\n");
}

TEST(TopicLookup, FindsTableTopicsAndSuggestsCloseNames) {
  EXPECT_EQ(topic::lookup_topic("demo/test_pattern").type_name, "humanav::msg::Image");
  EXPECT_EQ(topic::lookup_topic("/camera/top/image").name, "camera/top/image");
  try {
    topic::lookup_topic("camera/top/imgae");
    FAIL();
  } catch (const topic::UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'camera/top/image'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(topic::lookup_topic("no/such/topic/at/all"), topic::UsageError);
}
