// Shared memory: a manifest with `shared_memory: {start_roudi: true}` has humanav_launch start
// iox-roudi with deploy/iceoryx/roudi.toml before the components; a 640x480 image published
// with deploy/cyclonedds/shm.xml reaches a reader in another process; SIGINT stops the
// components, then RouDi. Needs the machine's only RouDi: ctest runs it alone (RESOURCE_LOCK).
//
// The reader is this test executable run again (SharedMemoryReader below): a process that has
// used shared memory stays a RouDi client until it exits, and RouDi sends SIGTERM to its
// clients when it stops, so the test process itself must not be one.
#include "launch_test_support.hpp"

#include <humanav/contract/harness.hpp>
#include <humanav/dds/participant.hpp>
#include <humanav/dds/reader.hpp>
#include <humanav/process/subprocess.hpp>
#include <humanav/topics.hpp>

#include <gtest/gtest.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>

using namespace std::chrono_literals;
namespace dds = humanav::dds;
using humanav::process::SpawnOptions;
using humanav::process::Subprocess;
using launch_test::repo_root;

namespace {

constexpr const char* kDomainVariable = "HUMANAV_SHM_TEST_DOMAIN";

bool has_line(const Subprocess& p, const std::string& fragment) {
  for (auto& line : p.lines())
    if (line.find(fragment) != std::string::npos) return true;
  return false;
}

std::string text(const Subprocess& p) {
  std::string s;
  for (auto& line : p.lines()) s += line + "\n";
  return s;
}

// Reads the launcher's output until a line contains `fragment`; false when it ends first.
bool wait_for_line(Subprocess& p, const std::string& fragment, std::chrono::seconds timeout) {
  for (auto deadline = std::chrono::steady_clock::now() + timeout; std::chrono::steady_clock::now() < deadline;) {
    if (has_line(p, fragment)) return true;
    if (!p.poll_output(50ms)) return has_line(p, fragment);
  }
  return has_line(p, fragment);
}

}  // namespace

TEST(SharedMemory, LauncherStartsRoudiAndImagesFlow) {
  launch_test::default_bin_dir();
  int domain = humanav::contract::unique_domain();
  Subprocess launcher(SpawnOptions{{"humanav_launch", repo_root() + "/test/launch/data/shared_memory.yaml", "--domain",
                                    std::to_string(domain), "--duration", "60"},
                                   {},
                                   "",
                                   true});
  ASSERT_TRUE(wait_for_line(launcher, "started camera", 15s)) << text(launcher);
  EXPECT_TRUE(has_line(launcher, "RouDi is ready for clients")) << text(launcher);

  Subprocess reader(SpawnOptions{{std::filesystem::read_symlink("/proc/self/exe").string(),
                                  "--gtest_filter=SharedMemoryReader.DISABLED_ReceivesAVgaImage",
                                  "--gtest_also_run_disabled_tests"},
                                 {{kDomainVariable, std::to_string(domain)}},
                                 "",
                                 true});
  std::optional<humanav::process::ExitStatus> read;
  for (auto deadline = std::chrono::steady_clock::now() + 20s; !read && std::chrono::steady_clock::now() < deadline;) {
    launcher.poll_output(20ms);
    read = reader.wait(20ms);
  }
  ASSERT_TRUE(read) << "the reader did not finish\n" << text(reader);
  EXPECT_TRUE(read->success()) << read->describe() << "\n" << text(reader) << "--- launcher:\n" << text(launcher);

  launcher.signal(SIGINT);
  auto status = launcher.wait(15s);
  ASSERT_TRUE(status) << text(launcher);
  EXPECT_EQ(status->code, 0) << text(launcher);
  EXPECT_TRUE(has_line(launcher, "camera stopped (exit code 0)")) << text(launcher);
  EXPECT_TRUE(has_line(launcher, "roudi stopped")) << text(launcher);
}

// Runs only as the child of the test above, which names the domain.
TEST(SharedMemoryReader, DISABLED_ReceivesAVgaImage) {
  const char* domain = std::getenv(kDomainVariable);
  ASSERT_NE(domain, nullptr) << "run by SharedMemory.LauncherStartsRoudiAndImagesFlow";
  dds::Participant participant(std::atoi(domain), repo_root() + "/deploy/cyclonedds/shm.xml");
  dds::Reader<humanav_msg_Image> images(participant, humanav::topics::demo_test_pattern);
  std::vector<dds::Received<humanav_msg_Image>> received;
  for (auto deadline = std::chrono::steady_clock::now() + 10s;
       received.empty() && std::chrono::steady_clock::now() < deadline;) {
    received = images.take();
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_FALSE(received.empty()) << "no image through shared memory";
  EXPECT_EQ(received[0].data->width, 640u);
  EXPECT_EQ(received[0].data->height, 480u);
  EXPECT_EQ(received[0].data->data._length, 640u * 480u * 3u);
}
