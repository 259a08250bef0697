#pragma once
// The player behind humanav_play: republishes the raw CDR of an MCAP recording on DDS with
// the recorded timing (log_time deltas divided by the rate), one writer per channel with the
// QoS profile that idl/topics.yaml gives its topic. A damaged recording is played as far as
// it is readable; every damage found is logged with its byte offset.
//
//   play::Player player(participant, options, log);   // opens the file, creates the writers
//   player.wait_for_readers();                        // when options.wait_for_readers > 0
//   player.run();                                     // until the end, or stop() from any thread

#include <humanav/dds/participant.hpp>
#include <humanav/dds/raw.hpp>
#include <humanav/mcap/reader.hpp>
#include <humanav/msg/type_support.hpp>

#include <spdlog/logger.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace humanav::play {

struct PlayerOptions {
  std::filesystem::path input;
  double rate = 1.0;  // 2: twice as fast
  bool loop = false;
  std::vector<std::string> topics;  // names or globs; empty: every channel
  double start_offset_s = 0;        // skip the first seconds of the recording
  uint32_t wait_for_readers = 0;    // before playing, until each writer has this many readers
  double delay_s = 0;               // pause before the first message (after the readers)
};

/// How one channel of the recording is played: on `topic`, or skipped for `skip_reason`.
struct ChannelPlan {
  uint16_t channel_id = 0;
  std::string topic;
  const msg::TopicInfo* info = nullptr;  // nullptr: skipped
  std::string skip_reason;
};

/// Decides for each channel of `summary` whether and how it is played: its topic must be in
/// topics.yaml (`find_topic`) with the recorded schema's type and a cdr encoding, and match
/// `topic_filter`. Throws std::invalid_argument for a filter entry that matches no channel.
std::vector<ChannelPlan> plan_channels(const mcap::Summary& summary, const std::vector<std::string>& topic_filter,
                                       const std::function<const msg::TopicInfo*(std::string_view)>& find_topic);

/// When a message is due: a message logged at t is published at
/// start + (t - first_log_time) / rate.
class PlaybackClock {
 public:
  using Clock = std::chrono::steady_clock;
  explicit PlaybackClock(double rate);
  void start(uint64_t first_log_time, Clock::time_point now);
  Clock::time_point due(uint64_t log_time) const;

 private:
  double rate_;
  uint64_t first_log_time_ = 0;
  Clock::time_point start_;
};

struct PlayerStatistics {
  uint64_t published = 0;
  uint64_t rejected = 0;  // bytes DDS would not take as the topic's CDR
  uint64_t skipped = 0;   // on channels that are not played
  double position_s = 0;  // recording time of the last published message, from its start
  double duration_s = 0;  // of the whole recording
  uint32_t loops_done = 0;
};

class Player {
 public:
  /// Opens the recording (scanning it when it has no usable summary) and creates a writer per
  /// played channel. Throws mcap::McapError, dds::DdsError or std::invalid_argument.
  Player(const dds::Participant& participant, PlayerOptions options, spdlog::logger& log);
  ~Player();

  /// Waits until every writer has options.wait_for_readers matched readers, then another 0.5 s
  /// so that the readers also match the writers (samples sent before that are lost to a
  /// volatile reader). False when stopped meanwhile.
  bool wait_for_readers();
  /// Plays until the end (every loop when options.loop) or stop().
  void run();
  /// Ends run() and wait_for_readers() soon; callable from any thread (a signal handler thread).
  void stop();

  PlayerStatistics statistics() const;
  const std::vector<ChannelPlan>& plan() const { return plan_; }
  const std::vector<mcap::Problem>& problems() const { return reader_.problems(); }

 private:
  void play_once();
  void publish(const mcap::Message& message);
  void report_new_problems();
  /// Sleeps until `t`; false when stopped first.
  bool sleep_until(PlaybackClock::Clock::time_point t);
  void flush_writers();

  PlayerOptions options_;
  spdlog::logger& log_;
  mcap::Reader reader_;
  std::vector<ChannelPlan> plan_;
  std::map<uint16_t, std::unique_ptr<dds::RawWriter>> writers_;
  uint64_t first_log_time_ = 0;
  uint64_t last_log_time_ = 0;
  size_t problems_reported_ = 0;

  mutable std::mutex mutex_;
  std::condition_variable stop_changed_;
  bool stop_requested_ = false;
  std::atomic<uint64_t> published_{0}, rejected_{0}, skipped_{0}, position_ns_{0};
  std::atomic<uint32_t> loops_done_{0};
};

/// "playing 12.3 / 60.0 s (x1.0): 370 msgs"
std::string progress_line(const PlayerStatistics& s, double rate);

}  // namespace humanav::play
