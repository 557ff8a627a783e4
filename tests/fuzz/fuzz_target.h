// SPDX-License-Identifier: MIT
// The entry point every harness in this folder defines: libFuzzer's, so that one source builds
// both the fuzzer (clang -fsanitize=fuzzer) and the corpus replay test (replay_main.cc).
// A harness returns 0; it calls Die() when the code under test broke a promise it makes
// (a NaN in an accepted result, an ok answer that is not valid JSON), so that the fuzzer
// reports it as a crash.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace sketchmo::fuzz {

[[noreturn]] inline void Die(const char* what) {
  std::fprintf(stderr, "fuzz harness: broken promise: %s\n", what);
  std::abort();
}

}  // namespace sketchmo::fuzz
