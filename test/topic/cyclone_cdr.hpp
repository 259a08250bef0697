#pragma once
// Test helpers: the CDR Cyclone itself produces for a sample, and a small hand-made CDR encoder
// for bytes Cyclone does not write here (big endian).

#include <humanav/dds/participant.hpp>
#include <humanav/msg/type_support.hpp>

#include <cstdint>
#include <cstring>
#include <string_view>
#include <vector>

namespace humanav::test {

/// Serializes `sample` (a C struct of type `type`) the way it goes on the wire: a writer and a
/// RawReader on a private topic in one participant; local delivery hands over the writer's
/// serialized data, encapsulation header included.
std::vector<uint8_t> serialize_with_cyclone(const dds::Participant& participant, const msg::TypeInfo& type,
                                            const void* sample);

template <msg::IdlType T>
std::vector<uint8_t> serialize_with_cyclone(const dds::Participant& participant, const T& sample) {
  return serialize_with_cyclone(participant, *msg::find_type(msg::TypeSupport<T>::name), &sample);
}

/// Writes XCDR1 in either byte order: primitives aligned to their size, counted from the payload.
class CdrBuilder {
 public:
  explicit CdrBuilder(bool little_endian) : little_(little_endian), bytes_{0, uint8_t(little_endian ? 1 : 0), 0, 0} {}

  template <class T>
  CdrBuilder& put(T value) {
    align(sizeof(T));
    uint8_t raw[sizeof(T)];
    std::memcpy(raw, &value, sizeof(T));
    if (!little_)
      for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(raw[i], raw[sizeof(T) - 1 - i]);
    bytes_.insert(bytes_.end(), raw, raw + sizeof(T));
    return *this;
  }
  CdrBuilder& string(std::string_view s) {
    put<uint32_t>(static_cast<uint32_t>(s.size() + 1));
    bytes_.insert(bytes_.end(), s.begin(), s.end());
    bytes_.push_back(0);
    return *this;
  }
  const std::vector<uint8_t>& bytes() const { return bytes_; }

 private:
  void align(size_t n) {
    while ((bytes_.size() - 4) % n) bytes_.push_back(0);
  }
  bool little_;
  std::vector<uint8_t> bytes_;
};

}  // namespace humanav::test
