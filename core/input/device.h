// SPDX-License-Identifier: MIT
// Raw evdev events and the description of the device that sends them, as plain fixed-size data
// (libinput's habit: a device is data, tests build devices from tables). Nothing here opens a
// device; the kiosk fills these from libevdev, the tools from recorded sessions.
#pragma once

#include <array>
#include <bitset>
#include <cstdint>

#include "core/input/event_codes.h"

namespace sketchmo {

// One kernel input event. time_us is the caller's clock (microseconds, e.g. since session start);
// the state machine only compares and copies it.
struct InputEvent {
  std::int64_t time_us = 0;
  std::uint16_t type = 0;
  std::uint16_t code = 0;
  std::int32_t value = 0;
  friend bool operator==(const InputEvent&, const InputEvent&) = default;
};

// struct input_absinfo. resolution is units/mm for X/Y and units/radian for tilt; 0 = unknown.
struct AbsInfo {
  std::int32_t value = 0;
  std::int32_t minimum = 0;
  std::int32_t maximum = 0;
  std::int32_t fuzz = 0;
  std::int32_t flat = 0;
  std::int32_t resolution = 0;
  friend bool operator==(const AbsInfo&, const AbsInfo&) = default;
};

// What a device can send: the EV_KEY and EV_ABS codes it advertises, their ranges, and whether
// it is a direct-input device (a pen display or touch screen rather than an external tablet).
struct DeviceDescription {
  std::bitset<evcode::kKeyCount> keys;
  std::bitset<evcode::kAbsCount> abs;
  std::array<AbsInfo, evcode::kAbsCount> absinfo{};
  bool direct = false;

  bool HasKey(int code) const { return code >= 0 && code < evcode::kKeyCount && keys[code]; }
  bool HasAbs(int code) const { return code >= 0 && code < evcode::kAbsCount && abs[code]; }
  // Advertise an axis with its range (for tests and for building descriptions by hand).
  void SetAbs(int code, std::int32_t minimum, std::int32_t maximum, std::int32_t resolution = 0) {
    abs.set(code);
    absinfo[code] = AbsInfo{0, minimum, maximum, 0, 0, resolution};
  }
};

// Multi-touch slots the state machine follows (protocol B); later slots are ignored.
inline constexpr int kMaxTouchSlots = 16;

struct TouchSlot {
  std::int32_t tracking_id = -1;  // -1: no finger in this slot
  std::int32_t x = 0;
  std::int32_t y = 0;
};

// The full state of a device at one moment, as libevdev's sync mode knows it after a
// SYN_DROPPED (libevdev_get_event_value / libevdev_get_slot_value). Codes the device does not
// have are ignored.
struct DeviceSnapshot {
  std::bitset<evcode::kKeyCount> keys;                // pressed keys and active tools
  std::array<std::int32_t, evcode::kAbsCount> abs{};  // current axis values
  std::array<TouchSlot, kMaxTouchSlots> slots{};
  std::int32_t current_slot = 0;
};

// Tilt in degrees from a raw ABS_TILT_X/Y value, for the three conventions seen on real
// devices: a resolution in units/radian (-64..63 r57 on Wacom, -9000..9000 r5730 on HID
// digitizers), or none (old Wacom 0..127: one unit per degree around the centre of the range).
double TiltDegrees(const AbsInfo& axis, std::int32_t value);

}  // namespace sketchmo
