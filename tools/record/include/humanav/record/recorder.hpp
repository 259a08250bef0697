#pragma once
// The recorder behind humanav_record: one raw reader per topic, a take thread that moves
// samples from DDS into a queue the moment they arrive, and a writer thread that compresses
// and writes them to MCAP, so that a slow disk or compression never delays taking (a
// reliable writer would otherwise block, a best-effort one would overwrite samples).
//
//   record::Recorder recorder(participant, options);   // opens the file, subscribes
//   recorder.start();
//   ... print recorder.statistics() now and then ...
//   recorder.stop();                                    // drains, writes summary and footer

#include <humanav/dds/participant.hpp>
#include <humanav/dds/qos.hpp>
#include <humanav/dds/raw.hpp>
#include <humanav/dds/wait_loop.hpp>
#include <humanav/mcap/writer.hpp>
#include <humanav/msg/type_support.hpp>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

namespace humanav::record {

/// Reader QoS of the recorder for a topic profile: the profile's reliability and durability
/// (so it matches the topic's writers) with a deeper history, so the recorder does not drop
/// what it is offered: sensor keep last 64, command and latched keep all.
dds::Qos recording_qos(msg::QosProfile profile);

struct RecorderOptions {
  std::filesystem::path output;
  std::vector<const msg::TopicInfo*> topics;
  mcap::Compression compression = mcap::Compression::zstd;
  uint64_t chunk_size = 4 * 1024 * 1024;
  /// A chunk open this long is written out, so low-rate topics reach the disk too.
  std::chrono::milliseconds max_chunk_age{1000};
  /// Taken samples waiting for the writer beyond this are dropped (and counted) rather than
  /// exhausting memory when the disk cannot keep up.
  uint64_t max_queue_bytes = uint64_t{1} << 30;
};

struct TopicStatistics {
  std::string_view topic;
  uint64_t messages = 0;  // taken from DDS
  uint64_t bytes = 0;
};

struct RecorderStatistics {
  std::vector<TopicStatistics> topics;  // in the order of RecorderOptions::topics
  uint64_t messages_taken = 0;
  uint64_t messages_written = 0;
  uint64_t messages_dropped = 0;  // queue full
  uint64_t queued_bytes = 0;
  uint64_t file_bytes = 0;  // written to disk so far
};

class SampleQueue;

class Recorder {
 public:
  /// Creates the output file and the readers. Throws mcap::McapError or dds::DdsError.
  Recorder(const dds::Participant& participant, RecorderOptions options);
  /// stop() if still running.
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  void start();
  /// Stops taking, writes what was taken and finishes the file. Idempotent.
  void stop();

  RecorderStatistics statistics() const;
  /// Why writing failed (disk full, ...); the recording stops taking when it does.
  std::optional<std::string> error() const;
  const RecorderOptions& options() const { return options_; }

 private:
  struct TopicState;
  void take_from(size_t topic_index);
  void write_loop();
  void write_sample(size_t topic_index, dds::RawSample& sample);
  void fail(const std::string& what);

  RecorderOptions options_;
  std::vector<std::unique_ptr<TopicState>> topics_;
  std::unique_ptr<SampleQueue> queue_;
  std::unique_ptr<mcap::Writer> writer_;  // used by the writer thread only once started
  dds::WaitLoop loop_;
  std::thread take_thread_;
  std::thread write_thread_;
  std::atomic<uint64_t> written_{0}, dropped_{0}, file_bytes_{0};
  mutable std::mutex error_mutex_;
  std::optional<std::string> error_;
  bool started_ = false;
  bool stopped_ = false;
};

/// One progress line from two statistics taken `interval_s` apart: elapsed time, messages,
/// file size, and the busiest topics with their rates.
std::string progress_line(const RecorderStatistics& now, const RecorderStatistics& before, double interval_s,
                          double elapsed_s);

}  // namespace humanav::record
