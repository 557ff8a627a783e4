// SPDX-License-Identifier: MIT
// Draws the flow's current screen into a caller's RGBA canvas with core/raster, and lists the
// text to put on it, laid out in boxes with the font's metrics (drawn later by the presenter's
// font code, the only place that needs SDL2_ttf). Nothing here allocates or keeps state: the
// same flow state and canvas give the same pixels.
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "core/raster/raster.h"
#include "firmware_app/flow/flow.h"
#include "firmware_app/messages/messages.h"
#include "firmware_app/render/text_fit.h"

namespace sketchmo::kiosk {

// How the screens read: the languages offered (the flow's language() indexes them; none: the
// built-in English) and the access modes, each a config option (options.h).
struct ScreenLook {
  std::span<const Catalogue> languages;
  bool large_text = false;     // every string larger, one more line where it fits
  bool high_contrast = false;  // black ground, white text, no grey text
};

// The screen's pixels and text. Any canvas size works; layout scales with it. The text list is
// cleared first. With `measure` (the painter's font), every string is fitted into its box
// (text_fit.h); without, each is one line at its wanted size. `look` null: English, standard.
raster::RasterResult RenderScreen(const Flow& flow, const raster::Canvas& canvas, TextList* text,
                                  TextMeasure* measure = nullptr,
                                  const ScreenLook* look = nullptr);

// A new screen fades in from the background over this long (seconds of the flow's own time).
inline constexpr double kScreenFadeInS = 0.25;

// Playback's figure where it stands (the figure's area, kPlaybackFigure): the floor with its
// grid and the figure's shadow, the matched postures near the playhead as ghosts, the trails
// of the hands and feet when `trail`, then the figure. RenderScreen draws it; tests call it.
raster::RasterResult DrawPlaybackScene(const raster::Canvas& canvas, const Bundle& bundle,
                                       const PlaybackState& playback, bool trail);

// How strongly matched posture k of `playback` shows as a ghost: 0 unless the playhead is
// within 0.75 s of it, rising to 0.55 (of full alpha) as the playhead reaches it
// (0.55 (1 - u^2), u = the distance / 0.75 s).
double GhostShare(const Bundle& bundle, const PlaybackState& playback, int k);

}  // namespace sketchmo::kiosk
