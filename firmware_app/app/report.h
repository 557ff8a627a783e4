// SPDX-License-Identifier: MIT
// The kiosk's JSON report of one session (REPORT.md beside this file), and the short text
// summary headless runs print.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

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
  std::string language = "en";  // the code of the language shown at the end
};

// Every text taken from outside (the session path, the device name, motion names, the
// screenshot path) goes in as valid UTF-8: invalid bytes become U+FFFD (ValidUtf8).
nlohmann::ordered_json BuildReport(const Flow& flow, const ReportInputs& in);
// The report file's text: the JSON indented by 2, then a newline. Never throws on text (any
// invalid UTF-8 left is replaced too).
std::string ReportText(const nlohmann::ordered_json& report);
// `text` with every byte that is not part of a well-formed UTF-8 sequence (stray continuation
// bytes, truncated, overlong or surrogate sequences, code points over U+10FFFF) replaced by
// U+FFFD.
std::string ValidUtf8(std::string_view text);
// A few human-readable lines: strokes, each sketch's outcome, the motions, the final screen.
std::string SummaryText(const nlohmann::ordered_json& report);

}  // namespace sketchmo::kiosk
