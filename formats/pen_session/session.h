// SPDX-License-Identifier: MIT
// A recorded pen session: the evdev device as a recording describes it, and its raw events.
// Readers: evemu.h (evemu-record text) and libinput_record.h (`libinput record` YAML v1);
// writer: evemu.h. Specs: EVEMU.md and LIBINPUT_RECORD.md beside this file.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/input/device.h"
#include "core/input/pen_state_machine.h"
#include "core/result/result.h"

namespace sketchmo::pen_session {

using sketchmo::Result;  // a value, or an error message "file:line: what"

// Bounds on what a reader accepts, so a hostile or broken file is refused with a message rather
// than exhausting memory or the stack. The defaults are generous for real recordings (the
// longest shipped one, a 13HD session, is 4 MB, 150,000 events, lines under 200 bytes); the
// kiosk raises them with --max-session-bytes, --max-session-line and --max-session-events.
// EVEMU.md and LIBINPUT_RECORD.md list them.
struct ReadLimits {
  std::uint64_t max_file_bytes = 64ull << 20;  // the whole file
  std::uint64_t max_line_bytes = 64ull << 10;  // one line, its end of line excluded
  std::uint64_t max_events = 4'000'000;        // evdev events in the file (all devices)
  int max_depth = 64;                          // YAML nesting, block and flow together
};

// Everything evemu-device needs to recreate the device.
struct EvdevDevice {
  std::string name;
  std::uint16_t bustype = 0;
  std::uint16_t vendor = 0;
  std::uint16_t product = 0;
  std::uint16_t version = 0;
  // EVIOCGBIT bytes per event type, as the B: lines give them; bits[0] holds the event types.
  std::map<int, std::vector<std::uint8_t>> bits;
  std::vector<std::uint8_t> properties;       // INPUT_PROP_* bytes (P: lines)
  std::map<int, AbsInfo> absinfo;             // per ABS_* code (A: lines)
  std::vector<std::pair<int, int>> leds;      // L: code value
  std::vector<std::pair<int, int>> switches;  // S: code value

  bool HasCode(int type, int code) const;
  // Marks `code` of `type` (and `type` itself in bits[0]) as supported.
  void SetCode(int type, int code);
  bool HasProperty(int prop) const;
  void SetProperty(int prop);
  // The part the pen state machine needs.
  DeviceDescription Description() const;
  // A device with the keys, axes and DIRECT property of `d` (name and ids left empty), e.g.
  // for the kiosk to record what libevdev told it.
  static EvdevDevice FromDescription(const DeviceDescription& d);
  friend bool operator==(const EvdevDevice&, const EvdevDevice&) = default;
};

struct Session {
  EvdevDevice device;
  std::vector<InputEvent> events;  // in file order, times as the file gives them
};

// The checks both readers make on every line before parsing it: no NUL byte, not longer than
// the limit. Empty when fine, else the reason (without "file:line: ").
std::string CheckLine(std::string_view line, const ReadLimits& limits);

// Feeds every event of `session` to `machine`, times made relative to the first event, and
// calls on_event(const PenEvent&) for each pen event. Returns the number of frames fed.
template <class F>
std::int64_t Replay(const Session& session, PenStateMachine& machine, F&& on_event) {
  std::int64_t frames = 0;
  const std::int64_t t0 = session.events.empty() ? 0 : session.events.front().time_us;
  for (InputEvent e : session.events) {
    e.time_us -= t0;
    frames += e.type == evcode::kEvSyn && e.code == evcode::kSynReport;
    for (const PenEvent& p : machine.Feed(e)) on_event(p);
  }
  return frames;
}

}  // namespace sketchmo::pen_session
