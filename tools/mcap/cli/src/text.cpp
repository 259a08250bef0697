#include <humanav/mcap/cli/text.hpp>

#include <cstdio>
#include <string>

#include <fnmatch.h>

namespace humanav::mcap::cli {

std::vector<std::string> split_list(std::string_view text) {
  std::vector<std::string> out;
  size_t start = 0;
  while (start <= text.size()) {
    size_t comma = text.find(',', start);
    if (comma == std::string_view::npos) comma = text.size();
    std::string_view item = text.substr(start, comma - start);
    size_t first = item.find_first_not_of(" \t");
    size_t last = item.find_last_not_of(" \t");
    if (first != std::string_view::npos) out.emplace_back(item.substr(first, last - first + 1));
    start = comma + 1;
  }
  return out;
}

std::vector<std::string> split_lists(const std::vector<std::string>& options) {
  std::vector<std::string> out;
  for (auto& o : options)
    for (auto& item : split_list(o)) out.push_back(item);
  return out;
}

bool matches_any(std::string_view name, const std::vector<std::string>& patterns) {
  std::string n(name);
  for (auto& p : patterns)
    if (p == n || fnmatch(p.c_str(), n.c_str(), 0) == 0) return true;
  return false;
}

std::string format_bytes(uint64_t bytes) {
  static const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB"};
  double value = static_cast<double>(bytes);
  int unit = 0;
  while (value >= 1024.0 && unit < 4) {
    value /= 1024.0;
    ++unit;
  }
  char buf[32];
  if (unit == 0)
    std::snprintf(buf, sizeof buf, "%llu B", static_cast<unsigned long long>(bytes));
  else
    std::snprintf(buf, sizeof buf, "%.1f %s", value, units[unit]);
  return buf;
}

std::string format_seconds(double seconds) {
  char buf[32];
  if (seconds < 3600) {
    std::snprintf(buf, sizeof buf, "%.1f s", seconds);
  } else {
    auto total = static_cast<long long>(seconds);
    std::snprintf(buf, sizeof buf, "%lld:%02lld:%02lld", total / 3600, total / 60 % 60, total % 60);
  }
  return buf;
}

}  // namespace humanav::mcap::cli
