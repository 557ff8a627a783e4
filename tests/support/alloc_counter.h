// SPDX-License-Identifier: MIT
// Counts calls to the global operator new in the test program that links alloc_counter.cc, so
// a test can prove that a code path does not allocate.
#pragma once

#include <cstddef>

namespace sketchmo::testing {

// Number of global operator new calls so far in this process (all threads).
std::size_t AllocationCount();

// Counts the allocations made while it is alive.
class AllocationScope {
 public:
  AllocationScope() : start_(AllocationCount()) {}
  std::size_t Count() const { return AllocationCount() - start_; }

 private:
  std::size_t start_;
};

}  // namespace sketchmo::testing
