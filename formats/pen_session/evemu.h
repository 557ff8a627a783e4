// SPDX-License-Identifier: MIT
// The evemu text format (evemu-record / evemu-describe output, evemu-play input). What we
// accept and write is in EVEMU.md.
#pragma once

#include <string>
#include <string_view>

#include "formats/file_io/file_io.h"
#include "formats/pen_session/session.h"

namespace sketchmo::pen_session {

// The evemu versions this reader knows ("# EVEMU 1.0" .. "# EVEMU 1.3"; no header = 1.0).
inline constexpr int kEvemuMajor = 1;
inline constexpr int kEvemuMaxMinor = 3;

// Parses evemu text; `file_name` is only used in error messages ("file:line: what"). A line or
// event count over `limits` refuses the whole file.
Result<Session> ParseEvemu(std::string_view text, std::string_view file_name,
                           const ReadLimits& limits = {});
// Reads a regular file of at most limits.max_file_bytes (a FIFO or a device is refused).
Result<Session> ReadEvemuFile(const std::string& path, const ReadLimits& limits = {});

// The session as "# EVEMU 1.3" text that evemu-device / evemu-play accept.
std::string FormatEvemu(const Session& session);
// The same in pieces, for a recorder that streams to a file and may stop at any moment: the
// description (everything before the first event), then one "E:" line per event.
std::string FormatEvemuHeader(const EvdevDevice& device);
std::string FormatEvemuEvent(const InputEvent& event);
// Writes FormatEvemu() to `path` through a temporary file and a rename (file_io.h), with
// `mode` whatever the umask: a recording is a visitor's drawing, private by default. When it
// cannot, the error says why and an existing file at `path` is left as it was.
Status WriteEvemuFile(const Session& session, const std::string& path,
                      unsigned mode = file_io::kModePrivate);

}  // namespace sketchmo::pen_session
