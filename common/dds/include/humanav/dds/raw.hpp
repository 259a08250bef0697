#pragma once
// Untyped access to serialized samples for tools (recorder, player, topic echo/hz):
// bytes are exactly the CDR on the wire, 4-byte encapsulation header included.

#include <humanav/dds/error.hpp>
#include <humanav/dds/participant.hpp>
#include <humanav/dds/qos.hpp>
#include <humanav/msg/type_support.hpp>

#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

struct ddsi_sertype;

namespace humanav::dds {

struct RawSample {
  std::vector<uint8_t> cdr;     // encapsulation header + payload
  int64_t source_timestamp_ns;  // the writer's timestamp
  int64_t receive_time_ns;      // wall clock when taken
};

class RawReader {
 public:
  RawReader(const Participant& participant, const msg::TopicInfo& topic, std::optional<Qos> qos = std::nullopt);
  /// Takes every available valid sample, appended to `out`; returns how many.
  size_t take(std::vector<RawSample>& out);
  dds_entity_t handle() const { return reader_.handle(); }
  const msg::TopicInfo& topic() const { return topic_; }
  uint32_t matched_writers() const;

 private:
  msg::TopicInfo topic_;
  Entity topic_entity_;
  Entity reader_;
};

class RawWriter {
 public:
  RawWriter(const Participant& participant, const msg::TopicInfo& topic, std::optional<Qos> qos = std::nullopt);
  ~RawWriter();
  RawWriter(const RawWriter&) = delete;
  RawWriter& operator=(const RawWriter&) = delete;

  /// Publishes serialized bytes (with encapsulation header) with the given source timestamp;
  /// false when a reliable writer stayed blocked (see Writer::write).
  bool write(std::span<const uint8_t> cdr, int64_t source_timestamp_ns);
  bool wait_for_readers(uint32_t count, std::chrono::milliseconds timeout) const;
  dds_entity_t handle() const { return writer_.handle(); }
  const msg::TopicInfo& topic() const { return topic_; }

 private:
  msg::TopicInfo topic_;
  Entity topic_entity_;
  Entity writer_;
  const ddsi_sertype* sertype_ = nullptr;
};

}  // namespace humanav::dds
