#include <humanav/mcap/reader.hpp>

#include "codec.hpp"
#include "reader_impl.hpp"
#include "record_codec.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <queue>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace humanav::mcap {

using detail::ByteReader;
using detail::ParseError;

namespace detail {

std::string hex32(uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08x", v);
  return buf;
}

FileSource::FileSource(const std::filesystem::path& path) : path_(path.string()) {
  fd_ = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) throw McapError("cannot open " + path_ + ": " + std::strerror(errno));
  struct stat st;
  if (::fstat(fd_, &st) != 0) {
    int e = errno;
    ::close(fd_);
    throw McapError("cannot stat " + path_ + ": " + std::strerror(e));
  }
  size_ = static_cast<uint64_t>(st.st_size);
}

FileSource::~FileSource() {
  if (fd_ >= 0) ::close(fd_);
}

void FileSource::read(uint64_t offset, uint64_t n, std::vector<uint8_t>& out) const {
  if (offset > size_ || n > size_ - offset)
    throw McapError("read of " + std::to_string(n) + " bytes at offset " + std::to_string(offset) +
                    " beyond the end of " + path_);
  out.resize(n);
  uint64_t done = 0;
  while (done < n) {
    ssize_t got = ::pread(fd_, out.data() + done, n - done, static_cast<off_t>(offset + done));
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) throw McapError("cannot read " + path_ + ": " + std::strerror(errno));
    if (got == 0) throw McapError(path_ + " shrank while being read");
    done += static_cast<uint64_t>(got);
  }
}

namespace {

// The chunks in the order their messages begin; a heap merges chunks that overlap in time.
class IndexedCursor : public Cursor {
 public:
  IndexedCursor(Reader::Impl& impl, uint64_t start_time) : impl_(impl), start_time_(start_time) {
    for (auto& c : impl_.summary->chunk_indexes)
      if (c.message_end_time >= start_time_) chunks_.push_back(&c);
    std::stable_sort(chunks_.begin(), chunks_.end(), [](const ChunkIndex* a, const ChunkIndex* b) {
      return std::tie(a->message_start_time, a->chunk_start_offset) <
             std::tie(b->message_start_time, b->chunk_start_offset);
    });
  }

  std::optional<Message> next() override {
    for (;;) {
      while (next_chunk_ < chunks_.size() &&
             (pending_.empty() || chunks_[next_chunk_]->message_start_time <= pending_.top().message.header.log_time))
        load(*chunks_[next_chunk_++]);
      if (pending_.empty()) return std::nullopt;
      Message m = pending_.top().message;
      pending_.pop();
      if (m.header.log_time >= start_time_) return m;
    }
  }

  uint32_t chunks_seen() const override { return chunks_seen_; }

 private:
  struct Pending {
    Message message;
    uint64_t order;  // keeps file order among equal log times
    bool operator>(const Pending& o) const {
      return std::tie(message.header.log_time, order) > std::tie(o.message.header.log_time, o.order);
    }
  };

  void load(const ChunkIndex& index) {
    ++chunks_seen_;
    uint64_t offset = index.chunk_start_offset;
    if (index.chunk_length < detail::kRecordPrefix || offset + index.chunk_length > impl_.file.size()) {
      impl_.add_problem(offset,
                        "chunk at offset " + std::to_string(offset) + ": its index points beyond the end of the file");
      return;
    }
    impl_.file.read(offset, index.chunk_length, record_);
    uint64_t length = detail::load_u64(record_.data() + 1);
    if (record_[0] != static_cast<uint8_t>(Opcode::chunk) || length != index.chunk_length - detail::kRecordPrefix) {
      impl_.add_problem(offset, "chunk at offset " + std::to_string(offset) + ": its index points to a " +
                                    opcode_name(record_[0]) + " record of length " + std::to_string(length) +
                                    ", not to its chunk");
      return;
    }
    std::vector<Message> messages;
    impl_.decode_chunk(offset, std::span<const uint8_t>(record_).subspan(detail::kRecordPrefix), messages);
    for (auto& m : messages) pending_.push(Pending{std::move(m), order_++});
  }

  Reader::Impl& impl_;
  uint64_t start_time_;
  std::vector<const ChunkIndex*> chunks_;
  size_t next_chunk_ = 0;
  std::priority_queue<Pending, std::vector<Pending>, std::greater<>> pending_;
  uint64_t order_ = 0;
  uint32_t chunks_seen_ = 0;
  std::vector<uint8_t> record_;
};

}  // namespace

std::unique_ptr<Cursor> make_indexed_cursor(Reader::Impl& impl, uint64_t start_time) {
  return std::make_unique<IndexedCursor>(impl, start_time);
}

}  // namespace detail

void Reader::Impl::add_problem(uint64_t offset, std::string what) {
  if (!reported.emplace(offset, what).second) return;  // a second pass finds the same damage
  problems.push_back(Problem{offset, std::move(what)});
}

void Reader::Impl::learn(Schema schema) {
  uint16_t id = schema.id;
  schemas.try_emplace(id, std::move(schema));
}

void Reader::Impl::learn(Channel channel) {
  uint16_t id = channel.id;
  channels.try_emplace(id, std::move(channel));
}

size_t Reader::Impl::parse_chunk_records(const std::shared_ptr<const std::vector<uint8_t>>& records,
                                         std::vector<Message>& out) {
  std::span<const uint8_t> bytes(*records);
  size_t pos = 0;
  while (pos < bytes.size()) {
    if (bytes.size() - pos < detail::kRecordPrefix) return pos;
    uint8_t opcode = bytes[pos];
    uint64_t length = detail::load_u64(bytes.data() + pos + 1);
    if (length > bytes.size() - pos - detail::kRecordPrefix) return pos;
    auto body = bytes.subspan(pos + detail::kRecordPrefix, length);
    switch (static_cast<Opcode>(opcode)) {
      case Opcode::message: {
        Message m;
        m.header = detail::decode_message(body, m.data);
        m.storage = records;
        out.push_back(std::move(m));
        break;
      }
      case Opcode::schema:
        learn(detail::decode_schema(body));
        break;
      case Opcode::channel:
        learn(detail::decode_channel(body));
        break;
      default:
        break;  // other records are allowed in chunks and carry nothing we need
    }
    pos += detail::kRecordPrefix + length;
  }
  return pos;
}

bool Reader::Impl::decode_chunk(uint64_t chunk_offset, std::span<const uint8_t> body, std::vector<Message>& out) {
  std::string where = "chunk at offset " + std::to_string(chunk_offset) + ": ";
  detail::ChunkHeader chunk;
  std::span<const uint8_t> compressed;
  try {
    chunk = detail::decode_chunk(body, compressed);
  } catch (const ParseError& e) {
    add_problem(chunk_offset, where + "malformed chunk header (" + e.what() + ")");
    return false;
  }
  if (!detail::known_compression(chunk.compression)) {
    add_problem(chunk_offset, where + "unsupported compression '" + chunk.compression + "'");
    return false;
  }
  if (chunk.uncompressed_size > detail::kMaxChunkSize) {
    add_problem(chunk_offset, where + "implausible uncompressed size " + std::to_string(chunk.uncompressed_size));
    return false;
  }
  auto records = std::make_shared<std::vector<uint8_t>>();
  std::string error = detail::decompress(chunk.compression, compressed, chunk.uncompressed_size, *records);
  if (!error.empty()) {
    add_problem(chunk_offset, where + error);
    return false;
  }
  if (chunk.uncompressed_crc != 0) {
    uint32_t crc = detail::crc32(0, *records);
    if (crc != chunk.uncompressed_crc) {
      add_problem(chunk_offset, where + "CRC mismatch (computed " + detail::hex32(crc) + ", stored " +
                                    detail::hex32(chunk.uncompressed_crc) + "): chunk skipped");
      return false;
    }
  }
  try {
    size_t end = parse_chunk_records(records, out);
    if (end != records->size())
      add_problem(chunk_offset, where + "record cut off at byte " + std::to_string(end) + " of its " +
                                    std::to_string(records->size()) + " uncompressed bytes");
  } catch (const ParseError& e) {
    add_problem(chunk_offset, where + "malformed record (" + e.what() + ")");
  }
  return true;
}

void Reader::Impl::salvage_truncated_chunk(uint64_t chunk_offset, uint64_t record_length,
                                           std::span<const uint8_t> body_part, std::vector<Message>& out) {
  std::string what = "file truncated at offset " + std::to_string(file.size()) +
                     " inside a Chunk record (chunk at offset " + std::to_string(chunk_offset) + " needs " +
                     std::to_string(record_length) + " bytes, " +
                     std::to_string(detail::kRecordPrefix + body_part.size()) + " present)";
  detail::ChunkHeader chunk;
  std::span<const uint8_t> compressed;
  try {
    ByteReader r(body_part);
    chunk.message_start_time = r.u64();
    chunk.message_end_time = r.u64();
    chunk.uncompressed_size = r.u64();
    chunk.uncompressed_crc = r.u32();
    chunk.compression = r.string();
    chunk.records_size = r.u64();
    compressed = r.bytes(std::min<uint64_t>(chunk.records_size, r.remaining()));
  } catch (const ParseError&) {
    add_problem(file.size(), what + "; its header is cut off, nothing recovered");
    return;
  }
  if (!detail::known_compression(chunk.compression) || chunk.uncompressed_size > detail::kMaxChunkSize) {
    add_problem(file.size(), what + "; its header is damaged, nothing recovered");
    return;
  }
  auto records = std::make_shared<std::vector<uint8_t>>();
  detail::decompress_prefix(chunk.compression, compressed, chunk.uncompressed_size, *records);
  size_t before = out.size();
  size_t end = 0;
  try {
    end = parse_chunk_records(records, out);
  } catch (const ParseError&) {
  }
  if (chunk.compression.empty() && end < records->size() && records->at(end) == static_cast<uint8_t>(Opcode::message))
    what = "file truncated at offset " + std::to_string(file.size()) + " inside a Message record (at offset " +
           std::to_string(file.size() - (records->size() - end)) + ", in the chunk at offset " +
           std::to_string(chunk_offset) + ")";
  add_problem(file.size(), what + "; recovered " + std::to_string(out.size() - before) +
                               " messages from its readable part (not CRC-checked)");
}

bool Reader::Impl::load_summary(bool report_missing_footer) {
  const uint64_t size = file.size();
  if (size < 2 * sizeof kMagic + detail::kFooterRecordSize) {
    if (report_missing_footer)
      add_problem(size, "file of " + std::to_string(size) +
                            " bytes is too short to hold a footer: truncated, or "
                            "the recorder did not finish it; reading it linearly");
    return false;
  }
  const uint64_t footer_offset = size - sizeof kMagic - detail::kFooterRecordSize;
  auto tail = file.read(footer_offset, detail::kFooterRecordSize + sizeof kMagic);
  if (!std::equal(std::begin(kMagic), std::end(kMagic), tail.begin() + detail::kFooterRecordSize)) {
    if (report_missing_footer)
      add_problem(size, "file ends at offset " + std::to_string(size) +
                            " without the closing MCAP magic: "
                            "truncated, or the recorder did not finish it; reading it linearly");
    return false;
  }
  if (tail[0] != static_cast<uint8_t>(Opcode::footer) || detail::load_u64(tail.data() + 1) != 20) {
    add_problem(footer_offset, "no Footer record at offset " + std::to_string(footer_offset) +
                                   " before the closing magic; reading linearly");
    return false;
  }
  Footer footer = detail::decode_footer(std::span<const uint8_t>(tail).subspan(detail::kRecordPrefix, 20));
  if (footer.summary_start == 0) return false;  // written without a summary: nothing is wrong
  if (footer.summary_start < sizeof kMagic || footer.summary_start > footer_offset) {
    add_problem(footer_offset, "footer at offset " + std::to_string(footer_offset) + " points to a summary at offset " +
                                   std::to_string(footer.summary_start) + " outside the file; reading linearly");
    return false;
  }
  auto section = file.read(footer.summary_start, footer_offset - footer.summary_start);
  if (footer.summary_crc != 0) {
    uint32_t crc = detail::crc32(0, section);
    crc = detail::crc32(crc, std::span<const uint8_t>(tail).first(detail::kRecordPrefix + 16));
    if (crc != footer.summary_crc) {
      add_problem(footer.summary_start, "summary section at offset " + std::to_string(footer.summary_start) +
                                            ": CRC mismatch (computed " + detail::hex32(crc) + ", stored " +
                                            detail::hex32(footer.summary_crc) + "); reading linearly");
      return false;
    }
  }
  Summary s;
  s.from_file = true;
  bool has_statistics = false;
  try {
    ByteReader r(section);
    while (r.remaining() > 0) {
      uint8_t opcode = r.u8();
      auto body = r.bytes64();
      switch (static_cast<Opcode>(opcode)) {
        case Opcode::schema: {
          auto x = detail::decode_schema(body);
          s.schemas[x.id] = x;
          break;
        }
        case Opcode::channel: {
          auto x = detail::decode_channel(body);
          s.channels[x.id] = x;
          break;
        }
        case Opcode::chunk_index:
          s.chunk_indexes.push_back(detail::decode_chunk_index(body));
          break;
        case Opcode::statistics:
          s.statistics = detail::decode_statistics(body);
          has_statistics = true;
          break;
        default:
          break;
      }
    }
  } catch (const ParseError& e) {
    add_problem(footer.summary_start + e.position(), "summary section at offset " +
                                                         std::to_string(footer.summary_start) + " is malformed (" +
                                                         e.what() + "); reading linearly");
    return false;
  }
  for (auto& c : s.chunk_indexes) {
    if (c.chunk_start_offset < sizeof kMagic || c.chunk_start_offset + c.chunk_length > footer.summary_start) {
      add_problem(footer.summary_start, "summary section at offset " + std::to_string(footer.summary_start) +
                                            ": a chunk index points outside the data section; reading linearly");
      return false;
    }
  }
  // Messages outside chunks cannot be found through chunk indexes: read such files linearly.
  if (!has_statistics || (s.statistics.message_count > 0 && s.chunk_indexes.empty())) return false;
  for (auto& [id, schema] : s.schemas) learn(schema);
  for (auto& [id, channel] : s.channels) learn(channel);
  summary = std::move(s);
  return true;
}

std::unique_ptr<detail::Cursor> Reader::Impl::make_cursor(uint64_t start_time) {
  return indexed ? detail::make_indexed_cursor(*this, start_time) : detail::make_linear_cursor(*this, start_time);
}

void Reader::Impl::compute_summary_by_scan() {
  Summary s;
  auto scan = detail::make_linear_cursor(*this, 0);
  Statistics& st = s.statistics;
  while (auto m = scan->next()) {
    const auto& h = m->header;
    if (st.message_count == 0) st.message_start_time = st.message_end_time = h.log_time;
    ++st.message_count;
    ++st.channel_message_counts[h.channel_id];
    st.message_start_time = std::min(st.message_start_time, h.log_time);
    st.message_end_time = std::max(st.message_end_time, h.log_time);
  }
  st.chunk_count = scan->chunks_seen();
  s.schemas = schemas;
  s.channels = channels;
  st.schema_count = static_cast<uint16_t>(schemas.size());
  st.channel_count = static_cast<uint32_t>(channels.size());
  summary = std::move(s);
}

Reader::Reader(const std::filesystem::path& path, ReadMode mode) : impl_(std::make_unique<Impl>(path)) {
  auto& file = impl_->file;
  if (file.size() < sizeof kMagic)
    throw McapError(file.path() + " is not an MCAP file: only " + std::to_string(file.size()) + " bytes");
  auto head = file.read(0, std::min<uint64_t>(file.size(), sizeof kMagic + detail::kRecordPrefix));
  if (!std::equal(std::begin(kMagic), std::end(kMagic), head.begin()))
    throw McapError(file.path() + " is not an MCAP file (no MCAP magic at offset 0)");
  if (head.size() < sizeof kMagic + detail::kRecordPrefix) {
    // Cut inside the Header: the linear scan reports it.
  } else if (head[sizeof kMagic] == static_cast<uint8_t>(Opcode::header)) {
    uint64_t length = detail::load_u64(head.data() + sizeof kMagic + 1);
    if (length <= file.size() - head.size()) {
      try {
        impl_->header = detail::decode_header(file.read(head.size(), length));
      } catch (const ParseError& e) {
        impl_->add_problem(sizeof kMagic, std::string("Header record at offset 8 is malformed (") + e.what() + ")");
      }
    }
  } else {
    impl_->add_problem(sizeof kMagic, "record at offset 8 is a " + opcode_name(head[sizeof kMagic]) + ", not a Header");
  }
  if (mode != ReadMode::linear) impl_->indexed = impl_->load_summary(mode == ReadMode::automatic);
  if (mode == ReadMode::indexed && !impl_->indexed) {
    std::string why = impl_->problems.empty() ? "it has no summary" : impl_->problems.back().what;
    throw McapError(file.path() + " cannot be read through its summary: " + why);
  }
  impl_->cursor = impl_->make_cursor(0);
}

Reader::~Reader() = default;

bool Reader::indexed() const { return impl_->indexed; }
uint64_t Reader::file_size() const { return impl_->file.size(); }
const Header& Reader::header() const { return impl_->header; }

const Summary& Reader::summary() {
  if (!impl_->summary) {
    impl_->compute_summary_by_scan();
    impl_->cursor = impl_->make_cursor(0);
  }
  return *impl_->summary;
}

const Schema* Reader::schema(uint16_t id) const {
  auto it = impl_->schemas.find(id);
  return it == impl_->schemas.end() ? nullptr : &it->second;
}

const Channel* Reader::channel(uint16_t id) const {
  auto it = impl_->channels.find(id);
  return it == impl_->channels.end() ? nullptr : &it->second;
}

std::optional<Message> Reader::next() { return impl_->cursor->next(); }

void Reader::rewind(uint64_t start_time) { impl_->cursor = impl_->make_cursor(start_time); }

const std::vector<Problem>& Reader::problems() const { return impl_->problems; }

}  // namespace humanav::mcap
