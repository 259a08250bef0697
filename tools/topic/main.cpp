// humanav_topic list|echo|hz: inspect the topics of a running deployment (`./humanav topic ...`).
#include <humanav/cdr/schema.hpp>
#include <humanav/dds/error.hpp>
#include <humanav/topic/commands.hpp>

#include <CLI/CLI.hpp>

#include <iostream>

namespace {

using namespace humanav::topic;

void add_bus_options(CLI::App& app, BusOptions& bus) {
  app.add_option("--domain", bus.domain, "DDS domain id (env HUMANAV_DOMAIN)")->check(CLI::Range(0, 232));
  app.add_option("--dds-config", bus.dds_config, "Cyclone DDS XML config file (env HUMANAV_DDS_CONFIG)");
}

int run(int argc, char** argv) {
  BusOptions bus = BusOptions::from_environment();
  ListOptions list;
  EchoOptions echo;
  HzOptions hz;

  CLI::App app{"Inspect humanav topics: the table of idl/topics.yaml and what is live on the bus"};
  app.require_subcommand(1);
  add_bus_options(app, bus);
  app.fallthrough();  // --domain and --dds-config also after the command name

  auto* list_cmd = app.add_subcommand("list", "topics of idl/topics.yaml with type, QoS, producer and live writers");
  list_cmd->add_option("--wait", list.listen_s, "seconds to listen for writers")->capture_default_str()->check(CLI::PositiveNumber);
  list_cmd->add_flag("--live", list.live_only, "only topics that have writers now");

  auto* echo_cmd = app.add_subcommand("echo", "print the samples of a topic");
  echo_cmd->add_option("topic", echo.topic, "topic name, e.g. camera/top/image")->required();
  echo_cmd->add_option("--count,-n", echo.count, "stop after N samples (default: until Ctrl-C)");
  echo_cmd->add_option("--field", echo.field, "print only this part, e.g. header.stamp_ns or poses[0].x");
  echo_cmd->add_flag("--no-arrays", echo.no_arrays, "show sequences and arrays only as type and length");
  echo_cmd->add_option("--max-items", echo.max_items, "list elements shown before '... (N items)'; 0: all")->capture_default_str();

  auto* hz_cmd = app.add_subcommand("hz", "rate, interval spread, bandwidth and latency of a topic");
  hz_cmd->add_option("topic", hz.topic, "topic name")->required();
  hz_cmd->add_option("--window", hz.window_s, "seconds of arrivals the statistics cover")->capture_default_str()
      ->check(CLI::PositiveNumber);
  hz_cmd->add_option("--duration", hz.duration_s, "stop after this many seconds (default: until Ctrl-C)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }

  if (list_cmd->parsed()) {
    list.bus = bus;
    return run_list(list, std::cout);
  }
  if (echo_cmd->parsed()) {
    echo.bus = bus;
    return run_echo(echo, std::cout);
  }
  hz.bus = bus;
  return run_hz(hz, std::cout);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const UsageError& e) {
    std::cerr << "humanav_topic: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "humanav_topic: " << e.what() << "\n";
    return 1;
  }
}
