// humanav_play: republishes an MCAP recording on DDS with its recorded timing.
//   humanav_play run.mcap [--rate 2] [--loop] [--topics a,b] [--start 10] [--wait-for-readers 1]
// See docs/recording.md. Exit codes: 0 played (a damaged file as far as readable), 1 runtime
// failure, 2 bad options.
#include <humanav/mcap/cli/progress_line.hpp>
#include <humanav/runtime/allocator.hpp>
#include <humanav/runtime/environment.hpp>
#include <humanav/runtime/stop_signal.hpp>
#include <humanav/mcap/cli/text.hpp>
#include <humanav/play/player.hpp>
#include <humanav/runtime/component.hpp>

#include <CLI/CLI.hpp>

#include <atomic>
#include <condition_variable>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <thread>

namespace {

using Clock = std::chrono::steady_clock;
namespace cli = humanav::mcap::cli;
namespace play = humanav::play;

struct CommandLine {
  play::PlayerOptions player;
  std::vector<std::string> topics;
  int domain = 0;
  std::string dds_config;
  bool no_progress = false;
};

void add_options(CLI::App& app, CommandLine& c) {
  app.add_option("file", c.player.input, "MCAP recording to play")->required();
  app.add_option("--rate", c.player.rate, "speed factor (2: twice as fast)")->check(CLI::Range(0.001, 1000.0));
  app.add_flag("--loop", c.player.loop, "start over at the end, until Ctrl-C");
  app.add_option("--topics", c.topics, "play only these topics, comma-separated; globs like camera/*")
      ->allow_extra_args(false);
  app.add_option("--start", c.player.start_offset_s, "skip the first S seconds of the recording")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--wait-for-readers", c.player.wait_for_readers,
                 "before playing, wait until every topic has N matched readers");
  app.add_option("--delay", c.player.delay_s, "seconds to wait before the first message")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--domain", c.domain, "DDS domain id (env HUMANAV_DOMAIN)")->check(CLI::Range(0, 232));
  app.add_option("--dds-config", c.dds_config, "Cyclone DDS XML config file (env HUMANAV_DDS_CONFIG)");
  app.add_flag("--no-progress", c.no_progress, "no progress line on stderr");
}

// Plays on a worker thread while this one prints the progress line once a second.
void play_with_progress(play::Player& player, const CommandLine& c) {
  std::mutex mutex;
  std::condition_variable finished_changed;
  bool finished = false;
  std::exception_ptr failure;
  std::thread worker([&] {
    try {
      if (player.wait_for_readers()) player.run();
    } catch (...) {
      failure = std::current_exception();  // rethrown on the main thread
    }
    std::lock_guard lock(mutex);
    finished = true;
    finished_changed.notify_all();
  });
  cli::ProgressLine progress(!c.no_progress);
  for (;;) {
    std::unique_lock lock(mutex);
    if (finished_changed.wait_for(lock, std::chrono::seconds(1), [&] { return finished; })) break;
    lock.unlock();
    progress.update(play::progress_line(player.statistics(), c.player.rate));
  }
  worker.join();
  progress.finish();
  if (failure) std::rethrow_exception(failure);
}

int play_main(CommandLine& c, humanav::runtime::StopSignal& signals) {
  auto log = humanav::runtime::make_logger("humanav_play", "info");
  c.player.topics = cli::split_lists(c.topics);
  try {
    humanav::dds::Participant participant(c.domain, c.dds_config);
    std::unique_ptr<play::Player> player;
    try {
      player = std::make_unique<play::Player>(participant, c.player, *log);
    } catch (const std::invalid_argument& e) {
      log->error("{}", e.what());
      return 2;
    }
    signals.start([&] { player->stop(); });
    auto stats = player->statistics();
    log->info("playing {} ({:.1f} s) on domain {} at x{}{}", c.player.input.string(), stats.duration_s, c.domain,
              c.player.rate, c.player.loop ? ", looping" : "");
    auto started = Clock::now();
    play_with_progress(*player, c);
    stats = player->statistics();
    log->info("published {} messages in {}{}{}", stats.published,
              cli::format_seconds(std::chrono::duration<double>(Clock::now() - started).count()),
              stats.rejected ? fmt::format(", {} rejected", stats.rejected) : "",
              player->problems().empty()
                  ? ""
                  : fmt::format("; the file has {} damaged places (see above)", player->problems().size()));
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
  CLI::App app{"humanav_play: republishes an MCAP recording on DDS with its recorded timing (docs/recording.md)"};
  add_options(app, c);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  return play_main(c, signals);
}
