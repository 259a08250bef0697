#pragma once
// Writes an MCAP file: Header, Schema and Channel records, Messages grouped in (compressed)
// Chunks each followed by its MessageIndex records, then DataEnd with the data section CRC,
// the Summary (Schemas, Channels, Statistics, ChunkIndexes), SummaryOffsets and the Footer.
//
//   mcap::Writer out("run.mcap", {.compression = mcap::Compression::zstd});
//   auto schema = out.add_schema("humanav::msg::Image", "omgidl", idl_text);
//   auto channel = out.add_channel(schema, "camera/top/image", "cdr", {{"qos_profile", "sensor"}});
//   out.write({.channel_id = channel, .sequence = 0, .log_time = t, .publish_time = t0}, cdr_bytes);
//   out.close();   // or let the destructor finish the file
//
// Not thread-safe: one thread writes.

#include <humanav/mcap/records.hpp>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace humanav::mcap {

struct WriterOptions {
  Compression compression = Compression::zstd;
  /// A chunk is written out once its uncompressed records reach this size. Bigger chunks
  /// compress better; smaller ones lose less when the recorder is killed.
  uint64_t chunk_size = 4 * 1024 * 1024;
  /// Codec level; 0 is a fast default (zstd 1, lz4 default).
  int compression_level = 0;
  std::string profile;  // "" (no well-known profile: humanav uses omgidl + cdr)
  std::string library = "humanav_mcap";
};

namespace detail {
class FileSink;
class Compressor;
}  // namespace detail

class Writer {
 public:
  /// Creates (truncates) `path` and writes the magic and Header. Throws McapError.
  Writer(const std::filesystem::path& path, WriterOptions options = {});
  /// Finishes the file like close(); errors are reported on stderr (a destructor cannot throw).
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// Adds a schema (ids start at 1); the same name, encoding and data again returns the same id.
  uint16_t add_schema(std::string_view name, std::string_view encoding, std::span<const uint8_t> data);
  uint16_t add_schema(std::string_view name, std::string_view encoding, std::string_view text);
  /// Adds a channel (ids start at 0); `schema_id` must come from add_schema (or be 0).
  uint16_t add_channel(uint16_t schema_id, std::string_view topic, std::string_view message_encoding,
                       const std::map<std::string, std::string>& metadata = {});
  /// Appends a message to the open chunk; writes the chunk out when it is full.
  void write(const MessageHeader& header, std::span<const uint8_t> data);
  /// Writes the open chunk (if any) to the file now and flushes it to the OS.
  void flush_chunk();
  /// Writes the open chunk, DataEnd, summary and footer and closes the file. Idempotent.
  void close();

  bool is_open() const;
  /// Bytes in the file so far (the open chunk not included).
  uint64_t file_bytes() const;
  /// Uncompressed bytes of records in the open chunk.
  uint64_t open_chunk_bytes() const { return chunk_records_.size(); }
  const Statistics& statistics() const { return statistics_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  void write_summary();

  std::filesystem::path path_;
  WriterOptions options_;
  std::unique_ptr<detail::FileSink> sink_;
  std::unique_ptr<detail::Compressor> compressor_;
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::vector<ChunkIndex> chunk_indexes_;
  Statistics statistics_;

  // The open chunk: its records, per-channel (log_time, offset in records) and time range.
  std::vector<uint8_t> chunk_records_;
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> chunk_message_index_;
  uint64_t chunk_start_time_ = 0;
  uint64_t chunk_end_time_ = 0;
  std::vector<uint8_t> compressed_;  // reused between chunks
};

}  // namespace humanav::mcap
