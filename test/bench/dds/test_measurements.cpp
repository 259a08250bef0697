// The benchmark reads ddsperf's output and ours the same way: recorded lines of both.
#include "measurements.hpp"

#include <gtest/gtest.h>

using namespace humanav::bench;

TEST(BenchDdsMeasurements, ParsesDdsperfPingLines) {
  auto w = parse_ddsperf_ping_line(
      "[15541] 3.000  vm:15513 size 921612 mean 295.570us min 235.812us 50% 286.713us 90% 322.596us 99% "
      "462.501us max 2791.132us cnt 1691");
  ASSERT_TRUE(w);
  EXPECT_DOUBLE_EQ(w->t_s, 3.0);
  EXPECT_EQ(w->count, 1691u);
  EXPECT_DOUBLE_EQ(w->median_us, 286.713);
  EXPECT_DOUBLE_EQ(w->p99_us, 462.501);
  EXPECT_FALSE(parse_ddsperf_ping_line("[15541] 3.000  rss:12.8MB vcsw:10878 ivcsw:2649 recvUC:20%+45%"));
  EXPECT_FALSE(parse_ddsperf_ping_line("[15541] participant vm:15513: new"));
}

TEST(BenchDdsMeasurements, ParsesDdsperfSubLines) {
  auto r = parse_ddsperf_sub_line(
      "[15650] 3.000  size 921612 total 7018 lost 0 delta 3231 lost 0 rate 3.23 kS/s 23821.90 Mb/s (0.70 kS/s "
      "5174.31 Mb/s)");
  ASSERT_TRUE(r);
  EXPECT_DOUBLE_EQ(r->t_s, 3.0);
  EXPECT_EQ(r->total, 7018u);
  EXPECT_FALSE(parse_ddsperf_sub_line("[15650] 1.000  rss:10.9MB vcsw:7147 ivcsw:524 tev:0%+3% recvUC:11%+17%"));
}

TEST(BenchDdsMeasurements, OurLinesRoundTrip) {
  auto w = parse_latency_line(format_line(LatencyWindow{2.5, 1700, 282.125, 466.5}));
  ASSERT_TRUE(w);
  EXPECT_EQ(w->count, 1700u);
  EXPECT_DOUBLE_EQ(w->median_us, 282.125);
  EXPECT_DOUBLE_EQ(w->p99_us, 466.5);
  auto r = parse_received_line(format_line(ReceivedSoFar{4.0, 12345}));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->total, 12345u);
}

TEST(BenchDdsMeasurements, PercentilesAsDdsperf) {
  std::vector<int64_t> v;
  for (int i = 1; i <= 100; ++i) v.push_back(i);
  EXPECT_EQ(ddsperf_percentile(v, 50), 51);  // raw[n - (n + 1) / 2]
  EXPECT_EQ(ddsperf_percentile(v, 99), 100);
  EXPECT_EQ(ddsperf_percentile({7}, 99), 7);
}

TEST(BenchDdsMeasurements, SummariesDropWarmUpAndWindDown) {
  std::vector<LatencyWindow> windows{{1, 10, 900, 5000}, {2, 100, 300, 400}, {3, 100, 310, 420},
                                     {4, 100, 290, 410}, {5, 5, 100, 100}};
  auto l = summarize_latency(windows);
  ASSERT_TRUE(l);
  EXPECT_EQ(l->windows, 3u);
  EXPECT_DOUBLE_EQ(l->median_us, 300);
  EXPECT_DOUBLE_EQ(l->p99_us, 410);

  // No data in the first second, then 1000/s for three seconds, then a partial second.
  std::vector<ReceivedSoFar> progress{{1, 0}, {2, 500}, {3, 1500}, {4, 2500}, {5, 3500}, {6, 3700}, {7, 3700}};
  auto t = summarize_throughput(progress);
  ASSERT_TRUE(t);
  EXPECT_DOUBLE_EQ(*t, 1000);
}
