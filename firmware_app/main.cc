// SPDX-License-Identifier: MIT
// sketchmo-kiosk: the museum kiosk. Live on a display with a pen tablet, or headless on a
// recorded session (--headless --replay FILE) for tests and scripts.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <cstdio>

#include "firmware_app/app/headless.h"
#include "firmware_app/app/options.h"
#include "firmware_app/sdl/live.h"
#include "firmware_app/sdl/ttf_text.h"

int main(int argc, char** argv) {
  sketchmo::kiosk::KioskOptions o;
  CLI::App app{"sketchmo-kiosk: sketch a stick figure, find motions that contain it"};
  app.set_config("--config", "", "read these options from a file (INI/TOML: key = value)");
  app.add_option("--bundle,-b", o.bundle, "posture bundle (sketchmo-build output)")->required();
  app.add_flag("--no-hash-check", o.no_hash_check,
               "load the bundle without recomputing its content hash (core/bundle/FORMAT.md)");
  app.add_option("--bundle-retry", o.bundle_retry_s,
                 "live, out of order: look at the bundle file again every SECONDS")
      ->check(CLI::Range(0.5, 86400.0));
  app.add_flag("--headless", o.headless, "no display: replay a session and report");
  app.add_option("--replay", o.replay, "recorded session: evemu text or libinput record YAML");
  app.add_option("--screenshot", o.screenshot, "write the final frame as PNG");
  app.add_option("--report", o.report, "write the session report as JSON (REPORT.md)");
  app.add_option("--record-dir", o.record_dir,
                 "record each visitor session (evemu) here: the evdev device's events only "
                 "(pen tablet or touch screen); SDL mouse and touch input is not recorded");
  app.add_flag("--allow-exit", o.allow_exit, "let the operator quit: Ctrl+Alt+Shift+Q");
  app.add_option("--device", o.device,
                 "pen device /dev/input/eventN (default: find by capability)");
  app.add_option("--rotate", o.rotate, "tablet mounted turned clockwise by 0|90|180|270 degrees")
      ->check(CLI::IsMember({0, 90, 180, 270}));
  app.add_option("--idle-timeout", o.idle_timeout_s, "seconds without input before attract")
      ->check(CLI::Range(1.0, 86400.0));
  app.add_flag("--trail", o.trail, "playback: draw the trails of the hands and feet");
  app.add_option("--width", o.width, "canvas width (headless frame; windowed mode)")
      ->check(CLI::Range(64, 8192));
  app.add_option("--height", o.height, "canvas height")->check(CLI::Range(64, 8192));
  app.add_flag("--windowed", o.windowed, "a window instead of full screen");
  app.add_option("--font", o.font, "TrueType font file");
  app.add_option("--messages-dir", o.messages_dir,
                 "folder of the message catalogues CODE.txt (firmware_app/messages/MESSAGES.md)");
  app.add_option("--language", o.language, "the language each visitor starts in (en, de, ...)");
  app.add_option("--languages", o.languages,
                 "languages offered on the attract screen, at most 4 (default en,de,fr,es)")
      ->delimiter(',');
  app.add_flag("--large-text", o.large_text, "larger text on every screen");
  app.add_flag("--high-contrast", o.high_contrast, "high-contrast colours");
  app.add_flag("--left-handed", o.left_handed, "buttons mirrored left to right");
  app.add_option("--display-dpi", o.display_dpi, "the display's pixels per inch")
      ->check(CLI::Range(20.0, 1000.0));
  app.add_option("--x-axis", o.x_axis, "ABS code carrying x (default 0 = ABS_X)")
      ->check(CLI::Range(0, 0x2e));
  app.add_option("--y-axis", o.y_axis, "ABS code carrying y (default 1 = ABS_Y)")
      ->check(CLI::Range(0, 0x2e));
  app.add_flag("--quiet,-q", o.quiet, "headless: print nothing but errors");
  app.add_option("--run-for", o.run_for_s, "live: stop after SECONDS (smoke tests, timing)")
      ->check(CLI::Range(0.0, 1e9));
  // Raised, not removed: a session is read whole into memory. The caps keep line numbers and
  // indentation within int.
  app.add_option("--max-session-bytes", o.session_limits.max_file_bytes,
                 "largest --replay file accepted (default 64 MiB)")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1} << 31));
  app.add_option("--max-session-line", o.session_limits.max_line_bytes,
                 "longest line of a --replay file (default 64 KiB)")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1} << 30));
  app.add_option("--max-session-events", o.session_limits.max_events,
                 "most events in a --replay file (default 4000000)")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1} << 30));
  CLI11_PARSE(app, argc, argv);

  if (!o.headless) {
    if (!o.replay.empty()) {
      std::fprintf(stderr, "sketchmo-kiosk: --replay needs --headless\n");
      return 2;
    }
    return sketchmo::kiosk::RunLive(o);
  }
  if (o.replay.empty()) {
    std::fprintf(stderr, "sketchmo-kiosk: --headless needs --replay FILE\n");
    return 2;
  }
  sketchmo::kiosk::TtfText text;
  if (const sketchmo::Status font = text.Open(o.font); !font.ok() && !o.quiet) {
    std::fprintf(stderr, "sketchmo-kiosk: no text on the frame: %s\n", font.error.c_str());
  }
  const auto r = sketchmo::kiosk::RunHeadless(o, &text);  // catches everything a session throws
  if (!r.ok()) {
    std::fprintf(stderr, "sketchmo-kiosk: %s\n", r.error.c_str());
    return 1;
  }
  if (!o.quiet) {
    std::fputs(r.value->summary.c_str(), stdout);
    if (!o.screenshot.empty()) std::printf("screenshot: %s\n", o.screenshot.c_str());
    if (!o.report.empty()) std::printf("report: %s\n", o.report.c_str());
  }
  if (!r.value->out_of_order.empty()) {
    std::fprintf(stderr, "sketchmo-kiosk: out of order: %s\n", r.value->out_of_order.c_str());
    return 1;  // the session was shown the out-of-order screen, not processed
  }
  return 0;
}
