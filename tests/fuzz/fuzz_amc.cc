// SPDX-License-Identifier: MIT
// The AMC importer on arbitrary text, against a fixed real ASF skeleton (CMU subject 02).
#include <string>
#include <string_view>

#include "tests/fuzz/fuzz_mocap.h"
#include "tools/mocap/importers.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sketchmo;
  static const std::string asf = fuzz::ReadFixture("tests/data/mocap/02.asf");
  const std::string_view amc(reinterpret_cast<const char*>(data), size);
  mocap::RawMotion motion;
  mocap::ImportError error;
  if (mocap::detail::ImportAmc("02_01.amc", amc, "02.asf", asf, mocap::ImportOptions{}, &motion,
                               &error)) {
    fuzz::CheckMotion(motion);
  }
  return 0;
}
