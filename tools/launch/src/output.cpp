#include <humanav/launch/output.hpp>

#include <algorithm>
#include <cstdlib>
#include <unistd.h>

namespace humanav::launch {
namespace {

// Red is left out: it would read as an error. The launcher's own lines are bold.
constexpr const char* kPalette[] = {"36", "32", "33", "35", "34", "96", "92", "93", "95", "94"};
constexpr const char* kLauncherColour = "1";

}  // namespace

PrefixedOutput::PrefixedOutput(const std::vector<std::string>& sources, std::FILE* out, std::FILE* err)
    : out_(out), err_(err), colour_out_(wants_colour(out)), colour_err_(wants_colour(err)) {
  size_t next = 0;
  for (auto& source : sources) {
    width_ = std::max(width_, source.size());
    if (!colours_.count(source))
      colours_[source] = source == "launch" ? kLauncherColour : kPalette[next++ % std::size(kPalette)];
  }
}

bool PrefixedOutput::wants_colour(std::FILE* stream) {
  const char* no_colour = std::getenv("NO_COLOR");
  return isatty(fileno(stream)) && !(no_colour && *no_colour);
}

std::string PrefixedOutput::prefix(const std::string& source) const {
  std::string p = source;
  p.resize(std::max(width_, source.size()), ' ');
  return p + " | ";
}

void PrefixedOutput::print(const std::string& source, const std::string& line, bool is_stderr) {
  std::FILE* stream = is_stderr ? err_ : out_;
  bool colour = is_stderr ? colour_err_ : colour_out_;
  std::lock_guard lock(mutex_);
  if (colour) {
    auto it = colours_.find(source);
    std::fprintf(stream, "\033[%sm%s\033[0m%s\n", it == colours_.end() ? kLauncherColour : it->second,
                 prefix(source).c_str(), line.c_str());
  } else {
    std::fprintf(stream, "%s%s\n", prefix(source).c_str(), line.c_str());
  }
  std::fflush(stream);
}

}  // namespace humanav::launch
