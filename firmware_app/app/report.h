// SPDX-License-Identifier: MIT
// The kiosk's JSON report of one session (REPORT.md beside this file), and the short text
// summary headless runs print.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "firmware_app/flow/flow.h"
#include "firmware_app/pen/pen_input.h"

namespace sketchmo::kiosk {

inline constexpr int kReportVersion = 1;

struct ReportInputs {
  std::string session;  // the replayed file, "" for a live session
  std::string device_name;
  long long events = 0;
  double duration_s = 0;
  PenCounts pen{};
  bool device_lost = false;
  int frame_width = 0, frame_height = 0;
  std::string pixel_hash, thumbnail, screenshot;
};

nlohmann::ordered_json BuildReport(const Flow& flow, const ReportInputs& in);
// A few human-readable lines: strokes, each sketch's outcome, the motions, the final screen.
std::string SummaryText(const nlohmann::ordered_json& report);

}  // namespace sketchmo::kiosk
