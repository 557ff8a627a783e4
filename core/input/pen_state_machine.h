// SPDX-License-Identifier: MIT
// The pen input state machine: raw evdev events in, whole frames at a time (everything up to
// SYN_REPORT), pen events and strokes out. Fixed-size: no allocation, no clock, no device I/O.
//
// Per frame (libinput's way: values accumulate until SYN_REPORT, then the changes decide):
// - proximity comes from the BTN_TOOL_* keys: PEN/PENCIL/BRUSH/AIRBRUSH draw (PenTool::kPen),
//   RUBBER is the eraser, MOUSE/LENS/FINGER (the pad on old Wacom kernels) are kCursor and
//   never draw. Devices without tool keys, and a pen already hovering when the session starts
//   (axes or BTN_TOUCH before any tool key), are in proximity with an implicit kPen until a
//   tool key is released;
// - the frame that releases the tool is not a position: real tablets zero their axes in it;
// - contact is BTN_TOUCH when the device has it, else pressure above a threshold (hysteresis);
// - a pen contact is a stroke in the StrokeStore; an eraser contact removes the last stroke
//   (kUndo) and draws nothing;
// - touch screens (no pen keys, BTN_TOUCH or ABS_MT_*): one finger draws, using the
//   single-touch axes when present, else the first multi-touch slot (protocol B) that touches;
// - SYN_DROPPED: events are discarded up to and including the next SYN_REPORT; then pass the
//   device state (libevdev sync mode) to Resync(). A pen still touching with the same tool
//   continues its stroke with a straight segment over the gap. Without Resync() the machine
//   goes on from the events that follow (libevdev's synthetic sync frame, if the kiosk feeds
//   it, does the same job).
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "core/input/device.h"
#include "core/input/stroke_store.h"

namespace sketchmo {

enum class InputMode : std::uint8_t { kAuto = 0, kPen, kTouch };
enum class ContactSource : std::uint8_t { kAuto = 0, kTouchButton, kPressure };

struct PenConfig {
  InputMode mode = InputMode::kAuto;  // kAuto: pen when the device has pen keys or pressure
  ContactSource contact = ContactSource::kAuto;  // kAuto: BTN_TOUCH if present, else pressure
  // Pressure thresholds as fractions of the ABS_PRESSURE range (used for kPressure only):
  // contact starts above `pressure_down` and ends at or below `pressure_up`.
  float pressure_down = 0.02f;
  float pressure_up = 0.01f;
  // The axes that carry the position (single-touch and pen modes). Some devices put it
  // elsewhere: an eGalax touch controller reports on ABS_Z/ABS_RX and never on ABS_X/ABS_Y.
  std::uint16_t x_axis = evcode::kAbsX;
  std::uint16_t y_axis = evcode::kAbsY;
  bool Validate() const {
    return pressure_up >= 0 && pressure_up <= pressure_down && pressure_down < 1 &&
           x_axis < evcode::kAbsMtSlot && y_axis < evcode::kAbsMtSlot && x_axis != y_axis;
  }
};

enum class PenStatus : std::uint8_t {
  kOk = 0,
  kBadConfig,         // PenConfig::Validate() failed
  kBadStore,          // no store, or a store with fewer than 2 points per stroke
  kNoPosition,        // no ABS_X/ABS_Y (or ABS_MT_POSITION_X/Y for touch)
  kNoContactSource,   // neither BTN_TOUCH nor ABS_PRESSURE (nor multi-touch slots)
  kBadPressureRange,  // contact by pressure, but ABS_PRESSURE has max <= min
};
const char* PenStatusMessage(PenStatus status);

enum class PenEventKind : std::uint8_t {
  kProximityIn,   // tool, point = position
  kProximityOut,  // tool = the tool leaving; point = its last position
  kHover,         // in proximity, not touching: point = cursor position
  kStrokeBegin,   // stroke = index in the store, point = first sample
  kStrokeMove,    // stroke, point = new sample
  kStrokeEnd,     // stroke, point = last sample
  kUndo,          // an eraser contact; stroke = index removed, -1 when the store was empty
  kButton,        // button = BTN_STYLUS / BTN_STYLUS2 / BTN_STYLUS3, pressed
  kStoreFull,     // a pen contact with no free stroke: nothing is drawn until it lifts
  kDropped,       // SYN_DROPPED seen: events discarded until the next SYN_REPORT
  kResynced,      // Resync() applied a snapshot
};

struct PenEvent {
  PenEventKind kind = PenEventKind::kHover;
  std::int64_t time_us = 0;
  PenTool tool = PenTool::kNone;
  StrokePoint point{};
  std::int32_t stroke = -1;
  std::uint16_t button = 0;
  bool pressed = false;
};

// What the machine believes now (for a cursor or a debug overlay).
struct PenState {
  PenTool tool = PenTool::kNone;
  bool implicit_tool = false;  // in proximity without a tool key (see above)
  bool contact = false;
  std::int32_t x = 0;
  std::int32_t y = 0;
  float pressure = 0.0f;
  std::int32_t tilt_x = 0;  // raw ABS_TILT_X/Y, carried as is; see TiltDegrees()
  std::int32_t tilt_y = 0;
  bool stylus = false;
  bool stylus2 = false;
  bool stylus3 = false;
};

struct PenCounters {
  std::int64_t frames = 0;
  std::int64_t drops = 0;             // SYN_DROPPED seen
  std::int64_t discarded_events = 0;  // events thrown away after a SYN_DROPPED
  std::int64_t lost_outputs = 0;      // pen events beyond kMaxEventsPerFrame in one frame
};

// Key codes 0x140..0x15f, the tool and stylus block (BTN_TOOL_PEN first), as bits.
inline constexpr int kPenKeyBase = evcode::kBtnToolPen;
inline constexpr int kPenKeyBits = 32;

class PenStateMachine {
 public:
  static constexpr int kMaxEventsPerFrame = 16;

  // Binds the machine to a device and a store (which must outlive it) and resets all state.
  // Anything but kOk leaves the machine unusable: Feed() then returns no events.
  PenStatus Init(const DeviceDescription& device, const PenConfig& config, StrokeStore* store);

  // One raw event. Returns the pen events of the frame it completes (empty for any event but
  // SYN_REPORT); the span is valid until the next call.
  std::span<const PenEvent> Feed(const InputEvent& event);

  // Applies the device's full state after a SYN_DROPPED (or at start-up), as one frame at
  // `time_us`. Returns the resulting pen events, the last one kResynced.
  std::span<const PenEvent> Resync(const DeviceSnapshot& snapshot, std::int64_t time_us);

  InputMode mode() const { return mode_; }
  ContactSource contact_source() const { return contact_; }
  const PenState& state() const { return state_; }
  const PenCounters& counters() const { return counters_; }
  bool dropping() const { return dropping_; }

 private:
  void Reset();
  // Appends an event carrying the current state; nullptr when this frame's buffer is full.
  PenEvent* Emit(PenEventKind kind, std::int64_t time_us, std::int32_t stroke = -1);
  void SetKey(int code, bool value);
  void SetAbs(int code, std::int32_t value);
  bool KeyDown(std::uint32_t keys, int code) const { return (keys >> (code - kPenKeyBase)) & 1u; }
  PenTool ToolOf(std::uint32_t keys) const;
  float NormalisedPressure(std::int32_t raw) const;
  // `authoritative`: the keys describe the whole state (a snapshot), not just this frame.
  void ApplyFrame(std::int64_t time_us, bool authoritative);
  void ApplyButtons(std::uint32_t old_keys, std::int64_t time_us);

  bool ready_ = false;
  InputMode mode_ = InputMode::kAuto;
  ContactSource contact_ = ContactSource::kAuto;
  PenConfig config_{};
  bool has_tool_keys_ = false;
  bool touch_uses_slots_ = false;
  AbsInfo pressure_axis_{};
  bool has_pressure_ = false;
  StrokeStore* store_ = nullptr;

  // Device state as the kernel has it after the last frame, and this frame's changes.
  std::uint32_t keys_ = 0;
  std::uint32_t pending_keys_ = 0;
  std::uint32_t pending_key_mask_ = 0;
  std::array<std::int32_t, evcode::kAbsCount> abs_{};
  std::array<std::int32_t, evcode::kAbsCount> pending_abs_{};
  std::uint64_t pending_abs_mask_ = 0;
  std::array<TouchSlot, kMaxTouchSlots> slots_{};
  std::int32_t slot_ = 0;
  std::int32_t finger_slot_ = -1;

  bool dropping_ = false;
  bool seen_tool_key_ = false;
  bool pressure_contact_ = false;
  std::int32_t stroke_ = -1;  // index of the stroke being drawn, -1 when none
  PenState state_{};
  PenCounters counters_{};
  std::array<PenEvent, kMaxEventsPerFrame> out_{};
  int out_count_ = 0;
};

}  // namespace sketchmo
