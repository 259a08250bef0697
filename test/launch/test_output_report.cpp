// Prefixed output (aligned names, no colour off a terminal) and the JSON report.
#include <humanav/launch/output.hpp>
#include <humanav/launch/report.hpp>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <csignal>

namespace launch = humanav::launch;

namespace {

std::string contents(std::FILE* f) {
  std::fflush(f);
  std::rewind(f);
  std::string out;
  char buf[256];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) out.append(buf, n);
  return out;
}

}  // namespace

TEST(PrefixedOutput, AlignsNamesAndSplitsStreams) {
  std::FILE* out = std::tmpfile();
  std::FILE* err = std::tmpfile();
  {
    launch::PrefixedOutput output({"launch", "test_pattern", "sm"}, out, err);
    EXPECT_EQ(output.prefix("sm"), "sm           | ");
    output.print("sm", "hello", false);
    output.print("test_pattern", "[info] running", true);
    output.print("launch", "started sm", true);
  }
  EXPECT_EQ(contents(out), "sm           | hello\n");
  EXPECT_EQ(contents(err), "test_pattern | [info] running\nlaunch       | started sm\n");
  std::fclose(out);
  std::fclose(err);
}

TEST(Report, IsJsonWithEveryComponent) {
  launch::RunDescription run{"deploy/manifests/x.yaml", "x", "robot", 3, "/a/loopback.xml", "2026-01-01T00:00:00Z"};
  launch::RunResult result;
  result.ending = launch::Ending::duration_elapsed;
  result.elapsed_s = 10.0;
  launch::ChildReport camera;
  camera.name = "camera \"top\"";   // quoting survives
  camera.host = "robot";
  camera.executable = "/bin/test_pattern";
  camera.restart_policy = "on-failure";
  camera.state = "stopped";
  camera.starts = 2;
  camera.restarts = 1;
  camera.uptime_s = 9.5;
  camera.start_times_s = {0.0, 0.6};
  launch::ExitRecord crash;
  crash.at_s = 0.1;
  crash.uptime_s = 0.1;
  crash.description = "signal Segmentation fault";
  crash.signal = SIGSEGV;
  launch::ExitRecord stop;
  stop.at_s = 10.0;
  stop.uptime_s = 9.4;
  stop.description = "exit code 0";
  stop.code = 0;
  camera.exits = {crash, stop};
  launch::ChildReport idle;
  idle.name = "idle";

  // JSON is YAML: read it back with the YAML parser.
  YAML::Node json = YAML::Load(launch::report_json(run, result, {camera, idle}));
  EXPECT_EQ(json["manifest"].as<std::string>(), "deploy/manifests/x.yaml");
  EXPECT_EQ(json["host"].as<std::string>(), "robot");
  EXPECT_EQ(json["domain"].as<int>(), 3);
  EXPECT_EQ(json["ending"].as<std::string>(), "duration-elapsed");
  EXPECT_EQ(json["exit_code"].as<int>(), 0);
  ASSERT_EQ(json["components"].size(), 2u);
  auto c = json["components"][0];
  EXPECT_EQ(c["name"].as<std::string>(), "camera \"top\"");
  EXPECT_EQ(c["starts"].as<int>(), 2);
  EXPECT_EQ(c["restarts"].as<int>(), 1);
  EXPECT_DOUBLE_EQ(c["uptime_s"].as<double>(), 9.5);
  ASSERT_EQ(c["exits"].size(), 2u);
  EXPECT_EQ(c["exits"][0]["signal"].as<int>(), SIGSEGV);
  EXPECT_FALSE(c["exits"][0]["code"].IsDefined());
  EXPECT_EQ(c["exits"][1]["code"].as<int>(), 0);
  EXPECT_FALSE(c["exits"][1]["killed_after_grace"].as<bool>());
  EXPECT_EQ(json["components"][1]["exits"].size(), 0u);
}

TEST(Report, ExitCodeFollowsTheWorstOutcome) {
  launch::RunResult result;
  EXPECT_EQ(result.exit_code(), 0);
  result.failure = true;
  EXPECT_EQ(result.exit_code(), 1);
  result.configuration_error = true;
  EXPECT_EQ(result.exit_code(), 2);
}
