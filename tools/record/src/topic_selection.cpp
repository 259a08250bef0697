#include <humanav/record/topic_selection.hpp>

#include <humanav/mcap/cli/text.hpp>

#include <algorithm>
#include <stdexcept>

namespace humanav::record {
namespace {

void check_each_pattern_matches(std::span<const msg::TopicInfo> all, const std::vector<std::string>& patterns,
                                const char* option) {
  for (auto& pattern : patterns) {
    bool matched = std::any_of(all.begin(), all.end(),
                               [&](const msg::TopicInfo& t) { return mcap::cli::matches_any(t.name, {pattern}); });
    if (!matched)
      throw std::invalid_argument(std::string(option) + ": no topic '" + pattern +
                                  "' in idl/topics.yaml (humanav_topic list shows them)");
  }
}

}  // namespace

std::vector<const msg::TopicInfo*> select_topics(std::span<const msg::TopicInfo> all,
                                                 const std::vector<std::string>& include,
                                                 const std::vector<std::string>& exclude) {
  check_each_pattern_matches(all, include, "--topics");
  check_each_pattern_matches(all, exclude, "--exclude");
  std::vector<const msg::TopicInfo*> out;
  for (auto& t : all) {
    bool wanted = include.empty() || mcap::cli::matches_any(t.name, include);
    if (wanted && !mcap::cli::matches_any(t.name, exclude)) out.push_back(&t);
  }
  if (out.empty()) throw std::invalid_argument("--exclude leaves no topic to record");
  return out;
}

}  // namespace humanav::record
