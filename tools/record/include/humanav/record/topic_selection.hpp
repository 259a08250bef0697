#pragma once
// Which topics of idl/topics.yaml the recorder subscribes to.

#include <humanav/msg/type_support.hpp>

#include <span>
#include <string>
#include <vector>

namespace humanav::record {

/// The topics named by `include` (exact names or globs such as "camera/*"; empty: every
/// topic), minus those matching `exclude`, in the order of `all`. Throws std::invalid_argument
/// for a name or pattern that matches no topic (a typo would otherwise record nothing), and
/// when nothing is left to record.
std::vector<const msg::TopicInfo*> select_topics(std::span<const msg::TopicInfo> all,
                                                 const std::vector<std::string>& include,
                                                 const std::vector<std::string>& exclude);

}  // namespace humanav::record
