#pragma once
// The main() of every humanav executable:
//   int main(int argc, char** argv) {
//     return humanav::runtime::run_component(argc, argv, "name", [](humanav::runtime::Component& c) {
//       double rate = c.params().get_in_range("rate_hz", 30.0, 0.1, 1000.0, "publish rate");
//       ... create readers and writers, register callbacks on c.loop() ...
//     });
//   }
// Options: --params file.yaml, --set key=value, --domain N, --log-level L, --dds-config FILE.
// Exit codes: 0 clean stop (SIGINT/SIGTERM or stop()), 1 runtime failure, 2 bad parameters or options.

#include <humanav/dds/participant.hpp>
#include <humanav/dds/wait_loop.hpp>
#include <humanav/dds/writer.hpp>
#include <humanav/msg/types.hpp>
#include <humanav/runtime/params.hpp>

#include <spdlog/spdlog.h>

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace humanav::runtime {

/// Wall-clock time in ns since the epoch (for stamps of components that are not on sim time).
int64_t wall_clock_ns();

/// Options every component takes.
struct ComponentOptions {
  std::string name;
  std::string params_file;
  std::vector<std::string> overrides;   // key=value
  int domain = 0;
  std::string log_level = "info";
  std::string dds_config;
  double health_period_s = 1.0;
};

class Component {
 public:
  Component(ComponentOptions options, Params params);
  ~Component();

  const std::string& name() const { return options_.name; }
  Params& params() { return params_; }
  dds::Participant& participant() { return *participant_; }
  dds::WaitLoop& loop() { return *loop_; }
  spdlog::logger& log() { return *logger_; }

  /// Counts a received sample (health statistics).
  void count_in() { ++samples_in_; }
  void count_out() { ++samples_out_; }
  /// Logs one line naming the topic and reason, counts the rejection; the caller drops the sample.
  void reject(std::string_view topic, std::string_view reason);
  /// Health reported from now on (HEALTH_OK after start-up).
  void set_health(humanav_msg_HealthState state, std::string message);
  void stop() { loop_->stop(); }

  /// Keeps an object (the node's state: readers, writers, algorithm) alive until the component
  /// ends; it is destroyed before the loop and the participant.
  template <class T, class... Args>
  T& emplace(Args&&... args) {
    auto p = std::make_shared<T>(std::forward<Args>(args)...);
    owned_.push_back(p);
    return *p;
  }

  /// Starts the loop: publishes health and runs until stopped.
  void run();

 private:
  void publish_health();

  ComponentOptions options_;
  Params params_;
  std::shared_ptr<spdlog::logger> logger_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::WaitLoop> loop_;
  std::unique_ptr<dds::Writer<humanav_msg_Health>> health_writer_;
  humanav_msg_HealthState health_state_ = humanav_msg_HEALTH_STARTING;
  std::string health_message_;
  int64_t started_ns_;
  uint32_t health_seq_ = 0;
  std::atomic<uint64_t> samples_in_{0}, samples_out_{0}, samples_rejected_{0};
  std::vector<std::shared_ptr<void>> owned_;
};

/// Parses options, loads parameters, calls setup, checks that every parameter was used and
/// runs the loop until SIGINT/SIGTERM. Returns the process exit code.
int run_component(int argc, char** argv, const std::string& name, const std::function<void(Component&)>& setup);

/// A logger tagged with `name` on stderr ("[12:00:00.000] [name] [info] ...").
std::shared_ptr<spdlog::logger> make_logger(const std::string& name, const std::string& level);

}  // namespace humanav::runtime
