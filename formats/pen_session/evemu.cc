// SPDX-License-Identifier: MIT
#include "formats/pen_session/evemu.h"

#include <charconv>
#include <cinttypes>
#include <cstdio>
#include <limits>
#include <vector>

#include "formats/file_io/file_io.h"

namespace sketchmo::pen_session {
namespace {

std::vector<std::string_view> Split(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\r')) ++i;
    const std::size_t start = i;
    while (i < s.size() && s[i] != ' ' && s[i] != '\t' && s[i] != '\r') ++i;
    if (i > start) out.push_back(s.substr(start, i - start));
  }
  return out;
}

template <class T>
bool ParseInt(std::string_view s, int base, T* out) {
  if (s.empty()) return false;
  const char* end = s.data() + s.size();
  const auto r = std::from_chars(s.data(), end, *out, base);
  return r.ec == std::errc() && r.ptr == end;
}

class Parser {
 public:
  Parser(std::string_view text, std::string_view file, const ReadLimits& limits)
      : text_(text), file_(file), limits_(limits) {}

  Result<Session> Run() {
    std::size_t pos = 0;
    while (pos <= text_.size() && error_.empty()) {
      std::size_t nl = text_.find('\n', pos);
      if (nl == std::string_view::npos) nl = text_.size();
      ++line_;
      const std::string_view line = text_.substr(pos, nl - pos);
      if (const std::string bad = CheckLine(line, limits_); !bad.empty()) {
        Fail(bad);
      } else {
        Line(line);
      }
      pos = nl + 1;
    }
    if (!error_.empty()) return Result<Session>::Fail(error_);
    if (!have_name_ || !have_id_) {
      return Result<Session>::Fail(Where() + "no device description (N: and I: lines)");
    }
    return Result<Session>{std::move(session_), {}};
  }

 private:
  std::string Where() const { return std::string(file_) + ":" + std::to_string(line_) + ": "; }
  void Fail(const std::string& what) {
    if (error_.empty()) error_ = Where() + what;
  }

  void Line(std::string_view line) {
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty()) return;
    if (line[0] == '#') return Header(line);
    if (line.size() < 2 || line[1] != ':') return Fail("unknown line '" + Excerpt(line) + "'");
    const char kind = line[0];
    std::string_view rest = line.substr(2);
    if (kind == 'N') {
      while (!rest.empty() && rest.front() == ' ') rest.remove_prefix(1);
      return Name(rest);
    }
    const std::size_t hash = rest.find('#');  // evemu 1.3 comments out event names after a tab
    if (hash != std::string_view::npos) rest = rest.substr(0, hash);
    const std::vector<std::string_view> f = Split(rest);
    if (kind != 'E' && seen_events_) return Fail("description line after the events");
    switch (kind) {
      case 'I':
        return Id(f);
      case 'P':
        return Bytes(f, 0, &session_.device.properties, "P:");
      case 'B':
        return Bits(f);
      case 'A':
        return Abs(f);
      case 'L':
      case 'S':
        return State(kind, f);
      case 'E':
        return Event(f);
      default:
        return Fail("unknown line '" + Excerpt(line) + "'");
    }
  }

  static std::string Excerpt(std::string_view line) {
    return std::string(line.substr(0, 20)) + (line.size() > 20 ? "..." : "");
  }

  void Header(std::string_view line) {
    if (line.rfind("# EVEMU ", 0) != 0) return;  // any other comment
    const std::vector<std::string_view> words = Split(line.substr(8));
    const std::string_view v = words.empty() ? std::string_view() : words[0];
    const std::size_t dot = v.find('.');
    int major = -1, minor = -1;
    if (dot == std::string_view::npos || !ParseInt(v.substr(0, dot), 10, &major) ||
        !ParseInt(v.substr(dot + 1), 10, &minor)) {
      return Fail("bad version header '" + Excerpt(line) + "'");
    }
    if (major != kEvemuMajor || minor > kEvemuMaxMinor) {
      return Fail("unsupported evemu version " + std::to_string(major) + "." +
                  std::to_string(minor) + " (this reader knows 1.0 to 1.3)");
    }
  }

  void Name(std::string_view name) {
    if (have_name_) return Fail("second N: line (one device per file)");
    session_.device.name = std::string(name);
    have_name_ = true;
  }

  void Id(const std::vector<std::string_view>& f) {
    std::uint16_t v[4];
    if (f.size() != 4) return Fail("I: needs 4 hex numbers (bus vendor product version)");
    for (int i = 0; i < 4; ++i) {
      if (!ParseInt(f[i], 16, &v[i])) return Fail("I: bad hex number '" + std::string(f[i]) + "'");
    }
    session_.device.bustype = v[0];
    session_.device.vendor = v[1];
    session_.device.product = v[2];
    session_.device.version = v[3];
    have_id_ = true;
  }

  void Bytes(const std::vector<std::string_view>& f, std::size_t first,
             std::vector<std::uint8_t>* out, const char* what) {
    for (std::size_t i = first; i < f.size(); ++i) {
      std::uint8_t b = 0;
      if (!ParseInt(f[i], 16, &b)) {
        return Fail(std::string(what) + " bad hex byte '" + std::string(f[i]) + "'");
      }
      out->push_back(b);
    }
  }

  void Bits(const std::vector<std::string_view>& f) {
    int type = 0;
    if (f.empty() || !ParseInt(f[0], 16, &type) || type < 0 || type > evcode::kEvMax) {
      return Fail("B: needs an event type 00..1f first");
    }
    Bytes(f, 1, &session_.device.bits[type], "B:");
  }

  void Abs(const std::vector<std::string_view>& f) {
    // evemu 1.0/1.1 write "code min max fuzz flat", 1.2 and later add the resolution.
    int code = 0;
    if (f.size() != 5 && f.size() != 6) return Fail("A: needs a code and 4 or 5 numbers");
    if (!ParseInt(f[0], 16, &code) || code < 0 || code > evcode::kAbsMax) {
      return Fail("A: bad axis code '" + std::string(f[0]) + "'");
    }
    std::int32_t v[5] = {0, 0, 0, 0, 0};
    for (std::size_t i = 1; i < f.size(); ++i) {
      if (!ParseInt(f[i], 10, &v[i - 1])) return Fail("A: bad number '" + std::string(f[i]) + "'");
    }
    if (v[1] < v[0]) return Fail("A: axis max below min");
    session_.device.absinfo[code] = AbsInfo{0, v[0], v[1], v[2], v[3], v[4]};
  }

  void State(char kind, const std::vector<std::string_view>& f) {
    int code = 0, value = 0;
    // Codes as the kernel has them: LED_MAX 0x0f, SW_MAX 0x10 (evemu writes them with %02x).
    const int max_code = kind == 'L' ? 0x0f : 0x10;
    if (f.size() != 2 || !ParseInt(f[0], 16, &code) || !ParseInt(f[1], 10, &value) || code < 0 ||
        code > max_code) {
      return Fail(std::string(1, kind) + ": needs a hex code 00.." + (kind == 'L' ? "0f" : "10") +
                  " and a value");
    }
    (kind == 'L' ? session_.device.leds : session_.device.switches).emplace_back(code, value);
  }

  void Event(const std::vector<std::string_view>& f) {
    if (!have_name_ || !have_id_) return Fail("event before the device description (N:, I:)");
    if (f.size() != 4) return Fail("E: needs 'sec.usec type code value'");
    const std::size_t dot = f[0].find('.');
    std::int64_t sec = 0, usec = 0;
    if (dot == std::string_view::npos || f[0].size() - dot - 1 != 6 ||
        !ParseInt(f[0].substr(0, dot), 10, &sec) || !ParseInt(f[0].substr(dot + 1), 10, &usec) ||
        sec < 0 || usec < 0 || sec > std::numeric_limits<std::int64_t>::max() / 2000000) {
      return Fail("E: bad time '" + std::string(f[0]) + "' (want sec.usec, 6 digits of usec)");
    }
    InputEvent e;
    e.time_us = sec * 1000000 + usec;
    if (!ParseInt(f[1], 16, &e.type) || e.type > evcode::kEvMax) {
      return Fail("E: bad event type '" + std::string(f[1]) + "'");
    }
    if (!ParseInt(f[2], 16, &e.code) || e.code > evcode::kKeyMax) {
      return Fail("E: bad event code '" + std::string(f[2]) + "'");
    }
    if (!ParseInt(f[3], 10, &e.value)) return Fail("E: bad value '" + std::string(f[3]) + "'");
    if (!session_.events.empty() && e.time_us < session_.events.back().time_us) {
      return Fail("E: time goes backwards");
    }
    if (session_.events.size() >= limits_.max_events) {
      return Fail("more than " + std::to_string(limits_.max_events) + " events, over the limit");
    }
    seen_events_ = true;
    session_.events.push_back(e);
  }

  std::string_view text_;
  std::string_view file_;
  ReadLimits limits_;
  long long line_ = 0;
  std::string error_;
  Session session_;
  bool have_name_ = false;
  bool have_id_ = false;
  bool seen_events_ = false;
};

void AppendBytesLines(std::string* out, const char* prefix, const std::vector<std::uint8_t>& b) {
  const std::size_t lines = b.empty() ? 1 : (b.size() + 7) / 8;
  char buf[8];
  for (std::size_t l = 0; l < lines; ++l) {
    *out += prefix;
    for (std::size_t i = l * 8; i < l * 8 + 8; ++i) {
      std::snprintf(buf, sizeof buf, " %02x", i < b.size() ? b[i] : 0);
      *out += buf;
    }
    *out += '\n';
  }
}

}  // namespace

Result<Session> ParseEvemu(std::string_view text, std::string_view file_name,
                           const ReadLimits& limits) {
  return Parser(text, file_name, limits).Run();
}

Result<Session> ReadEvemuFile(const std::string& path, const ReadLimits& limits) {
  const Result<std::string> text = file_io::ReadRegularFile(path, limits.max_file_bytes);
  if (!text.ok()) return Result<Session>::Fail(text.error);
  return ParseEvemu(*text.value, path, limits);
}

std::string FormatEvemuHeader(const EvdevDevice& d) {
  std::string name = d.name;
  for (char& ch : name) {
    if (ch == '\n' || ch == '\r') ch = ' ';  // one line per name
  }
  std::string out;
  char buf[160];
  out += "# EVEMU 1.3\n";
  out += "# Written by sketchmo formats/pen_session (see its EVEMU.md)\n";
  out += "# Input device name: \"" + name + "\"\n";
  std::snprintf(buf, sizeof buf, "# Input device ID: bus %#x vendor %#x product %#x version %#x\n",
                d.bustype, d.vendor, d.product, d.version);
  out += buf;
  out += "N: " + name + "\n";
  std::snprintf(buf, sizeof buf, "I: %04x %04x %04x %04x\n", d.bustype, d.vendor, d.product,
                d.version);
  out += buf;
  AppendBytesLines(&out, "P:", d.properties);
  for (const auto& [type, bytes] : d.bits) {
    std::snprintf(buf, sizeof buf, "B: %02x", type);
    AppendBytesLines(&out, buf, bytes);
  }
  for (const auto& [code, a] : d.absinfo) {
    std::snprintf(buf, sizeof buf, "A: %02x %d %d %d %d %d\n", code, a.minimum, a.maximum, a.fuzz,
                  a.flat, a.resolution);
    out += buf;
  }
  for (const auto& [code, value] : d.leds) {
    std::snprintf(buf, sizeof buf, "L: %02x %d\n", code, value);
    out += buf;
  }
  for (const auto& [code, value] : d.switches) {
    std::snprintf(buf, sizeof buf, "S: %02x %d\n", code, value);
    out += buf;
  }
  out += "################################\n";
  out += "#      Waiting for events      #\n";
  out += "################################\n";
  return out;
}

std::string FormatEvemuEvent(const InputEvent& e) {
  char buf[80];
  const std::int64_t t = e.time_us < 0 ? 0 : e.time_us;  // evemu times are unsigned
  std::snprintf(buf, sizeof buf, "E: %" PRId64 ".%06" PRId64 " %04x %04x %04d\n", t / 1000000,
                t % 1000000, e.type, e.code, e.value);
  return buf;
}

std::string FormatEvemu(const Session& session) {
  std::string out = FormatEvemuHeader(session.device);
  for (const InputEvent& e : session.events) out += FormatEvemuEvent(e);
  return out;
}

Status WriteEvemuFile(const Session& session, const std::string& path, unsigned mode) {
  return file_io::WriteFileAtomically(path, FormatEvemu(session), mode);
}

}  // namespace sketchmo::pen_session
