// SPDX-License-Identifier: MIT
// Headless replay: a recorded pen session drives the kiosk in virtual time (each frame of the
// recording is processed at its own timestamp; nothing sleeps), then the final frame is
// rendered, written as PNG (--screenshot) and described in the JSON report (--report).
// Deterministic: the same bundle, session and options give the same report and pixels.
//
// End of the recording: if the pen is still touching, the device vanished mid-stroke: the open
// stroke is dropped and the flow shows "tablet disconnected" (report: device_lost).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "firmware_app/app/frame.h"
#include "firmware_app/app/kiosk_core.h"
#include "firmware_app/app/options.h"
#include "firmware_app/pen/pen_input.h"
#include "core/result/result.h"
#include "formats/pen_session/session.h"

namespace sketchmo::kiosk {

// What a replay that could be processed gives; RunHeadless fails instead when the session
// cannot be used. A bundle that cannot be used is replayed on the out-of-order screen (input
// ignored): the frame, screenshot and report show it, and out_of_order says why.
struct HeadlessRun {
  nlohmann::ordered_json report;
  std::string summary;        // SummaryText(report)
  std::string recorded_path;  // with --record-dir: the evemu file written
  std::string out_of_order;   // "PATH: what" when the bundle could not be used, else ""
};

// `text_painter` draws the final frame's text (null: a frame without text).
Result<HeadlessRun> RunHeadless(const KioskOptions& options, TextPainter* text_painter);

// The replay alone, into a loaded core (for RunHeadless and the benchmark): reads
// options.replay, drives core->flow in virtual time. Fails when the recording or its device
// cannot be used.
struct ReplayOutcome {
  std::string device_name;
  long long events = 0;
  // The flow's time at the end: the last event's, or later by what was left of the last
  // screen's fade-in (kScreenFadeInS), so the final frame shows that screen settled.
  std::int64_t end_us = 0;
  PenCounts pen{};
  bool device_lost = false;
  std::vector<InputEvent> recorded;  // with options.record_dir
  pen_session::EvdevDevice device;
};
Result<ReplayOutcome> ReplaySession(const KioskOptions& options, KioskCore* core);

}  // namespace sketchmo::kiosk
