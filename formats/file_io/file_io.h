// SPDX-License-Identifier: MIT
// Safe file access for the allocating layers.
//
// Inputs: a path that names a file must name a regular file. A FIFO would block the reader
// forever, a device like /dev/zero never ends, a directory reads as garbage: all are refused
// with a message naming the path. Reads are bounded; a file over the bound is refused, not
// truncated.
//
// Outputs: written whole to a unique temporary file beside the target (mkstemp: O_CREAT | O_EXCL,
// then an explicit mode, so a planted symlink or a loose umask cannot redirect or widen
// it), flushed, then renamed over the target. Until the rename the old file is untouched; a
// failure at any step removes the temporary file and leaves the old output as it was.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "core/result/result.h"

namespace sketchmo::file_io {

// Mode bits of the files sketchmo writes.
inline constexpr unsigned kModeShared = 0644;   // reports, screenshots, bundles
inline constexpr unsigned kModePrivate = 0600;  // recorded pen sessions: a visitor's drawing

// Ok when `path` exists and is a regular file (symlinks are followed for reading). The error
// says what it is instead: "PATH: is a FIFO, not a regular file".
Status CheckRegularFile(const std::string& path);

// Reads a whole regular file of at most `max_bytes`. The file is opened without blocking and
// checked with fstat on the open descriptor, so a FIFO swapped in after a check is still refused.
Result<std::string> ReadRegularFile(const std::string& path, std::uint64_t max_bytes);

// Writes `bytes` to `path` through a unique temporary file and a rename, with `mode` (umask
// does not apply). The temporary is "PATH.tmp-XXXXXX" in the same folder, so the rename never
// crosses file systems.
Status WriteFileAtomically(const std::string& path, std::string_view bytes,
                           unsigned mode = kModeShared);

// Creates the folder (and its parents) when missing, with mode 0750 for new folders. Ok when it
// exists as a folder; refused when something else is at the path.
Status EnsureDirectory(const std::string& path);

}  // namespace sketchmo::file_io
