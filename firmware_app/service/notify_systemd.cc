// SPDX-License-Identifier: MIT
#include <systemd/sd-daemon.h>

#include "firmware_app/service/notify.h"

namespace sketchmo::kiosk {

std::int64_t ServiceWatchdogUs() {
  std::uint64_t usec = 0;
  // > 0 only when WATCHDOG_USEC is set for this very process (WATCHDOG_PID, if set, matches).
  if (sd_watchdog_enabled(0, &usec) <= 0) return 0;
  return static_cast<std::int64_t>(usec);
}

void NotifyService(const char* state) { sd_notify(0, state); }

bool ServiceNotifyBuiltIn() { return true; }

}  // namespace sketchmo::kiosk
