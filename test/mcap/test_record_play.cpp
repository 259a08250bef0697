// humanav_record and humanav_play end to end, as separate processes on an isolated domain:
// known samples are published, recorded by three recorders (zstd, lz4, none), checked in the
// files, played into fresh readers and compared byte for byte; damaged files are played as far
// as readable; bad options are refused. The recordings are left for validate.mjs.
#include "mcap_test_support.hpp"

#include <humanav/contract/harness.hpp>
#include <humanav/mcap/writer.hpp>
#include <humanav/msg/cdr_header.hpp>
#include <humanav/record/recorder.hpp>
#include <humanav/test_pattern/test_pattern.hpp>
#include <humanav/topics.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <csignal>
#include <iostream>

namespace contract = humanav::contract;
namespace dds = humanav::dds;
namespace mcap = humanav::mcap;
namespace msg = humanav::msg;
namespace record = humanav::record;
namespace topics = humanav::topics;
using namespace humanav::mcap_test;
using Clock = std::chrono::steady_clock;

namespace {

std::unique_ptr<contract::ComponentUnderTest> run_tool(const std::string& tool, int domain,
                                                       std::vector<std::string> args) {
  return std::make_unique<contract::ComponentUnderTest>(tool, domain, "", std::move(args));
}

/// Readers like the recorder's (nothing dropped) on `names`, in the test's participant.
std::vector<std::unique_ptr<dds::RawReader>> raw_readers(dds::Participant& participant,
                                                         const std::vector<std::string>& names) {
  std::vector<std::unique_ptr<dds::RawReader>> readers;
  for (auto& name : names) {
    const auto* info = topics::find(name);
    readers.push_back(std::make_unique<dds::RawReader>(participant, *info, record::recording_qos(info->qos)));
  }
  return readers;
}

double ms_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

// Sends `sig` and waits for the tool to finish; returns how long that took.
double stop_with(contract::ComponentUnderTest& tool, int sig) {
  auto t = Clock::now();
  tool.send(sig);
  auto status = tool.wait_exit(10s);
  double ms = ms_between(t, Clock::now());
  EXPECT_TRUE(status && status->success()) << (status ? status->describe() : "still running") << "\n"
                                           << tool.output_text();
  return ms;
}

const std::vector<std::string> kTopics = {"demo/test_pattern_reliable", "control/walk", "robot/calibration",
                                          "joints/state"};
constexpr size_t kFrames = 30;
constexpr size_t kJointEvery = 3;

struct Published {
  std::vector<size_t> counts;                        // per kTopics entry
  std::map<std::string, TopicExpectation> expected;  // for validate.mjs
};

// Publishes the known samples: one latched calibration (before any recorder exists), then
// 30 Hz images with a walk command each and a joint state every third frame.
class Publisher {
 public:
  explicit Publisher(contract::Bus& bus)
      : images(bus.writer(topics::demo_test_pattern_reliable)),
        walks(bus.writer(topics::control_walk)),
        calibrations(bus.writer(topics::robot_calibration)),
        joints(bus.writer(topics::joints_state)) {}

  void publish_calibration() {
    msg::Owned<humanav_msg_Calibration> c;
    c->header.seq = 7;
    c->header.stamp_ns = base_ns;
    msg::assign(c->header.frame_id, "Head");
    msg::assign(c->robot_model, "nao_v6");
    msg::assign(c->camera, "CameraTop");
    c->rmse_px = 0.42;
    c->num_observations = 123;
    calibrations.write(*c, base_ns);
    auto& e = result.expected["robot/calibration"];
    e.messages.push_back({{"header.seq", "7"},
                          {"robot_model", json_string("nao_v6")},
                          {"camera", json_string("CameraTop")},
                          {"rmse_px", "0.42"},
                          {"num_observations", "123"}});
    e.publish_times.push_back(base_ns);
  }

  bool wait_for_readers(uint32_t n) {
    return images.wait_for_readers(n, 10s) && walks.wait_for_readers(n, 10s) && calibrations.wait_for_readers(n, 10s) &&
           joints.wait_for_readers(n, 10s);
  }

  void publish_stream() {
    msg::Owned<humanav_msg_Image> image;
    msg::Owned<humanav_msg_WalkCommand> walk;
    msg::Owned<humanav_msg_JointState> joint;
    msg::assign(image->header.frame_id, "CameraTop_optical");
    msg::assign(walk->header.frame_id, "base");
    auto names = msg::resize(joint->name, 2);
    msg::assign(names[0], "HeadYaw");
    msg::assign(names[1], "HeadPitch");
    auto start = Clock::now();
    for (size_t k = 0; k < kFrames; ++k) {
      std::this_thread::sleep_until(start + k * std::chrono::microseconds(33'333));
      int64_t ts = base_ns + 1'000'000'000 + static_cast<int64_t>(k) * 33'333'333;
      humanav::test_pattern::render(*image, 640, 480, k);
      image->header.seq = static_cast<uint32_t>(k);
      image->header.stamp_ns = ts;
      images.write(*image, ts);
      add("demo/test_pattern_reliable", image_fields(*image, k % 5 == 0), ts);

      walk->header.seq = static_cast<uint32_t>(k);
      walk->header.stamp_ns = ts;
      walk->id = static_cast<uint32_t>(100 + k);
      walk->vx = 0.25 * static_cast<double>(k);
      walks.write(*walk, ts);
      add("control/walk",
          {{"header.seq", json_number(k)},
           {"id", json_number(100 + k)},
           {"vx", std::to_string(0.25 * static_cast<double>(k))}},
          ts);

      if (k % kJointEvery == 0) {
        joint->header.seq = static_cast<uint32_t>(k / kJointEvery);
        double p[2] = {0.125 * static_cast<double>(k), -0.5};
        msg::assign(joint->position, std::span<const double>(p, 2));
        joints.write(*joint, ts);
        add("joints/state",
            {{"header.seq", json_number(k / kJointEvery)},
             {"name.0", json_string("HeadYaw")},
             {"name.1", json_string("HeadPitch")},
             {"position.length", "2"}},
            ts);
      }
    }
  }

  const int64_t base_ns = dds_time();
  Published result;

 private:
  void add(const std::string& topic, Fields fields, int64_t ts) {
    result.expected[topic].messages.push_back(std::move(fields));
    result.expected[topic].publish_times.push_back(ts);
  }

  dds::Writer<humanav_msg_Image> images;
  dds::Writer<humanav_msg_WalkCommand> walks;
  dds::Writer<humanav_msg_Calibration> calibrations;
  dds::Writer<humanav_msg_JointState> joints;
};

// The file holds exactly what the witness readers got, with the metadata humanav writes.
void check_recording(const fs::path& path, const std::vector<std::vector<dds::RawSample>>& originals,
                     const std::string& compression) {
  SCOPED_TRACE(path.string());
  mcap::Reader reader(path);
  ASSERT_TRUE(reader.indexed()) << problems_text(reader);
  auto recorded = read_recording(reader);
  EXPECT_TRUE(reader.problems().empty()) << problems_text(reader);
  EXPECT_EQ(reader.header().library, "humanav_record");
  EXPECT_EQ(reader.summary().channels.size(), kTopics.size()) << "channels only for topics with messages";
  for (auto& c : reader.summary().chunk_indexes) EXPECT_TRUE(c.compression == compression || c.compression.empty());
  for (size_t t = 0; t < kTopics.size(); ++t) {
    const auto* info = topics::find(kTopics[t]);
    auto& messages = recorded[kTopics[t]];
    ASSERT_EQ(messages.size(), originals[t].size()) << kTopics[t];
    for (size_t i = 0; i < messages.size(); ++i) {
      EXPECT_EQ(messages[i].data, originals[t][i].cdr) << kTopics[t] << " #" << i;
      EXPECT_EQ(messages[i].header.publish_time, static_cast<uint64_t>(originals[t][i].source_timestamp_ns));
      EXPECT_EQ(messages[i].header.sequence, i);
      if (i > 0) {
        EXPECT_GE(messages[i].header.log_time, messages[i - 1].header.log_time);
      }
    }
    const auto* channel = reader.channel(messages.front().header.channel_id);
    EXPECT_EQ(channel->message_encoding, "cdr");
    EXPECT_EQ(channel->metadata.at("qos_profile"), msg::to_string(info->qos));
    const auto* schema = reader.schema(channel->schema_id);
    EXPECT_EQ(schema->name, info->type_name);
    EXPECT_EQ(schema->encoding, "omgidl");
    EXPECT_EQ(std::string(schema->data.begin(), schema->data.end()), info->type->schema);
  }
}

void write_expectations(const fs::path& path, const Published& published, const std::string& compression) {
  Expectations e;
  e.compression = compression;
  for (size_t t = 0; t < kTopics.size(); ++t) {
    auto expected = published.expected.at(kTopics[t]);
    const auto* info = topics::find(kTopics[t]);
    expected.schema = std::string(info->type_name);
    expected.qos_profile = std::string(msg::to_string(info->qos));
    expected.count = published.counts[t];
    e.message_count += published.counts[t];
    e.topics[kTopics[t]] = expected;
  }
  e.write_next_to(path);
}

// Plays `path` into fresh readers on a new domain; returns what they received.
std::vector<std::vector<dds::RawSample>> play(const fs::path& path, const std::vector<std::string>& names,
                                              std::vector<std::string> extra_args, std::string* output = nullptr) {
  int domain = contract::unique_domain();
  contract::Bus bus(domain);
  auto readers = raw_readers(bus.participant(), names);
  Collector collector(readers);
  std::vector<std::string> args = {path.string(), "--wait-for-readers", "1", "--no-progress"};
  args.insert(args.end(), extra_args.begin(), extra_args.end());
  auto player = run_tool("humanav_play", domain, args);
  auto status = player->wait_exit(60s);
  EXPECT_TRUE(status && status->success()) << (status ? status->describe() : "still running") << "\n"
                                           << player->output_text();
  std::this_thread::sleep_for(200ms);  // the last samples in flight
  if (output) *output = player->output_text();
  return collector.finish();
}

}  // namespace

TEST(RecordPlay, RecordThenPlayReproducesTheBytesAndTheTiming) {
  int domain = contract::unique_domain();
  contract::Bus bus(domain);
  Publisher publisher(bus);
  publisher.publish_calibration();  // latched: the recorders join later

  auto witness = raw_readers(bus.participant(), kTopics);
  auto zstd_file = fresh_recording("record_play_zstd");
  auto lz4_file = fresh_recording("record_play_lz4");
  auto none_file = fresh_recording("record_play_none");
  // Three ways to name the topics: two --topics lists, a glob, and the default (every topic).
  auto zstd = run_tool("humanav_record", domain,
                       {"-o", zstd_file.string(), "--no-progress", "--topics",
                        "demo/test_pattern_reliable,control/walk", "--topics", "robot/calibration,joints/state"});
  auto lz4 = run_tool("humanav_record", domain,
                      {"-o", lz4_file.string(), "--no-progress", "--compression", "lz4", "--topics",
                       "demo/test_pattern_reliable,control/*,robot/*,joints/state"});
  auto none = run_tool("humanav_record", domain, {"-o", none_file.string(), "--compression", "none"});
  for (auto* r : {zstd.get(), lz4.get(), none.get()})
    ASSERT_TRUE(r->wait_for_log("recording \\d+ topics", 15s)) << r->output_text();
  ASSERT_TRUE(publisher.wait_for_readers(4)) << "3 recorders and the witness";
  std::this_thread::sleep_for(1s);  // the recorders' readers also see our writers

  publisher.publish_stream();
  std::this_thread::sleep_for(1500ms);
  EXPECT_TRUE(none->wait_for_log("recording 1\\.\\d s: \\d+ msgs", 1s)) << "progress line\n" << none->output_text();
  double stop_zstd_ms = stop_with(*zstd, SIGINT);
  double stop_lz4_ms = stop_with(*lz4, SIGTERM);
  double stop_none_ms = stop_with(*none, SIGINT);
  std::cout << "[ measured ] recorder exit after signal: zstd " << stop_zstd_ms << " ms, lz4 " << stop_lz4_ms
            << " ms, none " << stop_none_ms << " ms\n";
  for (double ms : {stop_zstd_ms, stop_lz4_ms, stop_none_ms}) EXPECT_LT(ms, 1000.0) << "finish within 1 s";

  auto originals = take_until(witness, {kFrames, kFrames, 1, kFrames / kJointEvery}, 5s);
  Published& published = publisher.result;
  for (auto& o : originals) published.counts.push_back(o.size());
  ASSERT_EQ(published.counts, (std::vector<size_t>{kFrames, kFrames, 1, kFrames / kJointEvery}));

  check_recording(zstd_file, originals, "zstd");
  check_recording(lz4_file, originals, "lz4");
  check_recording(none_file, originals, "");
  write_expectations(zstd_file, published, "zstd");
  write_expectations(lz4_file, published, "lz4");
  write_expectations(none_file, published, "");
  std::cout << "[ measured ] file sizes: zstd " << fs::file_size(zstd_file) << " B, lz4 " << fs::file_size(lz4_file)
            << " B, none " << fs::file_size(none_file) << " B for " << kFrames << " 640x480 rgb8 images\n";

  // Play the zstd recording into fresh readers: same bytes, same source timestamps, and
  // each message about as far from the first as it was when recorded.
  mcap::Reader reader(zstd_file);
  auto recorded = read_recording(reader);
  auto played = play(zstd_file, kTopics, {});
  uint64_t first_log_time = reader.summary().statistics.message_start_time;
  int64_t first_receive = INT64_MAX;
  for (auto& samples : played)
    for (auto& s : samples) first_receive = std::min(first_receive, s.receive_time_ns);
  std::vector<double> lateness_ms;  // played offset minus recorded offset, per message
  for (size_t t = 0; t < kTopics.size(); ++t) {
    auto& rec = recorded[kTopics[t]];
    ASSERT_EQ(played[t].size(), rec.size()) << kTopics[t];
    for (size_t i = 0; i < rec.size(); ++i) {
      EXPECT_EQ(played[t][i].cdr, rec[i].data) << kTopics[t] << " #" << i;
      EXPECT_EQ(played[t][i].source_timestamp_ns, originals[t][i].source_timestamp_ns);
      double recorded_ms = static_cast<double>(rec[i].header.log_time - first_log_time) / 1e6;
      double played_ms = static_cast<double>(played[t][i].receive_time_ns - first_receive) / 1e6;
      lateness_ms.push_back(played_ms - recorded_ms);
    }
  }
  // Timing relative to the typical lateness, so a late first sample does not shift everything.
  std::sort(lateness_ms.begin(), lateness_ms.end());
  double median = lateness_ms[lateness_ms.size() / 2];
  double worst_ms = std::max(median - lateness_ms.front(), lateness_ms.back() - median);
  std::cout << "[ measured ] playback timing: median lateness " << median << " ms, worst deviation " << worst_ms
            << " ms over " << lateness_ms.size() << " messages\n";
  EXPECT_LT(worst_ms, 150.0) << "messages played at their recorded offsets";
}

TEST(RecordPlay, EveryTopicTypeIsRecordedWithASchemaFoxgloveParses) {
  // One zero-initialised sample of every topic, serialized by Cyclone and written by the
  // library as the recorder does; validate.mjs parses each schema and decodes each message.
  dds::Participant participant(contract::unique_domain(), contract::loopback_config());
  auto qos = dds::Qos().reliable().keep_all();
  auto path = fresh_recording("every_topic_type");
  Expectations expect;
  expect.compression = "zstd";
  {
    mcap::Writer writer(path, mcap::WriterOptions{.compression = mcap::Compression::zstd,
                                                  .chunk_size = 4 << 20,
                                                  .compression_level = 0,
                                                  .profile = "",
                                                  .library = "humanav_record"});
    uint32_t seq = 0;
    for (const auto& topic : topics::all()) {
      dds::RawReader reader(participant, topic, qos);
      dds::Entity topic_entity(dds::create_topic(participant, topic.name, topic.type->descriptor));
      dds::Entity dds_writer(
          dds::check(dds_create_writer(participant.handle(), topic_entity.handle(), qos.get(), nullptr), "writer"));
      void* sample = dds_alloc(topic.type->descriptor->m_size);
      std::string short_name(topic.type_name.substr(topic.type_name.rfind(':') + 1));
      bool has_header =
          std::string(topic.type->schema).find("struct " + short_name + " {\n  Header header;") != std::string::npos;
      if (has_header) {
        auto* header = static_cast<humanav_msg_Header*>(sample);
        header->seq = seq;
        header->frame_id = dds_string_dup(std::string(topic.name).c_str());
      }
      dds::check(dds_write(dds_writer.handle(), sample), "write");
      dds_sample_free(sample, topic.type->descriptor, DDS_FREE_ALL);
      std::vector<dds::RawSample> taken;
      for (int i = 0; i < 500 && taken.empty(); ++i) {
        reader.take(taken);
        std::this_thread::sleep_for(1ms);
      }
      ASSERT_EQ(taken.size(), 1u) << topic.name;
      auto schema = writer.add_schema(topic.type_name, "omgidl", topic.type->schema);
      auto channel =
          writer.add_channel(schema, topic.name, "cdr", {{"qos_profile", std::string(msg::to_string(topic.qos))}});
      writer.write({channel, 0, static_cast<uint64_t>(taken[0].receive_time_ns),
                    static_cast<uint64_t>(taken[0].source_timestamp_ns)},
                   taken[0].cdr);
      auto& e = expect.topics[std::string(topic.name)];
      e.schema = std::string(topic.type_name);
      e.qos_profile = std::string(msg::to_string(topic.qos));
      e.count = 1;
      if (has_header) {
        auto parsed = msg::parse_cdr_header(taken[0].cdr);
        ASSERT_TRUE(parsed) << topic.name;
        EXPECT_EQ(parsed->seq, seq);
        e.messages.push_back({{"header.seq", json_number(seq)}, {"header.frame_id", json_string(topic.name)}});
      }
      ++seq;
      ++expect.message_count;
    }
  }
  expect.write_next_to(path);
  mcap::Reader reader(path);
  EXPECT_EQ(reader.summary().statistics.message_count, topics::all().size());
  EXPECT_EQ(reader.summary().channels.size(), topics::all().size());
}

namespace {

// A recording of 40 real 320x240 images in uncompressed 256 KiB chunks, made with the library.
struct SmallRecording {
  fs::path path;
  std::vector<std::vector<uint8_t>> cdr;  // in log time order
  std::vector<mcap::ChunkIndex> chunks;
};

SmallRecording make_small_recording(const ScratchDir& dir) {
  SmallRecording r;
  r.path = dir.file("small.mcap");
  int domain = contract::unique_domain();
  contract::Bus bus(domain);
  auto witness = raw_readers(bus.participant(), {"demo/test_pattern_reliable"});
  auto writer = bus.writer(topics::demo_test_pattern_reliable);
  msg::Owned<humanav_msg_Image> image;
  for (uint32_t k = 0; k < 40; ++k) {
    humanav::test_pattern::render(*image, 320, 240, k);
    image->header.seq = k;
    writer.write(*image);
  }
  auto taken = take_until(witness, {40}, 5s);
  {
    mcap::Writer out(r.path, mcap::WriterOptions{.compression = mcap::Compression::none,
                                                 .chunk_size = 256 << 10,
                                                 .compression_level = 0,
                                                 .profile = "",
                                                 .library = "test"});
    const auto* info = topics::find("demo/test_pattern_reliable");
    auto channel = out.add_channel(out.add_schema(info->type_name, "omgidl", info->type->schema), info->name, "cdr");
    uint64_t t0 = static_cast<uint64_t>(dds_time());
    for (uint32_t k = 0; k < taken[0].size(); ++k) {
      out.write({channel, k, t0 + k * 25'000'000ull, static_cast<uint64_t>(taken[0][k].source_timestamp_ns)},
                taken[0][k].cdr);
      r.cdr.push_back(taken[0][k].cdr);
    }
  }
  mcap::Reader reader(r.path);
  r.chunks = reader.summary().chunk_indexes;
  return r;
}

std::vector<uint8_t> file_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), {});
}

void save(const fs::path& path, const std::vector<uint8_t>& bytes) {
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

}  // namespace

TEST(RecordPlay, PlayerReportsWhereATruncatedFileEndsAndPlaysTheRest) {
  ScratchDir dir;
  auto recording = make_small_recording(dir);
  ASSERT_EQ(recording.cdr.size(), 40u);
  auto bytes = file_bytes(recording.path);
  uint64_t cut = bytes.size() * 6 / 10;
  bytes.resize(cut);
  auto damaged = dir.file("truncated.mcap");
  save(damaged, bytes);

  mcap::Reader reader(damaged);
  auto readable = read_recording(reader)["demo/test_pattern_reliable"];
  ASSERT_GT(readable.size(), 10u);
  ASSERT_LT(readable.size(), 40u);

  std::string output;
  auto played = play(damaged, {"demo/test_pattern_reliable"}, {"--rate", "4"}, &output);
  EXPECT_NE(output.find("file truncated at offset " + std::to_string(cut)), std::string::npos) << output;
  ASSERT_EQ(played[0].size(), readable.size()) << output;
  for (size_t i = 0; i < readable.size(); ++i) EXPECT_EQ(played[0][i].cdr, recording.cdr[i]) << i;
  std::cout << "[ measured ] truncated at " << cut << " of " << fs::file_size(recording.path) << " B: played "
            << played[0].size() << " of 40 images\n";
}

TEST(RecordPlay, PlayerSkipsAChunkWithABadCrcAndPlaysTheOthers) {
  ScratchDir dir;
  auto recording = make_small_recording(dir);
  ASSERT_GE(recording.chunks.size(), 5u);
  const auto& bad = recording.chunks[2];
  auto bytes = file_bytes(recording.path);
  bytes[bad.chunk_start_offset + bad.chunk_length / 2] ^= 0x01;
  auto damaged = dir.file("bitflip.mcap");
  save(damaged, bytes);

  size_t in_bad_chunk = 0;
  mcap::Reader intact(recording.path);
  while (auto m = intact.next())
    if (m->header.log_time >= bad.message_start_time && m->header.log_time <= bad.message_end_time) ++in_bad_chunk;
  ASSERT_GT(in_bad_chunk, 0u);

  std::string output;
  auto played = play(damaged, {"demo/test_pattern_reliable"}, {"--rate", "4"}, &output);
  EXPECT_NE(output.find("chunk at offset " + std::to_string(bad.chunk_start_offset) + ": CRC mismatch"),
            std::string::npos)
      << output;
  EXPECT_EQ(played[0].size(), 40u - in_bad_chunk) << output;
  for (auto& s : played[0])
    EXPECT_NE(std::find(recording.cdr.begin(), recording.cdr.end(), s.cdr), recording.cdr.end());
}

TEST(RecordPlay, ToolsRefuseBadOptionsWithAClearError) {
  int domain = contract::unique_domain();
  ScratchDir dir;
  auto existing = dir.file("existing.mcap");
  save(existing, {1, 2, 3});
  struct Case {
    std::string tool;
    std::vector<std::string> args;
    int exit_code;
    std::string message;
  };
  std::vector<Case> cases = {
      {"humanav_record", {"-o", "/tmp/x.mcap", "--topics", "no/such/topic"}, 2, "no topic 'no/such/topic'"},
      {"humanav_record", {"-o", "/tmp/x.mcap", "--all", "--topics", "imu"}, 2, "--all and --topics"},
      {"humanav_record", {"-o", "/tmp/x.mcap", "--compression", "gzip"}, 2, "gzip not in"},
      {"humanav_record", {"-o", existing.string()}, 2, "exists (use --force"},
      {"humanav_record", {"-o", "/no/such/dir/x.mcap", "--topics", "imu"}, 1, "cannot create /no/such/dir/x.mcap"},
      {"humanav_record", {"--topics", "imu"}, 2, "--output is required"},
      {"humanav_play", {"/no/such/file.mcap"}, 1, "cannot open /no/such/file.mcap"},
      {"humanav_play", {existing.string()}, 1, "is not an MCAP file"},
      {"humanav_play", {existing.string(), "--rate", "0"}, 2, "--rate"},
  };
  for (auto& c : cases) {
    auto tool = run_tool(c.tool, domain, c.args);
    auto status = tool->wait_exit(15s);
    ASSERT_TRUE(status) << c.tool << " still running";
    EXPECT_TRUE(status->exited && status->code == c.exit_code) << c.tool << ": " << status->describe() << "\n"
                                                               << tool->output_text();
    EXPECT_NE(tool->output_text().find(c.message), std::string::npos) << c.tool << ":\n" << tool->output_text();
  }
}

TEST(RecordPlay, PlayerRefusesTopicsTheRecordingDoesNotHave) {
  ScratchDir dir;
  auto recording = make_small_recording(dir);
  auto tool = run_tool("humanav_play", contract::unique_domain(), {recording.path.string(), "--topics", "imu"});
  auto status = tool->wait_exit(15s);
  ASSERT_TRUE(status);
  EXPECT_EQ(status->code, 2) << tool->output_text();
  EXPECT_NE(tool->output_text().find("the recording has no topic 'imu'"), std::string::npos) << tool->output_text();
}

TEST(RecordPlay, PlayerStartsAtAnOffsetLoopsAndStopsOnSigint) {
  ScratchDir dir;
  auto recording = make_small_recording(dir);  // 40 images, 25 ms apart
  // --start 0.5: the images logged 500 ms or more after the first one (#20 on).
  auto played = play(recording.path, {"demo/test_pattern_reliable"}, {"--start", "0.5", "--rate", "2"});
  ASSERT_EQ(played[0].size(), 20u);
  EXPECT_EQ(played[0].front().cdr, recording.cdr[20]);

  // --loop plays until stopped; SIGINT ends it promptly and cleanly.
  int domain = contract::unique_domain();
  contract::Bus bus(domain);
  auto readers = raw_readers(bus.participant(), {"demo/test_pattern_reliable"});
  Collector collector(readers);
  auto player =
      run_tool("humanav_play", domain, {recording.path.string(), "--loop", "--rate", "2", "--wait-for-readers", "1"});
  ASSERT_TRUE(player->wait_for_log("playing .* loop [3-9]", 10s)) << player->output_text();
  double stop_ms = stop_with(*player, SIGINT);
  auto looped = collector.finish();
  std::cout << "[ measured ] player exit after SIGINT: " << stop_ms << " ms, " << looped[0].size()
            << " images over 2+ loops\n";
  EXPECT_LT(stop_ms, 1000.0);
  EXPECT_GE(looped[0].size(), 80u);
  for (size_t i = 0; i < looped[0].size(); ++i) EXPECT_EQ(looped[0][i].cdr, recording.cdr[i % 40]) << i;
}
