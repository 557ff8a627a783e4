// SPDX-License-Identifier: MIT
// Query by example (QUERY.md, "A posture from a motion file"): a frame of a motion file, read
// by the project's importers and projected like a database view, stands in for a drawn sketch.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "core/result/result.h"
#include "core/skeleton/pose.h"
#include "tools/mocap/motion.h"

namespace sketchmo::query {

// Where example files may come from.
struct PoseFiles {
  std::string root = ".";           // relative names resolve here
  bool allow_outside_root = false;  // absolute names and escapes from root accepted
};

// `file` resolved under files.root, symlinks and ".." resolved first: refused when the result
// lies outside the root (and for an absolute `file`) unless allow_outside_root, and when it is
// not an existing regular file.
Result<std::string> ResolveExampleFile(const std::string& file, const PoseFiles& files);

// Reads `pose` objects ({"file", "frame", "azimuth_deg", "elevation_deg"}) into 2D postures.
// Keeps the last file imported, so a sequence of frames from one file reads it once.
class PoseReader {
 public:
  explicit PoseReader(PoseFiles files) : files_(std::move(files)) {}
  // Fails naming the field, the file or the frame.
  Result<Posture2D> Read(const nlohmann::ordered_json& pose);

 private:
  PoseFiles files_;
  std::string cached_path_;
  mocap::RawMotion cached_;
};

}  // namespace sketchmo::query
