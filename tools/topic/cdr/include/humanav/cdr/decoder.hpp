#pragma once
// Decodes a serialized sample (XCDR1 "plain" CDR, as Cyclone writes @final types) into a Value
// tree by walking the schema: no generated code, so it works for every type of every topic.

#include <humanav/cdr/schema.hpp>
#include <humanav/cdr/value.hpp>

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>

namespace humanav::cdr {

/// The bytes do not fit the type: truncated, a length beyond the data, an unknown encapsulation.
/// what() names the field and the byte offset (counted from the start of the sample, i.e. the
/// encapsulation header is byte 0..3).
class DecodeError : public std::runtime_error {
 public:
  DecodeError(std::string field, size_t offset, const std::string& problem);
  const std::string& field() const { return field_; }  // e.g. "points[3].positions"; empty at top level
  size_t offset() const { return offset_; }

 private:
  std::string field_;
  size_t offset_;
};

/// Decodes `cdr` (4-byte encapsulation header 00 00 = big endian or 00 01 = little endian, then
/// the payload) as `type`. Throws DecodeError.
Value decode(const StructType& type, std::span<const uint8_t> cdr);

}  // namespace humanav::cdr
