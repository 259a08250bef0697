// The Cyclone DDS profiles of deploy/cyclonedds with the Debian Cyclone 0.10.2: a participant
// can be created with each, robot_laptop.xml names a missing address instead of guessing, and
// its unicast-only discovery works between two processes (here both on 127.0.0.1; the
// two-host test runs it between network namespaces). shm.xml needs RouDi: see
// test_shared_memory.cpp.
#include <humanav/contract/harness.hpp>
#include <humanav/dds/participant.hpp>
#include <humanav/dds/reader.hpp>
#include <humanav/process/subprocess.hpp>
#include <humanav/topics.hpp>

#include "launch_test_support.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

using namespace std::chrono_literals;
namespace contract = humanav::contract;
namespace dds = humanav::dds;

namespace {

using launch_test::repo_root;

std::string profile(const std::string& name) { return repo_root() + "/deploy/cyclonedds/" + name; }

const char* const kAddressVariables[] = {"HUMANAV_SELF_ADDRESS", "HUMANAV_ROBOT_ADDRESS", "HUMANAV_LAPTOP_ADDRESS"};

// Sets the robot_laptop.xml variables for this process for the scope of a test.
struct AllOnLoopback {
  AllOnLoopback() {
    for (const char* name : kAddressVariables) setenv(name, "127.0.0.1", 1);
  }
  ~AllOnLoopback() {
    for (const char* name : kAddressVariables) unsetenv(name);
  }
};

}  // namespace

TEST(Profiles, LoopbackCreatesAParticipant) {
  dds::Participant participant(contract::unique_domain(), profile("loopback.xml"));
  EXPECT_GT(participant.handle(), 0);
}

TEST(Profiles, RobotLaptopCreatesAParticipantWithTheAddressesSet) {
  AllOnLoopback env;
  dds::Participant participant(contract::unique_domain(), profile("robot_laptop.xml"));
  EXPECT_GT(participant.handle(), 0);
}

TEST(Profiles, RobotLaptopRefusesToStartWithoutTheAddresses) {
  for (const char* name : kAddressVariables) unsetenv(name);
  EXPECT_THROW(dds::Participant(contract::unique_domain(), profile("robot_laptop.xml")), dds::DdsError);
}

TEST(Profiles, RobotLaptopDiscoversPeersByUnicast) {
  AllOnLoopback env;
  int domain = contract::unique_domain();
  dds::Participant participant(domain, profile("robot_laptop.xml"));
  dds::Reader<humanav_msg_Image> images(participant, humanav::topics::demo_test_pattern);

  launch_test::default_bin_dir();
  humanav::process::SpawnOptions options;
  options.argv = {"test_pattern", "--domain", std::to_string(domain), "--dds-config", profile("robot_laptop.xml"),
                  "--set", "rate_hz=20"};
  humanav::process::Subprocess camera(options);   // inherits the addresses
  ASSERT_TRUE(images.wait_for_writers(1, 10s)) << "no discovery without multicast";
  std::vector<dds::Received<humanav_msg_Image>> received;
  for (auto deadline = std::chrono::steady_clock::now() + 5s;
       received.empty() && std::chrono::steady_clock::now() < deadline;) {
    camera.poll_output(20ms);
    received = images.take();
  }
  ASSERT_FALSE(received.empty());
  EXPECT_EQ(received[0].data->width, 640u);
  EXPECT_EQ(received[0].data->height, 480u);
  EXPECT_EQ(camera.stop().code, 0);
}
