// SPDX-License-Identifier: MIT
#include "firmware_app/app/heartbeat.h"

namespace sketchmo::kiosk {

void Heartbeat::FrameShown(std::int64_t now_us) {
  if (stopping_sent_ || !send_) return;
  if (!ready_sent_) {
    ready_sent_ = true;
    send_("READY=1");
    // The first ping goes with READY: the manager's timer starts when the unit is up.
    if (watchdog_us_ > 0) send_("WATCHDOG=1");
    last_ping_us_ = now_us;
    return;
  }
  // Half the interval, as sd_watchdog_enabled(3) advises, so one late frame is not a restart.
  if (watchdog_us_ > 0 && now_us - last_ping_us_ >= ping_interval_us()) {
    send_("WATCHDOG=1");
    last_ping_us_ = now_us;
  }
}

void Heartbeat::Stopping() {
  if (stopping_sent_ || !send_) return;
  stopping_sent_ = true;
  send_("STOPPING=1");
}

}  // namespace sketchmo::kiosk
