#include <humanav/runtime/environment.hpp>

#include <cstdlib>

namespace humanav::runtime {

int domain_from_environment(int fallback) {
  const char* d = std::getenv("HUMANAV_DOMAIN");
  return d && *d ? std::atoi(d) : fallback;
}

std::string dds_config_from_environment() {
  const char* c = std::getenv("HUMANAV_DDS_CONFIG");
  return c ? c : "";
}

}  // namespace humanav::runtime
