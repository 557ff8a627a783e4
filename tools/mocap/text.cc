// SPDX-License-Identifier: MIT
#include "tools/mocap/text.h"

#include <zlib.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace sketchmo::mocap::detail {
namespace {

bool EndsWith(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

}  // namespace

bool FileReadable(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return false;
  std::fclose(f);
  return true;
}

bool ReadWholeFile(const std::string& path, std::string* out, ImportError* error) {
  out->clear();
  if (EndsWith(path, ".gz")) {
    gzFile gz = gzopen(path.c_str(), "rb");
    if (!gz) {
      *error = {path, 0, "cannot open file"};
      return false;
    }
    gzbuffer(gz, 1 << 17);
    char chunk[1 << 16];
    for (;;) {
      const int n = gzread(gz, chunk, sizeof chunk);
      if (n < 0) {
        *error = {path, 0, "gzip stream is truncated or corrupt"};
        gzclose(gz);
        return false;
      }
      if (n == 0) break;
      out->append(chunk, static_cast<size_t>(n));
    }
    // A truncated gzip stream reads as a short file with Z_BUF_ERROR set.
    int code = 0;
    gzerror(gz, &code);
    gzclose(gz);
    if (code != Z_OK && code != Z_STREAM_END) {
      *error = {path, 0, "gzip stream is truncated or corrupt"};
      return false;
    }
    return true;
  }
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) {
    *error = {path, 0, "cannot open file"};
    return false;
  }
  char chunk[1 << 16];
  size_t n = 0;
  while ((n = std::fread(chunk, 1, sizeof chunk, f)) > 0) out->append(chunk, n);
  const bool failed = std::ferror(f) != 0;
  std::fclose(f);
  if (failed) {
    *error = {path, 0, "read error"};
    return false;
  }
  return true;
}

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
