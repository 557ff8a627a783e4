// SPDX-License-Identifier: MIT
// formats/pen_session's evemu reader on arbitrary text, then the session through the pen state
// machine.
#include <string_view>

#include "formats/pen_session/evemu.h"
#include "tests/fuzz/fuzz_pen_session.h"
#include "tests/fuzz/fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto session = sketchmo::pen_session::ParseEvemu(text, "fuzz.evemu");
  if (session.ok()) sketchmo::fuzz::ReplayThroughPen(*session.value);
  return 0;
}
