#pragma once
// One status line on stderr: redrawn in place on a terminal, one line per update otherwise
// (logs and pipes get readable history instead of carriage returns).

#include <cstdio>
#include <string>

namespace humanav::mcap::cli {

class ProgressLine {
 public:
  explicit ProgressLine(bool enabled, std::FILE* out = stderr);
  /// Replaces the status line with `text`.
  void update(const std::string& text);
  /// Ends the status line so that following output starts on a new line.
  void finish();
  bool enabled() const { return enabled_; }

 private:
  bool enabled_;
  std::FILE* out_;
  bool terminal_;
  bool open_ = false;
};

}  // namespace humanav::mcap::cli
