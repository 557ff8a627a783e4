// SPDX-License-Identifier: MIT
// The BVH importer on arbitrary text.
#include <string_view>

#include "tests/fuzz/fuzz_mocap.h"
#include "tools/mocap/importers.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sketchmo;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  mocap::RawMotion motion;
  mocap::ImportError error;
  if (mocap::detail::ImportBvh("01_01.bvh", text, mocap::ImportOptions{}, &motion, &error)) {
    fuzz::CheckMotion(motion);
  }
  return 0;
}
