#pragma once
// What every `humanav topic` command shares: which bus to join and how a topic name is looked up.

#include <humanav/msg/type_support.hpp>

#include <stdexcept>
#include <string>
#include <string_view>

namespace humanav::topic {

/// A mistake of the user (unknown topic, bad field path): reported without a stack of context,
/// exit code 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct BusOptions {
  int domain = 0;
  std::string dds_config;  // Cyclone XML file; empty: CYCLONEDDS_URI applies

  /// Defaults from the environment: HUMANAV_DOMAIN, HUMANAV_DDS_CONFIG.
  static BusOptions from_environment();
};

/// The topic of idl/topics.yaml of that name (a leading '/' is ignored); throws UsageError
/// that suggests the closest names.
const msg::TopicInfo& lookup_topic(std::string_view name);

}  // namespace humanav::topic
