// SPDX-License-Identifier: MIT
// Where every screen's buttons and tiles are, as fractions of the canvas, so the flow (hit
// tests), the renderer (drawing) and the session generator's tap positions agree. LAYOUT.md
// beside this file lists them; tests/kiosk checks tools/session_gen's copy against this one.
#pragma once

#include <cstdint>

namespace sketchmo::kiosk {

enum class Screen : std::uint8_t {
  kAttract = 0,
  kDrawing,
  kCandidates,
  kStrip,
  kResults,
  kPlayback,
  kOutOfOrder,  // no usable bundle: a notice for visitors and a line for staff, no input
};
inline constexpr int kScreenCount = 7;
const char* ScreenName(Screen screen);  // "attract", "drawing", ..., "out_of_order"

// A rectangle in fractions of the canvas: [x0, x1) x [y0, y1), y down.
struct FracRect {
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool Contains(float fx, float fy) const { return fx >= x0 && fx < x1 && fy >= y0 && fy < y1; }
};

enum class Button : std::uint8_t {
  kNone = 0,
  kUndo,          // drawing
  kClear,         // drawing
  kSearch,        // drawing: submit the strokes as they are
  kKeepDrawing,   // candidates: back to the strokes
  kUseSketch,     // candidates: add the posture without picking a candidate
  kAddPosture,    // strip
  kFindMotions,   // strip
  kNewSketch,     // strip, results, playback: start again
  kBackToStrip,   // results
  kPlayPause,     // playback
  kSpeed,         // playback: 0.5x -> 1x -> 2x
  kLoop,          // playback
  kBackToResults,  // playback
  kLanguage0,      // attract: the first language offered (config `languages`), ...
  kLanguage1,
  kLanguage2,
  kLanguage3,      // ... the fourth (kMaxLanguages)
};
inline constexpr int kLanguageButtons = 4;
const char* ButtonLabel(Button button);

struct ButtonPlace {
  Screen screen;
  Button button;
  FracRect rect;
};

// Every button, by screen. The bottom bar is y in [0.88, 0.98).
inline constexpr ButtonPlace kButtons[] = {
    {Screen::kDrawing, Button::kUndo, {0.02f, 0.88f, 0.16f, 0.98f}},
    {Screen::kDrawing, Button::kClear, {0.18f, 0.88f, 0.32f, 0.98f}},
    {Screen::kDrawing, Button::kSearch, {0.82f, 0.88f, 0.98f, 0.98f}},
    {Screen::kCandidates, Button::kKeepDrawing, {0.02f, 0.88f, 0.22f, 0.98f}},
    {Screen::kCandidates, Button::kUseSketch, {0.78f, 0.88f, 0.98f, 0.98f}},
    {Screen::kStrip, Button::kNewSketch, {0.02f, 0.88f, 0.20f, 0.98f}},
    {Screen::kStrip, Button::kAddPosture, {0.40f, 0.88f, 0.60f, 0.98f}},
    {Screen::kStrip, Button::kFindMotions, {0.78f, 0.88f, 0.98f, 0.98f}},
    {Screen::kResults, Button::kNewSketch, {0.02f, 0.88f, 0.20f, 0.98f}},
    {Screen::kResults, Button::kBackToStrip, {0.78f, 0.88f, 0.98f, 0.98f}},
    {Screen::kPlayback, Button::kPlayPause, {0.02f, 0.88f, 0.14f, 0.98f}},
    {Screen::kPlayback, Button::kSpeed, {0.16f, 0.88f, 0.28f, 0.98f}},
    {Screen::kPlayback, Button::kLoop, {0.30f, 0.88f, 0.42f, 0.98f}},
    {Screen::kPlayback, Button::kBackToResults, {0.60f, 0.88f, 0.78f, 0.98f}},
    {Screen::kPlayback, Button::kNewSketch, {0.80f, 0.88f, 0.98f, 0.98f}},
    // A column at the right of the attract loop, beside the figure (shown only when more than
    // one language is offered, and only as many as are offered).
    {Screen::kAttract, Button::kLanguage0, {0.84f, 0.22f, 0.98f, 0.32f}},
    {Screen::kAttract, Button::kLanguage1, {0.84f, 0.34f, 0.98f, 0.44f}},
    {Screen::kAttract, Button::kLanguage2, {0.84f, 0.46f, 0.98f, 0.56f}},
    {Screen::kAttract, Button::kLanguage3, {0.84f, 0.58f, 0.98f, 0.68f}},
};

// Which buttons are there and where: the left-handed layout mirrors every button (x -> 1 - x);
// the attract screen has a button for each of `languages` when there are at least two.
struct ButtonSet {
  bool left_handed = false;
  int languages = 1;
  bool Has(const ButtonPlace& b) const;
  FracRect Place(const ButtonPlace& b) const;  // b.rect, mirrored when left-handed
};
// A rectangle mirrored left to right.
inline FracRect Mirrored(const FracRect& r) { return {1.0f - r.x1, r.y0, 1.0f - r.x0, r.y1}; }
// The language a language button stands for (0..3), or -1 for any other button.
int LanguageOf(Button button);

// The smallest side, in millimetres, of any button of any screen (the strip's Remove buttons
// too) on a `width` x `height` canvas shown at `dpi` pixels per inch. Touch targets should be
// at least kMinTouchTargetMm.
inline constexpr double kMinTouchTargetMm = 15.0;
double SmallestTouchTargetMm(int width, int height, double dpi, const ButtonSet& set);

// The button of `screen` under (fx, fy), or kNone.
Button HitButton(Screen screen, float fx, float fy, const ButtonSet& set = {});
// The place of a button on a screen; false when the screen has no such button.
bool FindButton(Screen screen, Button button, FracRect* out, const ButtonSet& set = {});

// The drawing area of the drawing screen (strokes that start below it are button presses).
inline constexpr FracRect kDrawArea = {0.0f, 0.10f, 1.0f, 0.86f};

// Candidate and result tiles: kTileCount in a row, right of the visitor's sketch (drawn at
// the same size, not tappable), so the sketch can be compared with each.
inline constexpr int kTileCount = 4;
FracRect TileRect(int i);  // i in [0, kTileCount)
FracRect SketchTileRect();

// The strip's key-posture slots and their remove buttons.
inline constexpr int kStripSlots = 8;
FracRect StripSlotRect(int i);    // i in [0, kStripSlots)
FracRect StripRemoveRect(int i);  // the "x" under slot i

// Playback: the figure (drag to orbit) and the timeline (drag to scrub).
inline constexpr FracRect kPlaybackFigure = {0.0f, 0.08f, 1.0f, 0.76f};
inline constexpr FracRect kTimeline = {0.05f, 0.78f, 0.95f, 0.85f};

}  // namespace sketchmo::kiosk
