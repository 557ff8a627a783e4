// SPDX-License-Identifier: MIT
// The `libinput record` YAML format, version 1: the devices' evdev descriptions and their
// evdev event frames. What we accept is in LIBINPUT_RECORD.md.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "formats/pen_session/session.h"

namespace sketchmo::pen_session {

inline constexpr int kLibinputRecordVersion = 1;

// One Session per recorded device, in file order. `file_name` is for error messages. A line,
// nesting or event count over `limits` refuses the whole file.
Result<std::vector<Session>> ParseLibinputRecord(std::string_view text, std::string_view file_name,
                                                 const ReadLimits& limits = {});
// Reads a regular file of at most limits.max_file_bytes (a FIFO or a device is refused).
Result<std::vector<Session>> ReadLibinputRecordFile(const std::string& path,
                                                    const ReadLimits& limits = {});

}  // namespace sketchmo::pen_session
