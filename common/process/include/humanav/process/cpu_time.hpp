#pragma once
// The CPU time of the calling thread: what an algorithm's timing reports and a benchmark's time
// limit counts on a shared machine (wall time includes whatever else runs beside it).

#include <ctime>

namespace humanav::process {

inline double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

inline double thread_cpu_ms() { return 1e3 * thread_cpu_seconds(); }

}  // namespace humanav::process
