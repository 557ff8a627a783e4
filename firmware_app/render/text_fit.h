// SPDX-License-Identifier: MIT
// Text laid out into boxes with the real font's metrics (TEXT.md beside this file): each
// string is measured against its box at layout time and shrunk (down to a minimum size) or
// wrapped at spaces (up to a number of lines, the last one then ending in an ellipsis), so no
// line leaves its box. The metrics come from the painter's font through TextMeasure; nothing
// here allocates.
#pragma once

#include <array>
#include <cstdint>

#include "core/raster/raster.h"

namespace sketchmo::kiosk {

enum class TextAlign : std::uint8_t { kLeft = 0, kCentre, kRight };

// The size of a line as the painter will draw it, at a whole pixel size (the painter draws
// at the same whole sizes, so what is measured is what is drawn).
class TextMeasure {
 public:
  virtual ~TextMeasure() = default;
  virtual float Width(const char* utf8, int size_px) = 0;  // pixels, the drawn line's width
  virtual float Height(int size_px) = 0;                   // pixels, the drawn line's height
};

struct TextItem {
  std::array<char, 160> text{};  // UTF-8, NUL-terminated (longer text is cut at a character)
  float x = 0, y = 0;            // anchor: left/centre/right end of the line, vertical centre
  float size_px = 24;            // font size in pixels (whole, once fitted)
  raster::Rgba colour{};
  TextAlign align = TextAlign::kLeft;
  raster::RectF box{};           // pixels: the panel area the line must stay inside
  bool fitted = false;           // laid out with a TextMeasure (false: no font, size as asked)
};

class TextList {
 public:
  static constexpr int kCapacity = 96;
  void Clear() { count_ = 0; }
  // Adds a line; silently dropped when the list is full. Returns it, or null.
  TextItem* Add(const char* text, float x, float y, float size_px, raster::Rgba colour,
                TextAlign align);
  int size() const { return count_; }
  // Every line so far drawn at `share` (in [0, 1]) of its alpha: a screen fading in.
  void ScaleAlpha(float share);
  const TextItem& operator[](int i) const { return items_[static_cast<std::size_t>(i)]; }

 private:
  std::array<TextItem, kCapacity> items_{};
  int count_ = 0;
};

struct TextBoxStyle {
  float size_px = 24;      // the size wanted
  float min_size_px = 12;  // the smallest it may shrink to
  int max_lines = 1;       // wrapped at spaces up to this many lines
  raster::Rgba colour{};
  TextAlign align = TextAlign::kLeft;
};

// Lays `text` out in `box` and adds its lines to `list`: the largest whole size from
// style.size_px down to style.min_size_px at which it fits, wrapped into at most max_lines lines
// (and as many as the box height holds); if it does not fit even at the minimum, the lines that
// fit at the minimum, the last one cut with an ellipsis. The lines are centred vertically in
// the box and aligned in it as asked. Without a measure (no font), one line at size_px, not
// fitted. Returns the number of lines added.
int AddTextInBox(TextList* list, TextMeasure* measure, const char* text, const raster::RectF& box,
                 const TextBoxStyle& style);

}  // namespace sketchmo::kiosk
