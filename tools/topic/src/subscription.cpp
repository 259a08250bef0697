#include <humanav/topic/subscription.hpp>

#include <iostream>

namespace humanav::topic {

Subscription::Subscription(const BusOptions& bus, const msg::TopicInfo& topic, std::optional<dds::Qos> qos)
    : topic_(topic),
      participant_(bus.domain, bus.dds_config),
      reader_(participant_, topic, std::move(qos)),
      loop_(participant_) {}

void Subscription::run(const std::function<void(const dds::RawSample&)>& on_sample) {
  signals_.start([this] { loop_.stop(); });
  loop_.attach(reader_.handle(), [this, &on_sample] {
    batch_.clear();
    reader_.take(batch_);
    for (const auto& sample : batch_) {
      if (loop_.stopped()) return;
      on_sample(sample);
    }
  });
  auto started = std::chrono::steady_clock::now();
  loop_.every(std::chrono::seconds(1), [this, started, warned = false]() mutable {
    if (warned || std::chrono::steady_clock::now() - started < std::chrono::seconds(3)) return;
    if (reader_.matched_writers() == 0) {
      std::cerr << "humanav_topic: no writer on '" << topic_.name << "' has matched yet (domain "
                << participant_.domain() << ", qos " << msg::to_string(topic_.qos) << "); still waiting\n";
    }
    warned = true;
  });
  loop_.run();
}

bool starts_with_header(const cdr::StructType& type) {
  return !type.members.empty() && type.members[0].type->kind == cdr::Type::Kind::structure &&
         type.members[0].type->structure->name == "humanav::msg::Header";
}

}  // namespace humanav::topic
