// SPDX-License-Identifier: MIT
// SDL2 shows the frame: a full-screen (or windowed) window, on X11, Wayland or a bare console
// through KMSDRM, whichever SDL finds; the RGBA canvas is uploaded to one streaming texture per
// frame and scaled to the window. The system cursor stays hidden: the kiosk draws its own
// when the pen hovers.
#pragma once

#include <cstdint>

#include "core/result/result.h"

struct SDL_Window;
struct SDL_Renderer;
struct SDL_Texture;

namespace sketchmo::kiosk {

class Presenter {
 public:
  Presenter() = default;
  Presenter(const Presenter&) = delete;
  Presenter& operator=(const Presenter&) = delete;
  ~Presenter();
  // Opens the window. Full screen: *width x *height become the display's size; windowed: they
  // are the window's. Fails when SDL has no usable video driver.
  Status Open(bool windowed, int* width, int* height);
  void Present(const std::uint8_t* rgba, int stride_bytes);
  // Window pixels -> canvas pixels (they differ when the window is scaled).
  void ToCanvas(float wx, float wy, float* cx, float* cy) const;
  const char* driver() const;

 private:
  SDL_Window* window_ = nullptr;
  SDL_Renderer* renderer_ = nullptr;
  SDL_Texture* texture_ = nullptr;
  int width_ = 0, height_ = 0;
};

}  // namespace sketchmo::kiosk
