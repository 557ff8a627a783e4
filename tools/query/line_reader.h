// SPDX-License-Identifier: MIT
// Reads JSON Lines input one line at a time with a bound on the line length, so that a line of
// a gigabyte, or endless input without a newline, never holds more than the bound in memory.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace sketchmo::query {

class LineReader {
 public:
  enum class Got {
    kLine,     // *line holds the next line, without its '\n'
    kTooLong,  // the next line passed max_line_bytes; *line is empty and the rest of that line,
               // up to and including its '\n', is skipped by the following call
    kEnd,      // end of input (a last line without '\n' is returned as kLine first)
    kError,    // read() failed; error_number() says why
  };

  // Reads from `fd` (not owned, not closed). `max_line_bytes` excludes the '\n'.
  LineReader(int fd, std::size_t max_line_bytes);

  Got Next(std::string* line);

  // 1-based number of the line last returned (kLine or kTooLong); blank lines count.
  std::uint64_t line_number() const { return line_number_; }
  int error_number() const { return error_number_; }

 private:
  bool Fill();  // refills the buffer; false at end of input or on an error

  int fd_;
  std::size_t max_line_bytes_;
  std::vector<char> buffer_;
  std::size_t begin_ = 0, end_ = 0;
  bool at_end_ = false;
  bool skipping_ = false;
  int error_number_ = 0;
  std::uint64_t line_number_ = 0;
};

}  // namespace sketchmo::query
