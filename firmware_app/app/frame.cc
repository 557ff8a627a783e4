// SPDX-License-Identifier: MIT
#include "firmware_app/app/frame.h"

namespace sketchmo::kiosk {

raster::RasterResult RenderFrame(const Flow& flow, TextPainter* text, TextList* scratch,
                                 FrameBuffer* frame) {
  const raster::RasterResult r = RenderScreen(flow, frame->canvas(), scratch);
  if (text && text->ready()) text->Draw(*scratch, frame->canvas());
  return r;
}

}  // namespace sketchmo::kiosk
