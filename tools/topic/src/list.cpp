#include <humanav/topic/commands.hpp>
#include <humanav/topic/topic_list.hpp>
#include <humanav/topics.hpp>

#include <ostream>

namespace humanav::topic {

int run_list(const ListOptions& options, std::ostream& out) {
  dds::Participant participant(options.bus.domain, options.bus.dds_config);
  auto listen = std::chrono::milliseconds(static_cast<int64_t>(options.listen_s * 1000));
  print_topic_list(out, topics::all(), discover_writers(participant, listen), options.live_only);
  return 0;
}

}  // namespace humanav::topic
