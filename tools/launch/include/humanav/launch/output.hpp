#pragma once
// Prints the children's output with the child's name in front, names padded to one width and
// coloured when the stream is a terminal:
//   test_pattern   | [12:00:00.000] [test_pattern] [info] running on domain 0
//   launch         | started stream_monitor (pid 4242)

#include <cstdio>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace humanav::launch {

class PrefixedOutput {
 public:
  /// `sources`: every name that will print (for the width and the colours). Lines from a
  /// child's stdout go to `out`, from its stderr (and the launcher's own) to `err`.
  PrefixedOutput(const std::vector<std::string>& sources, std::FILE* out = stdout, std::FILE* err = stderr);

  void print(const std::string& source, const std::string& line, bool is_stderr);
  /// The prefix without colour, e.g. "test_pattern   | " (for tests and log parsing).
  std::string prefix(const std::string& source) const;

  /// A terminal, and NO_COLOR (https://no-color.org) not set.
  static bool wants_colour(std::FILE* stream);

 private:
  std::FILE* out_;
  std::FILE* err_;
  bool colour_out_, colour_err_;
  size_t width_ = 0;
  std::map<std::string, const char*> colours_;   // ANSI SGR code per source
  std::mutex mutex_;                              // one line at a time
};

}  // namespace humanav::launch
