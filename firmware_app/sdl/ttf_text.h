// SPDX-License-Identifier: MIT
// Text onto the RGBA canvas with SDL2_ttf: each TextItem is rendered once into a glyph surface
// (cached by font size, colour and text) and blended into the canvas. Works without a video
// driver, so headless screenshots carry the same text as the screen.
#pragma once

#include <map>
#include <string>
#include <tuple>
#include <unordered_map>

#include "core/raster/raster.h"
#include "core/result/result.h"
#include "firmware_app/app/frame.h"
#include "firmware_app/render/screens.h"

typedef struct _TTF_Font TTF_Font;
struct SDL_Surface;

namespace sketchmo::kiosk {

class TtfText final : public TextPainter {
 public:
  TtfText() = default;
  TtfText(const TtfText&) = delete;
  TtfText& operator=(const TtfText&) = delete;
  ~TtfText();
  // Fails when SDL2_ttf cannot start or the font file cannot be opened.
  Status Open(const std::string& font_path);
  bool ready() const override { return ready_; }
  void Draw(const TextList& text, const raster::Canvas& canvas) override;
  // TTF_SizeUTF8 and TTF_FontHeight at the size drawn (0 without a font); widths are cached.
  float Width(const char* utf8, int size_px) override;
  float Height(int size_px) override;
  // The whole size Draw uses for an item's size_px.
  static int DrawnSize(float size_px);

 private:
  TTF_Font* Font(int size);
  SDL_Surface* Rendered(const TextItem& item, int size);

  bool ready_ = false;
  bool ttf_started_ = false;
  std::string path_;
  std::map<int, TTF_Font*> fonts_;
  std::map<std::tuple<int, std::uint32_t, std::string>, SDL_Surface*> cache_;
  std::unordered_map<std::string, float> widths_;  // key: the size's bytes, then the text
  std::string width_key_;
};

}  // namespace sketchmo::kiosk
