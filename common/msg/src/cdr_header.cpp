#include <humanav/msg/cdr_header.hpp>

#include <cstring>

namespace humanav::msg {
namespace {

template <class T>
T load(const uint8_t* p, bool little_endian) {
  T v;
  std::memcpy(&v, p, sizeof v);
  if (!little_endian) {
    auto* b = reinterpret_cast<uint8_t*>(&v);
    for (size_t i = 0; i < sizeof v / 2; ++i) std::swap(b[i], b[sizeof v - 1 - i]);
  }
  return v;
}

}  // namespace

std::optional<HeaderFields> parse_cdr_header(std::span<const uint8_t> cdr) {
  // encapsulation: 00 00 = CDR_BE, 00 01 = CDR_LE (XCDR1); payload alignment counts from byte 4.
  if (cdr.size() < 4 + 8 + 4 + 1 + 4 || cdr[0] != 0 || cdr[1] > 1) return std::nullopt;
  bool le = cdr[1] == 1;
  const uint8_t* payload = cdr.data() + 4;
  size_t size = cdr.size() - 4;
  HeaderFields h;
  h.stamp_ns = load<int64_t>(payload, le);
  uint32_t len = load<uint32_t>(payload + 8, le);
  size_t pos = 12;
  if (len == 0 || pos + len > size) return std::nullopt;
  h.frame_id.assign(reinterpret_cast<const char*>(payload + pos), len - 1);
  pos += len;
  pos = (pos + 3) & ~size_t{3};
  if (pos + 4 > size) return std::nullopt;
  h.seq = load<uint32_t>(payload + pos, le);
  return h;
}

}  // namespace humanav::msg
