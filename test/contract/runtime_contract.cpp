// The runtime every component shares, exercised through the test_pattern executable:
// parameter errors exit with code 2 naming the key; SIGINT/SIGTERM stop within 1 s.
#include <humanav/contract/harness.hpp>
#include <humanav/topics.hpp>

#include <gtest/gtest.h>

#include <csignal>

using namespace std::chrono_literals;
namespace contract = humanav::contract;

namespace {

void expect_param_error(const std::string& yaml, const std::string& key, std::vector<std::string> args = {}) {
  contract::ComponentUnderTest node("test_pattern", contract::unique_domain(), yaml, args);
  auto status = node.wait_exit(10s);
  ASSERT_TRUE(status) << node.output_text();
  EXPECT_TRUE(status->exited);
  EXPECT_EQ(status->code, 2) << node.output_text();
  EXPECT_TRUE(node.wait_for_log("parameter '" + key + "'", 1s)) << node.output_text();
}

}  // namespace

TEST(RuntimeContract, UnknownParameterExitsWithCode2) { expect_param_error("rate_hz: 10\nrate_hzz: 5\n", "rate_hzz"); }
TEST(RuntimeContract, IllTypedParameterExitsWithCode2) { expect_param_error("width: wide\n", "width"); }
TEST(RuntimeContract, OutOfRangeParameterExitsWithCode2) { expect_param_error("rate_hz: -1\n", "rate_hz"); }
TEST(RuntimeContract, MalformedYamlExitsWithCode2) { expect_param_error("rate_hz: [1,\n", "<root>"); }
TEST(RuntimeContract, BadOverrideExitsWithCode2) { expect_param_error("", "height", {"--set", "height=tall"}); }

TEST(RuntimeContract, UnknownOptionExitsWithCode2) {
  contract::ComponentUnderTest node("test_pattern", contract::unique_domain(), "", {"--no-such-option"});
  auto status = node.wait_exit(10s);
  ASSERT_TRUE(status);
  EXPECT_EQ(status->code, 2);
}

class StopSignal : public ::testing::TestWithParam<int> {};

TEST_P(StopSignal, StopsCleanlyWithinOneSecond) {
  int domain = contract::unique_domain();
  contract::ComponentUnderTest node("test_pattern", domain, "rate_hz: 30\n");
  ASSERT_TRUE(node.wait_for_log("running on domain", 10s)) << node.output_text();
  std::this_thread::sleep_for(300ms);
  auto start = std::chrono::steady_clock::now();
  node.send(GetParam());
  auto status = node.wait_exit(1000ms);
  auto elapsed = std::chrono::steady_clock::now() - start;
  ASSERT_TRUE(status) << "did not stop within 1 s\n" << node.output_text();
  EXPECT_TRUE(status->success()) << status->describe();
  EXPECT_LT(elapsed, 1000ms);
  EXPECT_TRUE(node.wait_for_log("stopped", 100ms));
}

INSTANTIATE_TEST_SUITE_P(Signals, StopSignal, ::testing::Values(SIGINT, SIGTERM));
