// SPDX-License-Identifier: MIT
// The JSON side of sketchmo-query (QUERY.md): one query line in, one answer line out. Shared
// by the command and the kiosk's tests.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "core/result/result.h"
#include "core/retrieval/retrieval.h"
#include "core/skeleton/pose.h"
#include "core/sketch/sketch.h"

namespace sketchmo::query {

// The tool's own bounds on one query line (QUERY.md "Limits"); each has a flag. The counts the
// engine and the labeller bound themselves (sketches, picks, --top) are fixed there.
struct Limits {
  std::size_t max_line_bytes = std::size_t{4} << 20;  // 4 MiB, '\n' excluded
  int max_depth = 64;                                  // nested arrays and objects
  int max_strokes = 64;                                // per sketch
  int max_points = kMaxStrokeInputPoints;              // per stroke
};

struct Options {
  int top_k = 4;
  bool several_per_motion = false;
  bool brute_force = false;
  // The sequence search's found radius, the scan's key postures and completion by the fine measure
  // (SequenceOptions; QUERY.md "Options"): an offline search can afford wider ones than the
  // kiosk.
  double found_slack = SequenceOptions{}.found_slack;
  float complete_fine = SequenceOptions{}.complete_fine;
  int scan_found = SequenceOptions{}.scan_found;  // the full-joint scan's key postures per sketch
  Limits limits;
  // Reads a sketch's "pose" object (a frame of a motion file, QUERY.md) into a posture; unset:
  // such sketches are refused. sketchmo-query sets it to a PoseReader (pose_query.h).
  std::function<Result<Posture2D>(const nlohmann::ordered_json& pose)> read_pose;
};

// Answers one query line (line_number is for error messages). Never throws: any failure is
// one {"ok": false} answer. The answer is always valid UTF-8 (invalid bytes echoed in an error
// message become U+FFFD).
std::string AnswerLine(Engine& engine, const std::string& line, std::uint64_t line_number,
                       const Options& options);

// The answer to a line longer than options.limits.max_line_bytes, which the reader skipped.
std::string AnswerOverlongLine(std::uint64_t line_number, const Options& options);

// Deepest nesting of arrays and objects in `text`, outside strings; exact for valid JSON and,
// for invalid JSON, for the prefix a parser reads before it fails. Never recurses.
std::size_t NestingDepth(std::string_view text);

// One sketch object of the protocol -> a 2D posture (y up), or why not.
Result<Posture2D> SketchToPosture(const nlohmann::ordered_json& sketch,
                                  const Limits& limits = Limits{});

}  // namespace sketchmo::query
