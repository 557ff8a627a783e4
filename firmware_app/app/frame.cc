// SPDX-License-Identifier: MIT
#include "firmware_app/app/frame.h"

namespace sketchmo::kiosk {

raster::RasterResult RenderFrame(const Flow& flow, TextPainter* text, TextList* scratch,
                                 FrameBuffer* frame, const ScreenLook* look) {
  TextPainter* painter = text && text->ready() ? text : nullptr;
  const raster::RasterResult r = RenderScreen(flow, frame->canvas(), scratch, painter, look);
  if (painter) painter->Draw(*scratch, frame->canvas());
  return r;
}

}  // namespace sketchmo::kiosk
