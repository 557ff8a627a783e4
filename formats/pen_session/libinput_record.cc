// SPDX-License-Identifier: MIT
#include "formats/pen_session/libinput_record.h"

#include <charconv>
#include <limits>

#include "formats/file_io/file_io.h"
#include "formats/pen_session/yaml_subset.h"

namespace sketchmo::pen_session {
namespace {

using Sessions = std::vector<Session>;

class Reader {
 public:
  Reader(std::string_view file, const ReadLimits& limits) : file_(file), limits_(limits) {}

  Result<Sessions> Run(const YamlNode& root) {
    Sessions out;
    if (!root.is_map()) return Fail(root, "the top level must be a mapping");
    const YamlNode* version = root.Find("version");
    if (version == nullptr) return Fail(root, "missing 'version' (a libinput record file?)");
    std::int64_t v = 0;
    if (!Int(*version, &v)) return Fail(*version, "'version' is not a number");
    if (v != kLibinputRecordVersion) {
      return Fail(*version, "unsupported libinput record version " + std::to_string(v) +
                                " (this reader knows 1)");
    }
    const YamlNode* devices = root.Find("devices");
    if (devices == nullptr || !devices->is_seq() || devices->seq.empty()) {
      return Fail(devices ? *devices : root, "missing or empty 'devices' list");
    }
    if (const YamlNode* n = root.Find("ndevices")) {
      std::int64_t count = 0;
      if (!Int(*n, &count) || count != static_cast<std::int64_t>(devices->seq.size())) {
        return Fail(*n, "'ndevices' does not match the devices listed");
      }
    }
    for (const YamlNode& d : devices->seq) {
      Session s;
      if (!Device(d, &s)) return Result<Sessions>::Fail(error_);
      out.push_back(std::move(s));
    }
    return Result<Sessions>{std::move(out), {}};
  }

 private:
  Result<Sessions> Fail(const YamlNode& at, const std::string& what) {
    Error(at, what);
    return Result<Sessions>::Fail(error_);
  }
  bool Error(const YamlNode& at, const std::string& what) {
    if (error_.empty()) error_ = std::string(file_) + ":" + std::to_string(at.line) + ": " + what;
    return false;
  }

  static bool Int(std::string_view s, std::int64_t* out) {
    const char* end = s.data() + s.size();
    const auto r = std::from_chars(s.data(), end, *out);
    return !s.empty() && r.ec == std::errc() && r.ptr == end;
  }
  static bool Int(const YamlNode& n, std::int64_t* out) {
    return n.is_scalar() && Int(n.scalar, out);
  }

  // A flow or block list of integers in [lo, hi].
  bool Ints(const YamlNode& n, std::size_t count, std::int64_t lo, std::int64_t hi,
            std::vector<std::int64_t>* out, const char* what) {
    if (!n.is_seq() || (count && n.seq.size() != count)) {
      return Error(n, std::string(what) + ": expected a list of " +
                          (count ? std::to_string(count) + " " : std::string()) + "integers");
    }
    out->clear();
    for (const YamlNode& item : n.seq) {
      std::int64_t v = 0;
      if (!Int(item, &v) || v < lo || v > hi) {
        return Error(item, std::string(what) + ": bad integer '" + item.scalar + "'");
      }
      out->push_back(v);
    }
    return true;
  }

  bool Device(const YamlNode& d, Session* s) {
    if (!d.is_map()) return Error(d, "a device must be a mapping");
    const YamlNode* evdev = d.Find("evdev");
    if (evdev == nullptr || !evdev->is_map()) return Error(d, "device without an 'evdev' mapping");
    EvdevDevice& dev = s->device;
    const YamlNode* name = evdev->Find("name");
    if (name == nullptr || !name->is_scalar()) return Error(*evdev, "evdev: missing 'name'");
    dev.name = name->scalar;
    const YamlNode* id = evdev->Find("id");
    std::vector<std::int64_t> v;
    if (id == nullptr) return Error(*evdev, "evdev: missing 'id'");
    if (!Ints(*id, 4, 0, 0xffff, &v, "id")) return false;
    dev.bustype = static_cast<std::uint16_t>(v[0]);
    dev.vendor = static_cast<std::uint16_t>(v[1]);
    dev.product = static_cast<std::uint16_t>(v[2]);
    dev.version = static_cast<std::uint16_t>(v[3]);

    const YamlNode* codes = evdev->Find("codes");
    if (codes == nullptr || !codes->is_map()) return Error(*evdev, "evdev: missing 'codes'");
    for (const auto& [type_text, list] : codes->map) {
      std::int64_t type = 0;
      if (!Int(type_text, &type) || type < 0 || type > evcode::kEvMax) {
        return Error(list, "codes: bad event type '" + type_text + "'");
      }
      if (!Ints(list, 0, 0, evcode::kKeyMax, &v, "codes")) return false;
      dev.SetCode(0, static_cast<int>(type));
      // EV_SYN's list is its own codes (SYN_REPORT...), which evemu does not store.
      if (type == evcode::kEvSyn) continue;
      for (const std::int64_t code : v) dev.SetCode(static_cast<int>(type), static_cast<int>(code));
    }
    if (const YamlNode* absinfo = evdev->Find("absinfo")) {
      if (!absinfo->is_map() && !(absinfo->is_scalar() && absinfo->scalar.empty())) {
        return Error(*absinfo, "absinfo: expected a mapping");
      }
      constexpr std::int64_t kMin = std::numeric_limits<std::int32_t>::min();
      constexpr std::int64_t kMax = std::numeric_limits<std::int32_t>::max();
      for (const auto& [code_text, list] : absinfo->map) {
        std::int64_t code = 0;
        if (!Int(code_text, &code) || code < 0 || code > evcode::kAbsMax) {
          return Error(list, "absinfo: bad axis code '" + code_text + "'");
        }
        if (!Ints(list, 5, kMin, kMax, &v, "absinfo [min, max, fuzz, flat, resolution]")) {
          return false;
        }
        if (v[1] < v[0]) return Error(list, "absinfo: axis max below min");
        dev.absinfo[static_cast<int>(code)] = AbsInfo{0,
                                                      static_cast<std::int32_t>(v[0]),
                                                      static_cast<std::int32_t>(v[1]),
                                                      static_cast<std::int32_t>(v[2]),
                                                      static_cast<std::int32_t>(v[3]),
                                                      static_cast<std::int32_t>(v[4])};
        dev.SetCode(evcode::kEvAbs, static_cast<int>(code));
      }
    }
    if (const YamlNode* props = evdev->Find("properties")) {
      if (!Ints(*props, 0, 0, 0x1f, &v, "properties")) return false;
      dev.properties.assign(8, 0);
      for (const std::int64_t p : v) dev.SetProperty(static_cast<int>(p));
    }
    const YamlNode* events = d.Find("events");
    if (events == nullptr || (events->is_scalar() && events->scalar.empty())) return true;
    if (!events->is_seq()) return Error(*events, "events: expected a list");
    for (const YamlNode& frame : events->seq) {
      if (!frame.is_map()) return Error(frame, "events: each entry must be a mapping");
      const YamlNode* list = frame.Find("evdev");
      if (list == nullptr) continue;  // libinput's own events, not ours
      if (!list->is_seq()) return Error(*list, "evdev: expected a list of events");
      for (const YamlNode& e : list->seq) {
        if (!Ints(e, 5, std::numeric_limits<std::int32_t>::min(),
                  std::numeric_limits<std::int32_t>::max(), &v,
                  "event [sec, usec, type, code, value]")) {
          return false;
        }
        if (v[0] < 0 || v[1] < 0 || v[1] > 999999) return Error(e, "event: bad time");
        if (v[2] > evcode::kEvMax || v[2] < 0) return Error(e, "event: bad type");
        if (v[3] > evcode::kKeyMax || v[3] < 0) return Error(e, "event: bad code");
        InputEvent ev;
        ev.time_us = v[0] * 1000000 + v[1];
        ev.type = static_cast<std::uint16_t>(v[2]);
        ev.code = static_cast<std::uint16_t>(v[3]);
        ev.value = static_cast<std::int32_t>(v[4]);
        if (!s->events.empty() && ev.time_us < s->events.back().time_us) {
          return Error(e, "event: time goes backwards");
        }
        if (++events_ > limits_.max_events) {
          return Error(
              e, "more than " + std::to_string(limits_.max_events) + " events, over the limit");
        }
        s->events.push_back(ev);
      }
    }
    return true;
  }

  std::string_view file_;
  ReadLimits limits_;
  std::uint64_t events_ = 0;  // in the whole file, all devices
  std::string error_;
};

}  // namespace

Result<Sessions> ParseLibinputRecord(std::string_view text, std::string_view file_name,
                                     const ReadLimits& limits) {
  Result<YamlNode> yaml = ParseYamlSubset(text, file_name, limits);
  if (!yaml.ok()) return Result<Sessions>::Fail(yaml.error);
  return Reader(file_name, limits).Run(*yaml.value);
}

Result<Sessions> ReadLibinputRecordFile(const std::string& path, const ReadLimits& limits) {
  const Result<std::string> text = file_io::ReadRegularFile(path, limits.max_file_bytes);
  if (!text.ok()) return Result<Sessions>::Fail(text.error);
  return ParseLibinputRecord(*text.value, path, limits);
}

}  // namespace sketchmo::pen_session
