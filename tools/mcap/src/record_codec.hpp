#pragma once
// Serialization of whole MCAP records (opcode, u64 length, body) and parsing of record bodies
// (internal to humanav_mcap).

#include "byte_io.hpp"

#include <humanav/mcap/records.hpp>

#include <span>
#include <vector>

namespace humanav::mcap::detail {

/// Bytes of a record's opcode and length prefix.
inline constexpr uint64_t kRecordPrefix = 9;
/// A Footer record is always 9 + 20 bytes; it is followed by the closing magic.
inline constexpr uint64_t kFooterRecordSize = kRecordPrefix + 20;
/// A DataEnd record is always 9 + 4 bytes.
inline constexpr uint64_t kDataEndRecordSize = kRecordPrefix + 4;
/// Fixed fields of a Message record body before its data.
inline constexpr uint64_t kMessageHeaderSize = 2 + 4 + 8 + 8;

void encode(ByteWriter& w, const Header& r);
void encode(ByteWriter& w, const Footer& r);
void encode(ByteWriter& w, const Schema& r);
void encode(ByteWriter& w, const Channel& r);
void encode_message(ByteWriter& w, const MessageHeader& r, std::span<const uint8_t> data);
void encode(ByteWriter& w, const ChunkIndex& r);
void encode(ByteWriter& w, const Statistics& r);
void encode(ByteWriter& w, const SummaryOffset& r);
void encode_data_end(ByteWriter& w, uint32_t data_section_crc);
void encode_message_index(ByteWriter& w, uint16_t channel_id,
                          std::span<const std::pair<uint64_t, uint64_t>> time_offsets);

/// Chunk fields before the (compressed) records.
struct ChunkHeader {
  uint64_t message_start_time = 0;
  uint64_t message_end_time = 0;
  uint64_t uncompressed_size = 0;
  uint32_t uncompressed_crc = 0;
  std::string compression;
  uint64_t records_size = 0;  // compressed size
};
/// The bytes of a Chunk record up to its records (the caller appends `records_size` bytes).
void encode_chunk_prefix(ByteWriter& w, const ChunkHeader& r);
/// Body size of a Chunk record whose header is `r`.
uint64_t chunk_body_size(const ChunkHeader& r);

Header decode_header(std::span<const uint8_t> body);
Footer decode_footer(std::span<const uint8_t> body);
Schema decode_schema(std::span<const uint8_t> body);
Channel decode_channel(std::span<const uint8_t> body);
/// The fixed fields; `data` receives the rest of the body.
MessageHeader decode_message(std::span<const uint8_t> body, std::span<const uint8_t>& data);
/// The fixed fields; `records` receives the (compressed) records.
ChunkHeader decode_chunk(std::span<const uint8_t> body, std::span<const uint8_t>& records);
ChunkIndex decode_chunk_index(std::span<const uint8_t> body);
Statistics decode_statistics(std::span<const uint8_t> body);
uint32_t decode_data_end(std::span<const uint8_t> body);

}  // namespace humanav::mcap::detail
