#pragma once
// Little-endian encoding of MCAP's primitive types (internal to humanav_mcap).
// ByteReader never reads past its span: a short buffer is a ParseError naming the position,
// which the reader turns into a Problem at a file offset.

#include <humanav/mcap/records.hpp>

#include <cstdint>
#include <cstring>
#include <map>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace humanav::mcap::detail {

class ParseError : public std::runtime_error {
 public:
  ParseError(size_t position, const std::string& what) : std::runtime_error(what), position_(position) {}
  /// Position inside the parsed span where the problem is.
  size_t position() const { return position_; }

 private:
  size_t position_;
};

class ByteWriter {
 public:
  explicit ByteWriter(std::vector<uint8_t>& out) : out_(out) {}

  void u8(uint8_t v) { out_.push_back(v); }
  void u16(uint16_t v) { little_endian(v, 2); }
  void u32(uint32_t v) { little_endian(v, 4); }
  void u64(uint64_t v) { little_endian(v, 8); }
  void raw(std::span<const uint8_t> bytes) { out_.insert(out_.end(), bytes.begin(), bytes.end()); }
  /// u32 length prefix + bytes.
  void string(std::string_view s) {
    u32(static_cast<uint32_t>(s.size()));
    out_.insert(out_.end(), s.begin(), s.end());
  }
  void bytes32(std::span<const uint8_t> bytes) {
    u32(static_cast<uint32_t>(bytes.size()));
    raw(bytes);
  }
  /// u32 byte length + key/value strings.
  void string_map(const std::map<std::string, std::string>& map) {
    size_t length_at = reserve_u32();
    for (auto& [k, v] : map) {
      string(k);
      string(v);
    }
    patch_u32(length_at, static_cast<uint32_t>(out_.size() - length_at - 4));
  }
  /// u32 byte length + (u16 key, u64 value) pairs.
  void u16_u64_map(const std::map<uint16_t, uint64_t>& map) {
    u32(static_cast<uint32_t>(map.size() * 10));
    for (auto& [k, v] : map) {
      u16(k);
      u64(v);
    }
  }

  /// Starts a record: opcode and a length patched by end_record(); returns the record's start.
  size_t begin_record(Opcode op) {
    size_t start = out_.size();
    u8(static_cast<uint8_t>(op));
    u64(0);
    return start;
  }
  void end_record(size_t start) {
    uint64_t length = out_.size() - start - 9;
    for (int i = 0; i < 8; ++i) out_[start + 1 + i] = static_cast<uint8_t>(length >> (8 * i));
  }

  size_t size() const { return out_.size(); }

 private:
  void little_endian(uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_.push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
  size_t reserve_u32() {
    size_t at = out_.size();
    u32(0);
    return at;
  }
  void patch_u32(size_t at, uint32_t v) {
    for (int i = 0; i < 4; ++i) out_[at + i] = static_cast<uint8_t>(v >> (8 * i));
  }

  std::vector<uint8_t>& out_;
};

class ByteReader {
 public:
  explicit ByteReader(std::span<const uint8_t> data) : data_(data) {}

  uint8_t u8() { return static_cast<uint8_t>(little_endian(1, "u8")); }
  uint16_t u16() { return static_cast<uint16_t>(little_endian(2, "u16")); }
  uint32_t u32() { return static_cast<uint32_t>(little_endian(4, "u32")); }
  uint64_t u64() { return little_endian(8, "u64"); }
  std::span<const uint8_t> bytes(uint64_t n, const char* what = "bytes") {
    need(n, what);
    auto out = data_.subspan(pos_, n);
    pos_ += n;
    return out;
  }
  std::string string() {
    uint32_t n = u32();
    auto b = bytes(n, "string");
    return std::string(b.begin(), b.end());
  }
  std::span<const uint8_t> bytes32() { return bytes(u32(), "u32-prefixed bytes"); }
  std::span<const uint8_t> bytes64() { return bytes(u64(), "u64-prefixed bytes"); }
  std::map<std::string, std::string> string_map() {
    ByteReader inner(bytes(u32(), "map"));
    std::map<std::string, std::string> out;
    while (inner.remaining() > 0) {
      std::string key = inner.string();
      out[key] = inner.string();
    }
    return out;
  }
  std::map<uint16_t, uint64_t> u16_u64_map() {
    ByteReader inner(bytes(u32(), "map"));
    std::map<uint16_t, uint64_t> out;
    while (inner.remaining() > 0) {
      uint16_t key = inner.u16();
      out[key] = inner.u64();
    }
    return out;
  }
  std::span<const uint8_t> rest() { return bytes(remaining()); }

  size_t position() const { return pos_; }
  size_t remaining() const { return data_.size() - pos_; }

 private:
  void need(uint64_t n, const char* what) const {
    if (n > remaining())
      throw ParseError(
          pos_, std::string(what) + " needs " + std::to_string(n) + " bytes, " + std::to_string(remaining()) + " left");
  }
  uint64_t little_endian(int n, const char* what) {
    need(n, what);
    uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= static_cast<uint64_t>(data_[pos_ + i]) << (8 * i);
    pos_ += n;
    return v;
  }

  std::span<const uint8_t> data_;
  size_t pos_ = 0;
};

/// Little-endian u64 at `p` (caller checked the bounds).
inline uint64_t load_u64(const uint8_t* p) {
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<uint64_t>(p[i]) << (8 * i);
  return v;
}

}  // namespace humanav::mcap::detail
