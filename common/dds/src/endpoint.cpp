#include <humanav/dds/writer.hpp>

#include <thread>

namespace humanav::dds {

dds_entity_t create_topic(const Participant& participant, std::string_view name,
                          const dds_topic_descriptor_t* descriptor) {
  std::string n(name);
  return check(dds_create_topic(participant.handle(), descriptor, n.c_str(), nullptr, nullptr),
               ("dds_create_topic '" + n + "'").c_str());
}

uint32_t matched_count(dds_entity_t endpoint, bool is_writer) {
  if (is_writer) {
    dds_publication_matched_status_t status;
    check(dds_get_publication_matched_status(endpoint, &status), "dds_get_publication_matched_status");
    return status.current_count;
  }
  dds_subscription_matched_status_t status;
  check(dds_get_subscription_matched_status(endpoint, &status), "dds_get_subscription_matched_status");
  return status.current_count;
}

bool wait_for_matches(dds_entity_t endpoint, bool is_writer, uint32_t count, std::chrono::milliseconds timeout) {
  auto deadline = std::chrono::steady_clock::now() + timeout;
  while (matched_count(endpoint, is_writer) < count) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

}  // namespace humanav::dds
