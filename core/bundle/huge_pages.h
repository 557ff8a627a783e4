// SPDX-License-Identifier: MIT
// Large arrays filled once at load (features, playback, the stored search index) ask the
// kernel for 2 MiB pages before their first touch. On the default bundle most of the load was
// page faults, a few microseconds each on a virtual machine; with transparent huge pages
// ("madvise" or "always", Debian's default is "madvise") there are about 500 times fewer.
// Measured: open to first query ready 137 -> 101-122 ms CPU (bench_query, 82-trial bundle).
// Only a hint: nothing changes where the kernel has no huge pages.
#pragma once

#include <sys/mman.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace sketchmo {

// Advises the whole 2 MiB pages inside [data, data + bytes).
inline void AdviseHugePages(const void* data, std::size_t bytes) {
#ifdef MADV_HUGEPAGE
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  const std::uintptr_t at = reinterpret_cast<std::uintptr_t>(data);
  const std::uintptr_t begin = (at + kHuge - 1) & ~(kHuge - 1);
  const std::uintptr_t end = (at + bytes) & ~(kHuge - 1);
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)data;
  (void)bytes;
#endif
}

// Reserves room for `n` elements in an empty or small vector, with the hint above.
template <typename T>
void ReserveHuge(std::vector<T>* v, std::size_t n) {
  v->reserve(n);
  AdviseHugePages(v->data(), v->capacity() * sizeof(T));
}

}  // namespace sketchmo
