// humanav_record: records DDS topics of idl/topics.yaml into an MCAP file.
//   humanav_record -o run.mcap [--topics a,b] [--exclude c] [--duration 60] [--compression zstd]
// See docs/recording.md. Exit codes: 0 recorded, 1 runtime failure, 2 bad options.
#include <humanav/mcap/cli/progress_line.hpp>
#include <humanav/runtime/allocator.hpp>
#include <humanav/runtime/environment.hpp>
#include <humanav/runtime/stop_signal.hpp>
#include <humanav/mcap/cli/text.hpp>
#include <humanav/record/recorder.hpp>
#include <humanav/record/topic_selection.hpp>
#include <humanav/runtime/component.hpp>
#include <humanav/topics.hpp>

#include <CLI/CLI.hpp>

#include <condition_variable>
#include <cstdlib>
#include <filesystem>
#include <mutex>

namespace {

using Clock = std::chrono::steady_clock;
namespace cli = humanav::mcap::cli;
namespace record = humanav::record;

struct CommandLine {
  std::string output;
  std::vector<std::string> topics, exclude;
  bool all = false;
  double duration_s = 0;
  std::string compression = "zstd";
  double chunk_size_mib = 4;
  int domain = 0;
  std::string dds_config;
  bool no_progress = false;
  bool force = false;
};

void add_options(CLI::App& app, CommandLine& c) {
  app.add_option("-o,--output", c.output, "MCAP file to write")->required();
  app.add_option("--topics", c.topics, "topics to record, comma-separated; globs like camera/* (default: all)")
      ->allow_extra_args(false);
  app.add_option("--exclude", c.exclude, "topics not to record, comma-separated; globs allowed")
      ->allow_extra_args(false);
  app.add_flag("--all", c.all, "record every topic of idl/topics.yaml (the default)");
  app.add_option("--duration", c.duration_s, "stop after this many seconds (default: until Ctrl-C)")
      ->check(CLI::PositiveNumber);
  app.add_option("--compression", c.compression, "chunk compression")->check(CLI::IsMember({"zstd", "lz4", "none"}));
  app.add_option("--chunk-size", c.chunk_size_mib, "chunk size in MiB (uncompressed)")->check(CLI::Range(0.01, 1024.0));
  app.add_option("--domain", c.domain, "DDS domain id (env HUMANAV_DOMAIN)")->check(CLI::Range(0, 232));
  app.add_option("--dds-config", c.dds_config, "Cyclone DDS XML config file (env HUMANAV_DDS_CONFIG)");
  app.add_flag("--no-progress", c.no_progress, "no progress line on stderr");
  std::string name;  // humanav_launch passes every child its name; the recorder needs none
  app.add_option("--name", name, "name in a deployment (accepted for humanav_launch)");
  app.add_flag("-f,--force", c.force, "overwrite the output file if it exists");
}

record::RecorderOptions recorder_options(const CommandLine& c) {
  if (c.all && !c.topics.empty()) throw std::invalid_argument("--all and --topics exclude each other");
  if (std::filesystem::exists(c.output) && !c.force)
    throw std::invalid_argument(c.output + " exists (use --force to overwrite it)");
  record::RecorderOptions o;
  o.output = c.output;
  o.topics = record::select_topics(humanav::topics::all(), cli::split_lists(c.topics), cli::split_lists(c.exclude));
  o.compression = *humanav::mcap::parse_compression(c.compression);
  o.chunk_size = static_cast<uint64_t>(c.chunk_size_mib * 1024 * 1024);
  return o;
}

// Waits for a stop signal or the end of the duration, updating the progress line every second.
void run_until_stopped(record::Recorder& recorder, const CommandLine& c, std::mutex& mutex,
                       std::condition_variable& changed, const bool& stop_requested) {
  cli::ProgressLine progress(!c.no_progress);
  auto started = Clock::now();
  auto deadline =
      c.duration_s > 0
          ? started + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(c.duration_s))
          : Clock::time_point::max();
  auto before = recorder.statistics();
  auto last = started;
  for (;;) {
    auto tick = std::min(last + std::chrono::seconds(1), deadline);
    {
      std::unique_lock lock(mutex);
      if (changed.wait_until(lock, tick, [&] { return stop_requested; })) break;
    }
    if (Clock::now() >= deadline || recorder.error()) break;
    auto now_stats = recorder.statistics();
    auto now = Clock::now();
    progress.update(record::progress_line(now_stats, before, std::chrono::duration<double>(now - last).count(),
                                          std::chrono::duration<double>(now - started).count()));
    before = now_stats;
    last = now;
  }
  progress.finish();
}

int record_main(const CommandLine& c, humanav::runtime::StopSignal& signals) {
  auto log = humanav::runtime::make_logger("humanav_record", "info");
  record::RecorderOptions options;
  try {
    options = recorder_options(c);
  } catch (const std::invalid_argument& e) {
    log->error("{}", e.what());
    return 2;
  }
  try {
    humanav::dds::Participant participant(c.domain, c.dds_config);
    record::Recorder recorder(participant, options);
    std::mutex mutex;
    std::condition_variable changed;
    bool stop_requested = false;
    signals.start([&] {
      std::lock_guard lock(mutex);
      stop_requested = true;
      changed.notify_all();
    });
    recorder.start();
    log->info("recording {} topics on domain {} to {} ({}){}", options.topics.size(), c.domain, c.output, c.compression,
              c.duration_s > 0 ? "" : "; Ctrl-C stops");
    auto started = Clock::now();
    run_until_stopped(recorder, c, mutex, changed, stop_requested);
    recorder.stop();
    double seconds = std::chrono::duration<double>(Clock::now() - started).count();
    auto stats = recorder.statistics();
    for (auto& t : stats.topics)
      if (t.messages > 0) log->info("  {:>8} msgs  {:>10}  {}", t.messages, cli::format_bytes(t.bytes), t.topic);
    log->info(
        "wrote {} messages in {} to {} ({}){}", stats.messages_written, cli::format_seconds(seconds), c.output,
        cli::format_bytes(stats.file_bytes),
        stats.messages_dropped ? fmt::format("; {} DROPPED: the disk could not keep up", stats.messages_dropped) : "");
    if (auto error = recorder.error()) {
      log->critical("recording failed: {}", *error);
      return 1;
    }
    return 0;
  } catch (const std::exception& e) {
    log->critical("{}", e.what());
    return 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  humanav::runtime::StopSignal signals;  // before any thread starts, so that all of them block SIGINT/SIGTERM
  humanav::runtime::keep_freed_memory_for_large_messages();
  CommandLine c;
  c.domain = humanav::runtime::domain_from_environment();
  c.dds_config = humanav::runtime::dds_config_from_environment();
  CLI::App app{"humanav_record: records DDS topics of idl/topics.yaml into an MCAP file (docs/recording.md)"};
  add_options(app, c);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  return record_main(c, signals);
}
