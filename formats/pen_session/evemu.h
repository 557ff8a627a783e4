// SPDX-License-Identifier: MIT
// The evemu text format (evemu-record / evemu-describe output, evemu-play input). What we
// accept and write is in EVEMU.md.
#pragma once

#include <string>
#include <string_view>

#include "formats/pen_session/session.h"

namespace sketchmo::pen_session {

// The evemu versions this reader knows ("# EVEMU 1.0" .. "# EVEMU 1.3"; no header = 1.0).
inline constexpr int kEvemuMajor = 1;
inline constexpr int kEvemuMaxMinor = 3;

// Parses evemu text; `file_name` is only used in error messages ("file:line: what").
Result<Session> ParseEvemu(std::string_view text, std::string_view file_name);
Result<Session> ReadEvemuFile(const std::string& path);

// The session as "# EVEMU 1.3" text that evemu-device / evemu-play accept.
std::string FormatEvemu(const Session& session);
// The same in pieces, for a recorder that streams to a file and may stop at any moment: the
// description (everything before the first event), then one "E:" line per event.
std::string FormatEvemuHeader(const EvdevDevice& device);
std::string FormatEvemuEvent(const InputEvent& event);
// Writes FormatEvemu() to `path`; false with `error` set when it cannot.
bool WriteEvemuFile(const Session& session, const std::string& path, std::string* error);

}  // namespace sketchmo::pen_session
