#pragma once

#include <ctime>

namespace cropline::bench {

// This thread's CPU time in seconds: what the benchmarks divide by, since wall time on a
// shared machine counts its neighbours' work too.
inline double thread_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace cropline::bench
