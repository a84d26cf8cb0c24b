// CPU time of the whole process (all threads). On a shared machine the wall time of a run also
// counts the time other jobs held the cores; CPU time counts only this process's own work, so
// the benchmarks print it next to the wall time (it cannot show a parallel speed-up).
#pragma once
#include <ctime>

namespace rolldem::bench {

inline double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

} // namespace rolldem::bench
