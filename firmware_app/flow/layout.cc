// SPDX-License-Identifier: MIT
#include "firmware_app/flow/layout.h"

#include <algorithm>

namespace sketchmo::kiosk {

const char* ScreenName(Screen screen) {
  switch (screen) {
    case Screen::kAttract:
      return "attract";
    case Screen::kDrawing:
      return "drawing";
    case Screen::kCandidates:
      return "candidates";
    case Screen::kStrip:
      return "strip";
    case Screen::kResults:
      return "results";
    case Screen::kPlayback:
      return "playback";
    case Screen::kOutOfOrder:
      return "out_of_order";
  }
  return "unknown";
}

const char* ButtonLabel(Button button) {
  switch (button) {
    case Button::kNone:
      return "";
    case Button::kUndo:
      return "Undo";
    case Button::kClear:
      return "Clear";
    case Button::kSearch:
      return "Search";
    case Button::kKeepDrawing:
      return "Keep drawing";
    case Button::kUseSketch:
      return "Use my sketch";
    case Button::kAddPosture:
      return "Add a posture";
    case Button::kFindMotions:
      return "Find motions";
    case Button::kNewSketch:
      return "Start again";
    case Button::kBackToStrip:
      return "Back";
    case Button::kPlayPause:
      return "Play / pause";
    case Button::kSpeed:
      return "Speed";
    case Button::kLoop:
      return "Loop";
    case Button::kBackToResults:
      return "Results";
    case Button::kLanguage0:
    case Button::kLanguage1:
    case Button::kLanguage2:
    case Button::kLanguage3:
      return "Language";
  }
  return "";
}

int LanguageOf(Button button) {
  const int k = static_cast<int>(button) - static_cast<int>(Button::kLanguage0);
  return k >= 0 && k < kLanguageButtons ? k : -1;
}

bool ButtonSet::Has(const ButtonPlace& b) const {
  const int language = LanguageOf(b.button);
  return language < 0 || (languages > 1 && language < languages);
}

FracRect ButtonSet::Place(const ButtonPlace& b) const {
  return left_handed ? Mirrored(b.rect) : b.rect;
}

Button HitButton(Screen screen, float fx, float fy, const ButtonSet& set) {
  for (const ButtonPlace& b : kButtons) {
    if (b.screen == screen && set.Has(b) && set.Place(b).Contains(fx, fy)) return b.button;
  }
  return Button::kNone;
}

bool FindButton(Screen screen, Button button, FracRect* out, const ButtonSet& set) {
  for (const ButtonPlace& b : kButtons) {
    if (b.screen == screen && b.button == button && set.Has(b)) {
      *out = set.Place(b);
      return true;
    }
  }
  return false;
}

double SmallestTouchTargetMm(int width, int height, double dpi, const ButtonSet& set) {
  double smallest = 1e9;
  auto side = [&](const FracRect& r) {
    const double w = (r.x1 - r.x0) * width, h = (r.y1 - r.y0) * height;
    smallest = std::min(smallest, std::min(w, h) / dpi * 25.4);
  };
  for (const ButtonPlace& b : kButtons)
    if (set.Has(b)) side(set.Place(b));
  for (int i = 0; i < kStripSlots; ++i) side(StripRemoveRect(i));
  return smallest;
}

namespace {

// Five columns of one width: the sketch, then the tiles.
FracRect TileColumn(int k) {
  const float x0 = 0.02f + 0.195f * static_cast<float>(k);
  return {x0, 0.16f, x0 + 0.18f, 0.80f};
}

}  // namespace

FracRect TileRect(int i) { return TileColumn(i + 1); }
FracRect SketchTileRect() { return TileColumn(0); }

FracRect StripSlotRect(int i) {
  const float x0 = 0.02f + 0.12f * static_cast<float>(i);
  return {x0, 0.22f, x0 + 0.11f, 0.62f};
}

FracRect StripRemoveRect(int i) {
  const FracRect s = StripSlotRect(i);
  return {s.x0 + 0.02f, 0.64f, s.x1 - 0.02f, 0.71f};
}

}  // namespace sketchmo::kiosk
