// SPDX-License-Identifier: MIT
// The calling thread's CPU time, microseconds, for the query experiments: unlike the wall
// clock it leaves out the time the thread spends descheduled on a loaded machine.
#pragma once

#include <ctime>

namespace sketchmo::bench {

inline double ThreadCpuUs() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e6 + static_cast<double>(t.tv_nsec) / 1e3;
}

}  // namespace sketchmo::bench
