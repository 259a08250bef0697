// humanav_topic end to end: list, echo and hz against a running test_pattern component and
// against samples this test publishes, checked on the printed output and the exit codes.
#include <humanav/contract/harness.hpp>
#include <humanav/msg/message.hpp>
#include <humanav/topics.hpp>

#include <gtest/gtest.h>

#include <csignal>
#include <regex>

using namespace std::chrono_literals;
namespace contract = humanav::contract;
namespace msg = humanav::msg;
namespace topics = humanav::topics;

namespace {

struct ToolRun {
  humanav::process::ExitStatus status;
  std::string output;  // stdout and stderr, line by line
};

/// Runs humanav_topic with `args` on `domain` (loopback config) until it exits.
ToolRun run_topic_tool(int domain, std::vector<std::string> args, std::chrono::milliseconds timeout = 20s) {
  contract::ComponentUnderTest tool("humanav_topic", domain, "", std::move(args));
  auto status = tool.wait_exit(timeout);
  if (!status) {
    ADD_FAILURE() << "humanav_topic did not finish within " << timeout.count() << " ms:\n" << tool.output_text();
    status = tool.stop();
  }
  return {*status, tool.output_text()};
}

bool has_line(const std::string& text, const std::string& pattern) {
  return std::regex_search(text, std::regex("(^|\n)" + pattern + "(\n|$)"));
}

size_t count_of(const std::string& text, const std::string& needle) {
  size_t n = 0;
  for (size_t pos = text.find(needle); pos != std::string::npos; pos = text.find(needle, pos + 1)) ++n;
  return n;
}

// A 64x4 rgb8 test pattern at 20 Hz on demo/test_pattern.
class WithTestPattern : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(pattern_.wait_for_log("running on domain", 10s)) << pattern_.output_text();
  }

  int domain_ = contract::unique_domain();
  contract::ComponentUnderTest pattern_{"test_pattern", domain_, "width: 64\nheight: 4\nrate_hz: 20\n"};
};

}  // namespace

TEST_F(WithTestPattern, ListShowsLiveWritersAndTopicsNotInTheTable) {
  contract::Bus bus(domain_);
  auto unlisted = bus.writer(msg::TopicSpec<humanav_msg_Path2D>{"test/unlisted_path", msg::QosProfile::command});
  auto run = run_topic_tool(domain_, {"list", "--wait", "1.5"});
  ASSERT_TRUE(run.status.success()) << run.status.describe() << "\n" << run.output;
  EXPECT_TRUE(has_line(run.output, R"(demo/test_pattern +humanav::msg::Image +sensor +test_pattern +1)")) << run.output;
  EXPECT_TRUE(has_line(run.output, R"(system/health +humanav::msg::Health +latched +every component +1)")) << run.output;
  EXPECT_TRUE(has_line(run.output, R"(camera/top/image +humanav::msg::Image +sensor +sim +-)")) << run.output;
  EXPECT_TRUE(has_line(run.output, R"(\d+ topics in idl/topics.yaml, 2 live)")) << run.output;
  EXPECT_TRUE(has_line(run.output, "live topics not in idl/topics.yaml:")) << run.output;
  EXPECT_TRUE(has_line(run.output, R"(test/unlisted_path +humanav::msg::Path2D +1)")) << run.output;
}

TEST_F(WithTestPattern, ListLiveOnlyHidesTopicsWithoutWriters) {
  auto run = run_topic_tool(domain_, {"list", "--live"});
  ASSERT_TRUE(run.status.success()) << run.output;
  EXPECT_TRUE(has_line(run.output, R"(demo/test_pattern .* 1)")) << run.output;
  EXPECT_EQ(run.output.find("camera/top/image"), std::string::npos) << run.output;
}

TEST_F(WithTestPattern, EchoPrintsDecodedSamples) {
  auto run = run_topic_tool(domain_, {"echo", "demo/test_pattern", "--count", "2"});
  ASSERT_TRUE(run.status.success()) << run.status.describe() << "\n" << run.output;
  EXPECT_EQ(count_of(run.output, "\n---\n") + (run.output.rfind("---\n", 0) == 0), 2u) << run.output;
  EXPECT_TRUE(has_line(run.output, "header:")) << run.output;
  EXPECT_TRUE(has_line(run.output, R"(  stamp_ns: \d+)")) << run.output;
  EXPECT_TRUE(has_line(run.output, R"(  frame_id: "test_pattern")")) << run.output;
  EXPECT_TRUE(has_line(run.output, "height: 4")) << run.output;
  EXPECT_TRUE(has_line(run.output, "width: 64")) << run.output;
  EXPECT_TRUE(has_line(run.output, R"(encoding: "rgb8")")) << run.output;
  EXPECT_TRUE(has_line(run.output, "step: 192")) << run.output;
  // 64 x 4 x 3 bytes; the first 8 shown (row 0 starts with the frame number as 0/255 pixels).
  EXPECT_TRUE(has_line(run.output, R"(data: \[((0|255), ){8}\.\.\. \(768 items\)\])")) << run.output;
}

TEST_F(WithTestPattern, EchoOneFieldAndWithoutArrays) {
  auto field = run_topic_tool(domain_, {"echo", "demo/test_pattern", "-n", "1", "--field", "header.frame_id"});
  ASSERT_TRUE(field.status.success()) << field.output;
  EXPECT_EQ(field.output, "\"test_pattern\"\n---\n");

  auto seq = run_topic_tool(domain_, {"echo", "demo/test_pattern", "-n", "3", "--field", "header.seq"});
  ASSERT_TRUE(seq.status.success()) << seq.output;
  std::smatch m;
  ASSERT_TRUE(std::regex_match(seq.output, m, std::regex(R"((\d+)\n---\n(\d+)\n---\n(\d+)\n---\n)"))) << seq.output;
  EXPECT_EQ(std::stoul(m[2]), std::stoul(m[1]) + 1);
  EXPECT_EQ(std::stoul(m[3]), std::stoul(m[2]) + 1);

  auto no_arrays = run_topic_tool(domain_, {"echo", "demo/test_pattern", "-n", "1", "--no-arrays"});
  ASSERT_TRUE(no_arrays.status.success()) << no_arrays.output;
  EXPECT_TRUE(has_line(no_arrays.output, "data: <sequence<uint8>, length 768>")) << no_arrays.output;
}

TEST_F(WithTestPattern, HzReportsRateBandwidthAndLatency) {
  auto run = run_topic_tool(domain_, {"hz", "demo/test_pattern", "--window", "2", "--duration", "3.5"});
  ASSERT_TRUE(run.status.success()) << run.status.describe() << "\n" << run.output;
  static const std::regex rate_line(R"(average rate: ([0-9.]+) Hz)");
  std::string last_rate;
  for (auto it = std::sregex_iterator(run.output.begin(), run.output.end(), rate_line); it != std::sregex_iterator(); ++it)
    last_rate = (*it)[1];
  ASSERT_FALSE(last_rate.empty()) << run.output;
  EXPECT_NEAR(std::stod(last_rate), 20.0, 3.0) << run.output;
  EXPECT_TRUE(has_line(run.output, R"(  bandwidth: [0-9.]+ kB/s \(mean size 8\d\d B\))")) << run.output;
  EXPECT_TRUE(has_line(run.output, R"(  latency \(receive - header.stamp_ns\): median [0-9.]+ ms, p99 [0-9.]+ ms, max [0-9.]+ ms)"))
      << run.output;
  EXPECT_TRUE(has_line(run.output, R"(  lost: \d+ \(gaps in header.seq\))")) << run.output;
}

TEST(TopicCli, EchoGetsTheLastSampleOfALatchedTopic) {
  int domain = contract::unique_domain();
  contract::Bus bus(domain);
  auto writer = bus.writer(topics::robot_calibration);
  msg::Owned<humanav_msg_Calibration> c;
  msg::assign(c->header.frame_id, "Head");
  msg::assign(c->robot_model, "nao_v5");
  c->intrinsics.fx = 555.5;
  c->state = humanav_msg_CALIBRATION_CALIBRATED;
  auto offsets = msg::resize(c->joint_offsets, 2);
  msg::assign(offsets[0].joint, "HeadYaw");
  offsets[0].offset = 0.25;
  msg::assign(offsets[1].joint, "HeadPitch");
  writer.write(*c);  // before the echo starts: transient local delivers it late

  auto run = run_topic_tool(domain, {"echo", "robot/calibration", "-n", "1"});
  ASSERT_TRUE(run.status.success()) << run.output;
  EXPECT_TRUE(has_line(run.output, R"(robot_model: "nao_v5")")) << run.output;
  EXPECT_TRUE(has_line(run.output, "  fx: 555.5")) << run.output;
  EXPECT_TRUE(has_line(run.output, "state: CALIBRATION_CALIBRATED")) << run.output;
  EXPECT_NE(run.output.find("joint_offsets:\n  - joint: \"HeadYaw\"\n    offset: 0.25\n  - joint: \"HeadPitch\"\n"),
            std::string::npos)
      << run.output;
}

TEST(TopicCli, UsageErrorsExitWithCode2) {
  int domain = contract::unique_domain();
  auto unknown = run_topic_tool(domain, {"echo", "no/such_topic"});
  EXPECT_EQ(unknown.status.code, 2) << unknown.status.describe();
  EXPECT_NE(unknown.output.find("unknown topic 'no/such_topic'"), std::string::npos) << unknown.output;

  auto typo = run_topic_tool(domain, {"hz", "camera/top/imag"});
  EXPECT_EQ(typo.status.code, 2);
  EXPECT_NE(typo.output.find("did you mean 'camera/top/image'"), std::string::npos) << typo.output;

  auto field = run_topic_tool(domain, {"echo", "demo/test_pattern", "--field", "header.stamp"});
  EXPECT_EQ(field.status.code, 2);
  EXPECT_NE(field.output.find("no member 'stamp' in humanav::msg::Header (members: stamp_ns, frame_id, seq)"),
            std::string::npos)
      << field.output;

  auto no_command = run_topic_tool(domain, {});
  EXPECT_EQ(no_command.status.code, 2) << no_command.output;
}

TEST(TopicCli, SigintStopsEchoAndHzCleanly) {
  int domain = contract::unique_domain();
  for (const char* command : {"echo", "hz"}) {
    contract::ComponentUnderTest tool("humanav_topic", domain, "", {command, "nav/goal"});
    std::this_thread::sleep_for(1s);  // subscribed and waiting for data that never comes
    ASSERT_TRUE(tool.running()) << tool.output_text();
    tool.send(SIGINT);
    auto status = tool.wait_exit(5s);
    ASSERT_TRUE(status) << command << " did not stop on SIGINT:\n" << tool.output_text();
    EXPECT_TRUE(status->success()) << command << ": " << status->describe() << "\n" << tool.output_text();
  }
}
