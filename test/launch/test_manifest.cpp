// Manifest parsing and validation: the example parses, defaults apply, and every mistake is a
// ManifestError naming the file, the line and the key.
#include <humanav/launch/manifest.hpp>

#include "launch_test_support.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

namespace launch = humanav::launch;

namespace {

using launch_test::repo_root;


// A valid manifest; tests replace pieces of it.
const std::string kHead = R"(name: unit
dds:
  config: deploy/cyclonedds/loopback.xml
hosts:
  robot: {address: 10.0.0.1}
  laptop: {address: 10.0.0.2}
)";

const std::string kComponents = R"(components:
  - name: camera
    executable: test_pattern
    host: robot
)";

launch::Manifest parse(const std::string& text) { return launch::parse_manifest(text, "unit.yaml", repo_root()); }

// Parsing `text` fails with exactly `key`, and the message contains `fragment`.
void expect_error(const std::string& text, const std::string& key, const std::string& fragment) {
  try {
    parse(text);
    ADD_FAILURE() << "no error for:\n" << text;
  } catch (const launch::ManifestError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("unit.yaml", 0), 0u) << e.what();
  }
}

}  // namespace

TEST(Manifest, ParsesTheExampleDeployment) {
  auto m = launch::load_manifest(repo_root() + "/deploy/manifests/example.yaml", repo_root());
  EXPECT_EQ(m.name, "example");
  EXPECT_EQ(m.domain, 0);
  EXPECT_TRUE(std::filesystem::path(m.dds_config).is_absolute());
  EXPECT_EQ(std::filesystem::path(m.dds_config).filename(), "loopback.xml");
  ASSERT_EQ(m.hosts.size(), 2u);
  EXPECT_EQ(m.hosts[0].name, "robot");
  EXPECT_EQ(m.hosts[1].name, "laptop");
  ASSERT_EQ(m.components.size(), 2u);
  EXPECT_EQ(m.components[0].name, "test_pattern");
  EXPECT_EQ(m.components[0].host, "robot");
  EXPECT_EQ(m.components[0].params["width"].as<int>(), 640);
  EXPECT_EQ(m.components[0].params["height"].as<int>(), 480);
  EXPECT_EQ(m.components[1].name, "stream_monitor");
  EXPECT_EQ(m.components[1].host, "laptop");
  EXPECT_EQ(m.components[1].params["topic"].as<std::string>(), "demo/test_pattern");
  EXPECT_FALSE(m.shared_memory.start_roudi);
}

TEST(Manifest, EveryDeployedManifestIsValid) {
  int count = 0;
  for (auto& entry : std::filesystem::directory_iterator(repo_root() + "/deploy/manifests")) {
    if (entry.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW(launch::load_manifest(entry.path().string(), repo_root())) << entry.path();
    ++count;
  }
  EXPECT_GE(count, 1);
}

TEST(Manifest, AppliesDefaults) {
  auto m = parse(kHead + kComponents);
  EXPECT_EQ(m.domain, 0);
  ASSERT_EQ(m.components.size(), 1u);
  auto& c = m.components[0];
  EXPECT_EQ(c.restart, launch::RestartPolicy::on_failure);
  EXPECT_TRUE(c.params.IsMap());
  EXPECT_EQ(c.params.size(), 0u);
  EXPECT_TRUE(c.args.empty());
  EXPECT_TRUE(c.env.empty());
  EXPECT_EQ(c.line, 8);
}

TEST(Manifest, ReadsEveryComponentKey) {
  auto m = parse(kHead + R"(components:
  - name: camera
    executable: test_pattern
    host: robot
    params: {width: 320, nested: {a: 1}}
    args: [--log-level, debug]
    restart: always
    env: {HUMANAV_X: "1", OTHER: two}
)");
  auto& c = m.components[0];
  EXPECT_EQ(c.params["nested"]["a"].as<int>(), 1);
  EXPECT_EQ(c.args, (std::vector<std::string>{"--log-level", "debug"}));
  EXPECT_EQ(c.restart, launch::RestartPolicy::always);
  EXPECT_EQ(c.env.at("HUMANAV_X"), "1");
  EXPECT_EQ(c.env.at("OTHER"), "two");
}

TEST(Manifest, SharedMemoryDefaultsToTheDeployedRoudiConfig) {
  auto m = parse(kHead + "shared_memory: {start_roudi: true}\n" + kComponents);
  EXPECT_TRUE(m.shared_memory.start_roudi);
  EXPECT_EQ(m.shared_memory.roudi_config, repo_root() + "/deploy/iceoryx/roudi.toml");
}

TEST(Manifest, UnknownKeysAreErrors) {
  expect_error("nmae: x\n" + kHead + kComponents, "nmae", "unknown key");
  expect_error(kHead + kComponents + "    paramz: {}\n", "components[0].paramz", "unknown key (expected one of:");
  expect_error(R"(name: unit
dds: {config: deploy/cyclonedds/loopback.xml, domian: 3}
hosts: {robot: {address: 10.0.0.1}}
)" + kComponents,
               "dds.domian", "unknown key");
  expect_error(kHead + "shared_memory: {roudi: true}\n" + kComponents, "shared_memory.roudi", "unknown key");
}

TEST(Manifest, UnknownHostNamesTheKnownOnes) {
  expect_error(kHead + "components:\n  - {name: camera, executable: test_pattern, host: lapto}\n", "components[0].host",
               "unknown host 'lapto' (hosts: robot, laptop)");
}

TEST(Manifest, ErrorsCarryTheLine) {
  try {
    parse(kHead + kComponents + "    restart: sometimes\n");
    FAIL();
  } catch (const launch::ManifestError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("unit.yaml:11: components[0].restart: 'sometimes' is not one of", 0), 0u)
        << e.what();
  }
}

TEST(Manifest, MissingRequiredKeysAreErrors) {
  expect_error(kHead, "components", "missing");
  expect_error(kHead + "components:\n  - {name: camera, host: robot}\n", "components[0].executable", "missing");
  expect_error(kHead + "components:\n  - {executable: test_pattern, host: robot}\n", "components[0].name", "missing");
  expect_error(kHead + "components:\n  - {name: camera, executable: test_pattern}\n", "components[0].host", "missing");
  expect_error("name: unit\nhosts: {robot: {address: 10.0.0.1}}\n" + kComponents, "dds", "missing");
  expect_error("name: unit\ndds: {config: deploy/cyclonedds/loopback.xml}\nhosts: {robot: {}}\n" + kComponents,
               "hosts.robot.address", "missing");
}

TEST(Manifest, BadValuesAreErrors) {
  expect_error("name: unit\ndds: {config: deploy/cyclonedds/none.xml}\nhosts: {robot: {address: a}}\n" + kComponents,
               "dds.config", "file not found");
  expect_error("name: unit\ndds: {config: deploy/cyclonedds/loopback.xml, domain: 300}\nhosts: {robot: {address: a}}\n" +
                   kComponents,
               "dds.domain", "from 0 to 232, got 300");
  expect_error("name: unit\ndds: {config: deploy/cyclonedds/loopback.xml, domain: one}\nhosts: {robot: {address: a}}\n" +
                   kComponents,
               "dds.domain", "got 'one'");
  expect_error(kHead + kComponents + "    params: [1, 2]\n", "components[0].params", "expected a map");
  expect_error(kHead + kComponents + "    args: [--domain, 3]\n", "components[0].args[0]", "set by the launcher");
  expect_error(kHead + kComponents + "    args: [--dds-config=x.xml]\n", "components[0].args[0]", "set by the launcher");
  expect_error(kHead + kComponents + "    env: {1BAD: x}\n", "components[0].env.1BAD", "environment variable name");
  expect_error(kHead + "components:\n  - {name: 'a b', executable: test_pattern, host: robot}\n", "components[0].name",
               "not a valid name");
  expect_error(kHead + "components: []\n", "components", "at least one component");
}

TEST(Manifest, DuplicateComponentNamesAreErrors) {
  expect_error(kHead + kComponents + "  - {name: camera, executable: stream_monitor, host: laptop}\n",
               "components[1].name", "'camera' names another component too");
}

TEST(Manifest, InvalidYamlNamesTheLine) {
  try {
    parse(kHead + "components: [\n  - {name: x\n");
    FAIL();
  } catch (const launch::ManifestError& e) {
    EXPECT_NE(std::string(e.what()).find("unit.yaml:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not valid YAML"), std::string::npos) << e.what();
  }
}

TEST(Manifest, AMissingFileIsAnError) {
  EXPECT_THROW(launch::load_manifest("/no/such/manifest.yaml", repo_root()), launch::ManifestError);
}

TEST(Manifest, SelectsTheComponentsOfOneHost) {
  auto m = parse(kHead + kComponents + "  - {name: monitor, executable: stream_monitor, host: laptop}\n");
  EXPECT_EQ(launch::select_components(m, "").size(), 2u);
  auto robot = launch::select_components(m, "robot");
  ASSERT_EQ(robot.size(), 1u);
  EXPECT_EQ(robot[0]->name, "camera");
  try {
    launch::select_components(m, "tablet");
    FAIL();
  } catch (const launch::ManifestError& e) {
    EXPECT_NE(std::string(e.what()).find("no host 'tablet' (hosts: robot, laptop)"), std::string::npos) << e.what();
  }
}

TEST(Manifest, ResolvesExecutablesByNameOrPath) {
  auto m = parse(kHead + R"(components:
  - {name: by_name, executable: sh, host: robot}
  - {name: by_absolute_path, executable: /bin/sh, host: robot}
  - {name: by_repo_path, executable: ./humanav, host: robot}
  - {name: not_built, executable: humanav_no_such_component, host: robot}
  - {name: not_a_file, executable: deploy/none, host: robot}
)");
  EXPECT_EQ(std::filesystem::path(launch::resolve_executable(m, m.components[0], repo_root())).filename(), "sh");
  EXPECT_EQ(launch::resolve_executable(m, m.components[1], repo_root()), "/bin/sh");
  EXPECT_EQ(launch::resolve_executable(m, m.components[2], repo_root()), repo_root() + "/humanav");
  try {
    launch::resolve_executable(m, m.components[3], repo_root());
    FAIL();
  } catch (const launch::ManifestError& e) {
    EXPECT_EQ(e.key(), "components[3].executable");
    EXPECT_NE(std::string(e.what()).find("'humanav_no_such_component' not found in $HUMANAV_BIN_DIR"),
              std::string::npos)
        << e.what();
  }
  try {
    launch::resolve_executable(m, m.components[4], repo_root());
    FAIL();
  } catch (const launch::ManifestError& e) {
    EXPECT_EQ(e.key(), "components[4].executable");
    EXPECT_NE(std::string(e.what()).find("not an executable file"), std::string::npos) << e.what();
  }
}
