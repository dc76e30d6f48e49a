#pragma once
// The benchmarks' timer: the calling thread's CPU time by default (time spent preempted by other
// processes on a shared machine is not counted), or the wall clock.

#include <time.h>

#include <chrono>

namespace rmdp::bench {

inline double now_seconds(bool wall_clock) {
  if (wall_clock)
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace rmdp::bench
