#pragma once
// Runs a set of child processes: starts them, forwards their output line by line, restarts
// crashed ones with backoff, and stops them all (SIGTERM, then SIGKILL after a grace period).
// Single-threaded: run() multiplexes every child's pipes with poll().
//
//   Supervisor supervisor(children, [](auto& source, auto& line, bool is_stderr) { ... });
//   // from a signal handler: supervisor.request_stop();
//   RunResult result = supervisor.run(10s);
//   for (auto& child : supervisor.report()) ...

#include <humanav/launch/backoff.hpp>
#include <humanav/launch/manifest.hpp>
#include <humanav/process/subprocess.hpp>

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace humanav::launch {

/// Exit code by which a humanav component reports bad parameters or options: restarting it
/// cannot help, so it is reported as a configuration error instead.
constexpr int kConfigurationErrorExitCode = 2;

struct ChildSpec {
  std::string name;
  std::string host;              // for the report
  process::SpawnOptions spawn;   // argv[0] is an absolute path or a name in $HUMANAV_BIN_DIR / PATH
  RestartPolicy restart = RestartPolicy::on_failure;
  // A service (iox-roudi) starts before every component, and they start only once it has
  // printed a line containing `ready_line`; it stops after all of them.
  bool service = false;
  std::string ready_line;
};

struct ExitRecord {
  double at_s = 0;             // since run() began
  double uptime_s = 0;         // how long the run that ended lasted
  std::string description;     // "exit code 1", "signal Killed", "failed to start: ..."
  std::optional<int> code;
  std::optional<int> signal;
  bool killed_after_grace = false;   // did not stop on SIGTERM within the grace period
};

struct ChildReport {
  std::string name;
  std::string host;
  std::string executable;
  std::string restart_policy;
  int starts = 0;
  int restarts = 0;
  double uptime_s = 0;                 // summed over all runs
  std::vector<double> start_times_s;   // since run() began
  std::vector<ExitRecord> exits;
  std::string state;                   // stopped | finished | failed | config-error | waiting-restart | running
};

enum class Ending { stop_requested, duration_elapsed, all_finished, service_failed };

std::string_view to_string(Ending ending);

struct RunResult {
  Ending ending = Ending::all_finished;
  double elapsed_s = 0;
  bool configuration_error = false;   // a child exited with kConfigurationErrorExitCode
  bool failure = false;               // a child failed and was not restarted, or a service never got ready
  /// 2 for a configuration error, 1 for a failure, 0 otherwise.
  int exit_code() const;
};

/// Receives every output line of the children (source = child name) and the supervisor's own
/// messages (source = "launch", is_stderr = true).
using OutputSink = std::function<void(const std::string& source, const std::string& line, bool is_stderr)>;

struct SupervisorOptions {
  BackoffPolicy backoff;
  std::chrono::milliseconds stop_grace{5000};              // SIGTERM to SIGKILL
  std::chrono::milliseconds service_ready_timeout{10'000};
};

class Supervisor {
 public:
  Supervisor(std::vector<ChildSpec> children, OutputSink sink, SupervisorOptions options = {});
  ~Supervisor();
  Supervisor(const Supervisor&) = delete;
  Supervisor& operator=(const Supervisor&) = delete;

  /// Asks run() to stop every child; a second request during the stop kills them at once.
  /// Async-signal-safe and callable from any thread.
  void request_stop();

  /// Starts the services, then the components, and supervises them until a stop is requested,
  /// `duration` has passed, or no component is left running or waiting to restart; then stops
  /// the components and the services.
  RunResult run(std::optional<std::chrono::milliseconds> duration = std::nullopt);

  /// Per child: starts, restarts, exits and uptime so far.
  std::vector<ChildReport> report() const;

 private:
  using Clock = std::chrono::steady_clock;
  enum class State { pending, running, waiting_restart, finished, failed, config_error, stopped };
  struct Child;
  static std::string_view state_name(State state);

  bool start_services();
  void supervise(std::optional<Clock::time_point> deadline, RunResult& result);
  void stop_all(bool services);
  void start(Child& child);
  void pump(Clock::time_point until);
  void collect_exits(bool supervising);
  void handle_exit(Child& child, const process::ExitStatus& status, bool supervising);
  void schedule_restart_or_settle(Child& child, bool success, std::chrono::milliseconds uptime);
  bool any(bool services, std::initializer_list<State> states) const;
  void notice(const std::string& message);
  double since_start(Clock::time_point t) const;

  std::vector<std::unique_ptr<Child>> children_;
  OutputSink sink_;
  SupervisorOptions options_;
  Clock::time_point run_started_;
  std::atomic<int> stop_requests_{0};
  int wake_pipe_[2] = {-1, -1};   // request_stop() writes here to interrupt poll()
};

}  // namespace humanav::launch
