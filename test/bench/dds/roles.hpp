#pragma once
// The four processes of the benchmark, each one run of humanav_bench_dds:
//   pong  answers every ping with the same sample (typed Reader -> typed Writer, no copy)
//   ping  sends a sample, waits for its pong, sends the next; prints one-way latency windows
//   sub   counts the samples it receives; prints the running total every second
//   pub   writes samples as fast as flow control lets it
// All go through common/dds (dds::Writer/Reader/WaitLoop); the Cyclone config comes from
// CYCLONEDDS_URI, exactly as for ddsperf.

#include <string>

namespace humanav::bench {

struct RoleOptions {
  std::string role;       // ping | pong | pub | sub
  std::string payload;    // image | point_cloud
  int domain = 0;
  double seconds = 5.0;   // ping, pub: how long to run; pong, sub: an upper bound (they are stopped)
  bool batch = false;     // dds_write_set_batch(true), as ddsperf does (investigation)
  bool listener = false;  // take samples on Cyclone's receive thread, as ddsperf does (investigation)
};

/// Runs one role until done or SIGTERM/SIGINT; returns the exit code.
int run_role(const RoleOptions& options);

}  // namespace humanav::bench
