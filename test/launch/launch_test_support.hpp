#pragma once
// Shared by the launch tests. Where to find the repository and the executables: ctest sets
// HUMANAV_SOURCE_DIR and HUMANAV_BIN_DIR; run by hand, a test falls back to this build's.

#include <sys/types.h>

#include <cstdlib>
#include <fstream>
#include <string>

namespace launch_test {

inline std::string repo_root() {
  const char* dir = std::getenv("HUMANAV_SOURCE_DIR");
  return dir ? dir : HUMANAV_TEST_SOURCE_DIR;
}

/// Lets Subprocess find humanav_launch and the components by name.
inline void default_bin_dir() { setenv("HUMANAV_BIN_DIR", HUMANAV_TEST_BIN_DIR, 0); }

/// The process exists and is not a zombie (an orphan's zombie may linger where nothing reaps it).
inline bool process_alive(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string field, state;
  if (!(stat >> field >> field >> state)) return false;
  return state != "Z" && state != "X";
}

}  // namespace launch_test
