#include <humanav/topic/options.hpp>
#include <humanav/runtime/environment.hpp>
#include <humanav/topics.hpp>

#include <algorithm>
#include <cstdlib>
#include <vector>

namespace humanav::topic {
namespace {

size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string closest_topic(std::string_view name) {
  std::string best;
  size_t best_distance = std::max<size_t>(2, name.size() / 4) + 1;
  for (const auto& t : topics::all()) {
    size_t d = edit_distance(name, t.name);
    if (d < best_distance) {
      best_distance = d;
      best = t.name;
    }
  }
  return best;
}

}  // namespace

BusOptions BusOptions::from_environment() {
  BusOptions options;
  options.domain = runtime::domain_from_environment(options.domain);
  options.dds_config = runtime::dds_config_from_environment();
  return options;
}

const msg::TopicInfo& lookup_topic(std::string_view name) {
  if (!name.empty() && name.front() == '/') name.remove_prefix(1);  // ROS habit: /camera/top/image
  if (const msg::TopicInfo* t = topics::find(name)) return *t;
  std::string message = "unknown topic '" + std::string(name) + "': not in idl/topics.yaml";
  if (auto suggestion = closest_topic(name); !suggestion.empty()) message += " (did you mean '" + suggestion + "'?)";
  throw UsageError(message + "; `humanav topic list` shows every topic");
}

}  // namespace humanav::topic
