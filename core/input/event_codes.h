// SPDX-License-Identifier: MIT
// Our own copy of the Linux input event numbers we use (linux/input-event-codes.h), so that
// core/ needs no kernel or evdev header. tests/input checks them against the kernel header.
#pragma once

#include <cstdint>

namespace sketchmo::evcode {

// Event types.
inline constexpr std::uint16_t kEvSyn = 0x00;
inline constexpr std::uint16_t kEvKey = 0x01;
inline constexpr std::uint16_t kEvRel = 0x02;
inline constexpr std::uint16_t kEvAbs = 0x03;
inline constexpr std::uint16_t kEvMsc = 0x04;
inline constexpr std::uint16_t kEvSw = 0x05;
inline constexpr std::uint16_t kEvLed = 0x11;
inline constexpr std::uint16_t kEvMax = 0x1f;

// EV_SYN codes.
inline constexpr std::uint16_t kSynReport = 0;
inline constexpr std::uint16_t kSynMtReport = 2;
inline constexpr std::uint16_t kSynDropped = 3;

// EV_KEY codes of pens and touch screens.
inline constexpr std::uint16_t kBtnLeft = 0x110;
inline constexpr std::uint16_t kBtnToolPen = 0x140;
inline constexpr std::uint16_t kBtnToolRubber = 0x141;
inline constexpr std::uint16_t kBtnToolBrush = 0x142;
inline constexpr std::uint16_t kBtnToolPencil = 0x143;
inline constexpr std::uint16_t kBtnToolAirbrush = 0x144;
inline constexpr std::uint16_t kBtnToolFinger = 0x145;
inline constexpr std::uint16_t kBtnToolMouse = 0x146;
inline constexpr std::uint16_t kBtnToolLens = 0x147;
inline constexpr std::uint16_t kBtnStylus3 = 0x149;
inline constexpr std::uint16_t kBtnTouch = 0x14a;
inline constexpr std::uint16_t kBtnStylus = 0x14b;
inline constexpr std::uint16_t kBtnStylus2 = 0x14c;
inline constexpr std::uint16_t kBtnToolDoubletap = 0x14d;
inline constexpr std::uint16_t kKeyMax = 0x2ff;
inline constexpr int kKeyCount = kKeyMax + 1;

// EV_ABS codes.
inline constexpr std::uint16_t kAbsX = 0x00;
inline constexpr std::uint16_t kAbsY = 0x01;
inline constexpr std::uint16_t kAbsPressure = 0x18;
inline constexpr std::uint16_t kAbsDistance = 0x19;
inline constexpr std::uint16_t kAbsTiltX = 0x1a;
inline constexpr std::uint16_t kAbsTiltY = 0x1b;
inline constexpr std::uint16_t kAbsMtSlot = 0x2f;
inline constexpr std::uint16_t kAbsMtPositionX = 0x35;
inline constexpr std::uint16_t kAbsMtPositionY = 0x36;
inline constexpr std::uint16_t kAbsMtTrackingId = 0x39;
inline constexpr std::uint16_t kAbsMtPressure = 0x3a;
inline constexpr std::uint16_t kAbsMax = 0x3f;
inline constexpr int kAbsCount = kAbsMax + 1;

// Input properties.
inline constexpr std::uint16_t kInputPropDirect = 0x01;

}  // namespace sketchmo::evcode
