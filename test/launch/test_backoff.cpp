// Restart delays: doubling from the initial delay, capped, reset by a stable run.
#include <humanav/launch/backoff.hpp>

#include <gtest/gtest.h>

using namespace std::chrono_literals;
using humanav::launch::BackoffPolicy;
using humanav::launch::RestartBackoff;

TEST(RestartBackoff, DoublesUpToTheCap) {
  RestartBackoff backoff(BackoffPolicy{500ms, 10s, 10s});
  std::vector<std::chrono::milliseconds> delays;
  for (int i = 0; i < 8; ++i) delays.push_back(backoff.next_delay(100ms));
  EXPECT_EQ(delays, (std::vector<std::chrono::milliseconds>{500ms, 1s, 2s, 4s, 8s, 10s, 10s, 10s}));
}

TEST(RestartBackoff, AStableRunResetsTheDelay) {
  RestartBackoff backoff(BackoffPolicy{500ms, 10s, 10s});
  backoff.next_delay(0ms);
  backoff.next_delay(0ms);
  EXPECT_EQ(backoff.next_delay(0ms), 2s);
  EXPECT_EQ(backoff.next_delay(10s), 500ms);   // ran for the stable period
  EXPECT_EQ(backoff.next_delay(9999ms), 1s);   // just short of it
}

TEST(RestartBackoff, DefaultsAreHalfASecondToTenSeconds) {
  RestartBackoff backoff;
  EXPECT_EQ(backoff.next_delay(0ms), 500ms);
  for (int i = 0; i < 10; ++i) backoff.next_delay(0ms);
  EXPECT_EQ(backoff.next_delay(0ms), 10s);
  EXPECT_EQ(backoff.next_delay(10s), 500ms);
}
