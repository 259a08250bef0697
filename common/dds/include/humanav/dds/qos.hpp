#pragma once
// QoS profiles of idl/topics.yaml (sensor, command, latched) as dds_qos_t.

#include <humanav/msg/type_support.hpp>

#include <dds/dds.h>

#include <cstdint>
#include <optional>

namespace humanav::dds {

/// Owning dds_qos_t.
class Qos {
 public:
  Qos();
  ~Qos();
  Qos(Qos&& other) noexcept;
  Qos& operator=(Qos&& other) noexcept;
  Qos(const Qos& other);
  Qos& operator=(const Qos&) = delete;

  const dds_qos_t* get() const { return qos_; }
  dds_qos_t* get() { return qos_; }

  Qos& keep_last(int32_t depth);
  Qos& keep_all();
  Qos& reliable(dds_duration_t max_blocking = DDS_MSECS(100));
  Qos& best_effort();
  Qos& transient_local();
  Qos& volatile_durability();
  Qos& partition(const char* name);

 private:
  dds_qos_t* qos_;
};

/// Profile QoS for readers and writers. `depth` overrides the history depth (keep last N).
/// sensor: best effort, volatile, keep last 1; command: reliable, volatile, keep last 16;
/// latched: reliable, transient local, keep last 1.
Qos profile_qos(msg::QosProfile profile, std::optional<int32_t> depth = std::nullopt);

}  // namespace humanav::dds
