#pragma once
// `humanav_bench_dds run`: our typed Writer/Reader against ddsperf, the same payload size,
// config and domain, interleaved round by round; prints a table and writes the JSON results.

#include <string>
#include <vector>

namespace humanav::bench {

struct ComparisonOptions {
  std::string self;         // this executable, started in the roles ping/pong/pub/sub
  std::string ddsperf = "ddsperf";
  std::string config;       // Cyclone XML given to every process through CYCLONEDDS_URI
  std::string json_path;    // empty: no JSON
  int domain = 0;
  int rounds = 3;
  double seconds = 4.0;     // per measurement
  std::vector<std::string> payloads{"image", "point_cloud"};
  bool batch = false;       // our processes with dds_write_set_batch(true) as ddsperf
  bool listener = false;    // our processes dispatch on Cyclone's receive thread as ddsperf
};

/// Runs the comparison; returns 0 when every measurement produced numbers (targets missed or
/// not), 1 when a process failed.
int run_comparison(const ComparisonOptions& options);

}  // namespace humanav::bench
