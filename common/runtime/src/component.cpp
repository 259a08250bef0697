#include <humanav/runtime/allocator.hpp>
#include <humanav/runtime/component.hpp>
#include <humanav/runtime/environment.hpp>
#include <humanav/runtime/stop_signal.hpp>
#include <humanav/topics.hpp>

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>

#include <chrono>
#include <csignal>
#include <thread>
#include <unistd.h>

namespace humanav::runtime {
namespace {

std::string host_name() {
  char buf[256] = {};
  gethostname(buf, sizeof buf - 1);
  return buf;
}

}  // namespace

int64_t wall_clock_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::shared_ptr<spdlog::logger> make_logger(const std::string& name, const std::string& level) {
  auto logger = spdlog::get(name);
  if (!logger) logger = spdlog::stderr_color_mt(name);
  logger->set_pattern("[%H:%M:%S.%e] [%n] [%^%l%$] %v");
  auto lvl = spdlog::level::from_str(level);
  if (lvl == spdlog::level::off && level != "off") throw ParamError("--log-level", "unknown level '" + level + "'");
  logger->set_level(lvl);
  logger->flush_on(spdlog::level::warn);
  return logger;
}

Component::Component(ComponentOptions options, Params params)
    : options_(std::move(options)),
      params_(std::move(params)),
      logger_(make_logger(options_.name, options_.log_level)),
      participant_(std::make_unique<dds::Participant>(options_.domain, options_.dds_config)),
      loop_(std::make_unique<dds::WaitLoop>(*participant_)),
      health_writer_(std::make_unique<dds::Writer<humanav_msg_Health>>(*participant_, topics::system_health)),
      started_ns_(wall_clock_ns()) {}

Component::~Component() {
  // Node state references the loop and the participant: release it first, in reverse order.
  while (!owned_.empty()) owned_.pop_back();
  health_writer_.reset();
  loop_.reset();
  participant_.reset();
}

void Component::reject(std::string_view topic, std::string_view reason) {
  ++samples_rejected_;
  logger_->warn("dropped a sample on {}: {}", topic, reason);
}

void Component::set_health(humanav_msg_HealthState state, std::string message) {
  health_state_ = state;
  health_message_ = std::move(message);
  publish_health();
}

void Component::publish_health() {
  msg::Owned<humanav_msg_Health> h;
  h->header.stamp_ns = wall_clock_ns();
  h->header.seq = health_seq_++;
  msg::assign(h->header.frame_id, "");
  msg::assign(h->component, options_.name);
  msg::assign(h->host, host_name());
  h->pid = static_cast<int32_t>(getpid());
  h->state = health_state_;
  msg::assign(h->message, health_message_);
  h->uptime_s = static_cast<double>(h->header.stamp_ns - started_ns_) * 1e-9;
  h->samples_in = samples_in_;
  h->samples_out = samples_out_;
  h->samples_rejected = samples_rejected_;
  health_writer_->write(*h);
}

void Component::run() {
  if (health_state_ == humanav_msg_HEALTH_STARTING) set_health(humanav_msg_HEALTH_OK, "running");
  loop_->every(std::chrono::duration_cast<std::chrono::nanoseconds>(
                   std::chrono::duration<double>(options_.health_period_s)),
               [this] { publish_health(); });
  logger_->info("running on domain {}", options_.domain);
  loop_->run();
  set_health(humanav_msg_HEALTH_STOPPING, "stopping");
  logger_->info("stopped");
}

int run_component(int argc, char** argv, const std::string& name, const std::function<void(Component&)>& setup) {
  StopSignal signals;  // first: every thread started later inherits the blocked signals
  keep_freed_memory_for_large_messages();
  ComponentOptions options;
  options.name = name;
  options.domain = domain_from_environment();
  options.dds_config = dds_config_from_environment();

  CLI::App app{"humanav component " + name};
  app.add_option("--params", options.params_file, "YAML file with this component's parameters");
  app.add_option("--set", options.overrides, "override one parameter: key=value (YAML value)");
  app.add_option("--domain", options.domain, "DDS domain id (env HUMANAV_DOMAIN)")->check(CLI::Range(0, 232));
  app.add_option("--log-level", options.log_level, "trace|debug|info|warn|error|critical|off");
  app.add_option("--dds-config", options.dds_config, "Cyclone DDS XML config file (env HUMANAV_DDS_CONFIG)");
  app.add_option("--name", options.name, "component name in logs and health (default: " + name + ")");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }

  std::shared_ptr<spdlog::logger> log;
  try {
    log = make_logger(options.name, options.log_level);
    Params params = options.params_file.empty() ? Params() : Params::from_file(options.params_file);
    for (auto& kv : options.overrides) {
      auto eq = kv.find('=');
      if (eq == std::string::npos) throw ParamError(kv, "--set expects key=value");
      params.set(kv.substr(0, eq), kv.substr(eq + 1));
    }
    Component component(options, std::move(params));
    setup(component);
    component.params().check_all_used();
    for (auto& line : component.params().describe()) log->debug("param {}", line);
    signals.start([&component] { component.stop(); });
    component.run();
    return 0;
  } catch (const ParamError& e) {
    if (log) log->error("{}", e.what());
    else std::fprintf(stderr, "%s: %s\n", name.c_str(), e.what());
    return 2;
  } catch (const std::exception& e) {
    if (log) log->critical("{}", e.what());
    else std::fprintf(stderr, "%s: %s\n", name.c_str(), e.what());
    return 1;
  }
}

}  // namespace humanav::runtime
