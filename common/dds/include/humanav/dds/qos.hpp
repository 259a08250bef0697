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

/// Reader QoS of a profile; `depth` overrides the history depth (keep last N).
///   sensor   best effort, volatile, keep last 1
///   command  reliable, volatile, keep last 64
///   latched  reliable, transient local, keep last 1
Qos reader_qos(msg::QosProfile profile, std::optional<int32_t> depth = std::nullopt);

/// Writer QoS of a profile. Reliability, durability and depth as the reader's, except that
/// command writers keep all unacknowledged samples (up to kCommandWriterMaxSamples, then
/// write() waits up to 1 s): a keep-last writer would discard samples a slow reader has not
/// acknowledged yet, and on a command topic every sample counts.
Qos writer_qos(msg::QosProfile profile);

constexpr int32_t kCommandWriterMaxSamples = 128;

}  // namespace humanav::dds
