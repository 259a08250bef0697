#pragma once
// Helpers of the record/play tests: where recordings go, the expectations file that
// validate.mjs checks a recording against, and small DDS utilities.

#include <humanav/dds/raw.hpp>
#include <humanav/mcap/reader.hpp>
#include <humanav/msg/message.hpp>
#include <humanav/msg/types.hpp>

#include <zlib.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <unistd.h>

namespace humanav::mcap_test {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

/// Where tests leave recordings for validate.mjs ($HUMANAV_MCAP_TEST_OUT, set by ctest), or a
/// temporary directory.
inline fs::path output_dir() {
  const char* dir = std::getenv("HUMANAV_MCAP_TEST_OUT");
  fs::path path = dir ? fs::path(dir) : fs::temp_directory_path() / ("humanav-mcap-test-" + std::to_string(getpid()));
  fs::create_directories(path);
  return path;
}

/// A recording path in output_dir(), with any file of a previous run removed.
inline fs::path fresh_recording(const std::string& name) {
  auto path = output_dir() / (name + ".mcap");
  fs::remove(path);
  fs::remove(output_dir() / (name + ".expect.json"));
  return path;
}

/// A temporary directory for files no other test needs (damaged copies, ...), removed at the end.
class ScratchDir {
 public:
  ScratchDir()
      : path_(fs::temp_directory_path() /
              ("humanav-mcap-scratch-" + std::to_string(getpid()) + "-" + std::to_string(counter_++))) {
    fs::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  fs::path file(const std::string& name) const { return path_ / name; }

 private:
  static inline int counter_ = 0;
  fs::path path_;
};

inline std::string json_string(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
      continue;
    }
    out += c;
  }
  return out + "\"";
}

/// Field path -> JSON literal of its expected decoded value.
using Fields = std::vector<std::pair<std::string, std::string>>;

inline std::string json_number(uint64_t v) { return std::to_string(v); }
/// int64 values decode as BigInt: compared as strings.
inline std::string json_int64(int64_t v) { return json_string(std::to_string(v)); }

struct TopicExpectation {
  std::string schema;
  std::string qos_profile;
  size_t count = 0;
  std::vector<Fields> messages;        // in log time order; may cover only the first ones
  std::vector<int64_t> publish_times;  // idem
};

/// What validate.mjs must find in <recording>.expect.json.
struct Expectations {
  size_t message_count = 0;
  std::string compression;  // "zstd", "lz4", "" (chunks may also be stored plain)
  std::map<std::string, TopicExpectation> topics;

  void write_next_to(const fs::path& recording) const {
    auto path = recording;
    path.replace_extension(".expect.json");
    std::ofstream out(path);
    out << "{\n  \"message_count\": " << message_count << ",\n  \"compression\": " << json_string(compression)
        << ",\n  \"topics\": {";
    const char* topic_sep = "\n";
    for (auto& [topic, t] : topics) {
      out << topic_sep << "    " << json_string(topic) << ": {\"schema\": " << json_string(t.schema)
          << ", \"qos_profile\": " << json_string(t.qos_profile) << ", \"count\": " << t.count
          << ",\n      \"messages\": [";
      for (size_t i = 0; i < t.messages.size(); ++i) {
        out << (i ? ",\n        {" : "\n        {");
        for (size_t k = 0; k < t.messages[i].size(); ++k)
          out << (k ? ", " : "") << json_string(t.messages[i][k].first) << ": " << t.messages[i][k].second;
        out << "}";
      }
      out << "],\n      \"publish_times\": [";
      for (size_t i = 0; i < t.publish_times.size(); ++i) out << (i ? ", " : "") << json_int64(t.publish_times[i]);
      out << "]}";
      topic_sep = ",\n";
    }
    out << "\n  }\n}\n";
  }
};

inline uint32_t crc32_of(std::span<const uint8_t> bytes) {
  return static_cast<uint32_t>(::crc32_z(0, bytes.data(), bytes.size()));
}

/// The decoded fields validate.mjs checks for an image.
inline Fields image_fields(const humanav_msg_Image& image, bool with_data_crc) {
  Fields f{{"header.seq", json_number(image.header.seq)},
           {"header.stamp_ns", json_int64(image.header.stamp_ns)},
           {"header.frame_id", json_string(msg::view(image.header.frame_id))},
           {"width", json_number(image.width)},
           {"height", json_number(image.height)},
           {"encoding", json_string(msg::view(image.encoding))},
           {"step", json_number(image.step)},
           {"data.length", json_number(image.data._length)}};
  if (with_data_crc) f.emplace_back("data.crc32", json_number(crc32_of({image.data._buffer, image.data._length})));
  return f;
}

/// Takes from `readers` until each has `counts[i]` samples or `timeout` passes.
inline std::vector<std::vector<dds::RawSample>> take_until(std::vector<std::unique_ptr<dds::RawReader>>& readers,
                                                           const std::vector<size_t>& counts,
                                                           std::chrono::milliseconds timeout) {
  std::vector<std::vector<dds::RawSample>> out(readers.size());
  auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    bool complete = true;
    for (size_t i = 0; i < readers.size(); ++i) {
      readers[i]->take(out[i]);
      if (out[i].size() < counts[i]) complete = false;
    }
    if (complete || std::chrono::steady_clock::now() > deadline) return out;
    std::this_thread::sleep_for(5ms);
  }
}

/// Every message of a recording, per topic, in the reader's order.
struct RecordedMessage {
  mcap::MessageHeader header;
  std::vector<uint8_t> data;
};
inline std::map<std::string, std::vector<RecordedMessage>> read_recording(mcap::Reader& reader) {
  std::map<std::string, std::vector<RecordedMessage>> out;
  reader.summary();
  while (auto m = reader.next()) {
    const auto* channel = reader.channel(m->header.channel_id);
    out[channel ? channel->topic : "?"].push_back(
        RecordedMessage{m->header, std::vector<uint8_t>(m->data.begin(), m->data.end())});
  }
  return out;
}

inline std::string problems_text(const mcap::Reader& reader) {
  std::string s;
  for (auto& p : reader.problems()) s += p.what + "\n";
  return s;
}

}  // namespace humanav::mcap_test

namespace humanav::mcap_test {

/// Takes from a set of readers on a background thread every 2 ms, so receive times reflect
/// arrival (for timing checks of the player).
class Collector {
 public:
  explicit Collector(std::vector<std::unique_ptr<dds::RawReader>>& readers)
      : readers_(readers), samples_(readers.size()), thread_([this] { run(); }) {}
  ~Collector() { finish(); }

  /// Stops collecting (after a last take) and returns the samples per reader.
  std::vector<std::vector<dds::RawSample>> finish() {
    if (thread_.joinable()) {
      stop_ = true;
      thread_.join();
      for (size_t i = 0; i < readers_.size(); ++i) readers_[i]->take(samples_[i]);
    }
    return samples_;
  }

 private:
  void run() {
    while (!stop_) {
      for (size_t i = 0; i < readers_.size(); ++i) readers_[i]->take(samples_[i]);
      std::this_thread::sleep_for(2ms);
    }
  }

  std::vector<std::unique_ptr<dds::RawReader>>& readers_;
  std::vector<std::vector<dds::RawSample>> samples_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace humanav::mcap_test
