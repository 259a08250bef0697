#pragma once
// Contract tests: one component executable as a black box on an isolated DDS domain.
// The test feeds it topics through a Bus and asserts on what it publishes and logs.
//
//   auto domain = contract::unique_domain();
//   contract::ComponentUnderTest node("stream_monitor", domain, "topic: demo/test_pattern\n");
//   contract::Bus bus(domain);
//   auto stats = bus.reader(topics::diagnostics_stream_stats);
//   auto sample = bus.wait_for(stats, [](auto& s) { return s.received > 0; }, 5s);

#include <humanav/dds/participant.hpp>
#include <humanav/dds/reader.hpp>
#include <humanav/dds/writer.hpp>
#include <humanav/process/subprocess.hpp>

#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <regex>
#include <string>
#include <thread>
#include <vector>

namespace humanav::contract {

using namespace std::chrono_literals;

/// A DDS domain id no other test process uses: claimed with a lock file in the temp directory,
/// held until this process exits (each call claims another one).
int unique_domain();
/// The loopback Cyclone config of deploy/ (tests never leave the machine).
std::string loopback_config();

/// Runs build/bin/<executable> with --domain, --dds-config loopback and --params <yaml>.
class ComponentUnderTest {
 public:
  ComponentUnderTest(const std::string& executable, int domain, const std::string& params_yaml = "",
                     std::vector<std::string> extra_args = {});
  ~ComponentUnderTest();

  bool running();
  /// SIGTERM and wait (SIGKILL after `grace`).
  process::ExitStatus stop(std::chrono::milliseconds grace = 3000ms);
  /// Waits for the process to end on its own.
  std::optional<process::ExitStatus> wait_exit(std::chrono::milliseconds timeout);
  /// Waits until a log line matches `pattern`.
  bool wait_for_log(const std::string& pattern, std::chrono::milliseconds timeout);
  std::vector<std::string> output() const;
  /// All output as one string (for assertion messages).
  std::string output_text() const;
  pid_t pid() const { return pid_; }
  /// Sends a signal to the component's process group.
  void send(int sig);

 private:
  void pump();

  std::string params_path_;
  std::unique_ptr<process::Subprocess> process_;
  pid_t pid_ = -1;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<std::string> lines_;
  std::optional<process::ExitStatus> exit_;
  bool stop_pump_ = false;
  std::thread pump_;
};

/// The test's own participant on the component's domain.
class Bus {
 public:
  explicit Bus(int domain);
  dds::Participant& participant() { return participant_; }

  template <msg::IdlType T>
  dds::Writer<T> writer(msg::TopicSpec<T> spec) {
    return dds::Writer<T>(participant_, spec);
  }
  template <msg::IdlType T>
  std::unique_ptr<dds::Reader<T>> reader(msg::TopicSpec<T> spec, std::optional<dds::Qos> qos = std::nullopt) {
    return std::make_unique<dds::Reader<T>>(participant_, spec, std::move(qos));
  }

  /// Takes samples until one satisfies `pred` (others are discarded) or `timeout` passes.
  template <msg::IdlType T, class Pred>
  std::optional<dds::Received<T>> wait_for(dds::Reader<T>& reader, Pred pred, std::chrono::milliseconds timeout) {
    auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      for (auto& r : reader.take())
        if (pred(*r.data)) return std::move(r);
      std::this_thread::sleep_for(5ms);
    }
    return std::nullopt;
  }
  /// Collects every sample arriving within `duration`.
  template <msg::IdlType T>
  std::vector<dds::Received<T>> collect(dds::Reader<T>& reader, std::chrono::milliseconds duration) {
    std::vector<dds::Received<T>> out;
    auto deadline = std::chrono::steady_clock::now() + duration;
    while (std::chrono::steady_clock::now() < deadline) {
      for (auto& r : reader.take()) out.push_back(std::move(r));
      std::this_thread::sleep_for(5ms);
    }
    return out;
  }

 private:
  dds::Participant participant_;
};

}  // namespace humanav::contract
