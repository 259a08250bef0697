// The supervisor with /bin/sh children: output forwarding, restarts with backoff, exit code 2
// as a configuration error, the stop sequence (SIGTERM, SIGKILL after the grace period, a
// second request kills at once), services before components, and no leftover processes.
#include "launch_test_support.hpp"

#include <humanav/launch/supervisor.hpp>

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <regex>
#include <thread>

using namespace std::chrono_literals;
namespace launch = humanav::launch;

namespace {

using Clock = std::chrono::steady_clock;

launch::ChildSpec shell(const std::string& name, const std::string& script,
                        launch::RestartPolicy restart = launch::RestartPolicy::never) {
  launch::ChildSpec spec;
  spec.name = name;
  spec.host = "test";
  spec.spawn.argv = {"/bin/sh", "-c", script};
  spec.restart = restart;
  return spec;
}

struct Line {
  std::string source, text;
  bool is_stderr;
};

// Collects what the supervisor prints (run() calls the sink on its own thread only).
struct Capture {
  std::vector<Line> lines;
  launch::OutputSink sink() {
    return [this](const std::string& s, const std::string& t, bool e) { lines.push_back({s, t, e}); };
  }
  bool has(const std::string& source, const std::string& fragment) const { return index_of(source, fragment) >= 0; }
  int index_of(const std::string& source, const std::string& fragment) const {
    for (size_t i = 0; i < lines.size(); ++i)
      if (lines[i].source == source && lines[i].text.find(fragment) != std::string::npos) return static_cast<int>(i);
    return -1;
  }
  // The pid from the supervisor's "started <name> (pid N)".
  pid_t pid_of(const std::string& name) const {
    std::regex started("^started " + name + " \\(pid ([0-9]+)\\)$");
    std::smatch m;
    for (auto& l : lines)
      if (l.source == "launch" && std::regex_match(l.text, m, started)) return std::stoi(m[1]);
    return -1;
  }
  // The delays of "restarting <name> in <seconds> s", as printed ("0.10").
  std::vector<std::string> restart_delays(const std::string& name) const {
    std::regex restarting("^restarting " + name + " in ([0-9.]+) s$");
    std::vector<std::string> delays;
    std::smatch m;
    for (auto& l : lines)
      if (l.source == "launch" && std::regex_match(l.text, m, restarting)) delays.push_back(m[1]);
    return delays;
  }
  std::string text() const {
    std::string s;
    for (auto& l : lines) s += l.source + " | " + l.text + "\n";
    return s;
  }
};

// From each exit to the next start the supervisor waited the announced delay: never less,
// and not much more. The margin is wide: a loaded CI machine (parallel tests, RouDi setting up
// its pools) has been seen to stall a process for 0.7 s.
void expect_waited_as_announced(const launch::ChildReport& report, const std::vector<std::string>& delays,
                                const Capture& capture) {
  for (size_t i = 0; i + 1 < report.start_times_s.size() && i < delays.size(); ++i) {
    double waited = report.start_times_s[i + 1] - report.exits[i].at_s;
    double announced = std::stod(delays[i]);
    EXPECT_GE(waited, announced - 0.005) << "restart " << i + 1 << "\n" << capture.text();
    EXPECT_LT(waited, announced + 1.0) << "restart " << i + 1 << "\n" << capture.text();
  }
}


launch::SupervisorOptions fast_options() {
  launch::SupervisorOptions options;
  options.backoff = {100ms, 400ms, 10s};
  options.stop_grace = 500ms;
  options.service_ready_timeout = 2s;
  return options;
}

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

}  // namespace

TEST(Supervisor, ForwardsEachLineWithItsSourceAndStream) {
  Capture capture;
  launch::Supervisor supervisor({shell("talker", "echo hello; echo oops >&2; printf 'no newline'")}, capture.sink(),
                                fast_options());
  auto result = supervisor.run(5s);
  EXPECT_EQ(result.ending, launch::Ending::all_finished);
  EXPECT_EQ(result.exit_code(), 0);
  int hello = capture.index_of("talker", "hello");
  ASSERT_GE(hello, 0) << capture.text();
  EXPECT_FALSE(capture.lines[hello].is_stderr);
  int oops = capture.index_of("talker", "oops");
  ASSERT_GE(oops, 0) << capture.text();
  EXPECT_TRUE(capture.lines[oops].is_stderr);
  EXPECT_TRUE(capture.has("talker", "no newline")) << capture.text();
  auto report = supervisor.report();
  ASSERT_EQ(report.size(), 1u);
  EXPECT_EQ(report[0].state, "finished");
  EXPECT_EQ(report[0].starts, 1);
  EXPECT_EQ(report[0].restarts, 0);
  ASSERT_EQ(report[0].exits.size(), 1u);
  EXPECT_EQ(report[0].exits[0].code, 0);
}

TEST(Supervisor, RestartsACrashingChildWithDoublingDelays) {
  Capture capture;
  launch::Supervisor supervisor({shell("crasher", "exit 1", launch::RestartPolicy::on_failure)}, capture.sink(),
                                fast_options());
  auto result = supervisor.run(3s);
  EXPECT_EQ(result.ending, launch::Ending::duration_elapsed);
  auto report = supervisor.report()[0];
  // Starts at about 0, 0.1, 0.3, 0.7, 1.1, ... 2.7 s: 8 or 9 when nothing is late.
  ASSERT_GE(report.starts, 5) << capture.text();
  EXPECT_LE(report.starts, 10) << capture.text();
  EXPECT_EQ(report.restarts, report.starts - 1);
  auto delays = capture.restart_delays("crasher");
  ASSERT_GE(delays.size(), 4u) << capture.text();
  EXPECT_EQ(std::vector<std::string>(delays.begin(), delays.begin() + 4),
            (std::vector<std::string>{"0.10", "0.20", "0.40", "0.40"}))
      << "doubling, capped at 0.4 s\n" << capture.text();
  expect_waited_as_announced(report, delays, capture);
  for (auto& exit : report.exits) EXPECT_EQ(exit.code, 1);
  EXPECT_EQ(report.state, "stopped");   // it was waiting for its next start when time ran out
  EXPECT_FALSE(result.failure);
}

TEST(Supervisor, AStableRunResetsTheBackoff) {
  Capture capture;
  auto options = fast_options();
  options.backoff.stable_after = 200ms;
  launch::Supervisor supervisor({shell("flaky", "sleep 0.3; exit 1", launch::RestartPolicy::on_failure)},
                                capture.sink(), options);
  supervisor.run(1600ms);
  auto report = supervisor.report()[0];
  ASSERT_GE(report.starts, 3) << capture.text();
  auto delays = capture.restart_delays("flaky");
  for (auto& delay : delays) EXPECT_EQ(delay, "0.10") << "every run was stable\n" << capture.text();
  expect_waited_as_announced(report, delays, capture);
}

TEST(Supervisor, ExitCodeTwoIsAConfigurationErrorAndNeverRestarted) {
  Capture capture;
  launch::Supervisor supervisor(
      {shell("misconfigured", "echo \"parameter 'rate_hz': out of range\" >&2; exit 2", launch::RestartPolicy::always)},
      capture.sink(), fast_options());
  auto started = Clock::now();
  auto result = supervisor.run(20s);
  EXPECT_LT(seconds_since(started), 5.0) << "nothing was left to run";
  EXPECT_EQ(result.ending, launch::Ending::all_finished);
  EXPECT_TRUE(result.configuration_error);
  EXPECT_EQ(result.exit_code(), 2);
  auto report = supervisor.report()[0];
  EXPECT_EQ(report.starts, 1);
  EXPECT_EQ(report.state, "config-error");
  EXPECT_TRUE(capture.has("launch", "configuration error: misconfigured exited with code 2")) << capture.text();
}

TEST(Supervisor, RestartAlwaysRestartsACleanExit) {
  Capture capture;
  launch::Supervisor supervisor({shell("oneshot", "exit 0", launch::RestartPolicy::always)}, capture.sink(),
                                fast_options());
  supervisor.run(1500ms);
  EXPECT_GE(supervisor.report()[0].starts, 2) << capture.text();
}

TEST(Supervisor, OnFailureLeavesACleanExitFinished) {
  Capture capture;
  launch::Supervisor supervisor({shell("done", "exit 0", launch::RestartPolicy::on_failure)}, capture.sink(),
                                fast_options());
  auto result = supervisor.run(5s);
  EXPECT_EQ(result.ending, launch::Ending::all_finished);
  EXPECT_EQ(supervisor.report()[0].state, "finished");
  EXPECT_EQ(supervisor.report()[0].starts, 1);
}

TEST(Supervisor, AFailureWithoutRestartIsReported) {
  Capture capture;
  launch::Supervisor supervisor({shell("fragile", "kill -SEGV $$")}, capture.sink(), fast_options());
  auto result = supervisor.run(5s);
  EXPECT_TRUE(result.failure);
  EXPECT_EQ(result.exit_code(), 1);
  auto report = supervisor.report()[0];
  EXPECT_EQ(report.state, "failed");
  ASSERT_EQ(report.exits.size(), 1u);
  EXPECT_EQ(report.exits[0].signal, SIGSEGV);
  EXPECT_TRUE(capture.has("launch", "fragile failed and is not restarted (restart: never)")) << capture.text();
}

TEST(Supervisor, AnExecutableThatCannotStartIsAFailure) {
  Capture capture;
  launch::ChildSpec missing = shell("missing", "");
  missing.spawn.argv = {"/no/such/executable"};
  launch::Supervisor supervisor({missing}, capture.sink(), fast_options());
  auto result = supervisor.run(5s);
  EXPECT_TRUE(result.failure);
  auto report = supervisor.report()[0];
  EXPECT_EQ(report.starts, 0);
  ASSERT_EQ(report.exits.size(), 1u);
  EXPECT_NE(report.exits[0].description.find("failed to start"), std::string::npos);
}

TEST(Supervisor, StopSendsTermThenKillsWhatIgnoresIt) {
  Capture capture;
  launch::Supervisor supervisor({shell("polite", "exec sleep 30"),
                                 shell("stubborn", "trap '' TERM; while true; do sleep 0.05; done")},
                                capture.sink(), fast_options());
  std::thread stopper([&] {
    std::this_thread::sleep_for(300ms);
    supervisor.request_stop();
  });
  auto started = Clock::now();
  auto result = supervisor.run();
  double took = seconds_since(started);
  stopper.join();
  EXPECT_EQ(result.ending, launch::Ending::stop_requested);
  EXPECT_EQ(result.exit_code(), 0);
  EXPECT_GE(took, 0.3 + 0.5 - 0.05) << "the stubborn child got its grace period";
  EXPECT_LT(took, 0.3 + 0.5 + 2.0) << capture.text();
  auto report = supervisor.report();
  EXPECT_EQ(report[0].state, "stopped");
  EXPECT_EQ(report[0].exits.back().signal, SIGTERM);
  EXPECT_FALSE(report[0].exits.back().killed_after_grace);
  EXPECT_EQ(report[1].exits.back().signal, SIGKILL);
  EXPECT_TRUE(report[1].exits.back().killed_after_grace);
  EXPECT_TRUE(capture.has("launch", "stubborn did not stop within 0.50 s of SIGTERM: killed")) << capture.text();
  EXPECT_FALSE(launch_test::process_alive(capture.pid_of("polite")));
  EXPECT_FALSE(launch_test::process_alive(capture.pid_of("stubborn")));
}

TEST(Supervisor, ASecondStopRequestKillsAtOnce) {
  Capture capture;
  auto options = fast_options();
  options.stop_grace = 20s;
  launch::Supervisor supervisor({shell("stubborn", "trap '' TERM; while true; do sleep 0.05; done")}, capture.sink(),
                                options);
  std::thread stopper([&] {
    std::this_thread::sleep_for(300ms);
    supervisor.request_stop();
    std::this_thread::sleep_for(300ms);
    supervisor.request_stop();
  });
  auto started = Clock::now();
  supervisor.run();
  stopper.join();
  EXPECT_LT(seconds_since(started), 5.0) << "not the 20 s grace period\n" << capture.text();
  EXPECT_TRUE(supervisor.report()[0].exits.back().killed_after_grace);
  EXPECT_TRUE(capture.has("launch", "stubborn killed (second stop request)")) << capture.text();
}

TEST(Supervisor, ServicesStartFirstAndStopLast) {
  Capture capture;
  launch::ChildSpec service = shell("daemon", "sleep 0.2; echo daemon is ready; exec sleep 30");
  service.service = true;
  service.ready_line = "is ready";
  launch::Supervisor supervisor({shell("component", "exec sleep 30"), service}, capture.sink(), fast_options());
  auto result = supervisor.run(800ms);
  EXPECT_EQ(result.ending, launch::Ending::duration_elapsed);
  int ready = capture.index_of("daemon", "daemon is ready");
  int component_started = capture.index_of("launch", "started component");
  int component_stopped = capture.index_of("launch", "component stopped");
  int daemon_stopped = capture.index_of("launch", "daemon stopped");
  ASSERT_GE(ready, 0) << capture.text();
  EXPECT_GT(component_started, ready) << capture.text();
  EXPECT_GT(daemon_stopped, component_stopped) << capture.text();
}

TEST(Supervisor, AServiceThatNeverGetsReadyFailsTheRun) {
  Capture capture;
  auto options = fast_options();
  options.service_ready_timeout = 300ms;
  launch::ChildSpec service = shell("daemon", "exec sleep 30");
  service.service = true;
  service.ready_line = "ready";
  launch::Supervisor supervisor({service, shell("component", "exec sleep 30")}, capture.sink(), options);
  auto started = Clock::now();
  auto result = supervisor.run(20s);
  EXPECT_LT(seconds_since(started), 5.0);
  EXPECT_EQ(result.ending, launch::Ending::service_failed);
  EXPECT_EQ(result.exit_code(), 1);
  EXPECT_EQ(supervisor.report()[1].starts, 0) << "no component starts without its service";
  EXPECT_TRUE(capture.has("launch", "daemon did not print \"ready\" within 0.30 s")) << capture.text();
}

TEST(Supervisor, LeftoverGrandchildrenAreKilledWhenTheirParentExits) {
  Capture capture;
  launch::Supervisor supervisor({shell("forker", "sleep 30 & echo $!; exit 0")}, capture.sink(), fast_options());
  auto started = Clock::now();
  auto result = supervisor.run(20s);
  EXPECT_LT(seconds_since(started), 5.0) << "the grandchild holding the pipes must not keep the run going";
  EXPECT_EQ(result.ending, launch::Ending::all_finished);
  auto line = capture.index_of("forker", "");
  ASSERT_GE(line, 0) << capture.text();
  pid_t grandchild = std::stoi(capture.lines[line].text);
  // SIGKILL is sent; the kernel ends the process when it is next scheduled, so allow a moment.
  auto deadline = Clock::now() + 2s;
  while (launch_test::process_alive(grandchild) && Clock::now() < deadline) std::this_thread::sleep_for(10ms);
  EXPECT_FALSE(launch_test::process_alive(grandchild));
}
