// SPDX-License-Identifier: MIT
#include "firmware_app/sdl/presenter.h"

#include <SDL2/SDL.h>

namespace sketchmo::kiosk {

Presenter::~Presenter() {
  if (texture_) SDL_DestroyTexture(texture_);
  if (renderer_) SDL_DestroyRenderer(renderer_);
  if (window_) SDL_DestroyWindow(window_);
}

Status Presenter::Open(bool windowed, int* width, int* height) {
  Uint32 flags = SDL_WINDOW_SHOWN;
  if (!windowed) {
    SDL_DisplayMode mode;
    if (SDL_GetDesktopDisplayMode(0, &mode) == 0) {
      *width = mode.w;
      *height = mode.h;
    }
    flags |= SDL_WINDOW_FULLSCREEN_DESKTOP;
  }
  window_ = SDL_CreateWindow("sketchmo", SDL_WINDOWPOS_CENTERED, SDL_WINDOWPOS_CENTERED, *width,
                             *height, flags);
  if (!window_) return Status::Fail(std::string("cannot open a window: ") + SDL_GetError());
  renderer_ = SDL_CreateRenderer(window_, -1, SDL_RENDERER_PRESENTVSYNC);
  if (!renderer_) renderer_ = SDL_CreateRenderer(window_, -1, SDL_RENDERER_SOFTWARE);
  if (!renderer_) return Status::Fail(std::string("cannot create a renderer: ") + SDL_GetError());
  texture_ = SDL_CreateTexture(renderer_, SDL_PIXELFORMAT_RGBA32, SDL_TEXTUREACCESS_STREAMING,
                               *width, *height);
  if (!texture_)
    return Status::Fail(std::string("cannot create the frame texture: ") + SDL_GetError());
  width_ = *width;
  height_ = *height;
  SDL_ShowCursor(SDL_DISABLE);
  return Status::Ok();
}

void Presenter::Present(const std::uint8_t* rgba, int stride_bytes) {
  SDL_UpdateTexture(texture_, nullptr, rgba, stride_bytes);
  SDL_RenderClear(renderer_);
  SDL_RenderCopy(renderer_, texture_, nullptr, nullptr);
  SDL_RenderPresent(renderer_);
}

void Presenter::ToCanvas(float wx, float wy, float* cx, float* cy) const {
  int ww = width_, wh = height_;
  SDL_GetWindowSize(window_, &ww, &wh);
  *cx = ww > 0 ? wx * static_cast<float>(width_) / static_cast<float>(ww) : wx;
  *cy = wh > 0 ? wy * static_cast<float>(height_) / static_cast<float>(wh) : wy;
}

const char* Presenter::driver() const { return SDL_GetCurrentVideoDriver(); }

}  // namespace sketchmo::kiosk
