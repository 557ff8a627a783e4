// SPDX-License-Identifier: MIT
// Writes the raw evdev events a Wacom-style pen tablet sends (tool keys, BTN_TOUCH, ABS_X/Y,
// ABS_PRESSURE, ABS_DISTANCE, SYN_REPORT every 5 ms) for scripted gestures given in kiosk
// canvas pixels: hover, strokes, taps, eraser contacts, side buttons, a SYN_DROPPED, idle
// gaps. The canvas -> tablet mapping is the inverse of the kiosk's (firmware_app/flow/
// axis_map.h: the tablet cropped to the canvas aspect, centred, turned by `rotate`); tools may
// not include firmware_app, so it is restated here and tests/kiosk checks that they agree.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "formats/pen_session/session.h"

namespace sketchmo::session_gen {

struct CanvasPoint {
  double x = 0, y = 0;
  double pressure = 0.6;  // [0, 1]
};

// Tap targets of the kiosk's screens, in canvas fractions (centres of firmware_app/flow/
// layout.h's rectangles).
struct TapTarget {
  const char* name;
  double fx, fy;
};
inline constexpr TapTarget kTapTargets[] = {
    {"drawing.undo", 0.09, 0.93},          {"drawing.clear", 0.25, 0.93},
    {"drawing.search", 0.90, 0.93},        {"candidates.keep_drawing", 0.12, 0.93},
    {"candidates.use_sketch", 0.88, 0.93}, {"strip.new_sketch", 0.11, 0.93},
    {"strip.add_posture", 0.50, 0.93},     {"strip.find_motions", 0.88, 0.93},
    {"results.new_sketch", 0.11, 0.93},    {"results.back", 0.88, 0.93},
    {"playback.play_pause", 0.08, 0.93},   {"playback.speed", 0.22, 0.93},
    {"playback.loop", 0.36, 0.93},         {"playback.results", 0.69, 0.93},
    {"playback.new_sketch", 0.89, 0.93},
    // The attract screen's language buttons, first to fourth language offered.
    {"attract.language_0", 0.91, 0.27},    {"attract.language_1", 0.91, 0.39},
    {"attract.language_2", 0.91, 0.51},    {"attract.language_3", 0.91, 0.63},
};
// Centre of candidate / result tile i (0..3) and of the strip's remove button i.
inline double TileCentreX(int i) { return 0.02 + 0.195 * (i + 1) + 0.09; }
inline constexpr double kTileCentreY = 0.48;
inline double RemoveCentreX(int i) { return 0.02 + 0.12 * i + 0.055; }
inline constexpr double kRemoveCentreY = 0.675;

class PenScript {
 public:
  // `device` must have ABS_X, ABS_Y and ABS_PRESSURE. Canvas `width` x `height`.
  PenScript(const pen_session::EvdevDevice& device, int width, int height, int rotate,
            std::uint32_t seed);

  void Wait(double seconds);  // time passes, nothing is sent
  void EnterProximity(const CanvasPoint& at);
  void LeaveProximity();  // BTN_TOOL_PEN 0, axes zeroed (as real Wacom tablets do)
  void HoverTo(const CanvasPoint& to, double seconds);
  // A contact along `points` (already sampled; one frame each), ending with the lift.
  // `lift` false: the pen stays down (the recording may stop there: the device vanished).
  // `begin` false: continue the contact left down by the previous call.
  void Stroke(const std::vector<CanvasPoint>& points, bool lift = true, bool begin = true);
  void Tap(double fx, double fy);  // canvas fractions
  void EraserTap(const CanvasPoint& at);
  void SideButton();  // BTN_STYLUS press and release while hovering
  // SYN_DROPPED inside the next frame: a partial frame, the drop, one more discarded frame.
  void DropNextFrame() { drop_next_ = true; }
  void EmptyFrame();  // a SYN_REPORT alone

  double pressure_noise = 0;  // s.d. added to every pressure sample (clamped to [0.02, 1])
  const CanvasPoint& cursor() const { return cursor_; }
  pen_session::Session session() const { return {device_, events_}; }
  // Canvas pixels -> raw tablet axes (the inverse of the kiosk's AxisMap).
  void ToTablet(double cx, double cy, int* tx, int* ty) const;

 private:
  void Emit(int type, int code, int value);
  void Syn();
  void Position(const CanvasPoint& p);

  pen_session::EvdevDevice device_;
  AbsInfo ax_{}, ay_{}, ap_{};
  int width_, height_, rotate_;
  double u0_ = 0, u1_ = 1, v0_ = 0, v1_ = 1;
  std::int64_t t_us_ = 1'000'000;
  std::vector<InputEvent> events_;
  CanvasPoint cursor_{};
  bool in_proximity_ = false;
  bool drop_next_ = false;
  std::mt19937 rng_;
};

// Points every `step_px` along a polyline (canvas pixels), ends included.
std::vector<CanvasPoint> Sample(const std::vector<CanvasPoint>& polyline, double step_px);

}  // namespace sketchmo::session_gen
