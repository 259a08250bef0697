#include <humanav/launch/plan.hpp>

#include <humanav/process/subprocess.hpp>

#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace humanav::launch {
namespace {

namespace fs = std::filesystem;

std::string checked_config_override(const std::string& path) {
  auto absolute = fs::absolute(path).lexically_normal().string();
  if (!fs::is_regular_file(absolute)) throw std::invalid_argument("--dds-config: file not found: " + absolute);
  return absolute;
}

// What every child of this launch gets in its environment (before its own `env`).
std::map<std::string, std::string> shared_environment(const Manifest& manifest, int domain,
                                                      const std::string& dds_config) {
  std::map<std::string, std::string> env;
  for (auto& host : manifest.hosts) env[host_address_variable(host.name)] = host.address;
  env["HUMANAV_DOMAIN"] = std::to_string(domain);
  env["HUMANAV_DDS_CONFIG"] = dds_config;
  env["CYCLONEDDS_URI"] = "file://" + dds_config;
  return env;
}

std::string write_params_file(const ComponentSpec& component, const std::string& params_dir) {
  YAML::Emitter out;
  out << component.params;
  auto path = (fs::path(params_dir) / (component.name + ".yaml")).string();
  std::ofstream file(path);
  file << "# parameters of " << component.name << ", written by humanav_launch\n" << out.c_str() << "\n";
  if (!file) throw std::runtime_error("cannot write " + path);
  return path;
}

ChildSpec roudi_service(const Manifest& manifest, const std::string& host,
                        const std::map<std::string, std::string>& env) {
  std::string roudi;
  try {
    roudi = process::find_executable("iox-roudi");
  } catch (const std::runtime_error&) {
    throw ManifestError(manifest.path, 0, "shared_memory.start_roudi",
                        "iox-roudi not found in PATH (Debian package iceoryx)");
  }
  ChildSpec roudi_child;
  roudi_child.name = "roudi";
  roudi_child.host = host;
  roudi_child.spawn.argv = {roudi, "--config-file", manifest.shared_memory.roudi_config};
  roudi_child.spawn.env = env;
  // Components lose their shared memory with RouDi: a RouDi that dies is a failure to report,
  // and restarting it under running components would not help them.
  roudi_child.restart = RestartPolicy::never;
  roudi_child.service = true;
  roudi_child.ready_line = kRoudiReadyLine;
  return roudi_child;
}

// What is the same for every child of one launch.
struct Settings {
  int domain;
  std::string dds_config;
  std::map<std::string, std::string> env;
  std::string params_dir;
  std::string repo_root;
};

ChildSpec component_child(const Manifest& manifest, const ComponentSpec& component, const Settings& settings) {
  ChildSpec child;
  child.name = component.name;
  child.host = component.host;
  child.restart = component.restart;
  auto& argv = child.spawn.argv;
  argv.push_back(resolve_executable(manifest, component, settings.repo_root));
  // args first: a `/bin/sh -c script` executable then sees the launcher's options as $0, $1...
  argv.insert(argv.end(), component.args.begin(), component.args.end());
  if (component.params.size() > 0)
    argv.insert(argv.end(), {"--params", write_params_file(component, settings.params_dir)});
  argv.insert(argv.end(), {"--domain", std::to_string(settings.domain), "--dds-config", settings.dds_config, "--name",
                           component.name});
  child.spawn.env = settings.env;
  child.spawn.env["HUMANAV_SELF_ADDRESS"] = manifest.find_host(component.host)->address;
  for (auto& [key, value] : component.env) child.spawn.env[key] = value;
  return child;
}

}  // namespace

std::string host_address_variable(const std::string& host) {
  std::string name = "HUMANAV_";
  for (char c : host) name += std::isalnum(static_cast<unsigned char>(c)) ? static_cast<char>(std::toupper(c)) : '_';
  return name + "_ADDRESS";
}

LaunchPlan plan_launch(const Manifest& manifest, const LaunchOptions& options, const std::string& params_dir) {
  auto selected = select_components(manifest, options.host);
  if (selected.empty())
    throw ManifestError(manifest.path, 0, "components", "no component runs on host '" + options.host + "'");
  Settings settings;
  settings.domain = options.domain.value_or(manifest.domain);
  settings.dds_config = options.dds_config ? checked_config_override(*options.dds_config) : manifest.dds_config;
  settings.env = shared_environment(manifest, settings.domain, settings.dds_config);
  settings.params_dir = params_dir;
  settings.repo_root = options.repo_root;

  LaunchPlan plan{settings.domain, settings.dds_config, {}};
  if (manifest.shared_memory.start_roudi)
    plan.children.push_back(roudi_service(manifest, options.host.empty() ? "local" : options.host, settings.env));
  for (const ComponentSpec* component : selected)
    plan.children.push_back(component_child(manifest, *component, settings));
  return plan;
}

TemporaryDirectory::TemporaryDirectory(const std::string& prefix) {
  std::string pattern = (fs::temp_directory_path() / (prefix + "XXXXXX")).string();
  if (!mkdtemp(pattern.data())) throw std::runtime_error("cannot create a temporary directory: " + pattern);
  path_ = pattern;
}

TemporaryDirectory::~TemporaryDirectory() {
  std::error_code ignored;
  fs::remove_all(path_, ignored);
}

}  // namespace humanav::launch
