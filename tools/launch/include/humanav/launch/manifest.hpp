#pragma once
// A deployment manifest (deploy/manifests/*.yaml): which components run, on which host, with
// which parameters, on which DDS domain and profile. The format is described in
// docs/deployment.md; parsing validates all of it and names the file and key of every error.

#include <yaml-cpp/yaml.h>

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace humanav::launch {

/// "<file>:<line>: <key>: <message>", e.g. "example.yaml:12: components[1].host: unknown host 'lapto'".
class ManifestError : public std::runtime_error {
 public:
  ManifestError(const std::string& file, int line, const std::string& key, const std::string& message);
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

enum class RestartPolicy { always, on_failure, never };

std::string_view to_string(RestartPolicy policy);

struct HostSpec {
  std::string name;
  std::string address;   // this host's address on the robot-laptop network
};

struct ComponentSpec {
  std::string name;                         // unique; log prefix, --name, params file name
  std::string executable;                   // as written: a name in build/bin (or PATH) or a path
  std::string host;                         // a key of Manifest::hosts
  YAML::Node params;                        // a map (possibly empty), written to a --params file
  std::vector<std::string> args;            // extra command-line arguments
  RestartPolicy restart = RestartPolicy::on_failure;
  std::map<std::string, std::string> env;   // added to the launcher's environment
  size_t index = 0;                         // position in `components`, for later errors
  int line = 0;                             // where the entry starts, for later errors
};

struct SharedMemorySpec {
  bool start_roudi = false;   // the launcher starts iox-roudi before the components
  std::string roudi_config;   // absolute path of the RouDi TOML config
};

struct Manifest {
  std::string path;         // the file it was read from (errors name it)
  std::string name;
  std::string dds_config;   // absolute path of the Cyclone DDS XML profile
  int domain = 0;
  std::vector<HostSpec> hosts;   // in file order
  SharedMemorySpec shared_memory;
  std::vector<ComponentSpec> components;

  const HostSpec* find_host(std::string_view name) const;
  /// Comma-separated host names, for messages.
  std::string host_names() const;
};

/// Parses and validates manifest text; `source` names it in errors. Relative paths (dds.config,
/// shared_memory.roudi_config, executables containing '/') are resolved against `repo_root`.
Manifest parse_manifest(const std::string& yaml_text, const std::string& source, const std::string& repo_root);
/// Reads and parses a manifest file.
Manifest load_manifest(const std::string& path, const std::string& repo_root);

/// The components that run on `host` (all of them when `host` is empty); a ManifestError when
/// the host is not one of the manifest's.
std::vector<const ComponentSpec*> select_components(const Manifest& manifest, const std::string& host);

/// The absolute path of a component's executable: a path (relative to `repo_root` unless
/// absolute), or a name looked up in $HUMANAV_BIN_DIR then PATH. ManifestError when absent.
std::string resolve_executable(const Manifest& manifest, const ComponentSpec& component, const std::string& repo_root);

}  // namespace humanav::launch
