// From manifest to processes: command lines, parameter files, the environment the DDS
// profiles read, overrides, the host filter and the RouDi service.
#include <humanav/launch/plan.hpp>

#include "launch_test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace launch = humanav::launch;

namespace {

using launch_test::repo_root;


const std::string kManifest = R"(name: plan
dds: {config: deploy/cyclonedds/robot_laptop.xml, domain: 7}
hosts:
  robot: {address: 10.231.0.1}
  laptop: {address: 10.231.0.2}
components:
  - name: camera
    executable: /bin/sh
    host: robot
    params: {width: 320, camera: {fx: 500.5}}
    args: [-c, "exit 0"]
    env: {HUMANAV_DOMAIN: "99", EXTRA: "yes"}
  - name: monitor
    executable: /bin/true
    host: laptop
)";

struct PlanTest : ::testing::Test {
  launch::Manifest manifest = launch::parse_manifest(kManifest, "plan.yaml", repo_root());
  launch::TemporaryDirectory params_dir;
  launch::LaunchOptions options{"", std::nullopt, std::nullopt, repo_root()};

  launch::LaunchPlan plan() { return launch::plan_launch(manifest, options, params_dir.path()); }
};

std::vector<std::string> tail(const std::vector<std::string>& argv, size_t n) {
  return std::vector<std::string>(argv.end() - static_cast<std::ptrdiff_t>(n), argv.end());
}

}  // namespace

TEST_F(PlanTest, PassesArgsThenParamsDomainProfileAndName) {
  auto p = plan();
  ASSERT_EQ(p.children.size(), 2u);
  auto& argv = p.children[0].spawn.argv;
  ASSERT_EQ(argv.size(), 11u);
  EXPECT_EQ(argv[0], "/bin/sh");
  EXPECT_EQ(argv[1], "-c");
  EXPECT_EQ(argv[2], "exit 0");
  EXPECT_EQ(argv[3], "--params");
  EXPECT_EQ(tail(argv, 6), (std::vector<std::string>{"--domain", "7", "--dds-config",
                                                      repo_root() + "/deploy/cyclonedds/robot_laptop.xml", "--name",
                                                      "camera"}));
  // No params: no --params file.
  auto& monitor = p.children[1].spawn.argv;
  EXPECT_EQ(std::count(monitor.begin(), monitor.end(), "--params"), 0);
  EXPECT_EQ(monitor.size(), 7u);
}

TEST_F(PlanTest, WritesTheParamsAsYaml) {
  auto argv = plan().children[0].spawn.argv;
  std::string path = argv[4];
  EXPECT_EQ(std::filesystem::path(path).parent_path(), params_dir.path());
  YAML::Node params = YAML::LoadFile(path);
  EXPECT_EQ(params["width"].as<int>(), 320);
  EXPECT_DOUBLE_EQ(params["camera"]["fx"].as<double>(), 500.5);
}

TEST_F(PlanTest, SetsTheAddressesTheProfilesRead) {
  auto p = plan();
  auto& camera = p.children[0].spawn.env;
  auto& monitor = p.children[1].spawn.env;
  EXPECT_EQ(camera.at("HUMANAV_ROBOT_ADDRESS"), "10.231.0.1");
  EXPECT_EQ(camera.at("HUMANAV_LAPTOP_ADDRESS"), "10.231.0.2");
  EXPECT_EQ(camera.at("HUMANAV_SELF_ADDRESS"), "10.231.0.1");
  EXPECT_EQ(monitor.at("HUMANAV_SELF_ADDRESS"), "10.231.0.2");
  EXPECT_EQ(monitor.at("HUMANAV_DOMAIN"), "7");
  EXPECT_EQ(monitor.at("CYCLONEDDS_URI"), "file://" + repo_root() + "/deploy/cyclonedds/robot_laptop.xml");
  // The component's own env wins.
  EXPECT_EQ(camera.at("HUMANAV_DOMAIN"), "99");
  EXPECT_EQ(camera.at("EXTRA"), "yes");
}

TEST_F(PlanTest, CommandLineOverridesDomainAndProfile) {
  options.domain = 42;
  options.dds_config = repo_root() + "/deploy/cyclonedds/loopback.xml";
  auto p = plan();
  EXPECT_EQ(p.domain, 42);
  EXPECT_EQ(p.dds_config, repo_root() + "/deploy/cyclonedds/loopback.xml");
  EXPECT_EQ(tail(p.children[1].spawn.argv, 6)[1], "42");
  EXPECT_EQ(tail(p.children[1].spawn.argv, 6)[3], p.dds_config);
  options.dds_config = "/no/such/profile.xml";
  EXPECT_THROW(plan(), std::invalid_argument);
}

TEST_F(PlanTest, HostFilterKeepsThatHostsComponents) {
  options.host = "laptop";
  auto p = plan();
  ASSERT_EQ(p.children.size(), 1u);
  EXPECT_EQ(p.children[0].name, "monitor");
  EXPECT_EQ(p.children[0].host, "laptop");
  options.host = "tablet";
  EXPECT_THROW(plan(), launch::ManifestError);
}

TEST_F(PlanTest, OnlyTheSelectedHostsExecutablesMustExist) {
  manifest.components[1].executable = "humanav_not_built_here";
  options.host = "robot";
  EXPECT_NO_THROW(plan());
  options.host = "";
  EXPECT_THROW(plan(), launch::ManifestError);
}

TEST_F(PlanTest, AHostWithoutComponentsIsAnError) {
  manifest.components.pop_back();
  options.host = "laptop";
  try {
    plan();
    FAIL();
  } catch (const launch::ManifestError& e) {
    EXPECT_NE(std::string(e.what()).find("no component runs on host 'laptop'"), std::string::npos) << e.what();
  }
}

TEST_F(PlanTest, SharedMemoryStartsRoudiFirstAsAService) {
  manifest.shared_memory.start_roudi = true;
  manifest.shared_memory.roudi_config = repo_root() + "/deploy/iceoryx/roudi.toml";
  auto p = plan();
  ASSERT_EQ(p.children.size(), 3u);
  auto& roudi = p.children[0];
  EXPECT_EQ(roudi.name, "roudi");
  EXPECT_TRUE(roudi.service);
  EXPECT_EQ(roudi.ready_line, launch::kRoudiReadyLine);
  EXPECT_EQ(roudi.restart, launch::RestartPolicy::never);
  EXPECT_EQ(std::filesystem::path(roudi.spawn.argv[0]).filename(), "iox-roudi");
  EXPECT_EQ(roudi.spawn.argv.back(), manifest.shared_memory.roudi_config);
  EXPECT_FALSE(p.children[1].service);
}

TEST(HostAddressVariable, IsUpperCaseWithUnderscores) {
  EXPECT_EQ(launch::host_address_variable("robot"), "HUMANAV_ROBOT_ADDRESS");
  EXPECT_EQ(launch::host_address_variable("nao-2.lab"), "HUMANAV_NAO_2_LAB_ADDRESS");
}

TEST(TemporaryDirectory, IsRemovedWithItsFiles) {
  std::string path;
  {
    launch::TemporaryDirectory dir;
    path = dir.path();
    std::ofstream(path + "/file") << "x";
    EXPECT_TRUE(std::filesystem::exists(path + "/file"));
  }
  EXPECT_FALSE(std::filesystem::exists(path));
}
