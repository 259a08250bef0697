#include "roles.hpp"

#include "measurements.hpp"
#include "payloads.hpp"

#include <humanav/dds/reader.hpp>
#include <humanav/dds/wait_loop.hpp>
#include <humanav/dds/writer.hpp>

#include <dds/ddsc/dds_statistics.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <humanav/runtime/allocator.hpp>
#include <memory>
#include <mutex>
#include <stdexcept>

namespace humanav::bench {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

std::atomic<bool> g_stop_requested{false};

void request_stop(int) { g_stop_requested = true; }  // async-signal-safe: one atomic store

void install_stop_handlers() {
  std::signal(SIGTERM, request_stop);
  std::signal(SIGINT, request_stop);
}

/// Stops `loop` after `seconds` or when a stop signal arrived.
void stop_loop_when_done(dds::WaitLoop& loop, double seconds) {
  auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  loop.every(20ms, [&loop, end] {
    if (g_stop_requested || Clock::now() >= end) loop.stop();
  });
}

void print(const std::string& line) {
  std::printf("%s\n", line.c_str());
  std::fflush(stdout);
}

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// dds_write_set_batch changes only domains that exist, so it must follow the participant.
dds::Participant join_domain(const RoleOptions& options) {
  dds::Participant participant(options.domain);
  if (options.batch) dds_write_set_batch(true);
  return participant;
}

// With batching on, a write waits in the writer's packet buffer; ping and pong flush it at once,
// as ddsperf does after each of its pings and pongs.
template <class T>
void write_and_flush(dds::Writer<T>& writer, const T& sample, const RoleOptions& options) {
  writer.write(sample);
  if (options.batch) dds_write_flush(writer.handle());
}

template <class T>
void wait_for_peer(const dds::Writer<T>& writer) {
  if (!writer.wait_for_readers(1, 20s)) throw std::runtime_error("no reader matched within 20 s on " + writer.topic_name());
}

template <class T>
void wait_for_peer(const dds::Reader<T>& reader) {
  if (!reader.wait_for_writers(1, 20s)) throw std::runtime_error("no writer matched within 20 s on " + reader.topic_name());
}

// Runs fn(sample, info) for every sample of a typed reader on Cyclone's receive thread, through
// a data-available listener: how ddsperf dispatches by default (the --listener investigation).
template <class T, class Fn>
class ReceiveThreadDispatch {
 public:
  ReceiveThreadDispatch(dds::Reader<T>& reader, Fn fn) : reader_(reader), fn_(std::move(fn)) {
    dds_listener_t* listener = dds_create_listener(this);
    dds_lset_data_available(listener, &ReceiveThreadDispatch::on_data_available);
    dds_return_t rc = dds_set_listener(reader.handle(), listener);
    dds_delete_listener(listener);
    dds::check(rc, "dds_set_listener");
  }
  ~ReceiveThreadDispatch() { dds_set_listener(reader_.handle(), nullptr); }
  ReceiveThreadDispatch(const ReceiveThreadDispatch&) = delete;
  ReceiveThreadDispatch& operator=(const ReceiveThreadDispatch&) = delete;

 private:
  static void on_data_available(dds_entity_t, void* self) {
    auto* d = static_cast<ReceiveThreadDispatch*>(self);
    d->reader_.take_each(d->fn_);
  }
  dds::Reader<T>& reader_;
  Fn fn_;
};

/// fn for every sample: on the WaitLoop's thread (what components do) or, with --listener, on
/// Cyclone's receive thread. Keep the result alive as long as the reader.
template <class T, class Fn>
std::shared_ptr<void> dispatch_samples(const RoleOptions& options, dds::WaitLoop& loop, dds::Reader<T>& reader, Fn fn) {
  if (options.listener) return std::make_shared<ReceiveThreadDispatch<T, Fn>>(reader, std::move(fn));
  loop.on_data(reader, std::move(fn));
  return nullptr;
}

// One-way latencies (half round trips, ns) of the current one-second window.
class LatencyWindows {
 public:
  explicit LatencyWindows(Clock::time_point start) : start_(start) {}
  void add(int64_t one_way_ns) { values_.push_back(one_way_ns); }
  void print_and_reset() {
    std::sort(values_.begin(), values_.end());
    LatencyWindow w{seconds_since(start_), values_.size(), ddsperf_percentile(values_, 50) / 1e3,
                    ddsperf_percentile(values_, 99) / 1e3};
    print(format_line(w));
    values_.clear();
  }

 private:
  Clock::time_point start_;
  std::vector<int64_t> values_;
};

template <class T>
int run_pong(const RoleOptions& options) {
  dds::Participant participant = join_domain(options);
  dds::Reader<T> pings(participant, bench_topic<T>("ping"), latency_qos());
  dds::Writer<T> pongs(participant, bench_topic<T>("pong"), latency_qos());
  dds::WaitLoop loop(participant);
  // Writes the loaned sample straight back: one serialization, as ddsperf's pong.
  auto dispatch = dispatch_samples(options, loop, pings, [&](const T& ping, const dds_sample_info_t&) {
    write_and_flush(pongs, ping, options);
  });
  stop_loop_when_done(loop, options.seconds);
  print("ready");
  loop.run();
  return 0;
}

template <class T>
int run_ping(const RoleOptions& options) {
  dds::Participant participant = join_domain(options);
  dds::Writer<T> pings(participant, bench_topic<T>("ping"), latency_qos());
  dds::Reader<T> pongs(participant, bench_topic<T>("pong"), latency_qos());
  wait_for_peer(pings);
  wait_for_peer(pongs);

  auto sample = Payload<T>::make();
  std::mutex state;  // with --listener the pongs arrive on another thread than the timers run on
  uint32_t seq = 0;
  Clock::time_point sent_at;
  auto send_ping = [&] {
    sample->header.seq = ++seq;
    sent_at = Clock::now();
    write_and_flush(pings, *sample, options);
  };
  auto start = Clock::now();
  LatencyWindows windows(start);
  dds::WaitLoop loop(participant);
  auto dispatch = dispatch_samples(options, loop, pongs, [&](const T& pong, const dds_sample_info_t&) {
    auto received_at = Clock::now();
    std::lock_guard lock(state);
    if (pong.header.seq != seq) return;  // the answer to a ping that was given up on
    windows.add(std::chrono::duration_cast<std::chrono::nanoseconds>(received_at - sent_at).count() / 2);
    send_ping();
  });
  loop.every(1s, [&] {
    std::lock_guard lock(state);
    windows.print_and_reset();
  });
  loop.every(100ms, [&] {
    std::lock_guard lock(state);
    if (Clock::now() - sent_at > 1s) send_ping();  // a lost ping (it should not happen: reliable)
  });
  stop_loop_when_done(loop, options.seconds);
  {
    std::lock_guard lock(state);
    send_ping();
  }
  loop.run();
  return 0;
}

template <class T>
int run_sub(const RoleOptions& options) {
  dds::Participant participant = join_domain(options);
  dds::Reader<T> reader(participant, bench_topic<T>("data"), throughput_qos());
  std::atomic<uint64_t> received{0}, wrong_size{0};  // --listener counts on the receive thread
  dds::WaitLoop loop(participant);
  auto dispatch = dispatch_samples(options, loop, reader, [&](const T& s, const dds_sample_info_t&) {
    ++received;
    if (Payload<T>::data_bytes(s) != kPayloadBytes) ++wrong_size;
  });
  auto start = Clock::now();
  loop.every(1s, [&] { print(format_line(ReceivedSoFar{seconds_since(start), received})); });
  stop_loop_when_done(loop, options.seconds);
  print("ready");
  loop.run();
  print(format_line(ReceivedSoFar{seconds_since(start), received}));
  if (wrong_size > 0)
    std::fprintf(stderr, "%llu samples had the wrong size\n", static_cast<unsigned long long>(wrong_size.load()));
  return wrong_size == 0 ? 0 : 1;
}

// Cyclone's own account of the writer (what `ddsperf -X` prints): bytes sent again after a NACK
// and time spent blocked by flow control. Printed on stderr at the end of a pub run.
void print_writer_statistics(dds_entity_t writer, uint64_t samples) {
  dds_statistics* stats = dds_create_statistics(writer);
  if (!stats) return;
  dds_refresh_statistics(stats);
  std::string line = "writer statistics: samples=" + std::to_string(samples);
  for (size_t i = 0; i < stats->count; ++i) {
    const dds_stat_keyvalue& kv = stats->kv[i];
    uint64_t v = kv.kind == DDS_STAT_KIND_UINT32 ? kv.u.u32 : kv.kind == DDS_STAT_KIND_UINT64 ? kv.u.u64 : kv.u.lengthtime;
    line += std::string(" ") + kv.name + "=" + std::to_string(v);
  }
  std::fprintf(stderr, "%s\n", line.c_str());
  dds_delete_statistics(stats);
}

template <class T>
int run_pub(const RoleOptions& options) {
  dds::Participant participant = join_domain(options);
  dds::Writer<T> writer(participant, bench_topic<T>("data"), throughput_qos());
  wait_for_peer(writer);
  auto sample = Payload<T>::make();
  auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options.seconds));
  uint64_t timeouts = 0;
  while (!g_stop_requested && Clock::now() < end) {
    ++sample->header.seq;
    try {
      writer.write(*sample);  // blocks while the writer history is full of unacknowledged samples
    } catch (const dds::DdsError& e) {
      if (e.code() != DDS_RETCODE_TIMEOUT) throw;
      ++timeouts;
    }
  }
  if (timeouts) std::fprintf(stderr, "%llu writes timed out\n", static_cast<unsigned long long>(timeouts));
  print_writer_statistics(writer.handle(), sample->header.seq);
  return 0;
}

template <class T>
int run_typed(const RoleOptions& options) {
  if (options.role == "pong") return run_pong<T>(options);
  if (options.role == "ping") return run_ping<T>(options);
  if (options.role == "sub") return run_sub<T>(options);
  if (options.role == "pub") return run_pub<T>(options);
  throw std::invalid_argument("unknown role '" + options.role + "' (ping, pong, pub, sub)");
}

}  // namespace

int run_role(const RoleOptions& options) {
  install_stop_handlers();
  runtime::keep_freed_memory_for_large_messages();  // as every component does (run_component)
  if (options.payload == "image") return run_typed<humanav_msg_Image>(options);
  if (options.payload == "point_cloud") return run_typed<humanav_msg_PointCloud>(options);
  throw std::invalid_argument("unknown payload '" + options.payload + "' (image, point_cloud)");
}

}  // namespace humanav::bench
