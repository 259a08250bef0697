#include <humanav/dds/qos.hpp>

#include <stdexcept>
#include <utility>

namespace humanav::dds {

Qos::Qos() : qos_(dds_create_qos()) {}
Qos::~Qos() {
  if (qos_) dds_delete_qos(qos_);
}
Qos::Qos(Qos&& other) noexcept : qos_(std::exchange(other.qos_, nullptr)) {}
Qos& Qos::operator=(Qos&& other) noexcept {
  if (this != &other) {
    if (qos_) dds_delete_qos(qos_);
    qos_ = std::exchange(other.qos_, nullptr);
  }
  return *this;
}
Qos::Qos(const Qos& other) : qos_(dds_create_qos()) { dds_copy_qos(qos_, other.qos_); }

Qos& Qos::keep_last(int32_t depth) {
  if (depth < 1) throw std::invalid_argument("history depth must be >= 1");
  dds_qset_history(qos_, DDS_HISTORY_KEEP_LAST, depth);
  return *this;
}
Qos& Qos::keep_all() {
  dds_qset_history(qos_, DDS_HISTORY_KEEP_ALL, DDS_LENGTH_UNLIMITED);
  return *this;
}
Qos& Qos::reliable(dds_duration_t max_blocking) {
  dds_qset_reliability(qos_, DDS_RELIABILITY_RELIABLE, max_blocking);
  return *this;
}
Qos& Qos::best_effort() {
  dds_qset_reliability(qos_, DDS_RELIABILITY_BEST_EFFORT, 0);
  return *this;
}
Qos& Qos::transient_local() {
  dds_qset_durability(qos_, DDS_DURABILITY_TRANSIENT_LOCAL);
  return *this;
}
Qos& Qos::volatile_durability() {
  dds_qset_durability(qos_, DDS_DURABILITY_VOLATILE);
  return *this;
}
Qos& Qos::partition(const char* name) {
  dds_qset_partition1(qos_, name);
  return *this;
}

Qos reader_qos(msg::QosProfile profile, std::optional<int32_t> depth) {
  Qos q;
  switch (profile) {
    case msg::QosProfile::sensor:
      q.best_effort().volatile_durability().keep_last(depth.value_or(1));
      break;
    case msg::QosProfile::command:
      q.reliable(DDS_SECS(1)).volatile_durability().keep_last(depth.value_or(64));
      break;
    case msg::QosProfile::latched:
      q.reliable(DDS_SECS(1)).transient_local().keep_last(depth.value_or(1));
      break;
  }
  return q;
}

Qos writer_qos(msg::QosProfile profile) {
  Qos q = reader_qos(profile);
  if (profile == msg::QosProfile::command) {
    q.keep_all();
    dds_qset_resource_limits(q.get(), kCommandWriterMaxSamples, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  }
  return q;
}

}  // namespace humanav::dds
