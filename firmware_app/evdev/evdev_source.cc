// SPDX-License-Identifier: MIT
#include "firmware_app/evdev/evdev_source.h"

#include <fcntl.h>
#include <libevdev/libevdev.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <vector>

namespace sketchmo::kiosk {
namespace {

constexpr std::int64_t kMaxBackoffUs = 4'000'000;

}  // namespace

int PenSuitability(const DeviceDescription& d, bool direct) {
  const bool xy = d.HasAbs(evcode::kAbsX) && d.HasAbs(evcode::kAbsY);
  // The pen signs core/input's state machine goes by: some tablets (the UC-Logic WP5540U)
  // have BTN_STYLUS and BTN_TOUCH but no BTN_TOOL_PEN.
  const bool pen_signs = d.HasKey(evcode::kBtnToolPen) || d.HasKey(evcode::kBtnToolRubber) ||
                         d.HasKey(evcode::kBtnStylus) || d.HasAbs(evcode::kAbsTiltX);
  if (xy && pen_signs) return 2;
  const bool mt = d.HasAbs(evcode::kAbsMtPositionX) && d.HasAbs(evcode::kAbsMtPositionY);
  // A touch screen says INPUT_PROP_DIRECT; older drivers (the N-Trig of tests/data/pen) set
  // no property, so like udev's input_id a touch device without BTN_TOOL_FINGER counts too.
  // A touch pad has BTN_TOOL_FINGER and is not a drawing surface.
  const bool touch_pad = !direct && d.HasKey(evcode::kBtnToolFinger);
  if ((xy || mt) && d.HasKey(evcode::kBtnTouch) && !touch_pad) return 1;
  return 0;
}

pen_session::EvdevDevice DescribeEvdev(libevdev* dev) {
  pen_session::EvdevDevice d;
  d.name = libevdev_get_name(dev) ? libevdev_get_name(dev) : "";
  d.bustype = static_cast<std::uint16_t>(libevdev_get_id_bustype(dev));
  d.vendor = static_cast<std::uint16_t>(libevdev_get_id_vendor(dev));
  d.product = static_cast<std::uint16_t>(libevdev_get_id_product(dev));
  d.version = static_cast<std::uint16_t>(libevdev_get_id_version(dev));
  for (unsigned type = 0; type <= EV_MAX; ++type) {
    if (!libevdev_has_event_type(dev, type)) continue;
    const int max = libevdev_event_type_get_max(type);
    for (int code = 0; code <= max; ++code) {
      if (!libevdev_has_event_code(dev, type, static_cast<unsigned>(code))) continue;
      d.SetCode(static_cast<int>(type), code);
      if (type == EV_ABS) {
        const input_absinfo* a = libevdev_get_abs_info(dev, static_cast<unsigned>(code));
        if (a)
          d.absinfo[code] = {a->value, a->minimum, a->maximum, a->fuzz, a->flat, a->resolution};
      }
    }
  }
  for (unsigned p = 0; p <= INPUT_PROP_MAX; ++p) {
    if (libevdev_has_property(dev, p)) d.SetProperty(static_cast<int>(p));
  }
  return d;
}

EvdevSource::~EvdevSource() { Close(); }

void EvdevSource::Start(const std::string& path, Callbacks callbacks) {
  wanted_ = path;
  cb_ = std::move(callbacks);
  next_try_us_ = 0;
  status_ = "looking for a tablet";
}

void EvdevSource::Close() {
  if (dev_) {
    libevdev_grab(dev_, LIBEVDEV_UNGRAB);
    libevdev_free(dev_);
    dev_ = nullptr;
  }
  if (fd_ >= 0) close(fd_);
  fd_ = -1;
}

bool EvdevSource::TryOpen(std::int64_t now_us) {
  std::vector<std::string> paths;
  if (!wanted_.empty()) {
    paths.push_back(wanted_);
  } else {
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator("/dev/input", ec)) {
      const std::string name = e.path().filename().string();
      if (name.rfind("event", 0) == 0) paths.push_back(e.path().string());
    }
    std::sort(paths.begin(), paths.end());
  }
  int best = 0;
  std::string best_path;
  for (const std::string& p : paths) {
    const int fd = open(p.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) continue;
    libevdev* dev = nullptr;
    if (libevdev_new_from_fd(fd, &dev) == 0) {
      const pen_session::EvdevDevice d = DescribeEvdev(dev);
      const int s = PenSuitability(d.Description(), d.HasProperty(INPUT_PROP_DIRECT));
      // An explicit --device is taken even when it looks unsuitable: the operator knows.
      const int score = wanted_.empty() ? s : std::max(s, 1);
      if (score > best) {
        best = score;
        best_path = p;
      }
      libevdev_free(dev);
    }
    close(fd);
  }
  if (best == 0) {
    status_ = wanted_.empty() ? "no pen tablet or touch screen found" : wanted_ + ": cannot open";
    return false;
  }
  fd_ = open(best_path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0 || libevdev_new_from_fd(fd_, &dev_) != 0) {
    status_ = best_path + ": " + std::strerror(errno);
    Close();
    return false;
  }
  // Our own clock for event times: monotonic, like the kiosk's.
  libevdev_set_clock_id(dev_, CLOCK_MONOTONIC);
  if (libevdev_grab(dev_, LIBEVDEV_GRAB) != 0) {
    std::fprintf(stderr, "sketchmo-kiosk: %s: cannot grab; the desktop sees the pen too\n",
                 best_path.c_str());
  }
  path_ = best_path;
  status_ = path_ + ": " + (libevdev_get_name(dev_) ? libevdev_get_name(dev_) : "");
  std::fprintf(stderr, "sketchmo-kiosk: pen device %s\n", status_.c_str());
  if (cb_.opened) cb_.opened(DescribeEvdev(dev_), path_);
  Sync(now_us);  // a pen already hovering or touching
  return true;
}

void EvdevSource::Sync(std::int64_t now_us) {
  DeviceSnapshot s;
  for (int k = 0; k < evcode::kKeyCount; ++k) {
    s.keys[static_cast<std::size_t>(k)] =
        libevdev_has_event_code(dev_, EV_KEY, static_cast<unsigned>(k)) &&
        libevdev_get_event_value(dev_, EV_KEY, static_cast<unsigned>(k)) != 0;
  }
  for (int a = 0; a < evcode::kAbsCount; ++a) {
    if (libevdev_has_event_code(dev_, EV_ABS, static_cast<unsigned>(a))) {
      s.abs[static_cast<std::size_t>(a)] =
          libevdev_get_event_value(dev_, EV_ABS, static_cast<unsigned>(a));
    }
  }
  const int slots = std::min(libevdev_get_num_slots(dev_), kMaxTouchSlots);
  for (int i = 0; i < slots; ++i) {
    TouchSlot& t = s.slots[static_cast<std::size_t>(i)];
    t.tracking_id = libevdev_get_slot_value(dev_, static_cast<unsigned>(i), ABS_MT_TRACKING_ID);
    t.x = libevdev_get_slot_value(dev_, static_cast<unsigned>(i), ABS_MT_POSITION_X);
    t.y = libevdev_get_slot_value(dev_, static_cast<unsigned>(i), ABS_MT_POSITION_Y);
  }
  s.current_slot = std::max(0, libevdev_get_current_slot(dev_));
  if (cb_.resync) cb_.resync(s, now_us);
}

void EvdevSource::Poll(std::int64_t now_us) {
  if (!dev_) {
    if (now_us < next_try_us_) return;
    if (TryOpen(now_us)) {
      backoff_us_ = 250'000;
      was_connected_ = true;
    } else {
      next_try_us_ = now_us + backoff_us_;
      backoff_us_ = std::min(backoff_us_ * 2, kMaxBackoffUs);
    }
    return;
  }
  for (;;) {
    input_event ev;
    int rc = libevdev_next_event(dev_, LIBEVDEV_READ_FLAG_NORMAL, &ev);
    if (rc == LIBEVDEV_READ_STATUS_SYNC) {
      // Tell the machine a drop happened, let libevdev bring its state up to date, then hand
      // the whole state over.
      if (cb_.event) cb_.event({now_us, EV_SYN, SYN_DROPPED, 0});
      do {
        rc = libevdev_next_event(dev_, LIBEVDEV_READ_FLAG_SYNC, &ev);
      } while (rc == LIBEVDEV_READ_STATUS_SYNC);
      Sync(now_us);
      if (rc == -EAGAIN) break;
      continue;
    }
    if (rc == -EAGAIN) break;
    if (rc != LIBEVDEV_READ_STATUS_SUCCESS) {
      std::fprintf(stderr, "sketchmo-kiosk: %s: %s; waiting for it to come back\n", path_.c_str(),
                   std::strerror(-rc));
      Close();
      status_ = "tablet disconnected";
      next_try_us_ = now_us + backoff_us_;
      if (cb_.lost) cb_.lost(now_us);
      return;
    }
    const std::int64_t t =
        static_cast<std::int64_t>(ev.input_event_sec) * 1'000'000 + ev.input_event_usec;
    if (cb_.event) cb_.event({t, ev.type, ev.code, ev.value});
  }
}

}  // namespace sketchmo::kiosk
