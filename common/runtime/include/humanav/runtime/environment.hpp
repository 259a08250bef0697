#pragma once
// Defaults every humanav program takes from the environment (humanav_launch sets them for its
// children): HUMANAV_DOMAIN (DDS domain id) and HUMANAV_DDS_CONFIG (Cyclone XML profile).

#include <string>

namespace humanav::runtime {

/// HUMANAV_DOMAIN when set and non-empty, else `fallback`.
int domain_from_environment(int fallback = 0);
/// HUMANAV_DDS_CONFIG when set, else empty (Cyclone then reads CYCLONEDDS_URI).
std::string dds_config_from_environment();

}  // namespace humanav::runtime
