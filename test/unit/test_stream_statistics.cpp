#include <humanav/msg/message.hpp>
#include <humanav/stream_monitor/stream_statistics.hpp>
#include <humanav/test_pattern/test_pattern.hpp>

#include <gtest/gtest.h>

using humanav::stream_monitor::StreamStatistics;

TEST(StreamStatistics, RateLatencyAndGaps) {
  StreamStatistics s(10'000'000'000);
  int64_t t = 1'000'000'000;
  for (uint32_t i = 0; i < 31; ++i) {
    if (i == 10 || i == 11) continue;                     // two lost samples
    s.add(t + i * 33'333'333, i, t + i * 33'333'333 + (i % 2 ? 1'000'000 : 3'000'000));
  }
  auto r = s.report(t + 31 * 33'333'333);
  EXPECT_EQ(r.received, 29u);
  EXPECT_EQ(r.missed, 2u);
  EXPECT_NEAR(r.rate_hz, 28.0 / 1.0, 1.0);               // 28 intervals over the 1 s span
  EXPECT_NEAR(r.latency_median_ms, 2.0, 1.01);
  EXPECT_NEAR(r.latency_p99_ms, 3.0, 1e-6);
}

TEST(StreamStatistics, WindowForgetsOldArrivals) {
  StreamStatistics s(1'000'000'000);
  s.add(0, 0, 1);
  auto r = s.report(5'000'000'000);
  EXPECT_EQ(r.received, 1u);
  EXPECT_EQ(r.rate_hz, 0.0);
}

TEST(TestPattern, FrameNumberRoundTrips) {
  humanav::msg::Owned<humanav_msg_Image> img;
  humanav::test_pattern::render(*img, 640, 480, 123456789);
  EXPECT_EQ(img->data._length, 640u * 480u * 3u);
  uint64_t frame = 0;
  ASSERT_TRUE(humanav::test_pattern::decode_frame(*img, frame));
  EXPECT_EQ(frame, 123456789u);
}
