#pragma once
// `humanav topic list`: the topic table of idl/topics.yaml next to what is live on the bus,
// found through the DCPSPublication built-in topic (one sample per remote writer).

#include <humanav/dds/participant.hpp>
#include <humanav/msg/type_support.hpp>

#include <chrono>
#include <iosfwd>
#include <set>
#include <span>
#include <string>
#include <vector>

namespace humanav::topic {

/// Writers seen on one topic.
struct LiveTopic {
  std::string name;
  std::set<std::string> type_names;  // more than one: writers disagree on the type
  size_t writers = 0;
};

/// Listens for `listen` and returns the topics that alive writers publish, sorted by name.
/// Writers of the sertype probes of dds::RawWriter (private partitions) are left out.
std::vector<LiveTopic> discover_writers(const dds::Participant& participant, std::chrono::milliseconds listen);

/// Prints the table topics (with their live writer count, '-' for none) and then the live topics
/// that are not in the table. `live_only` hides table topics without writers.
void print_topic_list(std::ostream& out, std::span<const msg::TopicInfo> table, const std::vector<LiveTopic>& live,
                      bool live_only);

}  // namespace humanav::topic
