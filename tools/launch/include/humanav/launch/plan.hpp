#pragma once
// Turns a manifest into the processes to supervise: command lines, parameter files and the
// environment the Cyclone DDS profiles read (see deploy/cyclonedds/robot_laptop.xml).
//
// Every child gets, besides its own `env`:
//   HUMANAV_<HOST>_ADDRESS   the address of every host of the manifest (robot -> HUMANAV_ROBOT_ADDRESS)
//   HUMANAV_SELF_ADDRESS     the address of the host the child runs on
//   HUMANAV_DOMAIN, HUMANAV_DDS_CONFIG, CYCLONEDDS_URI   so that non-humanav DDS programs agree too
// and the command line: <executable> <args...> [--params <file>] --domain N --dds-config <xml> --name <name>.

#include <humanav/launch/manifest.hpp>
#include <humanav/launch/supervisor.hpp>

#include <optional>
#include <string>
#include <vector>

namespace humanav::launch {

/// The line iox-roudi prints once clients may connect.
inline constexpr const char* kRoudiReadyLine = "RouDi is ready for clients";

struct LaunchOptions {
  std::string host;                         // only this host's components; empty: every host's
  std::optional<int> domain;                // overrides dds.domain
  std::optional<std::string> dds_config;    // overrides dds.config (a path, relative to the working directory)
  std::string repo_root;                    // relative manifest paths start here
};

/// "HUMANAV_<NAME>_ADDRESS" with the host name upper-cased and '-' and '.' as '_'.
std::string host_address_variable(const std::string& host);

struct LaunchPlan {
  int domain = 0;                  // after --domain
  std::string dds_config;          // absolute, after --dds-config
  std::vector<ChildSpec> children; // services first, then components in manifest order
};

/// What to run for `manifest` with `options`; parameter files are written to `params_dir`.
/// Throws ManifestError for an unknown host, an executable that is not found (only those of
/// the selected host are looked up) or a host without components, std::invalid_argument for a
/// --dds-config file that does not exist.
LaunchPlan plan_launch(const Manifest& manifest, const LaunchOptions& options, const std::string& params_dir);

/// A private temporary directory (for parameter files), removed with its contents.
class TemporaryDirectory {
 public:
  explicit TemporaryDirectory(const std::string& prefix = "humanav-launch-");
  ~TemporaryDirectory();
  TemporaryDirectory(const TemporaryDirectory&) = delete;
  TemporaryDirectory& operator=(const TemporaryDirectory&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace humanav::launch
