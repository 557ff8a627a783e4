// SPDX-License-Identifier: MIT
#include "firmware_app/sdl/ttf_text.h"

#include <SDL2/SDL.h>
#include <SDL2/SDL_ttf.h>

#include <algorithm>
#include <cmath>

namespace sketchmo::kiosk {
namespace {

constexpr std::size_t kMaxCached = 512;
constexpr std::size_t kMaxWidthsCached = 8192;  // layout measures prefixes of every string

}  // namespace

TtfText::~TtfText() {
  for (auto& [key, s] : cache_) SDL_FreeSurface(s);
  for (auto& [size, f] : fonts_) TTF_CloseFont(f);
  if (ttf_started_) TTF_Quit();
}

Status TtfText::Open(const std::string& font_path) {
  if (!ttf_started_) {
    if (TTF_Init() != 0) return Status::Fail(std::string("SDL2_ttf: ") + TTF_GetError());
    ttf_started_ = true;
  }
  path_ = font_path;
  ready_ = false;
  TTF_Font* probe = TTF_OpenFont(path_.c_str(), 24);
  if (!probe) return Status::Fail(font_path + ": " + TTF_GetError());
  fonts_[24] = probe;
  ready_ = true;
  return Status::Ok();
}

TTF_Font* TtfText::Font(int size) {
  auto it = fonts_.find(size);
  if (it != fonts_.end()) return it->second;
  TTF_Font* f = TTF_OpenFont(path_.c_str(), size);
  if (f) fonts_[size] = f;
  return f;
}

SDL_Surface* TtfText::Rendered(const TextItem& item, int size) {
  const std::uint32_t rgb =
      (std::uint32_t{item.colour.r} << 16) | (std::uint32_t{item.colour.g} << 8) | item.colour.b;
  auto key = std::make_tuple(size, rgb, std::string(item.text.data()));
  auto it = cache_.find(key);
  if (it != cache_.end()) return it->second;
  TTF_Font* font = Font(size);
  if (!font) return nullptr;
  const SDL_Color c{item.colour.r, item.colour.g, item.colour.b, 255};
  SDL_Surface* s = TTF_RenderUTF8_Blended(font, item.text.data(), c);
  if (!s) return nullptr;
  SDL_Surface* argb = SDL_ConvertSurfaceFormat(s, SDL_PIXELFORMAT_ARGB8888, 0);
  SDL_FreeSurface(s);
  if (!argb) return nullptr;
  if (cache_.size() >= kMaxCached) {
    for (auto& [k, old] : cache_) SDL_FreeSurface(old);
    cache_.clear();
  }
  cache_.emplace(std::move(key), argb);
  return argb;
}

int TtfText::DrawnSize(float size_px) {
  return std::clamp(static_cast<int>(std::lround(size_px)), 6, 200);
}

float TtfText::Width(const char* utf8, int size_px) {
  const int size = DrawnSize(static_cast<float>(size_px));
  // One key buffer, reused: a lookup allocates nothing once it has grown.
  width_key_.assign(reinterpret_cast<const char*>(&size), sizeof size);
  width_key_ += utf8;
  auto it = widths_.find(width_key_);
  if (it != widths_.end()) return it->second;
  TTF_Font* font = ready_ ? Font(size) : nullptr;
  int w = 0, h = 0;
  if (!font || TTF_SizeUTF8(font, utf8, &w, &h) != 0) return 0;
  if (widths_.size() >= kMaxWidthsCached) widths_.clear();
  widths_.emplace(width_key_, static_cast<float>(w));
  return static_cast<float>(w);
}

float TtfText::Height(int size_px) {
  TTF_Font* font = ready_ ? Font(DrawnSize(static_cast<float>(size_px))) : nullptr;
  return font ? static_cast<float>(TTF_FontHeight(font)) : 0.0f;
}

void TtfText::Draw(const TextList& text, const raster::Canvas& canvas) {
  if (!ready_) return;
  for (int i = 0; i < text.size(); ++i) {
    const TextItem& item = text[i];
    const int size = DrawnSize(item.size_px);
    SDL_Surface* s = Rendered(item, size);
    if (!s) continue;
    int x0 = static_cast<int>(std::lround(item.x));
    if (item.align == TextAlign::kCentre) x0 -= s->w / 2;
    if (item.align == TextAlign::kRight) x0 -= s->w;
    const int y0 = static_cast<int>(std::lround(item.y)) - s->h / 2;
    if (SDL_LockSurface(s) != 0) continue;
    for (int y = std::max(0, -y0); y < s->h && y0 + y < canvas.height; ++y) {
      const auto* src = reinterpret_cast<const std::uint32_t*>(
          static_cast<const std::uint8_t*>(s->pixels) + static_cast<std::ptrdiff_t>(y) * s->pitch);
      std::uint8_t* dst = canvas.pixels + static_cast<std::ptrdiff_t>(y0 + y) * canvas.stride_bytes;
      for (int x = std::max(0, -x0); x < s->w && x0 + x < canvas.width; ++x) {
        const std::uint32_t p = src[x];
        const unsigned a = ((p >> 24) & 255u) * item.colour.a / 255u;
        if (a == 0) continue;
        std::uint8_t* d = dst + 4 * (x0 + x);
        const unsigned rgbv[3] = {(p >> 16) & 255u, (p >> 8) & 255u, p & 255u};
        for (int k = 0; k < 3; ++k) {
          d[k] = static_cast<std::uint8_t>((rgbv[k] * a + d[k] * (255u - a) + 127u) / 255u);
        }
        d[3] = static_cast<std::uint8_t>(a + d[3] * (255u - a) / 255u);
      }
    }
    SDL_UnlockSurface(s);
  }
}

}  // namespace sketchmo::kiosk
