// SPDX-License-Identifier: MIT
#include "tools/mocap/text.h"

#include <sys/stat.h>
#include <zlib.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "formats/file_io/file_io.h"

namespace sketchmo::mocap::detail {
namespace {

bool EndsWith(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

}  // namespace

bool FileExists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

namespace {

// "PATH: what" from file_io, as ImportError{PATH, 0, what}.
ImportError FromFileIo(const std::string& path, const std::string& message) {
  const std::string prefix = path + ": ";
  return {path, 0,
          message.compare(0, prefix.size(), prefix) == 0 ? message.substr(prefix.size()) : message};
}

// Inflates one or more concatenated gzip members (as gzip itself writes them), stopping as
// soon as the output would pass max_bytes, so a small file that claims gigabytes costs only the
// bound. Bytes after the last member that do not start another member are ignored, as zlib's
// gzread does.
bool Inflate(const std::string& path, std::string_view in, std::uint64_t max_bytes,
             std::string* out, ImportError* error) {
  z_stream z{};
  if (inflateInit2(&z, 16 + MAX_WBITS) != Z_OK) {
    *error = {path, 0, "cannot start zlib"};
    return false;
  }
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
  z.avail_in = static_cast<uInt>(std::min<size_t>(in.size(), 1u << 30));
  size_t fed = z.avail_in;
  char chunk[1 << 16];
  bool ok = true;
  for (;;) {
    z.next_out = reinterpret_cast<Bytef*>(chunk);
    z.avail_out = sizeof chunk;
    const int rc = inflate(&z, Z_NO_FLUSH);
    const size_t produced = sizeof chunk - z.avail_out;
    if (out->size() + produced > max_bytes) {
      *error = {path, 0,
                "gzip stream inflates past the limit of " + std::to_string(max_bytes) +
                    " bytes (--max-inflated-mb)"};
      ok = false;
      break;
    }
    out->append(chunk, produced);
    if (z.avail_in == 0 && fed < in.size()) {
      const size_t more = std::min<size_t>(in.size() - fed, 1u << 30);
      z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data() + fed));
      z.avail_in = static_cast<uInt>(more);
      fed += more;
    }
    if (rc == Z_STREAM_END) {
      const size_t left = z.avail_in + (in.size() - fed);
      const size_t at = in.size() - left;
      if (left >= 2 && static_cast<unsigned char>(in[at]) == 0x1f &&
          static_cast<unsigned char>(in[at + 1]) == 0x8b) {
        inflateReset(&z);
        continue;
      }
      break;
    }
    if (rc == Z_OK || (rc == Z_BUF_ERROR && z.avail_in > 0)) continue;
    // Z_BUF_ERROR with no input left: the stream ends early; anything else: corrupt.
    *error = {path, 0, "gzip stream is truncated or corrupt"};
    ok = false;
    break;
  }
  inflateEnd(&z);
  if (!ok) out->clear();
  return ok;
}

}  // namespace

bool ReadWholeFile(const std::string& path, const ImportLimits& limits, std::string* out,
                   ImportError* error) {
  out->clear();
  Result<std::string> bytes = file_io::ReadRegularFile(path, limits.max_file_bytes);
  if (!bytes.ok()) {
    *error = FromFileIo(path, bytes.error);
    if (error->what.find("over the limit") != std::string::npos) error->what += " (--max-file-mb)";
    return false;
  }
  if (!EndsWith(path, ".gz")) {
    *out = std::move(*bytes.value);
    return true;
  }
  return Inflate(path, *bytes.value, limits.max_inflated_bytes, out, error);
}

bool CheckText(const std::string& path, std::string_view text, const ImportLimits& limits,
               ImportError* error) {
  int line = 1;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t nl = text.find('\n', start);
    const size_t end = nl == std::string_view::npos ? text.size() : nl;
    if (end - start > limits.max_line_bytes) {
      *error = {path, line,
                "line of " + std::to_string(end - start) + " bytes, over the limit of " +
                    std::to_string(limits.max_line_bytes) + " (--max-line-bytes)"};
      return false;
    }
    if (std::memchr(text.data() + start, '\0', end - start) != nullptr) {
      *error = {path, line, "NUL byte in the text (a binary or damaged file)"};
      return false;
    }
    if (nl == std::string_view::npos) break;
    start = nl + 1;
    ++line;
  }
  return true;
}

std::string Shown(std::string_view token) {
  constexpr size_t kMax = 40;
  std::string s;
  for (size_t i = 0; i < token.size() && i < kMax; ++i) {
    const unsigned char c = static_cast<unsigned char>(token[i]);
    if (c >= 0x20 && c < 0x7f) {
      s += static_cast<char>(c);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      s += buf;
    }
  }
  if (token.size() > kMax) s += "...";
  return s;
}

bool InValueRange(double v) { return std::isfinite(v) && std::fabs(v) <= kMaxAbsValue; }

bool LineCursor::Next(std::string_view* line) {
  if (pos_ >= text_.size()) return false;
  last_start_ = pos_;
  const size_t nl = text_.find('\n', pos_);
  size_t end = nl == std::string_view::npos ? text_.size() : nl;
  pos_ = nl == std::string_view::npos ? text_.size() : nl + 1;
  if (end > last_start_ && text_[end - 1] == '\r') --end;
  *line = text_.substr(last_start_, end - last_start_);
  ++line_;
  return true;
}

void LineCursor::Unread() {
  pos_ = last_start_;
  --line_;
}

bool NextToken(std::string_view* s, std::string_view* token) {
  size_t i = 0;
  while (i < s->size() && ((*s)[i] == ' ' || (*s)[i] == '\t' || (*s)[i] == '\r')) ++i;
  if (i == s->size()) {
    *s = {};
    return false;
  }
  size_t j = i;
  while (j < s->size() && (*s)[j] != ' ' && (*s)[j] != '\t' && (*s)[j] != '\r') ++j;
  *token = s->substr(i, j - i);
  *s = s->substr(j);
  return true;
}

std::string_view Trim(std::string_view s) {
  size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '\r')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r')) --e;
  return s.substr(b, e - b);
}

bool ParseDouble(std::string_view token, double* value) {
  if (!token.empty() && token[0] == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, *value);
  return ec == std::errc() && ptr == end && std::isfinite(*value);
}

bool ParseInt(std::string_view token, int* value) {
  if (!token.empty() && token[0] == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, *value);
  return ec == std::errc() && ptr == end;
}

bool EqualsNoCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    char x = a[i], y = b[i];
    if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
    if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
    if (x != y) return false;
  }
  return true;
}

}  // namespace sketchmo::mocap::detail
