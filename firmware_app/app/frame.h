// SPDX-License-Identifier: MIT
// One frame buffer and the render of a whole frame: screen pixels, then its text. The text is
// drawn by a TextPainter that the program supplies (sdl/ttf_text.h in the kiosk), so the app
// layer and headless replay link no front end.
#pragma once

#include <cstdint>
#include <vector>

#include "core/raster/raster.h"
#include "firmware_app/render/screens.h"

namespace sketchmo::kiosk {

// Draws a screen's text items onto the canvas (glyphs come from a font library), and measures
// text with the same font so the screens lay it out into their boxes.
class TextPainter : public TextMeasure {
 public:
  virtual ~TextPainter() = default;
  virtual bool ready() const = 0;  // false: no font; frames are drawn without text
  virtual void Draw(const TextList& text, const raster::Canvas& canvas) = 0;
};

class FrameBuffer {
 public:
  FrameBuffer(int width, int height)
      : pixels_(static_cast<std::size_t>(width) * height * 4),
        canvas_{pixels_.data(), width, height, width * 4} {}
  const raster::Canvas& canvas() const { return canvas_; }
  std::uint8_t* data() { return pixels_.data(); }

 private:
  std::vector<std::uint8_t> pixels_;
  raster::Canvas canvas_;
};

// Renders the flow's screen into `frame`, its text laid out with `text`'s metrics, then the
// text when `text` is ready (it may be null). `look`: languages and modes (null: English).
raster::RasterResult RenderFrame(const Flow& flow, TextPainter* text, TextList* scratch,
                                 FrameBuffer* frame, const ScreenLook* look = nullptr);

}  // namespace sketchmo::kiosk
