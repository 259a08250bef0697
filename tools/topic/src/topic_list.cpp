#include <humanav/topic/topic_list.hpp>

#include <humanav/dds/error.hpp>

#include <dds/dds.h>

#include <algorithm>
#include <array>
#include <map>
#include <ostream>
#include <thread>

namespace humanav::topic {
namespace {

constexpr std::string_view kProbePartitionPrefix = "humanav.sertype_probe.";

bool in_probe_partition(const dds_qos_t* qos) {
  uint32_t n = 0;
  char** partitions = nullptr;
  if (!qos || !dds_qget_partition(qos, &n, &partitions)) return false;
  bool probe = false;
  for (uint32_t i = 0; i < n; ++i) {
    probe = probe || std::string_view(partitions[i]).substr(0, kProbePartitionPrefix.size()) == kProbePartitionPrefix;
    dds_free(partitions[i]);
  }
  dds_free(partitions);
  return probe;
}

// Rows of text printed as left-aligned columns.
class Table {
 public:
  explicit Table(std::vector<std::string> header) { rows_.push_back(std::move(header)); }
  void add(std::vector<std::string> row) { rows_.push_back(std::move(row)); }
  void print(std::ostream& out) const {
    std::vector<size_t> width(rows_[0].size(), 0);
    for (const auto& row : rows_)
      for (size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
    for (const auto& row : rows_) {
      std::string line;
      for (size_t c = 0; c < row.size(); ++c) {
        line += row[c];
        if (c + 1 < row.size()) line += std::string(width[c] - row[c].size() + 2, ' ');
      }
      while (!line.empty() && line.back() == ' ') line.pop_back();
      out << line << "\n";
    }
  }

 private:
  std::vector<std::vector<std::string>> rows_;
};

std::string join(const std::set<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace

std::vector<LiveTopic> discover_writers(const dds::Participant& participant, std::chrono::milliseconds listen) {
  dds::Entity reader(dds::check(dds_create_reader(participant.handle(), DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr),
                                "dds_create_reader DCPSPublication"));
  // Discovery has no "done" event: remote participants announce themselves (SPDP) and then
  // their endpoints (SEDP) within a few hundred milliseconds on one machine.
  std::this_thread::sleep_for(listen);

  std::map<std::string, LiveTopic> by_name;
  constexpr size_t kBatch = 64;
  for (;;) {
    std::array<void*, kBatch> samples{};  // null pointers: Cyclone loans its buffers
    std::array<dds_sample_info_t, kBatch> infos{};
    int n = dds::check(dds_take(reader.handle(), samples.data(), infos.data(), kBatch, kBatch), "dds_take DCPSPublication");
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data || infos[i].instance_state != DDS_IST_ALIVE) continue;
      const auto* writer = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
      if (in_probe_partition(writer->qos)) continue;
      LiveTopic& topic = by_name[writer->topic_name];
      topic.name = writer->topic_name;
      topic.type_names.insert(writer->type_name);
      ++topic.writers;
    }
    if (n > 0) dds_return_loan(reader.handle(), samples.data(), n);
    if (n < static_cast<int>(kBatch)) break;
  }
  std::vector<LiveTopic> live;
  for (auto& [name, topic] : by_name) live.push_back(std::move(topic));
  return live;
}

void print_topic_list(std::ostream& out, std::span<const msg::TopicInfo> table, const std::vector<LiveTopic>& live,
                      bool live_only) {
  std::map<std::string_view, const LiveTopic*> live_by_name;
  for (const auto& t : live) live_by_name[t.name] = &t;

  Table known({"TOPIC", "TYPE", "QOS", "PRODUCER", "WRITERS"});
  size_t live_known = 0;
  for (const auto& t : table) {
    auto it = live_by_name.find(t.name);
    const LiveTopic* l = it == live_by_name.end() ? nullptr : it->second;
    if (l) ++live_known;
    if (live_only && !l) continue;
    std::string writers = l ? std::to_string(l->writers) : "-";
    if (l && (l->type_names.size() != 1 || *l->type_names.begin() != t.type_name))
      writers += "  (live type: " + join(l->type_names) + ")";
    known.add({std::string(t.name), std::string(t.type_name), std::string(msg::to_string(t.qos)), std::string(t.producer),
               writers});
  }
  known.print(out);
  out << "\n" << table.size() << " topics in idl/topics.yaml, " << live_known << " live\n";

  Table unknown({"TOPIC", "TYPE", "WRITERS"});
  size_t unknown_count = 0;
  for (const auto& l : live) {
    bool in_table = std::any_of(table.begin(), table.end(), [&](const msg::TopicInfo& t) { return t.name == l.name; });
    if (in_table) continue;
    unknown.add({l.name, join(l.type_names), std::to_string(l.writers)});
    ++unknown_count;
  }
  if (unknown_count > 0) {
    out << "\nlive topics not in idl/topics.yaml:\n";
    unknown.print(out);
  }
}

}  // namespace humanav::topic
