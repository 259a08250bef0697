#pragma once
// The commands of humanav_topic. Each returns the process exit code: 0 done or stopped by
// SIGINT/SIGTERM, 1 runtime failure (DDS), 2 usage error (unknown topic, bad field path).

#include <humanav/topic/options.hpp>

#include <cstddef>
#include <iosfwd>
#include <string>

namespace humanav::topic {

struct ListOptions {
  BusOptions bus;
  double listen_s = 1.0;   // how long to collect discovery data
  bool live_only = false;  // hide table topics without writers
};

struct EchoOptions {
  BusOptions bus;
  std::string topic;
  size_t count = 0;        // stop after this many samples; 0: until stopped
  std::string field;       // print only this part ("header.stamp_ns"); empty: the whole sample
  bool no_arrays = false;  // sequences and arrays only as their type and length
  size_t max_items = 8;    // list elements shown before "... (N items)"; 0: all
};

struct HzOptions {
  BusOptions bus;
  std::string topic;
  double window_s = 10.0;   // statistics over the arrivals of the last window_s seconds
  double duration_s = 0.0;  // stop after this long; 0: until stopped
};

int run_list(const ListOptions& options, std::ostream& out);
int run_echo(const EchoOptions& options, std::ostream& out);
int run_hz(const HzOptions& options, std::ostream& out);

}  // namespace humanav::topic
