// humanav_launch: starts a deployment manifest's components (of one host with --host), prefixes
// their output, restarts crashed ones and stops everything on Ctrl-C / SIGTERM or --duration.
// Exit codes: 0 clean, 1 a component failed, 2 a bad manifest or a component's bad parameters.
#include <humanav/launch/manifest.hpp>
#include <humanav/launch/output.hpp>
#include <humanav/launch/plan.hpp>
#include <humanav/launch/report.hpp>
#include <humanav/launch/supervisor.hpp>

#include <CLI/CLI.hpp>

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <iostream>

namespace {

namespace launch = humanav::launch;
namespace fs = std::filesystem;

struct CommandLine {
  std::string manifest;
  launch::LaunchOptions options;
  std::optional<double> duration_s;
  std::string report_path;
  double stop_grace_s = 5.0;
  bool dry_run = false;
};

std::atomic<launch::Supervisor*> g_supervisor{nullptr};

void on_stop_signal(int) {
  if (auto* supervisor = g_supervisor.load()) supervisor->request_stop();
}

// A handler rather than SIG_IGN: ignored signals would stay ignored in the children after exec.
void on_broken_pipe(int) {}

void install_handler(std::initializer_list<int> signals, void (*handler)(int)) {
  struct sigaction action {};
  action.sa_handler = handler;
  sigemptyset(&action.sa_mask);
  for (int sig : signals) sigaction(sig, &action, nullptr);
}

std::string repo_root() {
  if (const char* dir = std::getenv("HUMANAV_SOURCE_DIR")) return dir;
  return HUMANAV_SOURCE_DIR_DEFAULT;
}

// Components are looked up next to this executable unless the environment says otherwise.
void default_bin_dir() {
  std::error_code ec;
  auto self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) setenv("HUMANAV_BIN_DIR", self.parent_path().c_str(), 0);
}

std::string shell_quoted(const std::string& arg) {
  if (!arg.empty() && arg.find_first_of(" \t\n'\"\\$`*?[]{}()<>|&;#~") == std::string::npos) return arg;
  std::string out = "'";
  for (char c : arg) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

void print_plan(const std::vector<launch::ChildSpec>& children) {
  for (auto& child : children) {
    std::cout << child.name << " (host " << child.host << ", restart " << launch::to_string(child.restart) << "):\n ";
    for (auto& [key, value] : child.spawn.env)
      if (key.rfind("HUMANAV_", 0) == 0) std::cout << " " << key << "=" << shell_quoted(value);
    for (auto& arg : child.spawn.argv) std::cout << " " << shell_quoted(arg);
    std::cout << "\n";
  }
}

int run(const CommandLine& cli, const launch::Manifest& manifest, launch::LaunchPlan plan) {
  std::vector<std::string> sources{"launch"};
  for (auto& child : plan.children) sources.push_back(child.name);
  launch::PrefixedOutput output(sources);
  auto sink = [&output](const std::string& source, const std::string& line, bool is_stderr) {
    output.print(source, line, is_stderr);
  };

  launch::SupervisorOptions options;
  options.stop_grace = std::chrono::milliseconds(static_cast<int64_t>(cli.stop_grace_s * 1000));
  launch::RunDescription description{manifest.path, manifest.name, cli.options.host, plan.domain, plan.dds_config,
                                     launch::utc_timestamp()};
  sink("launch",
       manifest.name + ": " + std::to_string(plan.children.size()) + " process(es)" +
           (cli.options.host.empty() ? "" : " of host " + cli.options.host) + ", domain " +
           std::to_string(description.domain) + ", DDS profile " + description.dds_config,
       true);

  launch::Supervisor supervisor(std::move(plan.children), sink, options);
  g_supervisor = &supervisor;
  // Only now: before, the default action (exit) is right, since nothing runs yet.
  install_handler({SIGINT, SIGTERM, SIGHUP}, on_stop_signal);
  std::optional<std::chrono::milliseconds> duration;
  if (cli.duration_s) duration = std::chrono::milliseconds(static_cast<int64_t>(*cli.duration_s * 1000));
  launch::RunResult result = supervisor.run(duration);
  g_supervisor = nullptr;

  sink("launch", "done (" + std::string(launch::to_string(result.ending)) + "), exit code " +
                     std::to_string(result.exit_code()), true);
  if (!cli.report_path.empty()) {
    launch::write_report(cli.report_path, description, result, supervisor.report());
    sink("launch", "report: " + cli.report_path, true);
  }
  return result.exit_code();
}

}  // namespace

int main(int argc, char** argv) {
  CommandLine cli;
  CLI::App app{"humanav_launch: start a deployment manifest (deploy/manifests/*.yaml); see docs/deployment.md"};
  app.add_option("manifest", cli.manifest, "deployment manifest (YAML)")->required();
  app.add_option("--host", cli.options.host, "start only the components of this host of the manifest");
  app.add_option("--duration", cli.duration_s, "stop everything after this many seconds")->check(CLI::PositiveNumber);
  app.add_option("--report", cli.report_path, "write a JSON report (starts, restarts, exits, uptime) here");
  app.add_option("--domain", cli.options.domain, "DDS domain id, overriding the manifest's dds.domain")
      ->check(CLI::Range(0, 232));
  app.add_option("--dds-config", cli.options.dds_config, "Cyclone DDS XML profile, overriding dds.config");
  app.add_option("--stop-grace", cli.stop_grace_s, "seconds from SIGTERM to SIGKILL when stopping (default 5)")
      ->check(CLI::PositiveNumber);
  app.add_flag("--dry-run", cli.dry_run, "validate and print the command lines, start nothing");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // --help is 0; a bad option is a configuration error like a bad manifest
  }

  install_handler({SIGPIPE}, on_broken_pipe);  // a closed `| tee` must not kill the supervisor
  default_bin_dir();
  cli.options.repo_root = repo_root();
  try {
    launch::Manifest manifest = launch::load_manifest(cli.manifest, cli.options.repo_root);
    launch::TemporaryDirectory params_dir;
    launch::LaunchPlan plan = launch::plan_launch(manifest, cli.options, params_dir.path());
    if (cli.dry_run) {
      print_plan(plan.children);
      return 0;
    }
    return run(cli, manifest, std::move(plan));
  } catch (const launch::ManifestError& e) {
    std::cerr << "humanav_launch: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "humanav_launch: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "humanav_launch: " << e.what() << "\n";
    return 1;
  }
}
