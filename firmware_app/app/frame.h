// SPDX-License-Identifier: MIT
// One frame buffer and the render of a whole frame: screen pixels, then its text.
#pragma once

#include <cstdint>
#include <vector>

#include "core/raster/raster.h"
#include "firmware_app/render/screens.h"
#include "firmware_app/sdl/ttf_text.h"

namespace sketchmo::kiosk {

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

// Renders the flow's screen into `frame`, then the text when `text` is ready (it may be null).
raster::RasterResult RenderFrame(const Flow& flow, TtfText* text, TextList* scratch,
                                 FrameBuffer* frame);

}  // namespace sketchmo::kiosk
