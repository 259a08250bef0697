// humanav_launch as a black box: manifest errors, --host, SIGTERM, a component's configuration
// error, and the example deployment end to end (stream_monitor's log and its
// diagnostics/stream_stats samples show images flowing).
//
// humanav_launch takes a component's standard --domain and --dds-config options (as overrides
// of the manifest), so the contract harness runs it like a component: on a domain of its own,
// over the loopback profile.
#include <humanav/contract/harness.hpp>
#include <humanav/topics.hpp>

#include "launch_test_support.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>

using namespace std::chrono_literals;
namespace contract = humanav::contract;
namespace fs = std::filesystem;

namespace {

using launch_test::repo_root;


// A manifest file in a private directory, removed with the test.
class TempManifest {
 public:
  explicit TempManifest(const std::string& text) {
    dir_ = fs::temp_directory_path() / ("humanav-launch-test-" + std::to_string(getpid()) + "-" +
                                        std::to_string(counter_++));
    fs::create_directories(dir_);
    std::ofstream(path()) << text;
  }
  ~TempManifest() { fs::remove_all(dir_); }
  std::string path() const { return (dir_ / "manifest.yaml").string(); }
  std::string report() const { return (dir_ / "report.json").string(); }

 private:
  static inline int counter_ = 0;
  fs::path dir_;
};

const std::string kHosts = R"(dds: {config: deploy/cyclonedds/loopback.xml}
hosts:
  robot: {address: 127.0.0.1}
  laptop: {address: 127.0.0.1}
)";


std::vector<pid_t> started_pids(const std::vector<std::string>& output) {
  std::regex started(R"(started \S+ \(pid ([0-9]+)\))");
  std::vector<pid_t> pids;
  std::smatch m;
  for (auto& line : output)
    if (std::regex_search(line, m, started)) pids.push_back(std::stoi(m[1]));
  return pids;
}

}  // namespace

TEST(LaunchCli, AnInvalidManifestExitsWithTwoNamingFileAndKey) {
  TempManifest manifest("name: bad\n" + kHosts + "components:\n  - {name: x, executable: test_pattern, host: lapto}\n");
  contract::ComponentUnderTest launcher("humanav_launch", contract::unique_domain(), "", {manifest.path()});
  auto status = launcher.wait_exit(10s);
  ASSERT_TRUE(status);
  EXPECT_EQ(status->code, 2);
  EXPECT_TRUE(launcher.wait_for_log(manifest.path() + ":[0-9]+: components\\[0\\]\\.host: unknown host 'lapto'", 1s))
      << launcher.output_text();
}

TEST(LaunchCli, HostFlagStartsOnlyThatHostsComponents) {
  TempManifest manifest("name: hosts\n" + kHosts + R"(components:
  - {name: on_robot, executable: /bin/sh, host: robot, args: [-c, "echo robot-ran"], restart: never}
  - {name: on_laptop, executable: /bin/sh, host: laptop, args: [-c, "echo laptop-ran"], restart: never}
)");
  contract::ComponentUnderTest launcher("humanav_launch", contract::unique_domain(), "",
                                        {manifest.path(), "--host", "robot"});
  auto status = launcher.wait_exit(10s);
  ASSERT_TRUE(status) << launcher.output_text();
  EXPECT_EQ(status->code, 0) << launcher.output_text();
  EXPECT_TRUE(launcher.wait_for_log("^on_robot +\\| robot-ran$", 1s)) << launcher.output_text();
  EXPECT_EQ(launcher.output_text().find("laptop-ran"), std::string::npos) << launcher.output_text();
}

TEST(LaunchCli, SigtermStopsEverythingWithinTheGracePeriod) {
  TempManifest manifest("name: stop\n" + kHosts + R"(components:
  - {name: sleeper, executable: /bin/sh, host: robot, args: [-c, "exec sleep 60"]}
  - {name: stubborn, executable: /bin/sh, host: laptop,
     args: [-c, "trap '' TERM; echo ignoring TERM; while true; do sleep 0.05; done"]}
)");
  contract::ComponentUnderTest launcher("humanav_launch", contract::unique_domain(), "",
                                        {manifest.path(), "--stop-grace", "1", "--report", manifest.report()});
  ASSERT_TRUE(launcher.wait_for_log("^stubborn +\\| ignoring TERM", 10s)) << launcher.output_text();
  auto pids = started_pids(launcher.output());
  ASSERT_EQ(pids.size(), 2u) << launcher.output_text();
  auto sent = std::chrono::steady_clock::now();
  launcher.send(SIGTERM);
  auto status = launcher.wait_exit(5s);
  ASSERT_TRUE(status) << "still running 5 s after SIGTERM\n" << launcher.output_text();
  EXPECT_LT(std::chrono::steady_clock::now() - sent, 4s);   // the 1 s grace period and margin
  EXPECT_EQ(status->code, 0) << launcher.output_text();
  for (pid_t pid : pids) EXPECT_FALSE(launch_test::process_alive(pid)) << "pid " << pid << " outlived the launcher";

  YAML::Node report = YAML::LoadFile(manifest.report());
  EXPECT_EQ(report["ending"].as<std::string>(), "stop-requested");
  ASSERT_EQ(report["components"].size(), 2u);
  EXPECT_EQ(report["components"][0]["exits"][0]["signal"].as<int>(), SIGTERM);
  EXPECT_TRUE(report["components"][1]["exits"][0]["killed_after_grace"].as<bool>());
}

TEST(LaunchCli, AComponentsBadParametersEndTheRunWithExitCodeTwo) {
  TempManifest manifest("name: badparams\n" + kHosts + R"(components:
  - {name: monitor, executable: stream_monitor, host: laptop, params: {topic: no/such/topic}, restart: always}
)");
  contract::ComponentUnderTest launcher("humanav_launch", contract::unique_domain(), "",
                                        {manifest.path(), "--duration", "30", "--report", manifest.report()});
  auto status = launcher.wait_exit(15s);
  ASSERT_TRUE(status) << "a configuration error leaves nothing to run: the launcher ends early\n"
                      << launcher.output_text();
  EXPECT_EQ(status->code, 2) << launcher.output_text();
  EXPECT_TRUE(launcher.wait_for_log("^monitor +\\| .*parameter 'topic'", 1s)) << launcher.output_text();
  EXPECT_TRUE(launcher.wait_for_log("configuration error: monitor exited with code 2", 1s)) << launcher.output_text();
  YAML::Node report = YAML::LoadFile(manifest.report());
  EXPECT_EQ(report["components"][0]["starts"].as<int>(), 1);
  EXPECT_EQ(report["components"][0]["state"].as<std::string>(), "config-error");
}

TEST(LaunchCli, ExampleDeploymentStreamsImagesToTheMonitor) {
  int domain = contract::unique_domain();
  contract::Bus bus(domain);
  auto stats = bus.reader(humanav::topics::diagnostics_stream_stats);
  std::string report_path = (fs::temp_directory_path() / ("humanav-launch-e2e-" + std::to_string(getpid()) + ".json"));
  contract::ComponentUnderTest launcher(
      "humanav_launch", domain, "",
      {repo_root() + "/deploy/manifests/example.yaml", "--duration", "5", "--report", report_path});

  auto sample = bus.wait_for(
      *stats, [](const humanav_msg_StreamStats& s) { return s.received > 0; }, 8s);
  ASSERT_TRUE(sample) << "no diagnostics/stream_stats with received > 0\n" << launcher.output_text();
  EXPECT_EQ(humanav::msg::view(sample->data->topic), "demo/test_pattern");
  EXPECT_GT(sample->data->rate_hz, 10.0);

  auto status = launcher.wait_exit(15s);
  ASSERT_TRUE(status) << launcher.output_text();
  EXPECT_EQ(status->code, 0) << launcher.output_text();
  // stream_monitor's own report lines, prefixed with its name by the launcher.
  std::regex report_line(R"(^stream_monitor +\| .*demo/test_pattern: ([0-9.]+) Hz, .* ([0-9]+) received, ([0-9]+) missed)");
  uint64_t received = 0;
  double rate = 0;
  std::smatch m;
  for (auto& line : launcher.output())
    if (std::regex_search(line, m, report_line)) {
      rate = std::stod(m[1]);
      received = std::stoull(m[2]);
    }
  EXPECT_GT(received, 60u) << launcher.output_text();   // 30 Hz for ~4 s
  EXPECT_GT(rate, 20.0) << launcher.output_text();
  EXPECT_TRUE(launcher.wait_for_log("^test_pattern +\\| .*running on domain " + std::to_string(domain), 1s))
      << launcher.output_text();

  YAML::Node report = YAML::LoadFile(report_path);
  fs::remove(report_path);
  EXPECT_EQ(report["ending"].as<std::string>(), "duration-elapsed");
  EXPECT_EQ(report["domain"].as<int>(), domain);
  ASSERT_EQ(report["components"].size(), 2u);
  for (auto c : report["components"]) {
    EXPECT_EQ(c["starts"].as<int>(), 1) << c["name"].as<std::string>();
    EXPECT_EQ(c["restarts"].as<int>(), 0) << c["name"].as<std::string>();
    EXPECT_EQ(c["state"].as<std::string>(), "stopped");
    EXPECT_EQ(c["exits"][0]["code"].as<int>(), 0);
    EXPECT_GT(c["uptime_s"].as<double>(), 4.0);
  }
}
