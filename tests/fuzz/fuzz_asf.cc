// SPDX-License-Identifier: MIT
// The ASF reader on arbitrary text, with a fixed short AMC of the same CMU subject, so that mutations of a real ASF seed reach the forward kinematics.
#include <string>
#include <string_view>

#include "tests/fuzz/fuzz_mocap.h"
#include "tools/mocap/importers.h"
#include "tools/mocap/text.h"

namespace {

using namespace sketchmo;

// The first three frames of CMU 02_01's AMC (the real motion of the seed ASF's subject).
std::string FixedAmc() {
  std::string amc;
  mocap::ImportError error;
  const std::string path = std::string(SKETCHMO_SOURCE_DIR) + "/tests/data/mocap/02_01.amc.gz";
  if (!mocap::detail::ReadWholeFile(path, mocap::ImportLimits{}, &amc, &error)) {
    fuzz::Die("fixture missing");
  }
  const std::size_t fourth = amc.find("\n4\n");
  if (fourth == std::string::npos) fuzz::Die("fixture too short");
  amc.resize(fourth + 1);
  return amc;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sketchmo;
  static const std::string amc = FixedAmc();
  const std::string_view asf(reinterpret_cast<const char*>(data), size);
  mocap::RawMotion motion;
  mocap::ImportError error;
  if (mocap::detail::ImportAmc("02_01.amc", amc, "02.asf", asf, mocap::ImportOptions{}, &motion,
                               &error)) {
    fuzz::CheckMotion(motion);
  }
  return 0;
}
