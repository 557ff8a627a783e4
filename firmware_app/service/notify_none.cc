// SPDX-License-Identifier: MIT
// Built when libsystemd was not found: the kiosk runs, but a Type=notify unit would never see
// it ready, so the packaged unit needs the libsystemd build.
#include "firmware_app/service/notify.h"

namespace sketchmo::kiosk {

std::int64_t ServiceWatchdogUs() { return 0; }
void NotifyService(const char*) {}
bool ServiceNotifyBuiltIn() { return false; }

}  // namespace sketchmo::kiosk
