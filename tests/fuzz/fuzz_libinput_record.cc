// SPDX-License-Identifier: MIT
// formats/pen_session's `libinput record` YAML reader on arbitrary text, then every device's
// session through the pen state machine.
#include <string_view>

#include "formats/pen_session/libinput_record.h"
#include "tests/fuzz/fuzz_pen_session.h"
#include "tests/fuzz/fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto sessions = sketchmo::pen_session::ParseLibinputRecord(text, "fuzz.yml");
  if (sessions.ok()) {
    for (const auto& s : *sessions.value) sketchmo::fuzz::ReplayThroughPen(s);
  }
  return 0;
}
