#include <humanav/dds/participant.hpp>

#include <filesystem>
#include <map>
#include <mutex>
#include <utility>

namespace humanav::dds {
namespace {

struct DomainRegistry {
  std::mutex mutex;
  std::map<dds_domainid_t, std::pair<dds_entity_t, int>> domains;  // handle, users
  static DomainRegistry& instance() {
    static DomainRegistry registry;
    return registry;
  }
};

}  // namespace

DomainLease::DomainLease(dds_domainid_t id, const std::string& config) : id_(id) {
  auto& reg = DomainRegistry::instance();
  std::lock_guard lock(reg.mutex);
  auto it = reg.domains.find(id);
  if (it != reg.domains.end()) {
    ++it->second.second;
  } else {
    dds_entity_t domain = check(dds_create_domain(id, config_uri(config).c_str()), "dds_create_domain");
    reg.domains[id] = {domain, 1};
  }
  held_ = true;
}

DomainLease::~DomainLease() {
  if (!held_) return;
  auto& reg = DomainRegistry::instance();
  std::lock_guard lock(reg.mutex);
  auto it = reg.domains.find(id_);
  if (it != reg.domains.end() && --it->second.second == 0) {
    dds_delete(it->second.first);
    reg.domains.erase(it);
  }
}

DomainLease::DomainLease(DomainLease&& other) noexcept : id_(other.id_), held_(std::exchange(other.held_, false)) {}

DomainLease& DomainLease::operator=(DomainLease&& other) noexcept {
  if (this != &other) {
    DomainLease old(std::move(*this));
    id_ = other.id_;
    held_ = std::exchange(other.held_, false);
  }
  return *this;
}

std::string config_uri(const std::string& config) {
  if (config.empty() || config.front() == '<' || config.rfind("file://", 0) == 0) return config;
  std::error_code ec;
  auto path = std::filesystem::absolute(config, ec);
  if (ec || !std::filesystem::exists(path))
    throw DdsError(DDS_RETCODE_BAD_PARAMETER, "reading DDS config file '" + config + "'");
  return "file://" + path.string();
}

Participant::Participant(dds_domainid_t domain, const std::string& config)
    : domain_id_(domain),
      domain_(config.empty() ? DomainLease() : DomainLease(domain, config)),
      participant_(check(dds_create_participant(domain, nullptr, nullptr), "dds_create_participant")) {}

}  // namespace humanav::dds
