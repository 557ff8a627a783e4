// SPDX-License-Identifier: MIT
// When the kiosk tells its service manager that it is up and still alive. Pure logic on a
// clock the caller passes in: the loop calls FrameShown() after every presented frame, and the
// heartbeat sends "READY=1" once, on the first frame (the first visitor screen or the
// out-of-order screen), then "WATCHDOG=1" every half watchdog interval. What sends the
// messages is injected (service/notify.h under systemd), so headless runs and tests need no
// systemd.
#pragma once

#include <cstdint>
#include <functional>
#include <utility>

namespace sketchmo::kiosk {

class Heartbeat {
 public:
  // `send` gets "READY=1", "WATCHDOG=1" or "STOPPING=1". `watchdog_us` is the service
  // manager's watchdog interval (0: no watchdog, so only READY and STOPPING are sent).
  Heartbeat(std::int64_t watchdog_us, std::function<void(const char*)> send)
      : watchdog_us_(watchdog_us), send_(std::move(send)) {}

  // After a frame reached the screen, at monotonic time `now_us`.
  void FrameShown(std::int64_t now_us);
  // Once, when the kiosk begins to shut down.
  void Stopping();

  std::int64_t ping_interval_us() const { return watchdog_us_ / 2; }
  bool ready_sent() const { return ready_sent_; }

 private:
  std::int64_t watchdog_us_;
  std::function<void(const char*)> send_;
  bool ready_sent_ = false;
  bool stopping_sent_ = false;
  std::int64_t last_ping_us_ = 0;
};

}  // namespace sketchmo::kiosk
