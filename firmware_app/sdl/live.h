// SPDX-License-Identifier: MIT
// The kiosk on a real display: SDL presenter, libevdev pen, SDL mouse and touch, one frame per
// display refresh. Visitors cannot quit it: SIGTERM/SIGINT (systemd) stop it, and with
// --allow-exit so does the operator chord Ctrl+Alt+Shift+Q or closing the window.
#pragma once

#include "firmware_app/app/options.h"

namespace sketchmo::kiosk {

// Returns the process exit code.
int RunLive(const KioskOptions& options);

}  // namespace sketchmo::kiosk
