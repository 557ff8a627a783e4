// SPDX-License-Identifier: MIT
// The kiosk's settings: command-line flags, or the same keys in an optional config file
// (--config FILE, INI/TOML as CLI11 reads it). See main.cc for the flag list.
#pragma once

#include <string>
#include <vector>

#include "formats/pen_session/session.h"

namespace sketchmo::kiosk {

// The default font (Debian's fonts-dejavu-core).
inline constexpr const char* kDefaultFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
// Where the Debian package installs the message catalogues (assets/kiosk/messages).
inline constexpr const char* kDefaultMessagesDir = "/usr/share/sketchmo/messages";

struct KioskOptions {
  std::string bundle;
  bool no_hash_check = false;  // load the bundle without its content hash check (FORMAT.md)
  // Live, out of order: how often to look at the bundle file again; a changed file is loaded.
  double bundle_retry_s = 10;
  bool headless = false;
  std::string replay;      // evemu (.evemu/.txt) or libinput record (.yml/.yaml)
  std::string screenshot;  // PNG of the final frame (headless) or of every exit (live)
  std::string report;      // JSON report (REPORT.md)
  std::string record_dir;  // write each visitor session as evemu here ("" = off)
  bool allow_exit = false;
  std::string device;  // /dev/input/eventN ("" = find by capability)
  int rotate = 0;
  double idle_timeout_s = 90;
  bool trail = false;               // playback: trails of the hands and feet
  int width = 1920, height = 1080;  // canvas (headless: frame size; live: the window's)
  bool windowed = false;            // live: a window instead of full screen
  std::string font = kDefaultFont;
  // Languages (firmware_app/messages/MESSAGES.md): the catalogues' folder, the language each
  // visitor starts in, and those offered on the attract screen (at most 4).
  std::string messages_dir = kDefaultMessagesDir;
  std::string language = "en";
  std::vector<std::string> languages = {"en", "de", "fr", "es"};
  // Access: larger text, high-contrast colours, buttons mirrored for the left hand.
  bool large_text = false;
  bool high_contrast = false;
  bool left_handed = false;
  // The display's pixels per inch, for the size of touch targets (docs/OPERATING.md).
  double display_dpi = 96;
  int x_axis = 0, y_axis = 1;  // evdev ABS codes carrying the position
  bool quiet = false;
  double run_for_s = 0;  // live: stop after this many seconds (smoke tests, timing); 0 = never
  // What --replay accepts (--max-session-bytes, --max-session-line, --max-session-events).
  pen_session::ReadLimits session_limits;
};

}  // namespace sketchmo::kiosk
