// SPDX-License-Identifier: MIT
// Placeholder kiosk: opens a window (or runs headless) until the kiosk issue replaces it.
#include <SDL2/SDL.h>

#include <cstdio>
#include <cstring>

#include "core/descriptor/descriptor.h"

int main(int argc, char** argv) {
  bool headless = false;
  for (int i = 1; i < argc; ++i) headless |= std::strcmp(argv[i], "--headless") == 0;
  if (headless) SDL_setenv("SDL_VIDEODRIVER", "dummy", 1);
  if (SDL_Init(SDL_INIT_VIDEO) != 0) {
    std::fprintf(stderr, "sketchmo-kiosk: cannot start video: %s\n", SDL_GetError());
    return 1;
  }
  std::printf("sketchmo-kiosk: descriptor v%d, %d dimensions\n", sketchmo::kDescriptorVersion,
              sketchmo::kDimensionCount);
  SDL_Window* window = SDL_CreateWindow("sketchmo", SDL_WINDOWPOS_CENTERED,
                                        SDL_WINDOWPOS_CENTERED, 960, 540, 0);
  if (!window) {
    std::fprintf(stderr, "sketchmo-kiosk: cannot open a window: %s\n", SDL_GetError());
    SDL_Quit();
    return 1;
  }
  bool running = !headless;
  while (running) {
    SDL_Event e;
    while (SDL_PollEvent(&e)) running &= e.type != SDL_QUIT;
    SDL_Delay(16);
  }
  SDL_DestroyWindow(window);
  SDL_Quit();
  return 0;
}
