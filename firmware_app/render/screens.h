// SPDX-License-Identifier: MIT
// Draws the flow's current screen into a caller's RGBA canvas with core/raster, and lists the
// text to put on it (drawn later by the presenter's font code, the only place that needs
// SDL2_ttf). Nothing here allocates or keeps state: the same flow state and canvas give the
// same pixels.
#pragma once

#include <array>
#include <cstdint>

#include "core/raster/raster.h"
#include "firmware_app/flow/flow.h"

namespace sketchmo::kiosk {

enum class TextAlign : std::uint8_t { kLeft = 0, kCentre, kRight };

struct TextItem {
  std::array<char, 160> text{};  // UTF-8, NUL-terminated (longer text is cut)
  float x = 0, y = 0;            // anchor: left/centre/right end of the line, vertical centre
  float size_px = 24;            // font size in pixels
  raster::Rgba colour{};
  TextAlign align = TextAlign::kLeft;
};

class TextList {
 public:
  static constexpr int kCapacity = 96;
  void Clear() { count_ = 0; }
  // Adds a line; silently dropped when the list is full.
  void Add(const char* text, float x, float y, float size_px, raster::Rgba colour, TextAlign align);
  int size() const { return count_; }
  const TextItem& operator[](int i) const { return items_[static_cast<std::size_t>(i)]; }

 private:
  std::array<TextItem, kCapacity> items_{};
  int count_ = 0;
};

// The screen's pixels and text. Any canvas size works; layout scales with it. The text list is
// cleared first.
raster::RasterResult RenderScreen(const Flow& flow, const raster::Canvas& canvas, TextList* text);

}  // namespace sketchmo::kiosk
