#include <humanav/process/subprocess.hpp>

#include <gtest/gtest.h>

#include <csignal>

using namespace std::chrono_literals;
using humanav::process::SpawnOptions;
using humanav::process::Subprocess;

TEST(Subprocess, CapturesLinesAndExitCode) {
  Subprocess p(SpawnOptions{{"/bin/sh", "-c", "echo one; echo two >&2; printf three; exit 3"}, {}, "", true});
  auto status = p.wait(5s);
  ASSERT_TRUE(status);
  EXPECT_TRUE(status->exited);
  EXPECT_EQ(status->code, 3);
  EXPECT_EQ(p.lines().size(), 3u);
  EXPECT_NE(std::find(p.lines().begin(), p.lines().end(), "three"), p.lines().end());
}

TEST(Subprocess, EnvironmentAndWorkingDirectory) {
  Subprocess p(SpawnOptions{{"/bin/sh", "-c", "echo $HUMANAV_X; pwd"}, {{"HUMANAV_X", "42"}}, "/tmp", true});
  ASSERT_TRUE(p.wait(5s));
  ASSERT_EQ(p.lines().size(), 2u);
  EXPECT_EQ(p.lines()[0], "42");
  EXPECT_EQ(p.lines()[1], "/tmp");
}

TEST(Subprocess, StopEscalatesToKill) {
  Subprocess p(SpawnOptions{{"/bin/sh", "-c", "trap '' TERM; while true; do sleep 0.05; done"}, {}, "", true});
  std::this_thread::sleep_for(100ms);
  auto status = p.stop(300ms);
  EXPECT_TRUE(status.signaled);
  EXPECT_EQ(status.signal, SIGKILL);
}

TEST(Subprocess, MissingExecutableThrows) {
  EXPECT_THROW(Subprocess(SpawnOptions{{"/no/such/binary"}, {}, "", true}), std::runtime_error);
  EXPECT_THROW(Subprocess(SpawnOptions{{"no_such_binary_humanav"}, {}, "", true}), std::runtime_error);
}
