#include <humanav/launch/manifest.hpp>

#include <humanav/process/subprocess.hpp>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <unistd.h>

namespace humanav::launch {
namespace {

namespace fs = std::filesystem;

constexpr int kMaxDomain = 232;   // Cyclone's largest domain id with the default port mapping

// The launcher passes these itself; a component's args repeating them would contradict it.
const std::vector<std::string> kLauncherOptions = {"--params", "--domain", "--dds-config", "--name"};

bool is_name(const std::string& s) {
  if (s.empty() || !(std::isalnum(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
}

bool is_env_name(const std::string& s) {
  if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0]))) return false;
  return std::all_of(s.begin(), s.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (auto& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

std::string absolute_from(const std::string& root, const std::string& path) {
  fs::path p(path);
  return (p.is_absolute() ? p : fs::path(root) / p).lexically_normal().string();
}

// Reads one manifest file; every error names the file, the line and the key.
class Validator {
 public:
  Validator(std::string file, std::string repo_root) : file_(std::move(file)), repo_root_(std::move(repo_root)) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& key, const std::string& message) const {
    int line = at.IsDefined() && at.Mark().line >= 0 ? at.Mark().line + 1 : 0;
    throw ManifestError(file_, line, key, message);
  }

  void expect_map(const YAML::Node& node, const std::string& key) const {
    if (!node.IsMap()) fail(node, key, "expected a map");
  }

  void expect_only(const YAML::Node& map, const std::string& key, const std::set<std::string>& allowed) const {
    std::vector<std::string> sorted(allowed.begin(), allowed.end());
    for (auto it = map.begin(); it != map.end(); ++it) {
      auto name = it->first.as<std::string>();
      if (!allowed.count(name))
        fail(it->first, key.empty() ? name : key + "." + name, "unknown key (expected one of: " + join(sorted) + ")");
    }
  }

  // The child `name` of `map`; a missing required child is an error at the map's line.
  YAML::Node child(const YAML::Node& map, const std::string& key, const std::string& name, bool required) const {
    YAML::Node node = map[name];
    if (required && (!node.IsDefined() || node.IsNull())) fail(map, qualified(key, name), "missing (required)");
    return node;
  }

  std::string scalar(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(node, key, "expected a single value");
    auto value = node.as<std::string>();
    if (value.empty()) fail(node, key, "must not be empty");
    return value;
  }

  std::string name(const YAML::Node& node, const std::string& key) const {
    auto value = scalar(node, key);
    if (!is_name(value)) fail(node, key, "'" + value + "' is not a valid name (letters, digits, _ - .)");
    return value;
  }

  int integer(const YAML::Node& node, const std::string& key, int min, int max) const {
    std::string expected = "an integer from " + std::to_string(min) + " to " + std::to_string(max);
    if (!node.IsScalar()) fail(node, key, "expected " + expected);
    int value = 0;
    try {
      value = node.as<int>();
    } catch (const YAML::BadConversion&) {
      fail(node, key, "expected " + expected + ", got '" + node.as<std::string>() + "'");
    }
    if (value < min || value > max) fail(node, key, "expected " + expected + ", got " + std::to_string(value));
    return value;
  }

  bool boolean(const YAML::Node& node, const std::string& key) const {
    try {
      if (node.IsScalar()) return node.as<bool>();
    } catch (const YAML::BadConversion&) {
    }
    fail(node, key, "expected true or false");
  }

  std::string existing_file(const YAML::Node& node, const std::string& key) const {
    auto path = absolute_from(repo_root_, scalar(node, key));
    if (!fs::is_regular_file(path)) fail(node, key, "file not found: " + path);
    return path;
  }

  static std::string qualified(const std::string& key, const std::string& name) {
    return key.empty() ? name : key + "." + name;
  }

 private:
  std::string file_;
  std::string repo_root_;
};

void read_dds(const Validator& v, const YAML::Node& root, Manifest& m) {
  YAML::Node dds = v.child(root, "", "dds", true);
  v.expect_map(dds, "dds");
  v.expect_only(dds, "dds", {"config", "domain"});
  m.dds_config = v.existing_file(v.child(dds, "dds", "config", true), "dds.config");
  if (auto domain = v.child(dds, "dds", "domain", false)) m.domain = v.integer(domain, "dds.domain", 0, kMaxDomain);
}

void read_hosts(const Validator& v, const YAML::Node& root, Manifest& m) {
  YAML::Node hosts = v.child(root, "", "hosts", true);
  v.expect_map(hosts, "hosts");
  if (hosts.size() == 0) v.fail(hosts, "hosts", "name at least one host");
  for (auto it = hosts.begin(); it != hosts.end(); ++it) {
    std::string key = "hosts." + it->first.as<std::string>();
    HostSpec host;
    host.name = v.name(it->first, key);
    v.expect_map(it->second, key);
    v.expect_only(it->second, key, {"address"});
    host.address = v.scalar(v.child(it->second, key, "address", true), key + ".address");
    if (std::any_of(host.address.begin(), host.address.end(), [](char c) { return std::isspace(c); }))
      v.fail(it->second["address"], key + ".address", "'" + host.address + "' is not an address");
    m.hosts.push_back(std::move(host));
  }
}

void read_shared_memory(const Validator& v, const YAML::Node& root, const std::string& repo_root, Manifest& m) {
  YAML::Node shm = v.child(root, "", "shared_memory", false);
  if (!shm.IsDefined() || shm.IsNull()) return;
  v.expect_map(shm, "shared_memory");
  v.expect_only(shm, "shared_memory", {"start_roudi", "roudi_config"});
  if (auto start = v.child(shm, "shared_memory", "start_roudi", false))
    m.shared_memory.start_roudi = v.boolean(start, "shared_memory.start_roudi");
  if (auto config = v.child(shm, "shared_memory", "roudi_config", false))
    m.shared_memory.roudi_config = v.existing_file(config, "shared_memory.roudi_config");
  else if (m.shared_memory.start_roudi)
    m.shared_memory.roudi_config = absolute_from(repo_root, "deploy/iceoryx/roudi.toml");
}

RestartPolicy restart_policy(const Validator& v, const YAML::Node& node, const std::string& key) {
  auto value = v.scalar(node, key);
  if (value == "always") return RestartPolicy::always;
  if (value == "on-failure") return RestartPolicy::on_failure;
  if (value == "never") return RestartPolicy::never;
  v.fail(node, key, "'" + value + "' is not one of: always, on-failure, never");
}

std::vector<std::string> read_args(const Validator& v, const YAML::Node& node, const std::string& key) {
  if (!node.IsSequence()) v.fail(node, key, "expected a list of arguments");
  std::vector<std::string> args;
  for (size_t i = 0; i < node.size(); ++i) {
    std::string item_key = key + "[" + std::to_string(i) + "]";
    if (!node[i].IsScalar()) v.fail(node[i], item_key, "expected a single value");
    auto arg = node[i].as<std::string>();
    for (auto& owned : kLauncherOptions)
      if (arg == owned || arg.rfind(owned + "=", 0) == 0)
        v.fail(node[i], item_key, owned + " is set by the launcher (from the manifest's dds and params)");
    args.push_back(std::move(arg));
  }
  return args;
}

std::map<std::string, std::string> read_env(const Validator& v, const YAML::Node& node, const std::string& key) {
  v.expect_map(node, key);
  std::map<std::string, std::string> env;
  for (auto it = node.begin(); it != node.end(); ++it) {
    auto name = it->first.as<std::string>();
    if (!is_env_name(name)) v.fail(it->first, key + "." + name, "not a valid environment variable name");
    if (!it->second.IsScalar()) v.fail(it->second, key + "." + name, "expected a single value");
    env[name] = it->second.as<std::string>();
  }
  return env;
}

ComponentSpec read_component(const Validator& v, const YAML::Node& node, size_t index, const Manifest& m) {
  std::string key = "components[" + std::to_string(index) + "]";
  v.expect_map(node, key);
  v.expect_only(node, key, {"name", "executable", "host", "params", "args", "restart", "env"});
  ComponentSpec c;
  c.index = index;
  c.line = node.Mark().line + 1;
  c.name = v.name(v.child(node, key, "name", true), key + ".name");
  c.executable = v.scalar(v.child(node, key, "executable", true), key + ".executable");
  YAML::Node host = v.child(node, key, "host", true);
  c.host = v.scalar(host, key + ".host");
  if (!m.find_host(c.host)) v.fail(host, key + ".host", "unknown host '" + c.host + "' (hosts: " + m.host_names() + ")");
  c.params = YAML::Node(YAML::NodeType::Map);
  if (auto params = v.child(node, key, "params", false); params.IsDefined() && !params.IsNull()) {
    v.expect_map(params, key + ".params");
    c.params = params;
  }
  if (auto args = v.child(node, key, "args", false)) c.args = read_args(v, args, key + ".args");
  if (auto restart = v.child(node, key, "restart", false)) c.restart = restart_policy(v, restart, key + ".restart");
  if (auto env = v.child(node, key, "env", false)) c.env = read_env(v, env, key + ".env");
  return c;
}

void read_components(const Validator& v, const YAML::Node& root, Manifest& m) {
  YAML::Node components = v.child(root, "", "components", true);
  if (!components.IsSequence() || components.size() == 0)
    v.fail(components, "components", "expected a list of at least one component");
  std::set<std::string> names;
  for (size_t i = 0; i < components.size(); ++i) {
    ComponentSpec c = read_component(v, components[i], i, m);
    if (!names.insert(c.name).second)
      v.fail(components[i]["name"], "components[" + std::to_string(i) + "].name",
             "'" + c.name + "' names another component too (names must be unique)");
    m.components.push_back(std::move(c));
  }
}

// "<file>:<line>: <key>: <message>", leaving out the line and key when unknown.
std::string located_message(const std::string& file, int line, const std::string& key, const std::string& message) {
  std::string text = file;
  if (line > 0) text.append(":").append(std::to_string(line));
  text.append(": ");
  if (!key.empty()) text.append(key).append(": ");
  return text.append(message);
}

}  // namespace

ManifestError::ManifestError(const std::string& file, int line, const std::string& key, const std::string& message)
    : std::runtime_error(located_message(file, line, key, message)), key_(key) {}

std::string_view to_string(RestartPolicy policy) {
  switch (policy) {
    case RestartPolicy::always: return "always";
    case RestartPolicy::on_failure: return "on-failure";
    case RestartPolicy::never: return "never";
  }
  return "?";
}

const HostSpec* Manifest::find_host(std::string_view host) const {
  for (auto& h : hosts)
    if (h.name == host) return &h;
  return nullptr;
}

std::string Manifest::host_names() const {
  std::vector<std::string> names;
  for (auto& h : hosts) names.push_back(h.name);
  return join(names);
}

Manifest parse_manifest(const std::string& yaml_text, const std::string& source, const std::string& repo_root) {
  Validator v(source, repo_root);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw ManifestError(source, e.mark.line + 1, "", "not valid YAML: " + e.msg);
  }
  if (!root.IsMap()) throw ManifestError(source, 0, "", "a manifest is a YAML map (name, dds, hosts, components)");
  v.expect_only(root, "", {"name", "dds", "hosts", "shared_memory", "components"});
  Manifest m;
  m.path = source;
  m.name = v.name(v.child(root, "", "name", true), "name");
  read_dds(v, root, m);
  read_hosts(v, root, m);
  read_shared_memory(v, root, repo_root, m);
  read_components(v, root, m);
  return m;
}

Manifest load_manifest(const std::string& path, const std::string& repo_root) {
  std::ifstream in(path);
  if (!in) throw ManifestError(path, 0, "", "cannot read the manifest file");
  std::stringstream text;
  text << in.rdbuf();
  return parse_manifest(text.str(), path, repo_root);
}

std::vector<const ComponentSpec*> select_components(const Manifest& manifest, const std::string& host) {
  if (!host.empty() && !manifest.find_host(host))
    throw ManifestError(manifest.path, 0, "hosts", "no host '" + host + "' (hosts: " + manifest.host_names() + ")");
  std::vector<const ComponentSpec*> selected;
  for (auto& c : manifest.components)
    if (host.empty() || c.host == host) selected.push_back(&c);
  return selected;
}

std::string resolve_executable(const Manifest& manifest, const ComponentSpec& component, const std::string& repo_root) {
  std::string key = "components[" + std::to_string(component.index) + "].executable";
  if (component.executable.find('/') != std::string::npos) {
    auto path = absolute_from(repo_root, component.executable);
    if (!fs::is_regular_file(path) || access(path.c_str(), X_OK) != 0)
      throw ManifestError(manifest.path, component.line, key, "not an executable file: " + path);
    return path;
  }
  try {
    return fs::absolute(process::find_executable(component.executable)).string();
  } catch (const std::runtime_error&) {
    const char* bin = std::getenv("HUMANAV_BIN_DIR");
    throw ManifestError(manifest.path, component.line, key,
                        "'" + component.executable + "' not found in $HUMANAV_BIN_DIR (" + (bin ? bin : "unset") +
                            ") or PATH (is it built?)");
  }
}

}  // namespace humanav::launch
