#pragma once
// Reads an MCAP file, intact or damaged.
//
// Intact files are read through the summary: chunk indexes give the chunks in time order and
// messages come out ordered by log_time. A file without a usable summary (recorder killed,
// disk full, copy cut short, bit flips in the summary) is scanned linearly instead: records are
// read one by one, lengths checked against the file, every chunk's CRC verified; a damaged
// chunk is skipped, the scan re-synchronises on the next chunk, and every readable message is
// returned. Each damage found becomes a Problem with its byte offset.
//
//   mcap::Reader in("run.mcap");
//   while (auto m = in.next()) use(*in.channel(m->header.channel_id), m->data);
//   for (auto& p : in.problems()) std::cerr << p.what << "\n";

#include <humanav/mcap/records.hpp>

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace humanav::mcap {

/// A damaged place in the file.
struct Problem {
  uint64_t offset;   // byte offset in the file
  std::string what;  // a sentence naming the offset: "chunk at offset 123456: CRC mismatch (...)"
  bool operator==(const Problem&) const = default;
};

struct Message {
  MessageHeader header;
  std::span<const uint8_t> data;
  /// Keeps `data` alive (the decompressed chunk it points into).
  std::shared_ptr<const std::vector<uint8_t>> storage;
};

/// What the summary section holds (or a linear scan found).
struct Summary {
  std::map<uint16_t, Schema> schemas;
  std::map<uint16_t, Channel> channels;
  Statistics statistics;
  std::vector<ChunkIndex> chunk_indexes;  // empty when computed by a scan
  bool from_file = false;                 // false: computed by a linear scan
};

enum class ReadMode {
  automatic,  // the summary when it is intact, a linear scan otherwise
  indexed,    // the summary or McapError
  linear,     // always scan (a full check of the file)
};

class Reader {
 public:
  /// Opens `path`; throws McapError when it cannot be read or does not start with the MCAP
  /// magic (or, with ReadMode::indexed, has no usable summary).
  explicit Reader(const std::filesystem::path& path, ReadMode mode = ReadMode::automatic);
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  /// True when messages come from the summary's chunk indexes (in log_time order); false for a
  /// linear scan (file order).
  bool indexed() const;
  uint64_t file_size() const;
  const Header& header() const;

  /// The summary of the file. Without a usable summary section a complete linear scan
  /// computes one on the first call (its problems are recorded; reading is rewound).
  const Summary& summary();

  /// Schemas and channels known so far: all of them once summary() was called.
  const Schema* schema(uint16_t id) const;
  const Channel* channel(uint16_t id) const;

  /// The next message, or nullopt at the end of the readable data.
  std::optional<Message> next();
  /// Starts over; messages with log_time < start_time are skipped (whole chunks when indexed).
  void rewind(uint64_t start_time = 0);

  /// Damage found so far, in the order found, each reported once.
  const std::vector<Problem>& problems() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace humanav::mcap
