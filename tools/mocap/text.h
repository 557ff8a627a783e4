// SPDX-License-Identifier: MIT
// Internal to sketchmo_mocap: whole-file reading (plain or gzip) and a line cursor with fast
// number parsing over the buffer (std::from_chars, no streams).
#pragma once

#include <string>
#include <string_view>

#include "tools/mocap/motion.h"

namespace sketchmo::mocap::detail {

// Reads the whole file into *out; a name ending in ".gz" is inflated through zlib.
bool ReadWholeFile(const std::string& path, std::string* out, ImportError* error);

// True for a file that exists and can be opened for reading.
bool FileReadable(const std::string& path);

// Walks a buffer line by line. Accepts LF, CRLF and mixed endings; the returned line never
// holds the '\r'. line_number() is 1-based and names the line last returned.
class LineCursor {
 public:
  explicit LineCursor(std::string_view text) : text_(text) {}
  bool Next(std::string_view* line);
  // Back up so the next Next() returns the line last returned again.
  void Unread();
  int line_number() const { return line_; }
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
