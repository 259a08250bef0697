#include <humanav/mcap/writer.hpp>

#include "codec.hpp"
#include "file_sink.hpp"
#include "record_codec.hpp"

#include <algorithm>
#include <cstdio>

namespace humanav::mcap {

using detail::ByteWriter;

Writer::Writer(const std::filesystem::path& path, WriterOptions options)
    : path_(path),
      options_(std::move(options)),
      sink_(std::make_unique<detail::FileSink>(path)),
      compressor_(std::make_unique<detail::Compressor>(options_.compression, options_.compression_level)) {
  if (options_.chunk_size == 0) throw McapError("chunk size must be > 0");
  std::vector<uint8_t> bytes(std::begin(kMagic), std::end(kMagic));
  ByteWriter w(bytes);
  detail::encode(w, Header{options_.profile, options_.library});
  sink_->write(bytes);
}

Writer::~Writer() {
  try {
    close();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "humanav_mcap: finishing %s failed: %s\n", path_.c_str(), e.what());
  }
}

bool Writer::is_open() const { return sink_ != nullptr; }

uint64_t Writer::file_bytes() const { return sink_ ? sink_->offset() : 0; }

uint16_t Writer::add_schema(std::string_view name, std::string_view encoding, std::span<const uint8_t> data) {
  if (!sink_) throw McapError("add_schema on a closed writer");
  for (auto& s : schemas_)
    if (s.name == name && s.encoding == encoding && std::equal(s.data.begin(), s.data.end(), data.begin(), data.end()))
      return s.id;
  if (schemas_.size() >= 0xFFFF) throw McapError("too many schemas");
  Schema schema{static_cast<uint16_t>(schemas_.size() + 1), std::string(name), std::string(encoding),
                std::vector<uint8_t>(data.begin(), data.end())};
  // Straight into the data section, ahead of the chunk that will hold its first message.
  std::vector<uint8_t> bytes;
  ByteWriter w(bytes);
  detail::encode(w, schema);
  sink_->write(bytes);
  schemas_.push_back(std::move(schema));
  statistics_.schema_count = static_cast<uint16_t>(schemas_.size());
  return schemas_.back().id;
}

uint16_t Writer::add_schema(std::string_view name, std::string_view encoding, std::string_view text) {
  return add_schema(name, encoding,
                    std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(text.data()), text.size()));
}

uint16_t Writer::add_channel(uint16_t schema_id, std::string_view topic, std::string_view message_encoding,
                             const std::map<std::string, std::string>& metadata) {
  if (!sink_) throw McapError("add_channel on a closed writer");
  if (schema_id > schemas_.size()) throw McapError("add_channel: unknown schema id " + std::to_string(schema_id));
  for (auto& c : channels_)
    if (c.schema_id == schema_id && c.topic == topic && c.message_encoding == message_encoding &&
        c.metadata == metadata)
      return c.id;
  if (channels_.size() >= 0xFFFF) throw McapError("too many channels");
  Channel channel{static_cast<uint16_t>(channels_.size()), schema_id, std::string(topic), std::string(message_encoding),
                  metadata};
  std::vector<uint8_t> bytes;
  ByteWriter w(bytes);
  detail::encode(w, channel);
  sink_->write(bytes);
  channels_.push_back(std::move(channel));
  statistics_.channel_count = static_cast<uint32_t>(channels_.size());
  return channels_.back().id;
}

void Writer::write(const MessageHeader& header, std::span<const uint8_t> data) {
  if (!sink_) throw McapError("write on a closed writer");
  if (header.channel_id >= channels_.size())
    throw McapError("write: unknown channel id " + std::to_string(header.channel_id));
  if (chunk_records_.empty()) {
    chunk_start_time_ = header.log_time;
    chunk_end_time_ = header.log_time;
  }
  chunk_message_index_[header.channel_id].emplace_back(header.log_time, chunk_records_.size());
  ByteWriter w(chunk_records_);
  detail::encode_message(w, header, data);
  chunk_start_time_ = std::min(chunk_start_time_, header.log_time);
  chunk_end_time_ = std::max(chunk_end_time_, header.log_time);

  if (statistics_.message_count == 0) {
    statistics_.message_start_time = header.log_time;
    statistics_.message_end_time = header.log_time;
  }
  ++statistics_.message_count;
  ++statistics_.channel_message_counts[header.channel_id];
  statistics_.message_start_time = std::min(statistics_.message_start_time, header.log_time);
  statistics_.message_end_time = std::max(statistics_.message_end_time, header.log_time);

  if (chunk_records_.size() >= options_.chunk_size) flush_chunk();
}

void Writer::flush_chunk() {
  if (!sink_ || chunk_records_.empty()) return;
  compressor_->compress(chunk_records_, compressed_);
  // Incompressible data (noise, already-compressed images) is stored as is: same size, no
  // decompression cost for the reader.
  bool store_plain = compressor_->compression() != Compression::none && compressed_.size() >= chunk_records_.size();
  std::span<const uint8_t> records = store_plain ? std::span<const uint8_t>(chunk_records_) : compressed_;

  detail::ChunkHeader chunk;
  chunk.message_start_time = chunk_start_time_;
  chunk.message_end_time = chunk_end_time_;
  chunk.uncompressed_size = chunk_records_.size();
  chunk.uncompressed_crc = detail::crc32(0, chunk_records_);
  chunk.compression = store_plain ? "" : std::string(file_name(compressor_->compression()));
  chunk.records_size = records.size();

  ChunkIndex index;
  index.message_start_time = chunk.message_start_time;
  index.message_end_time = chunk.message_end_time;
  index.chunk_start_offset = sink_->offset();
  index.chunk_length = detail::kRecordPrefix + detail::chunk_body_size(chunk);
  index.compression = chunk.compression;
  index.compressed_size = chunk.records_size;
  index.uncompressed_size = chunk.uncompressed_size;

  std::vector<uint8_t> prefix;
  ByteWriter pw(prefix);
  detail::encode_chunk_prefix(pw, chunk);
  sink_->write(prefix);
  sink_->write(records);

  std::vector<uint8_t> indexes;
  ByteWriter iw(indexes);
  uint64_t index_start = sink_->offset();
  for (auto& [channel_id, entries] : chunk_message_index_) {
    index.message_index_offsets[channel_id] = index_start + iw.size();
    detail::encode_message_index(iw, channel_id, entries);
  }
  index.message_index_length = indexes.size();
  sink_->write(indexes);
  sink_->flush();

  chunk_indexes_.push_back(std::move(index));
  statistics_.chunk_count = static_cast<uint32_t>(chunk_indexes_.size());
  chunk_records_.clear();
  chunk_message_index_.clear();
}

void Writer::close() {
  if (!sink_) return;
  try {
    flush_chunk();
    write_summary();
    sink_->close();
  } catch (...) {
    sink_.reset();  // a second attempt would append a second summary
    throw;
  }
  sink_.reset();
}

void Writer::write_summary() {
  std::vector<uint8_t> bytes;
  ByteWriter w(bytes);
  detail::encode_data_end(w, sink_->data_crc());
  sink_->write(bytes);
  sink_->end_data_section();

  uint64_t summary_start = sink_->offset();
  sink_->begin_summary_section();
  std::vector<SummaryOffset> offsets;
  auto write_group = [&](Opcode opcode, auto&& encode_all) {
    std::vector<uint8_t> group;
    ByteWriter gw(group);
    encode_all(gw);
    if (group.empty()) return;
    offsets.push_back(SummaryOffset{static_cast<uint8_t>(opcode), sink_->offset(), group.size()});
    sink_->write(group);
  };
  write_group(Opcode::schema, [&](ByteWriter& gw) {
    for (auto& s : schemas_) detail::encode(gw, s);
  });
  write_group(Opcode::channel, [&](ByteWriter& gw) {
    for (auto& c : channels_) detail::encode(gw, c);
  });
  write_group(Opcode::statistics, [&](ByteWriter& gw) { detail::encode(gw, statistics_); });
  write_group(Opcode::chunk_index, [&](ByteWriter& gw) {
    for (auto& c : chunk_indexes_) detail::encode(gw, c);
  });

  uint64_t summary_offset_start = sink_->offset();
  bytes.clear();
  for (auto& o : offsets) detail::encode(w, o);
  sink_->write(bytes);

  // The summary CRC covers the summary, the summary offsets and the footer up to the CRC itself.
  bytes.clear();
  detail::encode(w, Footer{summary_start, summary_offset_start, 0});
  uint32_t crc = detail::crc32(sink_->summary_crc(), std::span<const uint8_t>(bytes).first(bytes.size() - 4));
  bytes.clear();
  detail::encode(w, Footer{summary_start, summary_offset_start, crc});
  w.raw(kMagic);
  sink_->write(bytes);
}

}  // namespace humanav::mcap
