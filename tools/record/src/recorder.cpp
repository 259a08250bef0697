#include <humanav/record/recorder.hpp>

#include "sample_queue.hpp"

#include <humanav/mcap/cli/text.hpp>

#include <algorithm>
#include <cstdio>

namespace humanav::record {

dds::Qos recording_qos(msg::QosProfile profile) {
  switch (profile) {
    case msg::QosProfile::sensor:
      // Best effort cannot be made lossless; a deep history at least absorbs bursts while
      // the take thread is descheduled.
      return dds::reader_qos(profile, 64);
    case msg::QosProfile::command:
    case msg::QosProfile::latched:
      // Keep all: a reliable writer's samples stay in our cache until taken, nothing is
      // overwritten; transient local (latched) still hands us the writer's last sample.
      return std::move(dds::reader_qos(profile).keep_all());
  }
  return dds::reader_qos(profile);
}

struct Recorder::TopicState {
  TopicState(const dds::Participant& participant, const msg::TopicInfo& info)
      : info(info), reader(participant, info, recording_qos(info.qos)) {}

  const msg::TopicInfo& info;
  dds::RawReader reader;
  std::vector<dds::RawSample> batch;  // take thread only
  std::atomic<uint64_t> taken{0}, bytes{0};
  // Writer thread only: the MCAP channel, created with the first message.
  std::optional<uint16_t> channel;
  uint32_t sequence = 0;
};

namespace {
RecorderOptions validated(RecorderOptions options) {
  if (options.topics.empty()) throw std::invalid_argument("no topics to record");
  return options;
}
}  // namespace

Recorder::Recorder(const dds::Participant& participant, RecorderOptions options)
    : options_(validated(std::move(options))),
      queue_(std::make_unique<SampleQueue>(options_.max_queue_bytes)),
      writer_(std::make_unique<mcap::Writer>(options_.output, mcap::WriterOptions{.compression = options_.compression,
                                                                                  .chunk_size = options_.chunk_size,
                                                                                  .compression_level = 0,
                                                                                  .profile = "",
                                                                                  .library = "humanav_record"})),
      loop_(participant) {
  for (auto* info : options_.topics) topics_.push_back(std::make_unique<TopicState>(participant, *info));
  for (size_t i = 0; i < topics_.size(); ++i) loop_.attach(topics_[i]->reader.handle(), [this, i] { take_from(i); });
}

Recorder::~Recorder() {
  try {
    stop();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "humanav_record: stopping failed: %s\n", e.what());
  }
}

void Recorder::start() {
  if (started_) return;
  started_ = true;
  write_thread_ = std::thread([this] { write_loop(); });
  take_thread_ = std::thread([this] {
    try {
      loop_.run();
    } catch (const std::exception& e) {
      fail(std::string("taking samples failed: ") + e.what());
    }
  });
}

void Recorder::stop() {
  if (stopped_) return;
  stopped_ = true;
  if (started_) {
    loop_.stop();
    take_thread_.join();
    // What arrived after the last wake-up is still in the readers' caches.
    for (size_t i = 0; i < topics_.size(); ++i) take_from(i);
    queue_->close();
    write_thread_.join();
  }
  try {
    writer_->close();
  } catch (const mcap::McapError& e) {
    fail(e.what());
  }
  std::error_code ec;
  auto size = std::filesystem::file_size(options_.output, ec);
  if (!ec) file_bytes_ = size;
}

void Recorder::take_from(size_t topic_index) {
  auto& topic = *topics_[topic_index];
  topic.batch.clear();
  topic.reader.take(topic.batch);
  for (auto& sample : topic.batch) {
    uint64_t size = sample.cdr.size();
    ++topic.taken;
    topic.bytes += size;
    if (!queue_->push(QueuedSample{topic_index, std::move(sample)})) ++dropped_;
  }
}

void Recorder::write_loop() {
  using Clock = std::chrono::steady_clock;
  std::deque<QueuedSample> items;
  Clock::time_point chunk_opened{};
  bool failed = false;
  while (queue_->pop_all(items, std::chrono::milliseconds(100))) {
    if (failed) continue;  // keep draining so the take thread never blocks
    try {
      for (auto& item : items) {
        if (writer_->open_chunk_bytes() == 0) chunk_opened = Clock::now();
        write_sample(item.topic_index, item.sample);
      }
      if (writer_->open_chunk_bytes() > 0 && Clock::now() - chunk_opened > options_.max_chunk_age)
        writer_->flush_chunk();
      file_bytes_ = writer_->file_bytes();
    } catch (const std::exception& e) {
      fail(e.what());
      failed = true;
    }
  }
}

void Recorder::write_sample(size_t topic_index, dds::RawSample& sample) {
  auto& topic = *topics_[topic_index];
  if (!topic.channel) {
    const auto& type = *topic.info.type;
    uint16_t schema = writer_->add_schema(type.name, "omgidl", type.schema);
    topic.channel = writer_->add_channel(schema, topic.info.name, "cdr",
                                         {{"qos_profile", std::string(msg::to_string(topic.info.qos))}});
  }
  mcap::MessageHeader header;
  header.channel_id = *topic.channel;
  header.sequence = topic.sequence++;
  header.log_time = static_cast<uint64_t>(std::max<int64_t>(sample.receive_time_ns, 0));
  header.publish_time = static_cast<uint64_t>(std::max<int64_t>(sample.source_timestamp_ns, 0));
  writer_->write(header, sample.cdr);
  ++written_;
}

void Recorder::fail(const std::string& what) {
  std::lock_guard lock(error_mutex_);
  if (!error_) error_ = what;
}

std::optional<std::string> Recorder::error() const {
  std::lock_guard lock(error_mutex_);
  return error_;
}

RecorderStatistics Recorder::statistics() const {
  RecorderStatistics s;
  for (auto& t : topics_) {
    s.topics.push_back(TopicStatistics{t->info.name, t->taken.load(), t->bytes.load()});
    s.messages_taken += t->taken.load();
  }
  s.messages_written = written_.load();
  s.messages_dropped = dropped_.load();
  s.queued_bytes = queue_->bytes();
  s.file_bytes = file_bytes_.load();
  return s;
}

std::string progress_line(const RecorderStatistics& now, const RecorderStatistics& before, double interval_s,
                          double elapsed_s) {
  using mcap::cli::format_bytes;
  std::string line = "recording " + mcap::cli::format_seconds(elapsed_s) + ": " + std::to_string(now.messages_written) +
                     " msgs, " + format_bytes(now.file_bytes);
  if (now.messages_dropped > 0) line += ", " + std::to_string(now.messages_dropped) + " DROPPED (disk too slow)";
  if (now.queued_bytes > (16u << 20)) line += ", " + format_bytes(now.queued_bytes) + " queued";

  struct Rate {
    std::string_view topic;
    double hz;
  };
  std::vector<Rate> rates;
  for (size_t i = 0; i < now.topics.size(); ++i) {
    uint64_t previous = i < before.topics.size() ? before.topics[i].messages : 0;
    if (now.topics[i].messages > previous && interval_s > 0)
      rates.push_back({now.topics[i].topic, static_cast<double>(now.topics[i].messages - previous) / interval_s});
  }
  std::sort(rates.begin(), rates.end(), [](auto& a, auto& b) { return a.hz > b.hz; });
  constexpr size_t kShown = 4;
  for (size_t i = 0; i < rates.size() && i < kShown; ++i) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s %.1f Hz %.*s", i == 0 ? " |" : ",", rates[i].hz,
                  static_cast<int>(rates[i].topic.size()), rates[i].topic.data());
    line += buf;
  }
  if (rates.size() > kShown) line += " (+" + std::to_string(rates.size() - kShown) + " more)";
  return line;
}

}  // namespace humanav::record
