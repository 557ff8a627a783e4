// SPDX-License-Identifier: MIT
#include "firmware_app/sdl/live.h"

#include <SDL2/SDL.h>
#include <sys/stat.h>

#include <atomic>
#include <chrono>
#include <climits>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <memory>

#include "firmware_app/app/frame.h"
#include "firmware_app/app/heartbeat.h"
#include "firmware_app/app/image.h"
#include "firmware_app/app/kiosk_core.h"
#include "firmware_app/app/report.h"
#include "firmware_app/evdev/evdev_source.h"
#include "firmware_app/pen/pen_input.h"
#include "firmware_app/service/notify.h"
#include "firmware_app/sdl/presenter.h"
#include "firmware_app/sdl/ttf_text.h"
#include "formats/file_io/file_io.h"
#include "formats/pen_session/evemu.h"

namespace sketchmo::kiosk {
namespace {

std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop = true; }

std::int64_t MonotonicUs() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000 + ts.tv_nsec / 1000;
}

// Writes the events of one visitor session as evemu (--record-dir), then forgets them. The
// folder is made if missing (it may have been removed while the kiosk runs); the file is
// private (0600) and never replaces an earlier recording, even after a restart in the same
// second.
void SaveRecording(const KioskOptions& o, const pen_session::EvdevDevice& device,
                   std::vector<InputEvent>* events, int* counter) {
  if (o.record_dir.empty() || events->empty()) return;
  if (Status made = file_io::EnsureDirectory(o.record_dir); !made.ok()) {
    std::fprintf(stderr, "sketchmo-kiosk: recording failed: %s\n", made.error.c_str());
    events->clear();
    return;
  }
  char name[80];
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  std::string path;
  std::error_code ec;
  do {
    std::snprintf(name, sizeof name, "session-%04d%02d%02dT%02d%02d%02d-%d.evemu",
                  tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec,
                  ++*counter);
    path = (std::filesystem::path(o.record_dir) / name).string();
  } while (std::filesystem::symlink_status(path, ec).type() !=
               std::filesystem::file_type::not_found &&
           *counter < INT_MAX);
  if (const Status written =
          pen_session::WriteEvemuFile({device, *events}, path, file_io::kModePrivate);
      written.ok()) {
    std::fprintf(stderr, "sketchmo-kiosk: recorded %zu events to %s\n", events->size(),
                 path.c_str());
  } else {
    std::fprintf(stderr, "sketchmo-kiosk: recording failed: %s\n", written.error.c_str());
  }
  events->clear();
}

// What identifies one version of the bundle file, so an out-of-order kiosk loads it again
// only when it was replaced or changed (stat never blocks, even on a FIFO).
struct FileStamp {
  bool exists = false;
  dev_t dev = 0;
  ino_t ino = 0;
  off_t size = 0;
  std::int64_t mtime_ns = 0;
  bool operator==(const FileStamp& o) const {
    return exists == o.exists && dev == o.dev && ino == o.ino && size == o.size &&
           mtime_ns == o.mtime_ns;
  }
};

FileStamp StampOf(const std::string& path) {
  struct stat st {};
  FileStamp f;
  if (::stat(path.c_str(), &st) != 0) return f;
  f.exists = true;
  f.dev = st.st_dev;
  f.ino = st.st_ino;
  f.size = st.st_size;
  f.mtime_ns = static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1'000'000'000 + st.st_mtim.tv_nsec;
  return f;
}

bool ExitChord(const SDL_KeyboardEvent& k) {
  const Uint16 m = k.keysym.mod;
  return k.keysym.sym == SDLK_q && (m & KMOD_CTRL) && (m & KMOD_ALT) && (m & KMOD_SHIFT);
}

// SDL_Quit() once the run is over: declared first in LiveKiosk, so it is destroyed last.
struct SdlSession {
  bool started = false;
  ~SdlSession() {
    if (started) SDL_Quit();
  }
};

// One live run, split at its stages: video, engine, pen, the frame loop, shutdown. Members go
// in reverse order of declaration, so the pen stops before the engine and SDL stops last.
class LiveKiosk {
 public:
  explicit LiveKiosk(const KioskOptions& options)
      : o_(options), start_us_(MonotonicUs()), heartbeat_(ServiceWatchdogUs(), NotifyService) {}
  LiveKiosk(const LiveKiosk&) = delete;
  LiveKiosk& operator=(const LiveKiosk&) = delete;

  // The stages; each returns false after printing why the kiosk cannot go on.
  bool StartVideo();
  bool LoadEngine();
  void StartPen();
  void Loop();
  bool Stop();

 private:
  void OnSdlEvent(const SDL_Event& e, std::int64_t now);
  void OnMouse(const SDL_Event& e, std::int64_t now);
  void OnFinger(const SDL_Event& e, std::int64_t now);
  void SaveIfRecording();
  void BindPen();
  void RetryBundle(std::int64_t now);
  // Folds the pen pipeline's counts into the run's totals (the pipeline restarts at zero on
  // every device it is bound to, and a replugged tablet must not erase the strokes before).
  void BankPenCounts();
  bool WriteReport();

  SdlSession sdl_;
  KioskOptions o_;  // width/height become the presenter's canvas
  const std::int64_t start_us_;
  // READY=1 on the first frame, WATCHDOG=1 from the loop (systemd's Type=notify, WatchdogSec).
  Heartbeat heartbeat_;
  std::unique_ptr<Presenter> presenter_;
  std::unique_ptr<KioskCore> core_;
  Flow* flow_ = nullptr;
  TtfText ttf_;
  std::unique_ptr<FrameBuffer> frame_;
  TextList text_;
  std::unique_ptr<PenPipeline> pen_;
  bool pen_ready_ = false;
  bool pen_open_ = false;  // a device is open (pen_device_ is it)
  pen_session::EvdevDevice pen_device_;
  std::string pen_path_;
  int recordings_ = 0;
  EvdevSource source_;
  bool mouse_down_ = false;
  // Out of order: the bundle file as last tried, and when to look at it again.
  FileStamp tried_{};
  std::int64_t next_retry_us_ = 0;
  // For the report: totals over every device of this run, and the name of the last one.
  PenCounts pen_totals_{};
  long long pen_events_ = 0;
  std::string device_name_;
  bool ever_connected_ = false;
};

bool LiveKiosk::StartVideo() {
  SDL_SetHint(SDL_HINT_NO_SIGNAL_HANDLERS, "1");
  std::signal(SIGTERM, OnSignal);
  std::signal(SIGINT, OnSignal);
  if (SDL_Init(SDL_INIT_VIDEO | SDL_INIT_EVENTS) != 0) {
    std::fprintf(stderr, "sketchmo-kiosk: cannot start video: %s\n", SDL_GetError());
    return false;
  }
  sdl_.started = true;
  presenter_ = std::make_unique<Presenter>();
  if (const Status opened = presenter_->Open(o_.windowed, &o_.width, &o_.height); !opened.ok()) {
    std::fprintf(stderr, "sketchmo-kiosk: %s\n", opened.error.c_str());
    return false;
  }
  std::fprintf(stderr, "sketchmo-kiosk: video driver %s, canvas %dx%d\n", presenter_->driver(),
               o_.width, o_.height);
  if (heartbeat_.ping_interval_us() > 0) {
    std::fprintf(stderr, "sketchmo-kiosk: systemd watchdog: WATCHDOG=1 every %.1f s\n",
                 heartbeat_.ping_interval_us() * 1e-6);
  }
  return true;
}

bool LiveKiosk::LoadEngine() {
  core_ = std::make_unique<KioskCore>();
  tried_ = StampOf(o_.bundle);
  // A bundle that cannot be used keeps the kiosk up on its out-of-order screen: exiting would
  // only make systemd restart it into the same error, with a black screen in between.
  if (const Status loaded = core_->LoadOrShowOutOfOrder(o_); !loaded.ok()) {
    std::fprintf(stderr, "sketchmo-kiosk: %s\n", loaded.error.c_str());
    return false;
  }
  for (const std::string& p : core_->language_problems)
    std::fprintf(stderr, "sketchmo-kiosk: messages: %s\n", p.c_str());
  if (const double mm = SmallestTouchTargetMm(o_.width, o_.height, o_.display_dpi,
                                              core_->flow->buttons());
      mm < kMinTouchTargetMm)
    std::fprintf(stderr,
                 "sketchmo-kiosk: the smallest button is %.1f mm at %g dpi (%dx%d), under the "
                 "%.0f mm a finger needs\n",
                 mm, o_.display_dpi, o_.width, o_.height, kMinTouchTargetMm);
  if (!core_->out_of_order.empty()) {
    std::fprintf(stderr,
                 "sketchmo-kiosk: out of order: %s (showing the out-of-order screen; the bundle "
                 "is loaded again when its file changes, looked at every %g s)\n",
                 core_->out_of_order.c_str(), o_.bundle_retry_s);
  } else {
    // "stored", or why the stored search index was not used (the start is then slower).
    std::fprintf(stderr, "sketchmo-kiosk: search index %s\n", core_->engine.index_origin().c_str());
  }
  flow_ = core_->flow.get();
  if (const Status font = ttf_.Open(o_.font); !font.ok())
    std::fprintf(stderr, "sketchmo-kiosk: no text: %s\n", font.error.c_str());
  frame_ = std::make_unique<FrameBuffer>(o_.width, o_.height);
  return true;
}

void LiveKiosk::StartPen() {
  if (!o_.record_dir.empty()) {
    // Said at start, so a wrong --record-dir is seen before the first visitor, not after.
    if (Status made = file_io::EnsureDirectory(o_.record_dir); !made.ok()) {
      std::fprintf(stderr, "sketchmo-kiosk: --record-dir: %s\n", made.error.c_str());
    }
    // Only the evdev device's raw events can be replayed (evemu); SDL's mouse and touch events
    // reach the flow as pointer calls, with no kernel device to describe them.
    std::fprintf(stderr,
                 "sketchmo-kiosk: --record-dir %s: records the evdev device's sessions only (the "
                 "pen tablet or touch screen opened by --device or found); mouse and touch "
                 "input through SDL is not recorded\n",
                 o_.record_dir.c_str());
  }
  pen_ = std::make_unique<PenPipeline>();
  EvdevSource::Callbacks cb;
  cb.opened = [this](const pen_session::EvdevDevice& d, const std::string& path) {
    pen_device_ = d;
    pen_path_ = path;
    device_name_ = d.name;
    ever_connected_ = true;
    BindPen();
    flow_->DeviceBack(MonotonicUs());
  };
  cb.event = [this](const InputEvent& e) {
    ++pen_events_;
    if (pen_ready_) pen_->Feed(e);
  };
  cb.resync = [this](const DeviceSnapshot& s, std::int64_t t) {
    if (pen_ready_) pen_->Resync(s, t);
  };
  cb.lost = [this](std::int64_t t) {
    flow_->DeviceLost(t);
    SaveIfRecording();
    pen_ready_ = false;
    pen_open_ = false;
  };
  source_.Start(o_.device, cb);
}

// The open device's pipeline, feeding the current flow (again after the flow was replaced).
void LiveKiosk::BindPen() {
  BankPenCounts();  // Init() below starts the pipeline's counts again at zero
  PenConfig config;
  config.x_axis = static_cast<std::uint16_t>(o_.x_axis);
  config.y_axis = static_cast<std::uint16_t>(o_.y_axis);
  pen_open_ = true;
  const Status bound =
      pen_->Init(pen_device_.Description(), config, o_.rotate, flow_, !o_.record_dir.empty());
  pen_ready_ = bound.ok();
  if (!pen_ready_)
    std::fprintf(stderr, "sketchmo-kiosk: %s: %s\n", pen_path_.c_str(), bound.error.c_str());
}

// Out of order: every bundle_retry_s, loads the bundle again if its file changed since the
// last try, and goes into service when it loads.
void LiveKiosk::RetryBundle(std::int64_t now) {
  if (core_->out_of_order.empty() || now < next_retry_us_) return;
  next_retry_us_ = now + static_cast<std::int64_t>(o_.bundle_retry_s * 1e6);
  const FileStamp stamp = StampOf(o_.bundle);
  if (stamp == tried_) return;
  tried_ = stamp;
  auto fresh = std::make_unique<KioskCore>();
  if (const Status loaded = fresh->LoadOrShowOutOfOrder(o_); !loaded.ok()) {
    std::fprintf(stderr, "sketchmo-kiosk: %s\n", loaded.error.c_str());
    return;
  }
  if (fresh->out_of_order.empty()) {
    std::fprintf(stderr, "sketchmo-kiosk: %s loaded: back in service\n", o_.bundle.c_str());
  } else {
    std::fprintf(stderr, "sketchmo-kiosk: still out of order: %s\n",
                 fresh->out_of_order.c_str());
  }
  core_ = std::move(fresh);
  flow_ = core_->flow.get();
  if (pen_open_) BindPen();
}

void LiveKiosk::BankPenCounts() {
  if (!pen_) return;
  const PenCounts& c = pen_->counts();
  pen_totals_.strokes += c.strokes;
  pen_totals_.undos += c.undos;
  pen_totals_.drops += c.drops;
  pen_totals_.resyncs += c.resyncs;
  // Init() zeroes the pipeline's counts too, but a device that fails Init must not be
  // counted twice: start from zero here.
  pen_->ResetCounts();
}

void LiveKiosk::SaveIfRecording() {
  if (pen_ready_) SaveRecording(o_, pen_device_, &pen_->recorded(), &recordings_);
}

void LiveKiosk::OnMouse(const SDL_Event& e, std::int64_t now) {
  if (e.button.which == SDL_TOUCH_MOUSEID) return;  // touch comes as finger events
  const bool motion = e.type == SDL_MOUSEMOTION;
  float x = 0, y = 0;
  presenter_->ToCanvas(static_cast<float>(motion ? e.motion.x : e.button.x),
                       static_cast<float>(motion ? e.motion.y : e.button.y), &x, &y);
  const PointerSample p{x, y, 0.6f, now};
  if (e.type == SDL_MOUSEBUTTONDOWN && e.button.button == SDL_BUTTON_LEFT) {
    mouse_down_ = true;
    flow_->PointerDown(p);
  } else if (e.type == SDL_MOUSEBUTTONUP && e.button.button == SDL_BUTTON_LEFT && mouse_down_) {
    mouse_down_ = false;
    flow_->PointerUp(p);
  } else if (e.type == SDL_MOUSEBUTTONDOWN && e.button.button == SDL_BUTTON_RIGHT) {
    flow_->Undo(now);
  } else if (motion) {
    if (mouse_down_)
      flow_->PointerMove(p);
    else
      flow_->Hover(x, y, now);
  }
}

void LiveKiosk::OnFinger(const SDL_Event& e, std::int64_t now) {
  const PointerSample p{e.tfinger.x * static_cast<float>(o_.width - 1),
                        e.tfinger.y * static_cast<float>(o_.height - 1), 0.6f, now};
  if (e.type == SDL_FINGERDOWN) flow_->PointerDown(p);
  if (e.type == SDL_FINGERMOTION) flow_->PointerMove(p);
  if (e.type == SDL_FINGERUP) flow_->PointerUp(p);
}

void LiveKiosk::OnSdlEvent(const SDL_Event& e, std::int64_t now) {
  switch (e.type) {
    case SDL_QUIT:
      if (o_.allow_exit) g_stop = true;
      break;
    case SDL_KEYDOWN:
      if (o_.allow_exit && ExitChord(e.key)) g_stop = true;
      break;
    case SDL_MOUSEBUTTONDOWN:
    case SDL_MOUSEBUTTONUP:
    case SDL_MOUSEMOTION:
      OnMouse(e, now);
      break;
    case SDL_FINGERDOWN:
    case SDL_FINGERMOTION:
    case SDL_FINGERUP:
      OnFinger(e, now);
      break;
    default:
      break;
  }
}

void LiveKiosk::Loop() {
  bool first_frame = true;
  Screen last_screen = flow_->screen();
  const std::int64_t stop_at =
      o_.run_for_s > 0 ? start_us_ + static_cast<std::int64_t>(o_.run_for_s * 1e6) : INT64_MAX;
  while (!g_stop) {
    const std::int64_t now = MonotonicUs();
    SDL_Event e;
    while (SDL_PollEvent(&e)) OnSdlEvent(e, now);
    source_.Poll(now);
    if (pen_ready_ && pen_->recording_full()) SaveIfRecording();  // and go on in a new file
    RetryBundle(now);
    flow_->Tick(now);
    // A visitor's session ends when the kiosk falls back to attract.
    if (flow_->screen() == Screen::kAttract && last_screen != Screen::kAttract) SaveIfRecording();
    last_screen = flow_->screen();
    RenderFrame(*flow_, &ttf_, &text_, frame_.get(), &core_->look);
    presenter_->Present(frame_->data(), frame_->canvas().stride_bytes);
    heartbeat_.FrameShown(MonotonicUs());
    // Said as soon as it is shown, so a start slower than --run-for still reports it.
    if (first_frame) {
      first_frame = false;
      std::fprintf(stderr, "sketchmo-kiosk: first frame after %.0f ms\n",
                   (MonotonicUs() - start_us_) / 1000.0);
    }
    if (MonotonicUs() >= stop_at) break;  // after the frame: a slow start still shows one
    // Pace to about 60 Hz when the driver has no vsync (dummy, some KMSDRM set-ups).
    const std::int64_t spent = MonotonicUs() - now;
    if (spent < 16'000) SDL_Delay(static_cast<Uint32>((16'000 - spent) / 1000));
  }
}

// The same report as a headless replay (REPORT.md), of everything since the start.
bool LiveKiosk::WriteReport() {
  BankPenCounts();
  ReportInputs in;
  in.session = "";
  in.device_name = device_name_;
  in.events = pen_events_;
  in.duration_s = (MonotonicUs() - start_us_) * 1e-6;
  in.pen = pen_totals_;
  in.device_lost = ever_connected_ && !source_.connected();
  in.frame_width = o_.width;
  in.frame_height = o_.height;
  in.pixel_hash = PixelHash(frame_->canvas());
  in.thumbnail = LumaThumbnail(frame_->canvas());
  in.screenshot = o_.screenshot;
  in.language = core_->LanguageCode();
  const std::string text = BuildReport(*flow_, in).dump(2) + "\n";
  const Status written = file_io::WriteFileAtomically(o_.report, text, file_io::kModeShared);
  if (!written.ok()) {
    std::fprintf(stderr, "sketchmo-kiosk: %s: cannot write the report: %s\n", o_.report.c_str(),
                 written.error.c_str());
    return false;
  }
  std::fprintf(stderr, "sketchmo-kiosk: report %s\n", o_.report.c_str());
  return true;
}

// Returns false when an output asked for could not be written.
bool LiveKiosk::Stop() {
  heartbeat_.Stopping();
  SaveIfRecording();
  bool ok = true;
  if (!o_.screenshot.empty()) {
    if (const Status shot = WritePng(frame_->canvas(), o_.screenshot); !shot.ok()) {
      std::fprintf(stderr, "sketchmo-kiosk: %s\n", shot.error.c_str());
      ok = false;
    }
  }
  if (!o_.report.empty() && !WriteReport()) ok = false;
  std::fprintf(stderr, "sketchmo-kiosk: stopped\n");
  return ok;
}

}  // namespace

int RunLive(const KioskOptions& options) {
  LiveKiosk kiosk(options);
  if (!kiosk.StartVideo() || !kiosk.LoadEngine()) return 1;
  kiosk.StartPen();
  kiosk.Loop();
  return kiosk.Stop() ? 0 : 1;
}

}  // namespace sketchmo::kiosk
