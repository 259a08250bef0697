#pragma once
// Typed reader: owned copies or loans.

#include <humanav/dds/error.hpp>
#include <humanav/dds/participant.hpp>
#include <humanav/dds/qos.hpp>
#include <humanav/dds/writer.hpp>
#include <humanav/msg/message.hpp>

#include <array>
#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace humanav::dds {

/// A sample taken from a reader, owned by the caller.
template <msg::IdlType T>
struct Received {
  msg::Owned<T> data;
  dds_sample_info_t info;
};

template <msg::IdlType T>
class Reader {
 public:
  static constexpr size_t kBatch = 16;

  Reader(const Participant& participant, msg::TopicSpec<T> spec, std::optional<Qos> qos = std::nullopt)
      : name_(spec.name),
        topic_(create_topic(participant, spec.name, msg::TypeSupport<T>::descriptor())),
        reader_(check(dds_create_reader(participant.handle(), topic_.handle(),
                                        (qos ? *qos : reader_qos(spec.qos)).get(), nullptr),
                      "dds_create_reader")) {}

  /// Takes every available valid sample as an owned copy.
  std::vector<Received<T>> take() {
    std::vector<Received<T>> out;
    for (;;) {
      std::array<void*, kBatch> ptrs{};
      std::array<dds_sample_info_t, kBatch> infos{};
      int n = check(dds_take(reader_.handle(), ptrs.data(), infos.data(), kBatch, kBatch), "dds_take");
      for (int i = 0; i < n; ++i) {
        if (!infos[i].valid_data) continue;
        Received<T> r;
        std::memcpy(r.data.get(), ptrs[i], sizeof(T));   // steal the contents ...
        std::memset(ptrs[i], 0, sizeof(T));              // ... so returning the loan frees nothing
        r.info = infos[i];
        out.push_back(std::move(r));
      }
      if (n > 0) dds_return_loan(reader_.handle(), ptrs.data(), n);
      if (n < static_cast<int>(kBatch)) return out;
    }
  }

  /// Takes one sample into `sample`, reusing its sequence and string buffers (Cyclone
  /// deserialises into a preallocated sample, growing buffers only when they are too small).
  /// Returns false when nothing was available; invalid samples (disposals) are skipped.
  bool take_into(msg::Owned<T>& sample, dds_sample_info_t& info) {
    for (;;) {
      void* ptr = sample.get();
      int n = check(dds_take(reader_.handle(), &ptr, &info, 1, 1), "dds_take");
      if (n == 0) return false;
      if (info.valid_data) return true;
    }
  }

  /// Calls fn(const T&, const dds_sample_info_t&) for every available valid sample, each
  /// deserialised into one buffer the reader keeps: no allocation per sample once the buffer
  /// has grown to the stream's size (returning a loan frees its buffers, so a stream of images
  /// taken with loans allocates and page-faults a megabyte per sample). Returns the count.
  template <class Fn>
  size_t take_each(Fn&& fn) {
    size_t count = 0;
    dds_sample_info_t info;
    while (take_into(scratch_, info)) {
      ++count;
      fn(*scratch_, info);
    }
    return count;
  }

  /// Calls fn(const T&, const dds_sample_info_t&) for every available valid sample without
  /// copying it out of the reader cache (loaned); returns the number of valid samples.
  template <class Fn>
  size_t take_loaned(Fn&& fn) {
    size_t valid = 0;
    for (;;) {
      std::array<void*, kBatch> ptrs{};
      std::array<dds_sample_info_t, kBatch> infos{};
      int n = check(dds_take(reader_.handle(), ptrs.data(), infos.data(), kBatch, kBatch), "dds_take");
      struct LoanGuard {
        dds_entity_t rd; void** p; int n;
        ~LoanGuard() { if (n > 0) dds_return_loan(rd, p, n); }
      } guard{reader_.handle(), ptrs.data(), n};
      for (int i = 0; i < n; ++i) {
        if (!infos[i].valid_data) continue;
        ++valid;
        fn(*static_cast<const T*>(ptrs[i]), infos[i]);
      }
      if (n < static_cast<int>(kBatch)) return valid;
    }
  }

  uint32_t matched_writers() const { return matched_count(reader_.handle(), false); }
  bool wait_for_writers(uint32_t count, std::chrono::milliseconds timeout) const {
    return wait_for_matches(reader_.handle(), false, count, timeout);
  }
  dds_entity_t handle() const { return reader_.handle(); }
  const std::string& topic_name() const { return name_; }

 private:
  std::string name_;
  Entity topic_;
  Entity reader_;
  msg::Owned<T> scratch_;  // take_each's reused sample
};

}  // namespace humanav::dds
