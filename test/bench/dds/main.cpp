// humanav_bench_dds: `./humanav bench dds` (test/bench/bench_dds.sh) runs `humanav_bench_dds run`,
// which starts this executable again in the roles ping, pong, pub and sub, and ddsperf.
#include "comparison.hpp"
#include "roles.hpp"

#include <CLI/CLI.hpp>

#include <iostream>
#include <unistd.h>

namespace {

// The conventional domain of the benchmark: distinct per run so that parallel tests or a second
// benchmark do not mix in.
int default_domain() { return 100 + static_cast<int>(getpid() % 100); }

std::string own_path(const char* argv0) {
  char buf[4096];
  ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  return n > 0 ? std::string(buf, static_cast<size_t>(n)) : std::string(argv0);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace humanav::bench;
  CLI::App app{"DDS latency and throughput of common/dds next to ddsperf (./humanav bench dds)"};
  app.require_subcommand(1);

  ComparisonOptions comparison;
  comparison.self = own_path(argv[0]);
  comparison.domain = default_domain();
  auto* run = app.add_subcommand("run", "the whole comparison: table on stdout, JSON with --json");
  // bench_dds.sh passes --config and --json; options given after them win.
  run->option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  run->add_option("--config", comparison.config, "Cyclone XML for every process (CYCLONEDDS_URI)")
      ->required()
      ->check(CLI::ExistingFile);
  run->add_option("--json", comparison.json_path, "write the results here");
  run->add_option("--domain", comparison.domain, "DDS domain id for ours and ddsperf")->capture_default_str();
  run->add_option("--rounds", comparison.rounds, "repetitions (medians are reported)")->capture_default_str();
  run->add_option("--seconds", comparison.seconds, "length of one measurement")->capture_default_str();
  run->add_option("--ddsperf", comparison.ddsperf, "ddsperf executable")->capture_default_str();
  run->add_option("--payloads", comparison.payloads, "image, point_cloud")->delimiter(',')->capture_default_str();
  run->add_flag("--batch", comparison.batch, "our processes with write batching on, as ddsperf (investigation)");
  run->add_flag("--listener", comparison.listener,
                "our processes take samples on Cyclone's receive thread, as ddsperf (investigation)");

  RoleOptions role;
  std::vector<CLI::App*> role_commands;
  for (const char* name : {"ping", "pong", "pub", "sub"}) {
    auto* cmd = app.add_subcommand(name, std::string("one process of the benchmark: ") + name);
    cmd->add_option("--payload", role.payload, "image or point_cloud")->required();
    cmd->add_option("--domain", role.domain, "DDS domain id")->required();
    cmd->add_option("--seconds", role.seconds, "run time")->capture_default_str();
    cmd->add_flag("--batch", role.batch, "dds_write_set_batch(true)");
    cmd->add_flag("--listener", role.listener, "take samples in a data-available listener");
    role_commands.push_back(cmd);
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    if (run->parsed()) return run_comparison(comparison);
    for (auto* cmd : role_commands)
      if (cmd->parsed()) role.role = cmd->get_name();
    return run_role(role);
  } catch (const std::exception& e) {
    std::cerr << "humanav_bench_dds: " << e.what() << "\n";
    return 1;
  }
}
