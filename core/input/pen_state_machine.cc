// SPDX-License-Identifier: MIT
#include "core/input/pen_state_machine.h"

#include <algorithm>
#include <numbers>

namespace sketchmo {
namespace {

using namespace evcode;

constexpr std::uint32_t Bit(int code) { return 1u << (code - kPenKeyBase); }
constexpr std::uint32_t kDrawToolBits =
    Bit(kBtnToolPen) | Bit(kBtnToolPencil) | Bit(kBtnToolBrush) | Bit(kBtnToolAirbrush);
constexpr std::uint32_t kCursorToolBits =
    Bit(kBtnToolMouse) | Bit(kBtnToolLens) | Bit(kBtnToolFinger);
constexpr std::uint32_t kToolBits = kDrawToolBits | kCursorToolBits | Bit(kBtnToolRubber);
constexpr bool IsSlotCode(int code) { return code >= kAbsMtSlot && code <= kAbsMax; }

}  // namespace

double TiltDegrees(const AbsInfo& axis, std::int32_t value) {
  if (axis.resolution > 0) return value * (180.0 / std::numbers::pi) / axis.resolution;
  // No resolution: the old Wacom convention, one unit per degree around the range's centre.
  const double centre = (static_cast<double>(axis.minimum) + axis.maximum + 1) / 2;
  return value - centre;
}

const char* PenStatusMessage(PenStatus status) {
  switch (status) {
    case PenStatus::kOk:
      return "ok";
    case PenStatus::kBadConfig:
      return "bad pen config: need 0 <= pressure_up <= pressure_down < 1 and two distinct "
             "position axes below ABS_MT_SLOT";
    case PenStatus::kBadStore:
      return "no stroke store, or fewer than 2 points per stroke";
    case PenStatus::kNoPosition:
      return "device has no ABS_X/ABS_Y (nor ABS_MT_POSITION_X/Y for touch)";
    case PenStatus::kNoContactSource:
      return "device has neither BTN_TOUCH nor ABS_PRESSURE to detect contact";
    case PenStatus::kBadPressureRange:
      return "contact by pressure, but ABS_PRESSURE has max <= min";
  }
  return "unknown pen status";
}

void PenStateMachine::Reset() {
  keys_ = pending_keys_ = pending_key_mask_ = 0;
  abs_.fill(0);
  pending_abs_.fill(0);
  pending_abs_mask_ = 0;
  slots_.fill(TouchSlot{});
  slot_ = 0;
  finger_slot_ = -1;
  dropping_ = false;
  seen_tool_key_ = false;
  pressure_contact_ = false;
  stroke_ = -1;
  state_ = PenState{};
  counters_ = PenCounters{};
  out_count_ = 0;
}

PenStatus PenStateMachine::Init(const DeviceDescription& device, const PenConfig& config,
                                StrokeStore* store) {
  ready_ = false;
  Reset();
  if (!config.Validate()) return PenStatus::kBadConfig;
  if (store == nullptr || !store->valid()) return PenStatus::kBadStore;
  config_ = config;
  store_ = store;

  const bool pos = device.HasAbs(config.x_axis) && device.HasAbs(config.y_axis);
  const bool slots = device.HasAbs(kAbsMtSlot) && device.HasAbs(kAbsMtTrackingId) &&
                     device.HasAbs(kAbsMtPositionX) && device.HasAbs(kAbsMtPositionY);
  const bool pen_signs = device.HasKey(kBtnToolPen) || device.HasKey(kBtnToolRubber) ||
                         device.HasKey(kBtnStylus) || device.HasAbs(kAbsTiltX);
  mode_ = config.mode;
  if (mode_ == InputMode::kAuto) {
    if (pos && pen_signs) {
      mode_ = InputMode::kPen;
    } else if (slots || device.HasKey(kBtnToolFinger)) {
      mode_ = InputMode::kTouch;
    } else if (pos && device.HasKey(kBtnTouch) && !device.HasAbs(kAbsPressure)) {
      mode_ = InputMode::kTouch;
    } else {
      mode_ = InputMode::kPen;
    }
  }

  has_pressure_ = device.HasAbs(kAbsPressure) &&
                  device.absinfo[kAbsPressure].maximum > device.absinfo[kAbsPressure].minimum;
  pressure_axis_ = device.absinfo[kAbsPressure];
  has_tool_keys_ = false;
  for (int code = kBtnToolPen; code <= kBtnToolLens; ++code) {
    has_tool_keys_ = has_tool_keys_ || device.HasKey(code);
  }

  if (mode_ == InputMode::kTouch) {
    if (pos && device.HasKey(kBtnTouch)) {
      touch_uses_slots_ = false;  // the single-touch axes follow the first finger
    } else if (slots) {
      touch_uses_slots_ = true;
    } else {
      return pos ? PenStatus::kNoContactSource : PenStatus::kNoPosition;
    }
    contact_ = ContactSource::kTouchButton;
  } else {
    if (!pos) return PenStatus::kNoPosition;
    contact_ = config.contact;
    if (contact_ == ContactSource::kAuto) {
      if (device.HasKey(kBtnTouch)) {
        contact_ = ContactSource::kTouchButton;
      } else if (device.HasAbs(kAbsPressure)) {
        contact_ = ContactSource::kPressure;
      } else {
        return PenStatus::kNoContactSource;
      }
    }
    if (contact_ == ContactSource::kPressure && !has_pressure_) {
      return device.HasAbs(kAbsPressure) ? PenStatus::kBadPressureRange
                                         : PenStatus::kNoContactSource;
    }
  }
  for (int code = 0; code < kAbsCount; ++code) {
    if (device.HasAbs(code) && !IsSlotCode(code)) abs_[code] = device.absinfo[code].value;
  }
  ready_ = true;
  return PenStatus::kOk;
}

PenEvent* PenStateMachine::Emit(PenEventKind kind, std::int64_t time_us, std::int32_t stroke) {
  if (out_count_ >= kMaxEventsPerFrame) {
    ++counters_.lost_outputs;
    return nullptr;
  }
  PenEvent& e = out_[out_count_++];
  e = PenEvent{};
  e.kind = kind;
  e.time_us = time_us;
  e.tool = state_.tool;
  e.point = StrokePoint{state_.x, state_.y, state_.pressure, time_us};
  e.stroke = stroke;
  return &e;
}

void PenStateMachine::SetKey(int code, bool value) {
  if (code < kPenKeyBase || code >= kPenKeyBase + kPenKeyBits) return;
  const std::uint32_t bit = 1u << (code - kPenKeyBase);
  pending_key_mask_ |= bit;
  pending_keys_ = value ? (pending_keys_ | bit) : (pending_keys_ & ~bit);
}

void PenStateMachine::SetAbs(int code, std::int32_t value) {
  if (code < 0 || code >= kAbsCount) return;
  if (code == kAbsMtSlot) {
    slot_ = value;
    return;
  }
  if (IsSlotCode(code)) {
    if (slot_ < 0 || slot_ >= kMaxTouchSlots) return;
    TouchSlot& s = slots_[slot_];
    if (code == kAbsMtTrackingId) s.tracking_id = value;
    if (code == kAbsMtPositionX) s.x = value;
    if (code == kAbsMtPositionY) s.y = value;
    return;
  }
  pending_abs_[code] = value;
  pending_abs_mask_ |= 1ull << code;
}

PenTool PenStateMachine::ToolOf(std::uint32_t keys) const {
  if (keys & Bit(kBtnToolRubber)) return PenTool::kEraser;
  if (keys & kDrawToolBits) return PenTool::kPen;
  if (keys & kCursorToolBits) return PenTool::kCursor;
  return PenTool::kNone;
}

float PenStateMachine::NormalisedPressure(std::int32_t raw) const {
  if (!has_pressure_) return 1.0f;
  const double range = static_cast<double>(pressure_axis_.maximum) - pressure_axis_.minimum;
  const double f = (static_cast<double>(raw) - pressure_axis_.minimum) / range;
  return static_cast<float>(std::clamp(f, 0.0, 1.0));
}

std::span<const PenEvent> PenStateMachine::Feed(const InputEvent& event) {
  out_count_ = 0;
  if (!ready_) return {};
  if (dropping_) {
    ++counters_.discarded_events;
    if (event.type == kEvSyn && event.code == kSynReport) dropping_ = false;
    return {};
  }
  switch (event.type) {
    case kEvSyn:
      if (event.code == kSynReport) {
        ApplyFrame(event.time_us, false);
      } else if (event.code == kSynDropped) {
        // The kernel lost events: this partial frame and everything up to the next
        // SYN_REPORT are meaningless.
        dropping_ = true;
        ++counters_.drops;
        pending_key_mask_ = 0;
        pending_abs_mask_ = 0;
        Emit(PenEventKind::kDropped, event.time_us);
      }
      break;
    case kEvKey:
      SetKey(event.code, event.value != 0);
      break;
    case kEvAbs:
      SetAbs(event.code, event.value);
      break;
    default:
      break;
  }
  return {out_.data(), static_cast<std::size_t>(out_count_)};
}

std::span<const PenEvent> PenStateMachine::Resync(const DeviceSnapshot& snapshot,
                                                  std::int64_t time_us) {
  out_count_ = 0;
  if (!ready_) return {};
  dropping_ = false;
  pending_key_mask_ = ~0u;
  pending_keys_ = 0;
  for (int i = 0; i < kPenKeyBits; ++i) {
    if (snapshot.keys[kPenKeyBase + i]) pending_keys_ |= 1u << i;
  }
  pending_abs_mask_ = 0;
  for (int code = 0; code < kAbsMtSlot; ++code) {
    pending_abs_[code] = snapshot.abs[code];
    pending_abs_mask_ |= 1ull << code;
  }
  slots_ = snapshot.slots;
  slot_ = snapshot.current_slot;
  ApplyFrame(time_us, true);
  Emit(PenEventKind::kResynced, time_us);
  return {out_.data(), static_cast<std::size_t>(out_count_)};
}

void PenStateMachine::ApplyFrame(std::int64_t time_us, bool authoritative) {
  ++counters_.frames;
  const std::uint32_t old_keys = keys_;
  keys_ = (keys_ & ~pending_key_mask_) | (pending_keys_ & pending_key_mask_);
  // A tool key sent as 0 is a release even when we never saw it pressed (the recording began
  // with the pen in proximity).
  const bool tool_released = (pending_key_mask_ & ~pending_keys_ & kToolBits) != 0;
  const bool tool_key_sent = (pending_key_mask_ & kToolBits) != 0;
  const std::uint64_t abs_changed = pending_abs_mask_;
  for (int code = 0; code < kAbsCount; ++code) {
    if (abs_changed & (1ull << code)) abs_[code] = pending_abs_[code];
  }
  pending_key_mask_ = 0;
  pending_abs_mask_ = 0;

  if (tool_key_sent || (authoritative && has_tool_keys_)) seen_tool_key_ = true;
  if (stroke_ >= 0 && !store_->has_open_stroke()) stroke_ = -1;  // the caller cleared the store
  state_.tilt_x = abs_[kAbsTiltX];
  state_.tilt_y = abs_[kAbsTiltY];

  PenTool tool = PenTool::kNone;
  bool implicit = false;
  bool touching = false;
  std::int32_t x = abs_[config_.x_axis], y = abs_[config_.y_axis];
  float pressure = 1.0f;
  if (mode_ == InputMode::kTouch) {
    if (touch_uses_slots_) {
      if (finger_slot_ >= 0 && slots_[finger_slot_].tracking_id < 0) {
        finger_slot_ = -1;  // lifted; another finger may take over from the next frame
      } else if (finger_slot_ < 0) {
        for (int i = 0; i < kMaxTouchSlots && finger_slot_ < 0; ++i) {
          if (slots_[i].tracking_id >= 0) finger_slot_ = i;
        }
      }
      touching = finger_slot_ >= 0;
      if (touching) {
        x = slots_[finger_slot_].x;
        y = slots_[finger_slot_].y;
      }
    } else {
      touching = KeyDown(keys_, kBtnTouch);
    }
    tool = touching ? PenTool::kFinger : PenTool::kNone;
  } else {
    pressure = NormalisedPressure(abs_[kAbsPressure]);
    if (contact_ == ContactSource::kTouchButton) {
      touching = KeyDown(keys_, kBtnTouch);
    } else {
      if (pressure > config_.pressure_down) pressure_contact_ = true;
      if (pressure <= config_.pressure_up) pressure_contact_ = false;
      touching = pressure_contact_;
    }
    tool = ToolOf(keys_);
    const bool tool_known_absent = has_tool_keys_ && (tool_released || authoritative);
    if (tool == PenTool::kNone && !tool_known_absent) {
      // No tool key: a tablet without them, or a pen that was hovering before we started.
      const std::uint64_t xy = (1ull << config_.x_axis) | (1ull << config_.y_axis);
      const bool moved = (abs_changed & xy) != 0;
      if (state_.implicit_tool || touching || (moved && (!seen_tool_key_ || !has_tool_keys_))) {
        tool = PenTool::kPen;
        implicit = true;
      }
    }
    if (tool == PenTool::kNone) pressure_contact_ = false;
  }
  if (tool == PenTool::kNone || tool == PenTool::kCursor) touching = false;

  // Proximity. The frame that takes the tool away carries zeroed axes: not a position.
  const bool entering = tool != state_.tool && tool != PenTool::kNone;
  if (tool != state_.tool) {
    if (state_.tool != PenTool::kNone) {
      if (stroke_ >= 0) {
        store_->End(time_us);
        Emit(PenEventKind::kStrokeEnd, time_us, stroke_);
        stroke_ = -1;
      }
      state_.contact = false;
      Emit(PenEventKind::kProximityOut, time_us);
    }
    state_.tool = tool;
  }
  state_.implicit_tool = implicit;
  if (tool == PenTool::kNone) {
    state_.contact = false;
    ApplyButtons(old_keys, time_us);
    return;
  }

  const bool moved = entering || x != state_.x || y != state_.y;
  const float shown_pressure = touching ? pressure : (has_pressure_ ? pressure : 0.0f);
  const bool pressed_harder = shown_pressure != state_.pressure;
  state_.x = x;
  state_.y = y;
  state_.pressure = shown_pressure;
  if (entering) Emit(PenEventKind::kProximityIn, time_us);

  const StrokePoint point{x, y, shown_pressure, time_us};
  if (state_.contact && !touching) {
    if (stroke_ >= 0) {
      store_->End(time_us);
      Emit(PenEventKind::kStrokeEnd, time_us, stroke_);
      stroke_ = -1;
    }
  } else if (!state_.contact && touching) {
    if (tool == PenTool::kEraser) {
      const int last = store_->size() - 1;
      Emit(PenEventKind::kUndo, time_us, store_->PopLast() ? last : -1);
    } else {
      stroke_ = store_->Begin(time_us, tool);
      if (stroke_ >= 0) {
        store_->Append(point);
        Emit(PenEventKind::kStrokeBegin, time_us, stroke_);
      } else {
        Emit(PenEventKind::kStoreFull, time_us);
      }
    }
  } else if (touching && stroke_ >= 0 && (moved || pressed_harder)) {
    store_->Append(point);
    Emit(PenEventKind::kStrokeMove, time_us, stroke_);
  }
  state_.contact = touching;
  if (!touching && moved && (tool == PenTool::kPen || tool == PenTool::kEraser)) {
    Emit(PenEventKind::kHover, time_us);
  }
  ApplyButtons(old_keys, time_us);
}

void PenStateMachine::ApplyButtons(std::uint32_t old_keys, std::int64_t time_us) {
  for (const std::uint16_t code : {kBtnStylus, kBtnStylus2, kBtnStylus3}) {
    const bool now = KeyDown(keys_, code);
    if (now == KeyDown(old_keys, code)) continue;
    if (PenEvent* e = Emit(PenEventKind::kButton, time_us)) {
      e->button = code;
      e->pressed = now;
    }
  }
  state_.stylus = KeyDown(keys_, kBtnStylus);
  state_.stylus2 = KeyDown(keys_, kBtnStylus2);
  state_.stylus3 = KeyDown(keys_, kBtnStylus3);
}

}  // namespace sketchmo
