// SPDX-License-Identifier: MIT
// Internal to sketchmo_mocap: whole-file reading (plain or gzip) and a line cursor with fast
// number parsing over the buffer (std::from_chars, no streams).
#pragma once

#include <string>
#include <string_view>

#include "tools/mocap/motion.h"

namespace sketchmo::mocap::detail {

// Reads the whole file into *out; a name ending in ".gz" is inflated through zlib. Only a
// regular file is read (a FIFO or a device is refused, never waited on); a file over
// limits.max_file_bytes, or inflating past limits.max_inflated_bytes, is refused without
// reading or inflating further.
bool ReadWholeFile(const std::string& path, const ImportLimits& limits, std::string* out,
                   ImportError* error);

// True when something exists at the path (stat succeeds); whether it can be read as a file is
// ReadWholeFile's to say, so that a FIFO is reported rather than skipped or waited on.
bool FileExists(const std::string& path);

// Checks the text as a whole before parsing: no NUL byte (a binary file, or a text file cut
// into one) and no line longer than limits.max_line_bytes. Fails naming the first bad line.
bool CheckText(const std::string& path, std::string_view text, const ImportLimits& limits,
               ImportError* error);

// A token from the file as it appears in an error message: at most 40 bytes, and bytes
// outside printable ASCII written as \xNN, so a message stays one short readable line.
std::string Shown(std::string_view token);

// True for a finite number with |v| <= kMaxAbsValue (FORMATS.md "Values").
bool InValueRange(double v);

// Walks a buffer line by line. Accepts LF, CRLF and mixed endings; the returned line never
// holds the '\r'. line_number() is 1-based and names the line last returned.
class LineCursor {
 public:
  explicit LineCursor(std::string_view text) : text_(text) {}
  bool Next(std::string_view* line);
  // Back up so the next Next() returns the line last returned again.
  void Unread();
  int line_number() const { return line_; }
  // Bytes not yet returned.
  size_t remaining() const { return text_.size() - pos_; }
  bool at_end() const { return pos_ >= text_.size(); }

 private:
  std::string_view text_;
  size_t pos_ = 0;
  size_t last_start_ = 0;
  int line_ = 0;
};

// Splits tokens separated by spaces and tabs off the front of *s.
bool NextToken(std::string_view* s, std::string_view* token);
std::string_view Trim(std::string_view s);

// Parses a whole token as a finite number (an optional leading '+' is allowed).
bool ParseDouble(std::string_view token, double* value);
bool ParseInt(std::string_view token, int* value);

// Case-insensitive ASCII comparison.
bool EqualsNoCase(std::string_view a, std::string_view b);

}  // namespace sketchmo::mocap::detail
