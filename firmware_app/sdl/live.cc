// SPDX-License-Identifier: MIT
#include "firmware_app/sdl/live.h"

#include <SDL2/SDL.h>

#include <atomic>
#include <chrono>
#include <climits>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <memory>

#include "firmware_app/app/frame.h"
#include "firmware_app/app/image.h"
#include "firmware_app/app/kiosk_core.h"
#include "firmware_app/app/pen_input.h"
#include "firmware_app/evdev/evdev_source.h"
#include "firmware_app/sdl/presenter.h"
#include "tools/pen_session/evemu.h"

namespace sketchmo::kiosk {
namespace {

std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop = true; }

std::int64_t MonotonicUs() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000 + ts.tv_nsec / 1000;
}

// Writes the events of one visitor session as evemu (--record-dir), then forgets them.
void SaveRecording(const KioskOptions& o, const pen_session::EvdevDevice& device,
                   std::vector<InputEvent>* events, int* counter) {
  if (o.record_dir.empty() || events->empty()) return;
  char name[64];
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  std::snprintf(name, sizeof name, "session-%04d%02d%02dT%02d%02d%02d-%d.evemu", tm.tm_year + 1900,
                tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, ++*counter);
  const std::string path = (std::filesystem::path(o.record_dir) / name).string();
  std::string error;
  if (pen_session::WriteEvemuFile({device, *events}, path, &error)) {
    std::fprintf(stderr, "sketchmo-kiosk: recorded %zu events to %s\n", events->size(),
                 path.c_str());
  } else {
    std::fprintf(stderr, "sketchmo-kiosk: recording failed: %s\n", error.c_str());
  }
  events->clear();
}

bool ExitChord(const SDL_KeyboardEvent& k) {
  const Uint16 m = k.keysym.mod;
  return k.keysym.sym == SDLK_q && (m & KMOD_CTRL) && (m & KMOD_ALT) && (m & KMOD_SHIFT);
}

}  // namespace

int RunLive(const KioskOptions& options) {
  const std::int64_t start_us = MonotonicUs();
  SDL_SetHint(SDL_HINT_NO_SIGNAL_HANDLERS, "1");
  std::signal(SIGTERM, OnSignal);
  std::signal(SIGINT, OnSignal);
  if (SDL_Init(SDL_INIT_VIDEO | SDL_INIT_EVENTS) != 0) {
    std::fprintf(stderr, "sketchmo-kiosk: cannot start video: %s\n", SDL_GetError());
    return 1;
  }
  KioskOptions o = options;
  auto presenter = std::make_unique<Presenter>();
  std::string error;
  if (!presenter->Open(o.windowed, &o.width, &o.height, &error)) {
    std::fprintf(stderr, "sketchmo-kiosk: %s\n", error.c_str());
    SDL_Quit();
    return 1;
  }
  std::fprintf(stderr, "sketchmo-kiosk: video driver %s, canvas %dx%d\n", presenter->driver(),
               o.width, o.height);
  auto core = std::make_unique<KioskCore>();
  if (!core->Load(o, &error)) {
    std::fprintf(stderr, "sketchmo-kiosk: %s\n", error.c_str());
    presenter.reset();
    SDL_Quit();
    return 1;
  }
  Flow& flow = *core->flow;
  TtfText ttf;
  if (!ttf.Open(o.font, &error))
    std::fprintf(stderr, "sketchmo-kiosk: no text: %s\n", error.c_str());
  FrameBuffer frame(o.width, o.height);
  TextList text;

  auto pen = std::make_unique<PenPipeline>();
  bool pen_ready = false;
  pen_session::EvdevDevice pen_device;
  int recordings = 0;
  EvdevSource source;
  EvdevSource::Callbacks cb;
  cb.opened = [&](const pen_session::EvdevDevice& d, const std::string& path) {
    PenConfig config;
    config.x_axis = static_cast<std::uint16_t>(o.x_axis);
    config.y_axis = static_cast<std::uint16_t>(o.y_axis);
    pen_device = d;
    pen_ready = pen->Init(d.Description(), config, o.rotate, &flow, !o.record_dir.empty(), &error);
    if (!pen_ready) std::fprintf(stderr, "sketchmo-kiosk: %s: %s\n", path.c_str(), error.c_str());
    flow.DeviceBack(MonotonicUs());
  };
  cb.event = [&](const InputEvent& e) {
    if (pen_ready) pen->Feed(e);
  };
  cb.resync = [&](const DeviceSnapshot& s, std::int64_t t) {
    if (pen_ready) pen->Resync(s, t);
  };
  cb.lost = [&](std::int64_t t) {
    flow.DeviceLost(t);
    if (pen_ready) SaveRecording(o, pen_device, &pen->recorded(), &recordings);
    pen_ready = false;
  };
  source.Start(o.device, cb);

  bool mouse_down = false, first_frame = true;
  Screen last_screen = flow.screen();
  const std::int64_t stop_at =
      o.run_for_s > 0 ? start_us + static_cast<std::int64_t>(o.run_for_s * 1e6) : INT64_MAX;
  // (checked after each frame is presented)
  while (!g_stop) {
    const std::int64_t now = MonotonicUs();
    SDL_Event e;
    while (SDL_PollEvent(&e)) {
      float x = 0, y = 0;
      switch (e.type) {
        case SDL_QUIT:
          if (o.allow_exit) g_stop = true;
          break;
        case SDL_KEYDOWN:
          if (o.allow_exit && ExitChord(e.key)) g_stop = true;
          break;
        case SDL_MOUSEBUTTONDOWN:
        case SDL_MOUSEBUTTONUP:
        case SDL_MOUSEMOTION: {
          if (e.button.which == SDL_TOUCH_MOUSEID) break;  // touch comes as finger events
          const bool motion = e.type == SDL_MOUSEMOTION;
          presenter->ToCanvas(static_cast<float>(motion ? e.motion.x : e.button.x),
                              static_cast<float>(motion ? e.motion.y : e.button.y), &x, &y);
          const PointerSample p{x, y, 0.6f, now};
          if (e.type == SDL_MOUSEBUTTONDOWN && e.button.button == SDL_BUTTON_LEFT) {
            mouse_down = true;
            flow.PointerDown(p);
          } else if (e.type == SDL_MOUSEBUTTONUP && e.button.button == SDL_BUTTON_LEFT &&
                     mouse_down) {
            mouse_down = false;
            flow.PointerUp(p);
          } else if (e.type == SDL_MOUSEBUTTONDOWN && e.button.button == SDL_BUTTON_RIGHT) {
            flow.Undo(now);
          } else if (motion) {
            if (mouse_down)
              flow.PointerMove(p);
            else
              flow.Hover(x, y, now);
          }
          break;
        }
        case SDL_FINGERDOWN:
        case SDL_FINGERMOTION:
        case SDL_FINGERUP: {
          const PointerSample p{e.tfinger.x * static_cast<float>(o.width - 1),
                                e.tfinger.y * static_cast<float>(o.height - 1), 0.6f, now};
          if (e.type == SDL_FINGERDOWN) flow.PointerDown(p);
          if (e.type == SDL_FINGERMOTION) flow.PointerMove(p);
          if (e.type == SDL_FINGERUP) flow.PointerUp(p);
          break;
        }
        default:
          break;
      }
    }
    source.Poll(now);
    flow.Tick(now);
    if (flow.screen() == Screen::kAttract && last_screen != Screen::kAttract && pen_ready) {
      SaveRecording(o, pen_device, &pen->recorded(), &recordings);
    }
    last_screen = flow.screen();
    RenderFrame(flow, &ttf, &text, &frame);
    presenter->Present(frame.data(), frame.canvas().stride_bytes);
    // Pace to about 60 Hz when the driver has no vsync (dummy, some KMSDRM set-ups).
    if (MonotonicUs() >= stop_at) break;  // after the frame: a slow start still shows one
    const std::int64_t spent = MonotonicUs() - now;
    if (spent < 16'000) SDL_Delay(static_cast<Uint32>((16'000 - spent) / 1000));
    if (first_frame) {
      first_frame = false;
      std::fprintf(stderr, "sketchmo-kiosk: first frame after %.0f ms\n",
                   (MonotonicUs() - start_us) / 1000.0);
    }
  }
  if (pen_ready) SaveRecording(o, pen_device, &pen->recorded(), &recordings);
  if (!o.screenshot.empty() && !WritePng(frame.canvas(), o.screenshot, &error)) {
    std::fprintf(stderr, "sketchmo-kiosk: %s\n", error.c_str());
  }
  std::fprintf(stderr, "sketchmo-kiosk: stopped\n");
  presenter.reset();
  SDL_Quit();
  return 0;
}

}  // namespace sketchmo::kiosk
