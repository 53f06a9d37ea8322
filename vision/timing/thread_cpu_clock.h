// The CPU time of the calling thread, for benchmarks and evaluations: on a shared machine the wall clock
// counts other processes' turns on the core, this does not (shared caches and SMT still slow it).
// Thread-safety: reads the calling thread's own clock; safe from any thread.
#pragma once
#include <ctime>

namespace st::vision {

inline double ThreadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

}  // namespace st::vision
