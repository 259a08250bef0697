// Unit tests of humanav_mcap: write -> read with every compression, chunking and indexes,
// and the reader on truncated, bit-flipped and otherwise damaged files.
#include <humanav/mcap/reader.hpp>
#include <humanav/mcap/writer.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

namespace mcap = humanav::mcap;
namespace fs = std::filesystem;

namespace {

struct Sample {
  mcap::MessageHeader header;
  std::vector<uint8_t> data;
};

class TempDir {
 public:
  TempDir() {
    path_ = fs::temp_directory_path() /
            ("humanav-mcap-unit-" + std::to_string(getpid()) + "-" + std::to_string(counter_++));
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  fs::path file(const std::string& name) const { return path_ / name; }

 private:
  static inline int counter_ = 0;
  fs::path path_;
};

std::vector<uint8_t> read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), {});
}

void write_bytes(const fs::path& path, const std::vector<uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

// Messages on three channels with sizes from 0 bytes to beyond the chunk size; data is
// compressible (patterns) unless `random_data`.
std::vector<Sample> make_samples(size_t count, bool random_data = false) {
  std::mt19937 rng(42);
  std::vector<Sample> out;
  std::vector<uint32_t> sequence(3, 0);
  for (size_t i = 0; i < count; ++i) {
    Sample s;
    s.header.channel_id = static_cast<uint16_t>(i % 3);
    s.header.sequence = sequence[s.header.channel_id]++;
    s.header.log_time = 1'700'000'000'000'000'000ull + i * 10'000'000ull;
    s.header.publish_time = s.header.log_time - 1'000'000ull;
    size_t size = (i == 5) ? 0 : (i == 7 ? 70'000 : 100 + (i * 37) % 3000);
    s.data.resize(size);
    for (size_t k = 0; k < size; ++k)
      s.data[k] = random_data ? static_cast<uint8_t>(rng()) : static_cast<uint8_t>((k / 16 + i) & 0xFF);
    out.push_back(std::move(s));
  }
  return out;
}

const std::string kSchemaText = "module m { struct A { uint32 x; }; };\n";

void write_file(const fs::path& path, const std::vector<Sample>& samples, mcap::WriterOptions options) {
  mcap::Writer w(path, options);
  auto schema_a = w.add_schema("m::A", "omgidl", kSchemaText);
  auto schema_b = w.add_schema("m::B", "omgidl", std::string_view("module m { struct B { string s; }; };\n"));
  EXPECT_EQ(schema_a, 1);
  EXPECT_EQ(schema_b, 2);
  EXPECT_EQ(w.add_channel(schema_a, "a/one", "cdr", {{"qos_profile", "sensor"}}), 0);
  EXPECT_EQ(w.add_channel(schema_b, "b/two", "cdr", {{"qos_profile", "command"}}), 1);
  EXPECT_EQ(w.add_channel(schema_a, "a/three", "cdr"), 2);
  for (auto& s : samples) w.write(s.header, s.data);
  w.close();
}

std::vector<Sample> read_all(mcap::Reader& reader) {
  std::vector<Sample> out;
  while (auto m = reader.next()) out.push_back(Sample{m->header, std::vector<uint8_t>(m->data.begin(), m->data.end())});
  return out;
}

bool same(const Sample& a, const Sample& b) {
  return a.header.channel_id == b.header.channel_id && a.header.sequence == b.header.sequence &&
         a.header.log_time == b.header.log_time && a.header.publish_time == b.header.publish_time && a.data == b.data;
}

void expect_equal(const std::vector<Sample>& expected, const std::vector<Sample>& actual) {
  ASSERT_EQ(expected.size(), actual.size());
  for (size_t i = 0; i < expected.size(); ++i) EXPECT_TRUE(same(expected[i], actual[i])) << "message " << i;
}

// True when `s` is one of the original samples, unchanged.
bool is_original(const std::vector<Sample>& originals, const Sample& s) {
  return std::any_of(originals.begin(), originals.end(), [&](const Sample& o) { return same(o, s); });
}

std::string describe(const std::vector<mcap::Problem>& problems) {
  std::string s;
  for (auto& p : problems) s += p.what + "\n";
  return s;
}

bool mentions(const std::vector<mcap::Problem>& problems, const std::string& text) {
  return std::any_of(problems.begin(), problems.end(),
                     [&](const mcap::Problem& p) { return p.what.find(text) != std::string::npos; });
}

mcap::WriterOptions chunked(mcap::Compression c, uint64_t chunk_size) {
  mcap::WriterOptions o;
  o.compression = c;
  o.chunk_size = chunk_size;
  return o;
}

// Several chunks from a small test.
mcap::WriterOptions small_chunks(mcap::Compression c) { return chunked(c, 16 * 1024); }

}  // namespace

class WriteRead : public ::testing::TestWithParam<mcap::Compression> {};

TEST_P(WriteRead, IndexedReadReturnsEverythingWritten) {
  TempDir dir;
  auto path = dir.file("a.mcap");
  auto samples = make_samples(200);
  write_file(path, samples, small_chunks(GetParam()));

  mcap::Reader reader(path);
  EXPECT_TRUE(reader.indexed());
  EXPECT_EQ(reader.header().profile, "");
  EXPECT_EQ(reader.header().library, "humanav_mcap");
  const auto& summary = reader.summary();
  EXPECT_TRUE(summary.from_file);
  EXPECT_EQ(summary.statistics.message_count, 200u);
  EXPECT_EQ(summary.statistics.schema_count, 2u);
  EXPECT_EQ(summary.statistics.channel_count, 3u);
  EXPECT_GT(summary.statistics.chunk_count, 5u);
  EXPECT_EQ(summary.chunk_indexes.size(), summary.statistics.chunk_count);
  EXPECT_EQ(summary.statistics.message_start_time, samples.front().header.log_time);
  EXPECT_EQ(summary.statistics.message_end_time, samples.back().header.log_time);
  EXPECT_EQ(summary.statistics.channel_message_counts.at(0), 67u);
  EXPECT_EQ(summary.statistics.channel_message_counts.at(1), 67u);
  EXPECT_EQ(summary.statistics.channel_message_counts.at(2), 66u);
  ASSERT_NE(reader.channel(1), nullptr);
  EXPECT_EQ(reader.channel(1)->topic, "b/two");
  EXPECT_EQ(reader.channel(1)->message_encoding, "cdr");
  EXPECT_EQ(reader.channel(1)->metadata.at("qos_profile"), "command");
  ASSERT_NE(reader.schema(1), nullptr);
  EXPECT_EQ(reader.schema(1)->name, "m::A");
  EXPECT_EQ(reader.schema(1)->encoding, "omgidl");
  EXPECT_EQ(std::string(reader.schema(1)->data.begin(), reader.schema(1)->data.end()), kSchemaText);
  for (auto& c : summary.chunk_indexes) {
    EXPECT_EQ(c.compression, GetParam() == mcap::Compression::none ? "" : std::string(mcap::to_string(GetParam())));
    EXPECT_FALSE(c.message_index_offsets.empty());
    EXPECT_GT(c.message_index_length, 0u);
  }
  expect_equal(samples, read_all(reader));
  EXPECT_TRUE(reader.problems().empty()) << describe(reader.problems());
}

TEST_P(WriteRead, LinearScanOfAnIntactFileFindsNoProblem) {
  TempDir dir;
  auto path = dir.file("a.mcap");
  auto samples = make_samples(200);
  write_file(path, samples, small_chunks(GetParam()));

  mcap::Reader reader(path, mcap::ReadMode::linear);
  EXPECT_FALSE(reader.indexed());
  expect_equal(samples, read_all(reader));
  EXPECT_TRUE(reader.problems().empty()) << describe(reader.problems());
  const auto& summary = reader.summary();  // computed by a scan
  EXPECT_FALSE(summary.from_file);
  EXPECT_EQ(summary.statistics.message_count, 200u);
  EXPECT_EQ(summary.channels.size(), 3u);
  EXPECT_EQ(summary.schemas.size(), 2u);
  EXPECT_EQ(summary.statistics.message_start_time, samples.front().header.log_time);
  EXPECT_EQ(summary.statistics.message_end_time, samples.back().header.log_time);
  // summary() rewinds: the messages can be read again.
  expect_equal(samples, read_all(reader));
}

INSTANTIATE_TEST_SUITE_P(Compressions, WriteRead,
                         ::testing::Values(mcap::Compression::none, mcap::Compression::zstd, mcap::Compression::lz4),
                         [](const auto& info) { return std::string(mcap::to_string(info.param)); });

TEST(McapWriter, CompressionShrinksRepetitiveData) {
  TempDir dir;
  auto samples = make_samples(300);
  std::map<mcap::Compression, uint64_t> sizes;
  for (auto c : {mcap::Compression::none, mcap::Compression::zstd, mcap::Compression::lz4}) {
    auto path = dir.file(std::string(mcap::to_string(c)) + ".mcap");
    write_file(path, samples, chunked(c, 1 << 20));
    sizes[c] = fs::file_size(path);
  }
  EXPECT_LT(sizes[mcap::Compression::zstd] * 4, sizes[mcap::Compression::none]);
  EXPECT_LT(sizes[mcap::Compression::lz4] * 2, sizes[mcap::Compression::none]);
}

TEST(McapWriter, StoresIncompressibleChunksUncompressed) {
  TempDir dir;
  auto path = dir.file("noise.mcap");
  auto samples = make_samples(50, /*random_data=*/true);
  write_file(path, samples, small_chunks(mcap::Compression::zstd));
  mcap::Reader reader(path);
  for (auto& c : reader.summary().chunk_indexes) {
    EXPECT_EQ(c.compression, "");
    EXPECT_EQ(c.compressed_size, c.uncompressed_size);
  }
  expect_equal(samples, read_all(reader));
}

TEST(McapWriter, FileWithoutMessagesIsValid) {
  TempDir dir;
  auto path = dir.file("empty.mcap");
  {
    mcap::Writer w(path);
    w.add_channel(w.add_schema("m::A", "omgidl", kSchemaText), "a", "cdr");
  }  // the destructor finishes the file
  mcap::Reader reader(path);
  EXPECT_FALSE(reader.next());
  EXPECT_EQ(reader.summary().statistics.message_count, 0u);
  EXPECT_EQ(reader.summary().channels.size(), 1u);
  EXPECT_TRUE(reader.problems().empty()) << describe(reader.problems());
  mcap::Reader linear(path, mcap::ReadMode::linear);
  EXPECT_FALSE(linear.next());
  EXPECT_TRUE(linear.problems().empty()) << describe(linear.problems());
}

TEST(McapWriter, RejectsMisuse) {
  TempDir dir;
  mcap::Writer w(dir.file("x.mcap"));
  EXPECT_THROW(w.add_channel(7, "a", "cdr"), mcap::McapError);
  EXPECT_THROW(w.write(mcap::MessageHeader{.channel_id = 3}, {}), mcap::McapError);
  auto schema = w.add_schema("m::A", "omgidl", kSchemaText);
  EXPECT_EQ(w.add_schema("m::A", "omgidl", kSchemaText), schema);  // deduplicated
  auto channel = w.add_channel(schema, "a", "cdr");
  EXPECT_EQ(w.add_channel(schema, "a", "cdr"), channel);
  w.close();
  EXPECT_FALSE(w.is_open());
  EXPECT_THROW(w.write(mcap::MessageHeader{.channel_id = channel}, {}), mcap::McapError);
  EXPECT_THROW(mcap::Writer(dir.file("no/such/dir/x.mcap")), mcap::McapError);
}

TEST(McapReader, OrdersMessagesByLogTimeAcrossChunks) {
  TempDir dir;
  auto path = dir.file("unordered.mcap");
  auto samples = make_samples(120);
  // Two interleaved time ranges: chunks overlap in time and must be merged.
  for (size_t i = 0; i < samples.size(); ++i)
    samples[i].header.log_time = 1000 + (i % 2 ? i * 10 : (samples.size() - i) * 10);
  write_file(path, samples, small_chunks(mcap::Compression::zstd));
  mcap::Reader reader(path);
  auto read = read_all(reader);
  ASSERT_EQ(read.size(), samples.size());
  EXPECT_TRUE(
      std::is_sorted(read.begin(), read.end(), [](auto& a, auto& b) { return a.header.log_time < b.header.log_time; }));
}

TEST(McapReader, RewindSkipsMessagesBeforeTheStartTime) {
  TempDir dir;
  auto path = dir.file("a.mcap");
  auto samples = make_samples(100);
  write_file(path, samples, small_chunks(mcap::Compression::lz4));
  for (auto mode : {mcap::ReadMode::automatic, mcap::ReadMode::linear}) {
    mcap::Reader reader(path, mode);
    reader.rewind(samples[60].header.log_time);
    auto read = read_all(reader);
    ASSERT_EQ(read.size(), 40u);
    EXPECT_TRUE(same(read.front(), samples[60]));
  }
}

TEST(McapReader, RejectsFilesThatAreNotMcap) {
  TempDir dir;
  auto path = dir.file("not.mcap");
  write_bytes(path, std::vector<uint8_t>(100, 'x'));
  EXPECT_THROW(mcap::Reader{path}, mcap::McapError);
  write_bytes(path, {});
  EXPECT_THROW(mcap::Reader{path}, mcap::McapError);
  EXPECT_THROW(mcap::Reader{dir.file("missing.mcap")}, mcap::McapError);
}

TEST(McapReader, IndexedModeRefusesFilesWithoutSummary) {
  TempDir dir;
  auto path = dir.file("a.mcap");
  write_file(path, make_samples(20), small_chunks(mcap::Compression::zstd));
  auto bytes = read_bytes(path);
  bytes.resize(bytes.size() - 10);
  write_bytes(path, bytes);
  EXPECT_THROW(mcap::Reader(path, mcap::ReadMode::indexed), mcap::McapError);
}

// --- damaged files -------------------------------------------------------------------------

class DamagedFile : public ::testing::TestWithParam<mcap::Compression> {
 protected:
  void SetUp() override {
    path_ = dir_.file("a.mcap");
    samples_ = make_samples(200);
    write_file(path_, samples_, small_chunks(GetParam()));
    original_ = read_bytes(path_);
    mcap::Reader reader(path_);
    chunks_ = reader.summary().chunk_indexes;
    ASSERT_GE(chunks_.size(), 4u);
  }
  std::vector<Sample> read_damaged(const std::vector<uint8_t>& bytes, mcap::ReadMode mode,
                                   std::vector<mcap::Problem>& problems) {
    write_bytes(damaged_, bytes);
    mcap::Reader reader(damaged_, mode);
    auto read = read_all(reader);
    problems = reader.problems();
    return read;
  }

  TempDir dir_;
  fs::path path_, damaged_ = dir_.file("damaged.mcap");
  std::vector<Sample> samples_;
  std::vector<uint8_t> original_;
  std::vector<mcap::ChunkIndex> chunks_;
};

TEST_P(DamagedFile, TruncatedAfterAChunkKeepsEveryCompleteChunk) {
  // Cut right after chunk 2 and its message indexes: chunks 0..2 are complete.
  const auto& c = chunks_[2];
  auto bytes = original_;
  bytes.resize(c.chunk_start_offset + c.chunk_length + c.message_index_length);
  std::vector<mcap::Problem> problems;
  auto read = read_damaged(bytes, mcap::ReadMode::automatic, problems);
  mcap::Reader full(path_);
  size_t expected = 0;
  while (auto m = full.next())
    if (m->header.log_time <= c.message_end_time) ++expected;
  EXPECT_EQ(read.size(), expected);
  for (size_t i = 0; i < read.size(); ++i) EXPECT_TRUE(same(read[i], samples_[i]));
  EXPECT_TRUE(mentions(problems, "without DataEnd and Footer")) << describe(problems);
}

TEST_P(DamagedFile, TruncatedInsideAChunkReportsTheOffsetAndRecoversItsReadablePart) {
  // Chunks as big as the recorder's, so that compressed ones hold several codec blocks.
  auto path = dir_.file("big_chunks.mcap");
  auto samples = make_samples(1500);
  write_file(path, samples, chunked(GetParam(), 1 << 20));
  auto original = read_bytes(path);
  mcap::Reader full(path);
  auto chunks = full.summary().chunk_indexes;
  ASSERT_GE(chunks.size(), 2u);
  const auto& c = chunks[1];
  uint64_t cut = c.chunk_start_offset + c.chunk_length * 2 / 3;
  original.resize(cut);
  std::vector<mcap::Problem> problems;
  auto read = read_damaged(original, mcap::ReadMode::automatic, problems);
  ASSERT_FALSE(problems.empty());
  EXPECT_TRUE(mentions(problems, "file truncated at offset " + std::to_string(cut))) << describe(problems);
  if (GetParam() == mcap::Compression::none) {
    EXPECT_TRUE(mentions(problems, "inside a Message record")) << describe(problems);
  } else {
    EXPECT_TRUE(mentions(problems, "inside a Chunk record (chunk at offset " + std::to_string(c.chunk_start_offset)))
        << describe(problems);
  }
  // All of chunk 0 plus part of chunk 1, unchanged and in order.
  size_t complete = 0;
  for (auto& s : samples)
    if (s.header.log_time <= chunks[0].message_end_time) ++complete;
  EXPECT_GT(read.size(), complete + 100) << describe(problems);
  for (size_t i = 0; i < read.size(); ++i) EXPECT_TRUE(same(read[i], samples[i])) << i;
}

TEST_P(DamagedFile, TruncatedAnywhereNeverReturnsGarbage) {
  for (uint64_t cut = 8; cut < original_.size(); cut += original_.size() / 97 + 1) {
    auto bytes = original_;
    bytes.resize(cut);
    std::vector<mcap::Problem> problems;
    auto read = read_damaged(bytes, mcap::ReadMode::automatic, problems);
    EXPECT_FALSE(problems.empty()) << "cut at " << cut;
    ASSERT_LE(read.size(), samples_.size());
    for (size_t i = 0; i < read.size(); ++i) ASSERT_TRUE(same(read[i], samples_[i])) << "cut at " << cut;
  }
}

TEST_P(DamagedFile, BitFlipInAChunkSkipsOnlyThatChunk) {
  for (auto mode : {mcap::ReadMode::automatic, mcap::ReadMode::linear}) {
    const auto& c = chunks_[1];
    auto bytes = original_;
    bytes[c.chunk_start_offset + c.chunk_length / 2] ^= 0x10;
    std::vector<mcap::Problem> problems;
    auto read = read_damaged(bytes, mode, problems);
    ASSERT_FALSE(problems.empty());
    EXPECT_EQ(problems.front().offset, c.chunk_start_offset) << describe(problems);
    EXPECT_TRUE(problems.front().what.starts_with("chunk at offset " + std::to_string(c.chunk_start_offset)))
        << describe(problems);
    size_t in_chunk = 0;
    for (auto& s : samples_)
      if (s.header.log_time >= c.message_start_time && s.header.log_time <= c.message_end_time) ++in_chunk;
    EXPECT_EQ(read.size(), samples_.size() - in_chunk);
    for (auto& s : read) EXPECT_TRUE(is_original(samples_, s));
  }
}

TEST_P(DamagedFile, DamagedChunkLengthIsSkippedByResynchronising) {
  const auto& c = chunks_[2];
  auto bytes = original_;
  bytes[c.chunk_start_offset + 1 + 6] ^= 0x40;  // a huge length
  std::vector<mcap::Problem> problems;
  auto read = read_damaged(bytes, mcap::ReadMode::linear, problems);
  EXPECT_TRUE(mentions(problems, "record at offset " + std::to_string(c.chunk_start_offset) + " is damaged"))
      << describe(problems);
  EXPECT_TRUE(mentions(problems, "skipped")) << describe(problems);
  EXPECT_EQ(problems.front().offset, c.chunk_start_offset) << describe(problems);
  size_t in_chunk = 0;
  for (auto& s : samples_)
    if (s.header.log_time >= c.message_start_time && s.header.log_time <= c.message_end_time) ++in_chunk;
  EXPECT_EQ(read.size(), samples_.size() - in_chunk);
  for (auto& s : read) EXPECT_TRUE(is_original(samples_, s));
}

TEST_P(DamagedFile, DamagedSummaryFallsBackToALinearScan) {
  auto bytes = original_;
  bytes[chunks_.back().chunk_start_offset + chunks_.back().chunk_length + chunks_.back().message_index_length + 30] ^=
      0x01;  // in the summary section
  std::vector<mcap::Problem> problems;
  write_bytes(damaged_, bytes);
  mcap::Reader reader(damaged_);
  EXPECT_FALSE(reader.indexed());
  expect_equal(samples_, read_all(reader));
  EXPECT_TRUE(mentions(reader.problems(), ": CRC mismatch")) << describe(reader.problems());
}

// Every single-bit flip anywhere: the linear scan (a full check) notices it, and the
// automatic reader never returns a message that differs from what was written.
TEST_P(DamagedFile, RandomBitFlipsAreDetected) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<size_t> byte(0, original_.size() - 1);
  for (int trial = 0; trial < 150; ++trial) {
    size_t at = byte(rng);
    auto bytes = original_;
    bytes[at] ^= static_cast<uint8_t>(1u << (rng() % 8));
    write_bytes(damaged_, bytes);
    if (at < sizeof mcap::kMagic) {
      EXPECT_THROW(mcap::Reader{damaged_}, mcap::McapError);
      continue;
    }
    {
      mcap::Reader reader(damaged_, mcap::ReadMode::automatic);
      for (auto& s : read_all(reader)) ASSERT_TRUE(is_original(samples_, s)) << "flip at " << at;
    }
    mcap::Reader linear(damaged_, mcap::ReadMode::linear);
    auto read = read_all(linear);
    EXPECT_FALSE(linear.problems().empty()) << "flip at " << at << " went unnoticed";
    if (!mentions(linear.problems(), "data section CRC mismatch")) {
      for (auto& s : read) ASSERT_TRUE(is_original(samples_, s)) << "flip at " << at;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Compressions, DamagedFile,
                         ::testing::Values(mcap::Compression::none, mcap::Compression::zstd, mcap::Compression::lz4),
                         [](const auto& info) { return std::string(mcap::to_string(info.param)); });

TEST(McapCompression, ParsesCommandLineNames) {
  EXPECT_EQ(mcap::parse_compression("zstd"), mcap::Compression::zstd);
  EXPECT_EQ(mcap::parse_compression("lz4"), mcap::Compression::lz4);
  EXPECT_EQ(mcap::parse_compression("none"), mcap::Compression::none);
  EXPECT_FALSE(mcap::parse_compression("gzip"));
  EXPECT_EQ(mcap::file_name(mcap::Compression::none), "");
}
