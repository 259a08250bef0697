#include "record_codec.hpp"

#include <cstdio>

namespace humanav::mcap {

std::string opcode_name(uint8_t opcode) {
  switch (static_cast<Opcode>(opcode)) {
    case Opcode::header:
      return "Header";
    case Opcode::footer:
      return "Footer";
    case Opcode::schema:
      return "Schema";
    case Opcode::channel:
      return "Channel";
    case Opcode::message:
      return "Message";
    case Opcode::chunk:
      return "Chunk";
    case Opcode::message_index:
      return "MessageIndex";
    case Opcode::chunk_index:
      return "ChunkIndex";
    case Opcode::attachment:
      return "Attachment";
    case Opcode::attachment_index:
      return "AttachmentIndex";
    case Opcode::statistics:
      return "Statistics";
    case Opcode::metadata:
      return "Metadata";
    case Opcode::metadata_index:
      return "MetadataIndex";
    case Opcode::summary_offset:
      return "SummaryOffset";
    case Opcode::data_end:
      return "DataEnd";
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "unknown (0x%02X)", opcode);
  return buf;
}

std::string_view to_string(Compression compression) {
  switch (compression) {
    case Compression::none:
      return "none";
    case Compression::zstd:
      return "zstd";
    case Compression::lz4:
      return "lz4";
  }
  return "none";
}

std::string_view file_name(Compression compression) {
  return compression == Compression::none ? std::string_view() : to_string(compression);
}

std::optional<Compression> parse_compression(std::string_view name) {
  if (name == "none" || name.empty()) return Compression::none;
  if (name == "zstd") return Compression::zstd;
  if (name == "lz4") return Compression::lz4;
  return std::nullopt;
}

namespace detail {

void encode(ByteWriter& w, const Header& r) {
  size_t start = w.begin_record(Opcode::header);
  w.string(r.profile);
  w.string(r.library);
  w.end_record(start);
}

void encode(ByteWriter& w, const Footer& r) {
  size_t start = w.begin_record(Opcode::footer);
  w.u64(r.summary_start);
  w.u64(r.summary_offset_start);
  w.u32(r.summary_crc);
  w.end_record(start);
}

void encode(ByteWriter& w, const Schema& r) {
  size_t start = w.begin_record(Opcode::schema);
  w.u16(r.id);
  w.string(r.name);
  w.string(r.encoding);
  w.bytes32(r.data);
  w.end_record(start);
}

void encode(ByteWriter& w, const Channel& r) {
  size_t start = w.begin_record(Opcode::channel);
  w.u16(r.id);
  w.u16(r.schema_id);
  w.string(r.topic);
  w.string(r.message_encoding);
  w.string_map(r.metadata);
  w.end_record(start);
}

void encode_message(ByteWriter& w, const MessageHeader& r, std::span<const uint8_t> data) {
  w.u8(static_cast<uint8_t>(Opcode::message));
  w.u64(kMessageHeaderSize + data.size());
  w.u16(r.channel_id);
  w.u32(r.sequence);
  w.u64(r.log_time);
  w.u64(r.publish_time);
  w.raw(data);
}

void encode(ByteWriter& w, const ChunkIndex& r) {
  size_t start = w.begin_record(Opcode::chunk_index);
  w.u64(r.message_start_time);
  w.u64(r.message_end_time);
  w.u64(r.chunk_start_offset);
  w.u64(r.chunk_length);
  w.u16_u64_map(r.message_index_offsets);
  w.u64(r.message_index_length);
  w.string(r.compression);
  w.u64(r.compressed_size);
  w.u64(r.uncompressed_size);
  w.end_record(start);
}

void encode(ByteWriter& w, const Statistics& r) {
  size_t start = w.begin_record(Opcode::statistics);
  w.u64(r.message_count);
  w.u16(r.schema_count);
  w.u32(r.channel_count);
  w.u32(r.attachment_count);
  w.u32(r.metadata_count);
  w.u32(r.chunk_count);
  w.u64(r.message_start_time);
  w.u64(r.message_end_time);
  w.u16_u64_map(r.channel_message_counts);
  w.end_record(start);
}

void encode(ByteWriter& w, const SummaryOffset& r) {
  size_t start = w.begin_record(Opcode::summary_offset);
  w.u8(r.group_opcode);
  w.u64(r.group_start);
  w.u64(r.group_length);
  w.end_record(start);
}

void encode_data_end(ByteWriter& w, uint32_t data_section_crc) {
  size_t start = w.begin_record(Opcode::data_end);
  w.u32(data_section_crc);
  w.end_record(start);
}

void encode_message_index(ByteWriter& w, uint16_t channel_id,
                          std::span<const std::pair<uint64_t, uint64_t>> time_offsets) {
  size_t start = w.begin_record(Opcode::message_index);
  w.u16(channel_id);
  w.u32(static_cast<uint32_t>(time_offsets.size() * 16));
  for (auto& [time, offset] : time_offsets) {
    w.u64(time);
    w.u64(offset);
  }
  w.end_record(start);
}

uint64_t chunk_body_size(const ChunkHeader& r) { return 8 + 8 + 8 + 4 + 4 + r.compression.size() + 8 + r.records_size; }

void encode_chunk_prefix(ByteWriter& w, const ChunkHeader& r) {
  w.u8(static_cast<uint8_t>(Opcode::chunk));
  w.u64(chunk_body_size(r));
  w.u64(r.message_start_time);
  w.u64(r.message_end_time);
  w.u64(r.uncompressed_size);
  w.u32(r.uncompressed_crc);
  w.string(r.compression);
  w.u64(r.records_size);
}

Header decode_header(std::span<const uint8_t> body) {
  ByteReader r(body);
  Header h;
  h.profile = r.string();
  h.library = r.string();
  return h;
}

Footer decode_footer(std::span<const uint8_t> body) {
  ByteReader r(body);
  Footer f;
  f.summary_start = r.u64();
  f.summary_offset_start = r.u64();
  f.summary_crc = r.u32();
  return f;
}

Schema decode_schema(std::span<const uint8_t> body) {
  ByteReader r(body);
  Schema s;
  s.id = r.u16();
  s.name = r.string();
  s.encoding = r.string();
  auto data = r.bytes32();
  s.data.assign(data.begin(), data.end());
  return s;
}

Channel decode_channel(std::span<const uint8_t> body) {
  ByteReader r(body);
  Channel c;
  c.id = r.u16();
  c.schema_id = r.u16();
  c.topic = r.string();
  c.message_encoding = r.string();
  c.metadata = r.string_map();
  return c;
}

MessageHeader decode_message(std::span<const uint8_t> body, std::span<const uint8_t>& data) {
  ByteReader r(body);
  MessageHeader m;
  m.channel_id = r.u16();
  m.sequence = r.u32();
  m.log_time = r.u64();
  m.publish_time = r.u64();
  data = r.rest();
  return m;
}

ChunkHeader decode_chunk(std::span<const uint8_t> body, std::span<const uint8_t>& records) {
  ByteReader r(body);
  ChunkHeader c;
  c.message_start_time = r.u64();
  c.message_end_time = r.u64();
  c.uncompressed_size = r.u64();
  c.uncompressed_crc = r.u32();
  c.compression = r.string();
  c.records_size = r.u64();
  records = r.bytes(c.records_size, "chunk records");
  return c;
}

ChunkIndex decode_chunk_index(std::span<const uint8_t> body) {
  ByteReader r(body);
  ChunkIndex c;
  c.message_start_time = r.u64();
  c.message_end_time = r.u64();
  c.chunk_start_offset = r.u64();
  c.chunk_length = r.u64();
  c.message_index_offsets = r.u16_u64_map();
  c.message_index_length = r.u64();
  c.compression = r.string();
  c.compressed_size = r.u64();
  c.uncompressed_size = r.u64();
  return c;
}

Statistics decode_statistics(std::span<const uint8_t> body) {
  ByteReader r(body);
  Statistics s;
  s.message_count = r.u64();
  s.schema_count = r.u16();
  s.channel_count = r.u32();
  s.attachment_count = r.u32();
  s.metadata_count = r.u32();
  s.chunk_count = r.u32();
  s.message_start_time = r.u64();
  s.message_end_time = r.u64();
  s.channel_message_counts = r.u16_u64_map();
  return s;
}

uint32_t decode_data_end(std::span<const uint8_t> body) {
  ByteReader r(body);
  return r.u32();
}

}  // namespace detail
}  // namespace humanav::mcap
