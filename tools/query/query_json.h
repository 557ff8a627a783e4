// SPDX-License-Identifier: MIT
// The JSON side of sketchmo-query (QUERY.md): one query line in, one answer line out. Shared
// by the command and the kiosk's tests.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "core/retrieval/retrieval.h"
#include "core/skeleton/pose.h"

namespace sketchmo::query {

struct Options {
  int top_k = 4;
  bool several_per_motion = false;
  bool brute_force = false;
  // Reads a sketch's "pose" object (a frame of a motion file, QUERY.md) into a posture; unset:
  // such sketches are refused. sketchmo-query sets it to a PoseReader (pose_query.h).
  std::function<bool(const nlohmann::ordered_json& pose, Posture2D* out, std::string* error)>
      read_pose;
};

// Answers one query line (line_number is for error messages). Never throws.
std::string AnswerLine(Engine& engine, const std::string& line, int line_number,
                       const Options& options);

// One sketch object of the protocol -> a 2D posture (y up). False with *error set.
bool SketchToPosture(const nlohmann::ordered_json& sketch, Posture2D* out, std::string* error);

}  // namespace sketchmo::query
