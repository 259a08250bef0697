#pragma once
// Internals of mcap::Reader: the file, what is known about it, and the two cursors.

#include "byte_io.hpp"

#include <humanav/mcap/reader.hpp>

#include <cstdint>
#include <deque>
#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace humanav::mcap {
namespace detail {

/// Random access to the file (pread).
class FileSource {
 public:
  explicit FileSource(const std::filesystem::path& path);
  ~FileSource();
  FileSource(const FileSource&) = delete;
  FileSource& operator=(const FileSource&) = delete;

  uint64_t size() const { return size_; }
  /// Reads [offset, offset + n); the range must lie inside the file. Throws McapError on I/O errors.
  void read(uint64_t offset, uint64_t n, std::vector<uint8_t>& out) const;
  std::vector<uint8_t> read(uint64_t offset, uint64_t n) const {
    std::vector<uint8_t> out;
    read(offset, n, out);
    return out;
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
  uint64_t size_ = 0;
};

/// Yields messages in some order until exhausted.
class Cursor {
 public:
  virtual ~Cursor() = default;
  virtual std::optional<Message> next() = 0;
  /// Chunks decoded so far (for a summary computed by a scan).
  virtual uint32_t chunks_seen() const = 0;
};

/// Largest chunk accepted when decompressing: bigger sizes are taken as corrupted fields.
inline constexpr uint64_t kMaxChunkSize = uint64_t{4} << 30;

}  // namespace detail

struct Reader::Impl {
  explicit Impl(const std::filesystem::path& path) : file(path) {}

  void add_problem(uint64_t offset, std::string what);
  void learn(Schema schema);
  void learn(Channel channel);

  /// Decodes the body of the Chunk record at `chunk_offset` into `out`. Damage is reported;
  /// false when the chunk had to be skipped.
  bool decode_chunk(uint64_t chunk_offset, std::span<const uint8_t> body, std::vector<Message>& out);
  /// Recovers the messages in the readable part of a Chunk record cut off by the end of the file.
  void salvage_truncated_chunk(uint64_t chunk_offset, uint64_t record_length, std::span<const uint8_t> body_part,
                               std::vector<Message>& out);
  /// Parses the records of a decompressed chunk; schemas and channels are learned.
  /// Returns the position of the first record that is cut off (records.size() if none).
  size_t parse_chunk_records(const std::shared_ptr<const std::vector<uint8_t>>& records, std::vector<Message>& out);

  /// Loads the summary through the footer; false (and maybe a problem) when it is unusable.
  bool load_summary(bool report_missing_footer);
  std::unique_ptr<detail::Cursor> make_cursor(uint64_t start_time);
  void compute_summary_by_scan();

  detail::FileSource file;
  Header header;
  bool indexed = false;
  std::optional<Summary> summary;
  std::map<uint16_t, Schema> schemas;
  std::map<uint16_t, Channel> channels;
  std::vector<Problem> problems;
  std::set<std::pair<uint64_t, std::string>> reported;
  std::unique_ptr<detail::Cursor> cursor;
};

namespace detail {
std::unique_ptr<Cursor> make_linear_cursor(Reader::Impl& impl, uint64_t start_time);
std::unique_ptr<Cursor> make_indexed_cursor(Reader::Impl& impl, uint64_t start_time);
/// "0x1234abcd"
std::string hex32(uint32_t v);
}  // namespace detail

}  // namespace humanav::mcap
