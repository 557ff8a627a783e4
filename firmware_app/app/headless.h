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

#include "firmware_app/app/options.h"

namespace sketchmo::kiosk {

struct HeadlessResult {
  int exit_code = 0;  // 0: processed; 1: the session or bundle could not be processed
  std::string error;  // why, when exit_code != 0
  nlohmann::ordered_json report;
  std::string summary;        // SummaryText(report)
  std::string recorded_path;  // with --record-dir: the evemu file written
};

HeadlessResult RunHeadless(const KioskOptions& options);

}  // namespace sketchmo::kiosk
