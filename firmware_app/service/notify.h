// SPDX-License-Identifier: MIT
// The kiosk's line to systemd (sd_notify(3)): the watchdog interval the unit asks for and a
// way to send state messages. Built on libsystemd when CMake found it; without it, or when the
// kiosk does not run under a Type=notify unit, the interval is 0 and nothing is sent.
#pragma once

#include <cstdint>

namespace sketchmo::kiosk {

// The unit's WatchdogSec in microseconds for this process, 0 when there is none.
std::int64_t ServiceWatchdogUs();
// Sends one state line ("READY=1", "WATCHDOG=1", ...); does nothing outside systemd.
void NotifyService(const char* state);
// Whether this build can talk to systemd at all (said in the kiosk's start-up log).
bool ServiceNotifyBuiltIn();

}  // namespace sketchmo::kiosk
