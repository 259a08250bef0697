#include <humanav/play/player.hpp>

#include <humanav/dds/writer.hpp>
#include <humanav/mcap/cli/text.hpp>
#include <humanav/topics.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace humanav::play {

using Clock = PlaybackClock::Clock;

namespace {

std::string skip_reason(const mcap::Channel& channel, const mcap::Schema* schema, const msg::TopicInfo* info) {
  if (!info) return "not a topic of idl/topics.yaml";
  if (channel.message_encoding != "cdr") return "message encoding '" + channel.message_encoding + "', not cdr";
  std::string recorded = schema ? schema->name : "(no schema)";
  if (recorded != info->type_name)
    return "recorded as " + recorded + ", idl/topics.yaml has " + std::string(info->type_name);
  return {};
}

}  // namespace

std::vector<ChannelPlan> plan_channels(const mcap::Summary& summary, const std::vector<std::string>& topic_filter,
                                       const std::function<const msg::TopicInfo*(std::string_view)>& find_topic) {
  for (auto& pattern : topic_filter) {
    bool matched = std::any_of(summary.channels.begin(), summary.channels.end(),
                               [&](auto& entry) { return mcap::cli::matches_any(entry.second.topic, {pattern}); });
    if (!matched) throw std::invalid_argument("--topics: the recording has no topic '" + pattern + "'");
  }
  std::vector<ChannelPlan> plan;
  for (auto& [id, channel] : summary.channels) {
    ChannelPlan p;
    p.channel_id = id;
    p.topic = channel.topic;
    if (!topic_filter.empty() && !mcap::cli::matches_any(channel.topic, topic_filter)) {
      p.skip_reason = "not selected by --topics";
    } else {
      auto schema_it = summary.schemas.find(channel.schema_id);
      const mcap::Schema* schema = schema_it == summary.schemas.end() ? nullptr : &schema_it->second;
      const msg::TopicInfo* info = find_topic(channel.topic);
      p.skip_reason = skip_reason(channel, schema, info);
      if (p.skip_reason.empty()) p.info = info;
    }
    plan.push_back(std::move(p));
  }
  return plan;
}

PlaybackClock::PlaybackClock(double rate) : rate_(rate) {
  if (!(rate > 0) || !std::isfinite(rate)) throw std::invalid_argument("the playback rate must be > 0");
}

void PlaybackClock::start(uint64_t first_log_time, Clock::time_point now) {
  first_log_time_ = first_log_time;
  start_ = now;
}

Clock::time_point PlaybackClock::due(uint64_t log_time) const {
  // Messages logged before the first one (clock steps while recording) are due at once.
  if (log_time <= first_log_time_) return start_;
  double offset_ns = static_cast<double>(log_time - first_log_time_) / rate_;
  return start_ + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double, std::nano>(offset_ns));
}

Player::Player(const dds::Participant& participant, PlayerOptions options, spdlog::logger& log)
    : options_(std::move(options)), log_(log), reader_(options_.input) {
  PlaybackClock check_rate(options_.rate);
  if (options_.start_offset_s < 0) throw std::invalid_argument("--start must be >= 0");
  if (!reader_.indexed()) log_.warn("{} has no usable summary: scanning the whole file", options_.input.string());
  const auto& summary = reader_.summary();
  report_new_problems();
  first_log_time_ = summary.statistics.message_start_time;
  last_log_time_ = summary.statistics.message_end_time;

  plan_ = plan_channels(summary, options_.topics, [](std::string_view name) { return topics::find(name); });
  for (auto& p : plan_) {
    if (!p.info) {
      if (p.skip_reason != "not selected by --topics")
        log_.warn("skipping channel {} '{}': {}", p.channel_id, p.topic, p.skip_reason);
      continue;
    }
    const auto* schema = reader_.schema(reader_.channel(p.channel_id)->schema_id);
    if (schema && std::string_view(reinterpret_cast<const char*>(schema->data.data()), schema->data.size()) !=
                      p.info->type->schema)
      log_.warn("'{}': the recorded IDL of {} differs from the current one; playing it anyway", p.topic,
                p.info->type_name);
    writers_[p.channel_id] = std::make_unique<dds::RawWriter>(participant, *p.info);
  }
  if (writers_.empty()) throw std::runtime_error("no channel of " + options_.input.string() + " can be played");
}

Player::~Player() = default;

void Player::report_new_problems() {
  const auto& problems = reader_.problems();
  for (; problems_reported_ < problems.size(); ++problems_reported_)
    log_.warn("damaged recording: {}", problems[problems_reported_].what);
}

bool Player::sleep_until(Clock::time_point t) {
  std::unique_lock lock(mutex_);
  return !stop_changed_.wait_until(lock, t, [this] { return stop_requested_; });
}

void Player::stop() {
  {
    std::lock_guard lock(mutex_);
    stop_requested_ = true;
  }
  stop_changed_.notify_all();
}

bool Player::wait_for_readers() {
  if (options_.wait_for_readers > 0) {
    auto next_report = Clock::now() + std::chrono::seconds(2);
    for (;;) {
      size_t satisfied = std::count_if(writers_.begin(), writers_.end(), [&](auto& entry) {
        return dds::matched_count(entry.second->handle(), true) >= options_.wait_for_readers;
      });
      if (satisfied == writers_.size()) break;
      if (Clock::now() >= next_report) {
        log_.info("waiting for readers: {} of {} topics have {}", satisfied, writers_.size(),
                  options_.wait_for_readers);
        next_report = Clock::now() + std::chrono::seconds(5);
      }
      if (!sleep_until(Clock::now() + std::chrono::milliseconds(20))) return false;
    }
    // Our writers see the readers; give the readers the same time to see our writers.
    if (!sleep_until(Clock::now() + std::chrono::milliseconds(500))) return false;
  }
  if (options_.delay_s > 0 && !sleep_until(Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                              std::chrono::duration<double>(options_.delay_s))))
    return false;
  return true;
}

void Player::run() {
  for (;;) {
    uint64_t published_before = published_;
    play_once();
    {
      std::lock_guard lock(mutex_);
      if (stop_requested_) break;
    }
    ++loops_done_;
    if (!options_.loop) break;
    if (published_ == published_before) {
      log_.warn("nothing was played in a pass over the recording: not looping");
      break;
    }
  }
  flush_writers();
}

void Player::play_once() {
  uint64_t start = first_log_time_ + static_cast<uint64_t>(options_.start_offset_s * 1e9);
  reader_.rewind(start);
  PlaybackClock clock(options_.rate);
  bool clock_started = false;
  while (auto message = reader_.next()) {
    report_new_problems();
    if (!writers_.count(message->header.channel_id)) {
      ++skipped_;
      continue;
    }
    if (!clock_started) {
      clock.start(message->header.log_time, Clock::now());
      clock_started = true;
    }
    if (!sleep_until(clock.due(message->header.log_time))) return;
    publish(*message);
  }
  report_new_problems();
}

void Player::publish(const mcap::Message& message) {
  auto& writer = *writers_.at(message.header.channel_id);
  try {
    writer.write(message.data, static_cast<int64_t>(message.header.publish_time));
    ++published_;
    position_ns_ = message.header.log_time >= first_log_time_ ? message.header.log_time - first_log_time_ : 0;
  } catch (const dds::DdsError& e) {
    if (rejected_++ < 5)
      log_.warn("'{}': message {} (log time {}) not published: {}", writer.topic().name, message.header.sequence,
                message.header.log_time, e.what());
  }
}

void Player::flush_writers() {
  // Reliable readers get what is still in flight before our writers disappear.
  bool stopping;
  {
    std::lock_guard lock(mutex_);
    stopping = stop_requested_;
  }
  dds_duration_t timeout = stopping ? DDS_MSECS(500) : DDS_SECS(3);
  for (auto& [id, writer] : writers_) dds_wait_for_acks(writer->handle(), timeout);
}

PlayerStatistics Player::statistics() const {
  PlayerStatistics s;
  s.published = published_;
  s.rejected = rejected_;
  s.skipped = skipped_;
  s.position_s = static_cast<double>(position_ns_.load()) / 1e9;
  s.duration_s = last_log_time_ > first_log_time_ ? static_cast<double>(last_log_time_ - first_log_time_) / 1e9 : 0;
  s.loops_done = loops_done_;
  return s;
}

std::string progress_line(const PlayerStatistics& s, double rate) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "playing %.1f / %.1f s (x%g): %llu msgs", s.position_s, s.duration_s, rate,
                static_cast<unsigned long long>(s.published));
  std::string line = buf;
  if (s.loops_done > 0) line += ", loop " + std::to_string(s.loops_done + 1);
  if (s.rejected > 0) line += ", " + std::to_string(s.rejected) + " rejected";
  return line;
}

}  // namespace humanav::play
