// SPDX-License-Identifier: MIT
// ParallelFor: fn(i) for every i in [0, n) on up to `threads` workers (the caller is one of
// them), items taken in order from a shared counter. Offline tools only (it makes threads).
// - The result must not depend on which worker runs an item: write item i's output to slot i.
// - When the system refuses a thread, the workers already running share the items.
// - The first exception a worker throws is rethrown here after every worker has stopped; the
//   items not yet started are skipped.
#pragma once

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

namespace sketchmo {

template <typename Fn>
void ParallelFor(int n, int threads, Fn&& fn) {
  std::atomic<int> next{0};
  std::exception_ptr first_error;
  std::mutex error_mutex;
  auto work = [&] {
    for (int i = next++; i < n; i = next++) {
      try {
        fn(i);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (!first_error) first_error = std::current_exception();
        next = n;  // stop handing out items
      }
    }
  };
  std::vector<std::thread> pool;
  const int extra = std::min(std::max(1, threads), std::max(1, n)) - 1;
  try {
    for (int t = 0; t < extra; ++t) pool.emplace_back(work);
  } catch (const std::system_error&) {
    // No more threads: the ones started, and this one, do all the items.
  }
  work();
  for (std::thread& t : pool) t.join();
  if (first_error) std::rethrow_exception(first_error);
}

}  // namespace sketchmo
