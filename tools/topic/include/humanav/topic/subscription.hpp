#pragma once
// A RawReader on one table topic in a WaitLoop that SIGINT/SIGTERM stops: the frame of echo and hz.

#include <humanav/cdr/schema.hpp>
#include <humanav/dds/participant.hpp>
#include <humanav/dds/raw.hpp>
#include <humanav/dds/wait_loop.hpp>
#include <humanav/topic/options.hpp>
#include <humanav/runtime/stop_signal.hpp>

#include <functional>
#include <optional>
#include <vector>

namespace humanav::topic {

class Subscription {
 public:
  /// Joins the bus and subscribes to `topic` with `qos` (default: the topic's profile).
  Subscription(const BusOptions& bus, const msg::TopicInfo& topic, std::optional<dds::Qos> qos = std::nullopt);
  ~Subscription() { signals_.finish(); }  // before the loop it stops goes away

  /// Calls on_sample for every sample until stop() or a stop signal; tells on stderr when no
  /// writer has matched after a few seconds (a typo'd domain, or a QoS that does not match).
  /// Call it once.
  void run(const std::function<void(const dds::RawSample&)>& on_sample);
  void stop() { loop_.stop(); }
  dds::WaitLoop& loop() { return loop_; }

 private:
  runtime::StopSignal signals_;  // first: blocks the signals before Cyclone starts its threads
  const msg::TopicInfo& topic_;
  dds::Participant participant_;
  dds::RawReader reader_;
  dds::WaitLoop loop_;
  std::vector<dds::RawSample> batch_;
};

/// True when the first member of `type` is a humanav::msg::Header (cdr_header.hpp can read it).
bool starts_with_header(const cdr::StructType& type);

}  // namespace humanav::topic
