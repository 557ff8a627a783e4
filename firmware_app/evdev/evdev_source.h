// SPDX-License-Identifier: MIT
// The live pen: finds the tablet by capability (ABS_X/ABS_Y with a pen sign: BTN_TOOL_PEN,
// BTN_TOOL_RUBBER, BTN_STYLUS or ABS_TILT_X, first; a touch screen second: BTN_TOUCH and
// INPUT_PROP_DIRECT, or no BTN_TOOL_FINGER) or opens --device, grabs it so the desktop does not also get the pen, reads
// it with libevdev (sync mode after SYN_DROPPED: the device's state is handed to the pen
// pipeline as a snapshot), and survives unplug/replug: on ENODEV it closes, reports the loss,
// and retries with a backoff doubling from 0.25 s to 4 s. Non-blocking: Poll() never waits.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "formats/pen_session/session.h"

struct libevdev;

namespace sketchmo::kiosk {

// How well a device suits as the pen: 2 pen tablet, 1 touch screen, 0 neither.
int PenSuitability(const DeviceDescription& d, bool direct);

class EvdevSource {
 public:
  struct Callbacks {
    // A device was opened (its description and evemu header data).
    std::function<void(const pen_session::EvdevDevice&, const std::string& path)> opened;
    std::function<void(const InputEvent&)> event;
    std::function<void(const DeviceSnapshot&, std::int64_t time_us)> resync;
    std::function<void(std::int64_t time_us)> lost;
  };
  EvdevSource() = default;
  EvdevSource(const EvdevSource&) = delete;
  EvdevSource& operator=(const EvdevSource&) = delete;
  ~EvdevSource();

  // `path` = "" to search /dev/input by capability. `now_us` is the kiosk's clock; events are
  // stamped on it.
  void Start(const std::string& path, Callbacks callbacks);
  void Poll(std::int64_t now_us);
  bool connected() const { return dev_ != nullptr; }
  const std::string& status() const { return status_; }

 private:
  bool TryOpen(std::int64_t now_us);
  void Close();
  void Sync(std::int64_t now_us);

  std::string wanted_;
  Callbacks cb_;
  libevdev* dev_ = nullptr;
  int fd_ = -1;
  std::string path_;
  std::string status_ = "not started";
  std::int64_t next_try_us_ = 0;
  std::int64_t backoff_us_ = 250'000;
  bool was_connected_ = false;
};

// The evdev description of an open libevdev device (for the pen state machine and recording).
pen_session::EvdevDevice DescribeEvdev(libevdev* dev);

}  // namespace sketchmo::kiosk
