#include <humanav/mcap/cli/progress_line.hpp>

#include <unistd.h>

namespace humanav::mcap::cli {

ProgressLine::ProgressLine(bool enabled, std::FILE* out)
    : enabled_(enabled), out_(out), terminal_(::isatty(fileno(out)) == 1) {}

void ProgressLine::update(const std::string& text) {
  if (!enabled_) return;
  if (terminal_) {
    std::fprintf(out_, "\r\033[K%s", text.c_str());
    open_ = true;
  } else {
    std::fprintf(out_, "%s\n", text.c_str());
  }
  std::fflush(out_);
}

void ProgressLine::finish() {
  if (open_) std::fputc('\n', out_);
  open_ = false;
  std::fflush(out_);
}

}  // namespace humanav::mcap::cli
