#pragma once
// MCAP records (https://mcap.dev/spec) as plain structs, shared by the writer and the reader.
//
// humanav carries its own MCAP implementation: Debian 12 packages no MCAP library, and the
// subset a recorder needs (chunked messages, indexes, summary, CRCs) is small. Compatibility
// with the official readers is checked by test/mcap/validate.mjs (@mcap/core, Foxglove).

#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace humanav::mcap {

/// 0x89 'M' 'C' 'A' 'P' '0' '\r' '\n': the first and the last 8 bytes of every MCAP file.
inline constexpr uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

enum class Opcode : uint8_t {
  header = 0x01,
  footer = 0x02,
  schema = 0x03,
  channel = 0x04,
  message = 0x05,
  chunk = 0x06,
  message_index = 0x07,
  chunk_index = 0x08,
  attachment = 0x09,
  attachment_index = 0x0A,
  statistics = 0x0B,
  metadata = 0x0C,
  metadata_index = 0x0D,
  summary_offset = 0x0E,
  data_end = 0x0F,
};

/// "Chunk", "Message", ... or "unknown (0xNN)" (for error messages).
std::string opcode_name(uint8_t opcode);

/// Chunk compression. The file names it "" (none), "zstd" or "lz4" (LZ4 frame format).
enum class Compression { none, zstd, lz4 };

std::string_view to_string(Compression compression);  // "none", "zstd", "lz4"
std::string_view file_name(Compression compression);  // "", "zstd", "lz4"
/// Parses a command-line name ("none", "zstd", "lz4"); nullopt when unknown.
std::optional<Compression> parse_compression(std::string_view name);

/// Any failure to write a file or to read one that is not MCAP at all. Damage inside a
/// readable MCAP file is not an exception: the reader reports it as a Problem and goes on.
class McapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Header {
  std::string profile;
  std::string library;
};

struct Footer {
  uint64_t summary_start = 0;         // 0: the file has no summary section
  uint64_t summary_offset_start = 0;  // 0: no summary offset records
  uint32_t summary_crc = 0;           // 0: not computed
};

struct Schema {
  uint16_t id = 0;            // 0 is reserved (a channel without schema)
  std::string name;           // humanav::msg::Image
  std::string encoding;       // omgidl
  std::vector<uint8_t> data;  // the IDL text
};

struct Channel {
  uint16_t id = 0;
  uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;  // cdr
  std::map<std::string, std::string> metadata;
};

/// The fixed fields of a Message record; its data follows them to the end of the record.
struct MessageHeader {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;      // per-channel counter
  uint64_t log_time = 0;      // ns: when the recorder received it
  uint64_t publish_time = 0;  // ns: the writer's source timestamp
};

struct ChunkIndex {
  uint64_t message_start_time = 0;
  uint64_t message_end_time = 0;
  uint64_t chunk_start_offset = 0;                     // file offset of the Chunk record's opcode
  uint64_t chunk_length = 0;                           // whole record: opcode, length and body
  std::map<uint16_t, uint64_t> message_index_offsets;  // channel -> file offset of its MessageIndex
  uint64_t message_index_length = 0;                   // bytes of the MessageIndex records after the chunk
  std::string compression;                             // as in the file: "", "zstd", "lz4"
  uint64_t compressed_size = 0;
  uint64_t uncompressed_size = 0;
};

struct Statistics {
  uint64_t message_count = 0;
  uint16_t schema_count = 0;
  uint32_t channel_count = 0;
  uint32_t attachment_count = 0;
  uint32_t metadata_count = 0;
  uint32_t chunk_count = 0;
  uint64_t message_start_time = 0;
  uint64_t message_end_time = 0;
  std::map<uint16_t, uint64_t> channel_message_counts;
};

struct SummaryOffset {
  uint8_t group_opcode = 0;
  uint64_t group_start = 0;
  uint64_t group_length = 0;
};

}  // namespace humanav::mcap
