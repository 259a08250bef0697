#include <humanav/dds/raw.hpp>
#include <humanav/dds/writer.hpp>

#include <dds/ddsi/ddsi_serdata.h>

#include <array>
#include <atomic>
#include <cstdlib>
#include <string>
#include <unistd.h>

namespace humanav::dds {
namespace {

constexpr size_t kBatch = 32;

// Cyclone 0.10 has no public getter for a topic's sertype; a serdata taken from a reader of
// the same topic entity carries it. The probe endpoints live in a private partition.
const ddsi_sertype* probe_sertype(const Participant& participant, dds_entity_t topic, const msg::TypeInfo& type) {
  static std::atomic<int> counter{0};
  std::string partition = "humanav.sertype_probe." + std::to_string(getpid()) + "." + std::to_string(counter++);
  Qos qos = Qos().reliable().keep_all().volatile_durability().partition(partition.c_str());
  Entity writer(check(dds_create_writer(participant.handle(), topic, qos.get(), nullptr), "probe writer"));
  Entity reader(check(dds_create_reader(participant.handle(), topic, qos.get(), nullptr), "probe reader"));
  void* sample = dds_alloc(type.descriptor->m_size);  // zero: empty strings and sequences
  dds_return_t rc = dds_write(writer.handle(), sample);
  dds_free(sample);
  check(rc, "probe write");
  ddsi_serdata* sd = nullptr;
  dds_sample_info_t info;
  for (int attempt = 0; attempt < 1000; ++attempt) {
    if (check(dds_takecdr(reader.handle(), &sd, 1, &info, DDS_ANY_STATE), "probe takecdr") == 1) break;
    usleep(1000);
  }
  if (!sd) throw DdsError(DDS_RETCODE_TIMEOUT, "probing the sertype of " + std::string(type.name));
  const ddsi_sertype* sertype = sd->type;
  ddsi_serdata_unref(sd);
  return sertype;
}

int64_t wall_clock_ns() { return dds_time(); }

// A sample delivered through shared memory (iceoryx) carries the sample in its chunk rather than
// CDR in the serdata; re-serialise it through the sample representation.
void copy_cdr(ddsi_serdata* sd, const dds_topic_descriptor_t* descriptor, std::vector<uint8_t>& out) {
#ifdef DDS_HAS_SHM
  if (sd->iox_chunk) {
    void* sample = dds_alloc(descriptor->m_size);
    ddsi_serdata_to_sample(sd, sample, nullptr, nullptr);
    ddsi_serdata* serialized = ddsi_serdata_from_sample(sd->type, SDK_DATA, sample);
    dds_sample_free(sample, descriptor, DDS_FREE_ALL);
    if (!serialized) throw DdsError(DDS_RETCODE_ERROR, "re-serialising a shared-memory sample");
    out.resize(ddsi_serdata_size(serialized));
    ddsi_serdata_to_ser(serialized, 0, out.size(), out.data());
    ddsi_serdata_unref(serialized);
    return;
  }
#else
  (void)descriptor;
#endif
  out.resize(ddsi_serdata_size(sd));
  ddsi_serdata_to_ser(sd, 0, out.size(), out.data());
}

}  // namespace

RawReader::RawReader(const Participant& participant, const msg::TopicInfo& topic, std::optional<Qos> qos)
    : topic_(topic),
      topic_entity_(create_topic(participant, topic.name, topic.type->descriptor)),
      reader_(check(dds_create_reader(participant.handle(), topic_entity_.handle(),
                                      (qos ? *qos : reader_qos(topic.qos)).get(), nullptr),
                    "dds_create_reader")) {}

size_t RawReader::take(std::vector<RawSample>& out) {
  size_t taken = 0;
  for (;;) {
    std::array<ddsi_serdata*, kBatch> sds{};
    std::array<dds_sample_info_t, kBatch> infos{};
    int n = check(dds_takecdr(reader_.handle(), sds.data(), kBatch, infos.data(), DDS_ANY_STATE), "dds_takecdr");
    int64_t now = wall_clock_ns();
    for (int i = 0; i < n; ++i) {
      if (infos[i].valid_data) {
        RawSample s;
        copy_cdr(sds[i], topic_.type->descriptor, s.cdr);
        s.source_timestamp_ns = infos[i].source_timestamp;
        s.receive_time_ns = now;
        out.push_back(std::move(s));
        ++taken;
      }
      ddsi_serdata_unref(sds[i]);
    }
    if (n < static_cast<int>(kBatch)) return taken;
  }
}

uint32_t RawReader::matched_writers() const { return matched_count(reader_.handle(), false); }

RawWriter::RawWriter(const Participant& participant, const msg::TopicInfo& topic, std::optional<Qos> qos)
    : topic_(topic),
      topic_entity_(create_topic(participant, topic.name, topic.type->descriptor)),
      writer_(check(dds_create_writer(participant.handle(), topic_entity_.handle(),
                                      (qos ? *qos : writer_qos(topic.qos)).get(), nullptr),
                    "dds_create_writer")),
      sertype_(probe_sertype(participant, topic_entity_.handle(), *topic.type)) {}

RawWriter::~RawWriter() = default;

bool RawWriter::write(std::span<const uint8_t> cdr, int64_t source_timestamp_ns) {
  if (cdr.size() < 4) throw DdsError(DDS_RETCODE_BAD_PARAMETER, "raw write of a sample shorter than its CDR header");
  ddsrt_iovec_t iov;
  iov.iov_base = const_cast<uint8_t*>(cdr.data());
  iov.iov_len = static_cast<ddsrt_iov_len_t>(cdr.size());
  ddsi_serdata* sd = ddsi_serdata_from_ser_iov(sertype_, SDK_DATA, 1, &iov, cdr.size());
  if (!sd) throw DdsError(DDS_RETCODE_BAD_PARAMETER, "malformed CDR for " + std::string(topic_.type_name));
  sd->timestamp.v = source_timestamp_ns;
  return written(dds_forwardcdr(writer_.handle(), sd), "dds_forwardcdr");  // keeps our timestamp; consumes sd
}

bool RawWriter::wait_for_readers(uint32_t count, std::chrono::milliseconds timeout) const {
  return wait_for_matches(writer_.handle(), true, count, timeout);
}

}  // namespace humanav::dds
