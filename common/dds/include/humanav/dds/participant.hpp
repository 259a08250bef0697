#pragma once
// A DDS domain participant, optionally on a domain created from an explicit Cyclone XML config.

#include <humanav/dds/error.hpp>

#include <dds/dds.h>

#include <string>

namespace humanav::dds {

/// A process-wide share of a domain created from an explicit config (reference counted,
/// because deleting a domain deletes every participant on it).
class DomainLease {
 public:
  DomainLease() = default;
  DomainLease(dds_domainid_t id, const std::string& config);
  ~DomainLease();
  DomainLease(DomainLease&& other) noexcept;
  DomainLease& operator=(DomainLease&& other) noexcept;
  DomainLease(const DomainLease&) = delete;
  DomainLease& operator=(const DomainLease&) = delete;

 private:
  dds_domainid_t id_ = 0;
  bool held_ = false;
};

class Participant {
 public:
  /// Joins `domain`. When `config` is non-empty (Cyclone XML text or a file:// URI or a path to
  /// an XML file) the domain is created with it; otherwise CYCLONEDDS_URI applies.
  explicit Participant(dds_domainid_t domain = 0, const std::string& config = "");
  Participant(Participant&&) noexcept = default;
  Participant& operator=(Participant&&) noexcept = default;

  dds_entity_t handle() const { return participant_.handle(); }
  dds_domainid_t domain() const { return domain_id_; }

 private:
  dds_domainid_t domain_id_;
  DomainLease domain_;   // destroyed after the participant
  Entity participant_;
};

/// Turns a path to an XML file into a file:// URI; XML text and URIs pass unchanged.
std::string config_uri(const std::string& config);

}  // namespace humanav::dds
