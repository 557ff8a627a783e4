// SPDX-License-Identifier: MIT
#include "tools/query/line_reader.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace sketchmo::query {
namespace {
constexpr std::size_t kChunkBytes = 64 * 1024;
}  // namespace

LineReader::LineReader(int fd, std::size_t max_line_bytes)
    : fd_(fd), max_line_bytes_(max_line_bytes), buffer_(kChunkBytes) {}

bool LineReader::Fill() {
  begin_ = end_ = 0;
  if (at_end_ || error_number_ != 0) return false;
  for (;;) {
    const ssize_t n = ::read(fd_, buffer_.data(), buffer_.size());
    if (n > 0) {
      end_ = static_cast<std::size_t>(n);
      return true;
    }
    if (n == 0) {
      at_end_ = true;
      return false;
    }
    if (errno == EINTR) continue;
    error_number_ = errno;
    return false;
  }
}

LineReader::Got LineReader::Next(std::string* line) {
  line->clear();
  // The rest of an over-long line is dropped chunk by chunk, never stored.
  while (skipping_) {
    if (begin_ == end_ && !Fill()) {
      skipping_ = false;
      return error_number_ != 0 ? Got::kError : Got::kEnd;
    }
    const char* start = buffer_.data() + begin_;
    const void* newline = std::memchr(start, '\n', end_ - begin_);
    if (newline != nullptr) {
      begin_ += static_cast<std::size_t>(static_cast<const char*>(newline) - start) + 1;
      skipping_ = false;
    } else {
      begin_ = end_;
    }
  }
  bool started = false;
  for (;;) {
    if (begin_ == end_ && !Fill()) {
      if (error_number_ != 0) return Got::kError;
      if (!started) return Got::kEnd;
      ++line_number_;
      return Got::kLine;
    }
    started = true;
    const char* start = buffer_.data() + begin_;
    const void* newline = std::memchr(start, '\n', end_ - begin_);
    const std::size_t take = newline != nullptr
                                 ? static_cast<std::size_t>(static_cast<const char*>(newline) - start)
                                 : end_ - begin_;
    if (take > max_line_bytes_ - line->size()) {
      ++line_number_;
      line->clear();
      line->shrink_to_fit();
      begin_ += take;
      if (newline != nullptr) {
        ++begin_;
      } else {
        skipping_ = true;
      }
      return Got::kTooLong;
    }
    line->append(start, take);
    begin_ += take;
    if (newline != nullptr) {
      ++begin_;
      ++line_number_;
      return Got::kLine;
    }
  }
}

}  // namespace sketchmo::query
