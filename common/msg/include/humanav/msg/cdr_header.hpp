#pragma once
// Reads the Header that starts every humanav message straight from its serialized CDR,
// so tools can stamp, count and time any topic without knowing its type.

#include <cstdint>
#include <optional>
#include <span>
#include <string>

namespace humanav::msg {

struct HeaderFields {
  int64_t stamp_ns;
  std::string frame_id;
  uint32_t seq;
};

/// Parses the leading Header of a sample serialized as plain (XCDR1) CDR, encapsulation
/// header included; nullopt when the bytes are too short or not CDR.
std::optional<HeaderFields> parse_cdr_header(std::span<const uint8_t> cdr);

}  // namespace humanav::msg
