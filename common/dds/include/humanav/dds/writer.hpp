#pragma once
// Typed writer for a topic of idl/topics.yaml.

#include <humanav/dds/error.hpp>
#include <humanav/dds/participant.hpp>
#include <humanav/dds/qos.hpp>
#include <humanav/msg/type_support.hpp>

#include <chrono>
#include <optional>
#include <string>

namespace humanav::dds {

/// Creates the topic entity of a typed topic in the participant.
dds_entity_t create_topic(const Participant& participant, std::string_view name,
                          const dds_topic_descriptor_t* descriptor);

/// Number of matched remote endpoints of a reader or writer.
uint32_t matched_count(dds_entity_t endpoint, bool is_writer);

/// Polls until `endpoint` has at least `count` matches or `timeout` passes.
bool wait_for_matches(dds_entity_t endpoint, bool is_writer, uint32_t count, std::chrono::milliseconds timeout);

/// false for DDS_RETCODE_TIMEOUT, true for success; throws DdsError otherwise.
inline bool written(dds_return_t rc, const char* what) {
  if (rc == DDS_RETCODE_TIMEOUT) return false;
  check(rc, what);
  return true;
}

template <msg::IdlType T>
class Writer {
 public:
  Writer(const Participant& participant, msg::TopicSpec<T> spec, std::optional<Qos> qos = std::nullopt)
      : name_(spec.name),
        topic_(create_topic(participant, spec.name, msg::TypeSupport<T>::descriptor())),
        writer_(check(dds_create_writer(participant.handle(), topic_.handle(),
                                        (qos ? *qos : writer_qos(spec.qos)).get(), nullptr),
                      "dds_create_writer")) {}

  /// Publishes with the current time as source timestamp. Returns false when a reliable
  /// writer's history stayed full for the QoS' max blocking time (a reader far behind); other
  /// failures throw DdsError.
  bool write(const T& sample) { return written(dds_write(writer_.handle(), &sample), "dds_write"); }
  /// Publishes with an explicit source timestamp (ns), e.g. the sim time of the measurement.
  bool write(const T& sample, dds_time_t source_timestamp) {
    return written(dds_write_ts(writer_.handle(), &sample, source_timestamp), "dds_write_ts");
  }

  uint32_t matched_readers() const { return matched_count(writer_.handle(), true); }
  bool wait_for_readers(uint32_t count, std::chrono::milliseconds timeout) const {
    return wait_for_matches(writer_.handle(), true, count, timeout);
  }
  dds_entity_t handle() const { return writer_.handle(); }
  const std::string& topic_name() const { return name_; }

 private:
  std::string name_;
  Entity topic_;
  Entity writer_;
};

}  // namespace humanav::dds
