// The linear scan of mcap::Reader: record by record from the start of the file, checking each
// length against the file, each chunk against its CRC and the data section against DataEnd's
// CRC. After a damaged record header it re-synchronises on the next record that is plausible.
#include "codec.hpp"
#include "reader_impl.hpp"
#include "record_codec.hpp"

#include <algorithm>
#include <cstring>
#include <deque>

namespace humanav::mcap::detail {
namespace {

bool is_defined_opcode(uint8_t op) { return (op >= 0x01 && op <= 0x0F) || op >= 0x80; }

// The most a record other than a Chunk, Attachment or loose Message plausibly holds
// (schemas, channels, indexes). A bigger length is taken as a damaged length field.
constexpr uint64_t kMaxSmallRecord = 64ull << 20;

class LinearCursor : public Cursor {
 public:
  LinearCursor(Reader::Impl& impl, uint64_t start_time) : impl_(impl), start_time_(start_time) {
    data_crc_ = crc32(0, std::span<const uint8_t>(kMagic, sizeof kMagic));
  }

  std::optional<Message> next() override {
    for (;;) {
      while (!pending_.empty()) {
        Message m = std::move(pending_.front());
        pending_.pop_front();
        if (m.header.log_time >= start_time_) return m;
      }
      if (done_) return std::nullopt;
      step();
    }
  }

  uint32_t chunks_seen() const override { return chunks_seen_; }

 private:
  uint64_t size() const { return impl_.file.size(); }

  // Reads and handles the record at pos_.
  void step() {
    if (pos_ == size()) {
      if (!seen_footer_)
        impl_.add_problem(pos_, "file ends at offset " + std::to_string(pos_) +
                                    (seen_data_end_ ? " inside the summary section"
                                                    : " without DataEnd and Footer: truncated, or the recorder did "
                                                      "not finish it"));
      done_ = true;
      return;
    }
    if (size() - pos_ < kRecordPrefix) {
      impl_.add_problem(pos_, "file truncated at offset " + std::to_string(size()) + " inside a record header");
      done_ = true;
      return;
    }
    impl_.file.read(pos_, kRecordPrefix, prefix_);
    uint8_t opcode = prefix_[0];
    uint64_t length = load_u64(prefix_.data() + 1);
    uint64_t available = size() - pos_ - kRecordPrefix;
    if (!is_defined_opcode(opcode)) return resync("invalid record opcode " + opcode_name(opcode));
    if (length > available) return handle_overlong(opcode, length, available);
    impl_.file.read(pos_ + kRecordPrefix, length, body_);
    if (!seen_data_end_) {
      data_crc_before_record_ = data_crc_;
      data_crc_ = crc32(crc32(data_crc_, prefix_), body_);
    } else {
      summary_crc_before_record_ = summary_crc_;
      summary_crc_ = crc32(crc32(summary_crc_, prefix_), body_);
    }
    if (!handle(opcode, body_))
      return resync(opcode_name(opcode) + " record of length " + std::to_string(length) + " does not parse");
    pos_ += kRecordPrefix + length;
  }

  // A record longer than the rest of the file: the file was cut short, unless the length is so
  // large that it must be a damaged field.
  void handle_overlong(uint8_t opcode, uint64_t length, uint64_t available) {
    bool big_kind = opcode == static_cast<uint8_t>(Opcode::chunk) || opcode == static_cast<uint8_t>(Opcode::message) ||
                    opcode == static_cast<uint8_t>(Opcode::attachment);
    if (length > kMaxChunkSize || (!big_kind && length > kMaxSmallRecord))
      return resync(opcode_name(opcode) + " record claims " + std::to_string(length) + " bytes");
    if (opcode == static_cast<uint8_t>(Opcode::chunk)) {
      std::vector<Message> salvaged;
      impl_.salvage_truncated_chunk(pos_, kRecordPrefix + length, impl_.file.read(pos_ + kRecordPrefix, available),
                                    salvaged);
      for (auto& m : salvaged) pending_.push_back(std::move(m));
    } else {
      impl_.add_problem(size(), "file truncated at offset " + std::to_string(size()) + " inside a " +
                                    opcode_name(opcode) + " record (at offset " + std::to_string(pos_) + ", needs " +
                                    std::to_string(kRecordPrefix + length) + " bytes, " +
                                    std::to_string(kRecordPrefix + available) + " present)");
    }
    done_ = true;
  }

  // False when the record is implausible (its length field is probably damaged).
  bool handle(uint8_t opcode, std::span<const uint8_t> body) {
    try {
      switch (static_cast<Opcode>(opcode)) {
        case Opcode::header:
          return pos_ == sizeof kMagic;
        case Opcode::schema:
          impl_.learn(decode_schema(body));
          return true;
        case Opcode::channel:
          impl_.learn(decode_channel(body));
          return true;
        case Opcode::message:
          return handle_loose_message(body);
        case Opcode::chunk:
          return handle_chunk(body);
        case Opcode::data_end:
          handle_data_end(body);
          return true;
        case Opcode::footer:
          return handle_footer(body);
        default:
          return true;  // indexes, statistics, attachments, metadata: nothing to play
      }
    } catch (const ParseError&) {
      return false;
    }
  }

  bool handle_loose_message(std::span<const uint8_t> body) {
    auto storage = std::make_shared<std::vector<uint8_t>>(body.begin(), body.end());
    Message m;
    m.header = decode_message(*storage, m.data);
    m.storage = storage;
    pending_.push_back(std::move(m));
    return true;
  }

  bool handle_chunk(std::span<const uint8_t> body) {
    // The chunk's own fields must add up to the record length, or the length is damaged.
    std::span<const uint8_t> records;
    ChunkHeader header = decode_chunk(body, records);
    if (chunk_body_size(header) != body.size()) return false;
    ++chunks_seen_;
    std::vector<Message> messages;
    if (!impl_.decode_chunk(pos_, body, messages)) data_crc_checkable_ = false;  // reported already
    for (auto& m : messages) pending_.push_back(std::move(m));
    return true;
  }

  // The end of the file: checks the summary CRC and the closing magic.
  bool handle_footer(std::span<const uint8_t> body) {
    if (body.size() != 20) return false;
    seen_footer_ = true;
    done_ = true;
    Footer footer = decode_footer(body);
    if (footer.summary_start != 0 && footer.summary_crc != 0 && seen_data_end_ &&
        footer.summary_start == summary_start_) {
      uint32_t computed = crc32(crc32(summary_crc_before_record_, prefix_), body.first(16));
      if (computed != footer.summary_crc)
        impl_.add_problem(summary_start_, "summary section at offset " + std::to_string(summary_start_) +
                                              ": CRC mismatch (computed " + hex32(computed) + ", stored " +
                                              hex32(footer.summary_crc) + ")");
    } else if (footer.summary_start != 0 && footer.summary_start != summary_start_) {
      impl_.add_problem(pos_, "footer at offset " + std::to_string(pos_) + " points to a summary at offset " +
                                  std::to_string(footer.summary_start) + ", but the data section ends at " +
                                  std::to_string(summary_start_));
    }
    uint64_t magic_at = pos_ + kRecordPrefix + body.size();
    std::vector<uint8_t> magic;
    if (size() >= magic_at + sizeof kMagic) impl_.file.read(magic_at, sizeof kMagic, magic);
    if (!std::equal(magic.begin(), magic.end(), std::begin(kMagic), std::end(kMagic)))
      impl_.add_problem(magic_at, "no closing MCAP magic at offset " + std::to_string(magic_at) + " after the footer");
    return true;
  }

  void handle_data_end(std::span<const uint8_t> body) {
    seen_data_end_ = true;
    summary_start_ = pos_ + kRecordPrefix + body.size();
    uint32_t stored = decode_data_end(body);
    // The data section CRC covers every byte before the DataEnd record.
    uint32_t computed = data_crc_before_record_;
    if (stored != 0 && data_crc_checkable_ && computed != stored)
      impl_.add_problem(pos_, "DataEnd at offset " + std::to_string(pos_) + ": data section CRC mismatch (computed " +
                                  hex32(computed) + ", stored " + hex32(stored) +
                                  "): damage outside what chunk CRCs cover (indexes, channels, chunk headers)");
  }

  // Skips to the next offset where a record plausibly starts and reports the gap.
  void resync(const std::string& reason) {
    data_crc_checkable_ = false;
    uint64_t bad = pos_;
    std::optional<uint64_t> next = find_next_record(bad + 1);
    if (!next) {
      impl_.add_problem(
          bad, "record at offset " + std::to_string(bad) + " is damaged (" + reason + "); nothing readable after it");
      done_ = true;
      return;
    }
    impl_.add_problem(bad, "record at offset " + std::to_string(bad) + " is damaged (" + reason + "); skipped " +
                               std::to_string(*next - bad) + " bytes to the next readable record at offset " +
                               std::to_string(*next));
    pos_ = *next;
  }

  std::optional<uint64_t> find_next_record(uint64_t from) {
    constexpr uint64_t kWindow = 1 << 20;
    std::vector<uint8_t> window;
    for (uint64_t base = from; base < size(); base += kWindow) {
      impl_.file.read(base, std::min(kWindow, size() - base), window);
      for (size_t i = 0; i < window.size(); ++i) {
        uint8_t op = window[i];
        if (op != static_cast<uint8_t>(Opcode::chunk) && op != static_cast<uint8_t>(Opcode::data_end) &&
            op != static_cast<uint8_t>(Opcode::schema) && op != static_cast<uint8_t>(Opcode::channel))
          continue;
        if (plausible_record_at(base + i)) return base + i;
      }
    }
    return std::nullopt;
  }

  // Strict checks, so random bytes inside damaged data are not mistaken for a record.
  bool plausible_record_at(uint64_t at) {
    if (size() - at < kRecordPrefix) return false;
    auto prefix = impl_.file.read(at, kRecordPrefix);
    uint8_t op = prefix[0];
    uint64_t length = load_u64(prefix.data() + 1);
    uint64_t available = size() - at - kRecordPrefix;
    if (op == static_cast<uint8_t>(Opcode::data_end)) return length == 4 && available >= 4;
    if (op == static_cast<uint8_t>(Opcode::chunk)) return plausible_chunk_at(at, length, available);
    if (length > std::min(available, kMaxSmallRecord) || length < 4) return false;
    auto body = impl_.file.read(at + kRecordPrefix, length);
    try {
      if (op == static_cast<uint8_t>(Opcode::schema)) {
        auto s = decode_schema(body);
        return 2 + 4 + s.name.size() + 4 + s.encoding.size() + 4 + s.data.size() == length && !s.name.empty();
      }
      auto c = decode_channel(body);
      return !c.topic.empty() && !c.message_encoding.empty();
    } catch (const ParseError&) {
      return false;
    }
  }

  bool plausible_chunk_at(uint64_t at, uint64_t length, uint64_t available) {
    constexpr uint64_t kFixed = 8 + 8 + 8 + 4 + 4;
    if (length < kFixed + 8 || length > kMaxChunkSize || available < kFixed + 4 + 8) return false;
    auto head = impl_.file.read(at + kRecordPrefix, std::min<uint64_t>(available, kFixed + 4 + 8));
    ByteReader r(head);
    uint64_t start = r.u64(), end = r.u64(), uncompressed = r.u64();
    r.u32();
    uint32_t name_length = r.u32();
    if (start > end || uncompressed > kMaxChunkSize || name_length > 4) return false;
    // From the compression name's length on: u32 length, name, u64 records size.
    constexpr uint64_t kBeforeName = kFixed - 4;
    auto rest = impl_.file.read(at + kRecordPrefix + kBeforeName,
                                std::min<uint64_t>(available - kBeforeName, 4 + name_length + 8));
    if (rest.size() < 4 + name_length + 8) return false;
    std::string name(rest.begin() + 4, rest.begin() + 4 + name_length);
    uint64_t records_size = load_u64(rest.data() + 4 + name_length);
    return known_compression(name) && kFixed + name_length + 8 + records_size == length;
  }

  Reader::Impl& impl_;
  uint64_t start_time_;
  uint64_t pos_ = sizeof kMagic;
  bool done_ = false;
  bool seen_data_end_ = false;
  bool seen_footer_ = false;
  bool data_crc_checkable_ = true;
  uint32_t data_crc_ = 0;
  uint32_t data_crc_before_record_ = 0;
  uint32_t summary_crc_ = 0;
  uint32_t summary_crc_before_record_ = 0;
  uint64_t summary_start_ = 0;
  uint32_t chunks_seen_ = 0;
  std::deque<Message> pending_;
  std::vector<uint8_t> prefix_, body_;
};

}  // namespace

std::unique_ptr<Cursor> make_linear_cursor(Reader::Impl& impl, uint64_t start_time) {
  return std::make_unique<LinearCursor>(impl, start_time);
}

}  // namespace humanav::mcap::detail
