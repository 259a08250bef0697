#include "cyclone_cdr.hpp"

#include <humanav/dds/raw.hpp>
#include <humanav/dds/writer.hpp>

#include <atomic>
#include <stdexcept>
#include <string>
#include <thread>

namespace humanav::test {

std::vector<uint8_t> serialize_with_cyclone(const dds::Participant& participant, const msg::TypeInfo& type,
                                            const void* sample) {
  static std::atomic<int> counter{0};
  std::string name = "test/cdr/" + std::to_string(counter++);
  msg::TopicInfo topic{name, type.name, msg::QosProfile::command, "test", &type};
  dds::Qos qos = dds::Qos().reliable().keep_all();
  dds::RawReader reader(participant, topic, qos);
  dds::Entity topic_entity(dds::create_topic(participant, name, type.descriptor));
  dds::Entity writer(dds::check(dds_create_writer(participant.handle(), topic_entity.handle(), qos.get(), nullptr),
                                "dds_create_writer"));
  dds::check(dds_write(writer.handle(), sample), "dds_write");
  std::vector<dds::RawSample> taken;
  for (int attempt = 0; attempt < 2000 && taken.empty(); ++attempt) {
    if (reader.take(taken) == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  if (taken.size() != 1) throw std::runtime_error("no sample came back for " + std::string(type.name));
  return std::move(taken[0].cdr);
}

}  // namespace humanav::test
