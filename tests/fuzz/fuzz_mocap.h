// SPDX-License-Identifier: MIT
// Shared by the mocap harnesses: an imported motion must be sound. Every frame the importer
// accepts (and does not mark bad) has finite joint positions, so nothing non-finite reaches a bundle.
#pragma once

#include <cmath>
#include <fstream>
#include <iterator>
#include <string>

#include "tests/fuzz/fuzz_target.h"
#include "tools/mocap/motion.h"

namespace sketchmo::fuzz {

inline void CheckMotion(const mocap::RawMotion& motion) {
  for (std::size_t f = 0; f < motion.frames.size(); ++f) {
    if (f < motion.bad_frame.size() && motion.bad_frame[f]) continue;  // skipped by the builder
    for (const auto& j : motion.frames[f]) {
      if (!std::isfinite(j.x) || !std::isfinite(j.y) || !std::isfinite(j.z)) {
        Die("imported joint is not finite");
      }
    }
  }
}

// A fixture the harness holds fixed while it fuzzes the other file (the ASF for AMC, ...).
inline std::string ReadFixture(const char* relative_path) {
  std::ifstream in(std::string(SKETCHMO_SOURCE_DIR) + "/" + relative_path, std::ios::binary);
  if (!in) Die("fixture missing");
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace sketchmo::fuzz
