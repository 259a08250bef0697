#pragma once
// Text helpers of the recorder and player command lines.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace humanav::mcap::cli {

/// "a,b, c" -> {"a", "b", "c"}; empty items are dropped.
std::vector<std::string> split_list(std::string_view comma_separated);
/// Several --topics options, each a comma-separated list -> one list.
std::vector<std::string> split_lists(const std::vector<std::string>& options);

/// True when `name` matches one of `patterns`: exact names or shell globs ("camera/*").
bool matches_any(std::string_view name, const std::vector<std::string>& patterns);

/// 1536 -> "1.5 KiB", 3.2e9 -> "3.0 GiB".
std::string format_bytes(uint64_t bytes);
/// Seconds as "12.3 s" or "1:02:03".
std::string format_seconds(double seconds);

}  // namespace humanav::mcap::cli
