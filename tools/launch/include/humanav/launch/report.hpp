#pragma once
// The JSON run report of `humanav_launch --report out.json`:
// {
//   "manifest": "...", "name": "example", "host": "" (all), "domain": 0, "dds_config": "...",
//   "started_at": "2026-01-01T12:00:00Z", "elapsed_s": 10.0, "ending": "duration-elapsed", "exit_code": 0,
//   "components": [ {"name", "host", "executable", "restart", "state", "starts", "restarts", "uptime_s",
//                    "start_times_s": [...], "exits": [{"at_s", "uptime_s", "status", "code"|"signal",
//                    "killed_after_grace"}]} ]
// }

#include <humanav/launch/supervisor.hpp>

#include <string>
#include <vector>

namespace humanav::launch {

struct RunDescription {
  std::string manifest;
  std::string name;
  std::string host;        // empty: every host
  int domain = 0;
  std::string dds_config;
  std::string started_at;  // ISO 8601 UTC
};

std::string report_json(const RunDescription& run, const RunResult& result, const std::vector<ChildReport>& children);

/// Writes report_json() to `path`; throws std::runtime_error when it cannot.
void write_report(const std::string& path, const RunDescription& run, const RunResult& result,
                  const std::vector<ChildReport>& children);

/// Now as "YYYY-MM-DDTHH:MM:SSZ".
std::string utc_timestamp();

}  // namespace humanav::launch
