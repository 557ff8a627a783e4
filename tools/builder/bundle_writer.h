// SPDX-License-Identifier: MIT
// Writes a posture bundle (core/bundle/FORMAT.md) atomically: to PATH.tmp-PID, then renamed.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/skeleton/skeleton.h"

namespace sketchmo::builder {

struct WriterMotion {
  std::string name, description, categories, source_file, source_format;
  int subject = 0, trial = 0;
  double source_fps = 0;
  int source_frame_offset = 0, source_frames = 0;
  double playback_fps = 0;
  std::vector<float> playback;  // frames x 12 x 3
};

struct WriterKeypose {
  int motion = 0;
  int source_frame = 0;
  double time_s = 0;
  std::array<float, kJointCount * 3> pose{};
};

struct WriterDimension {
  int dim = 0;
  std::string name;
  double score = 0;
};

struct BundleContents {
  std::vector<std::pair<std::string, std::string>> meta;  // without content_hash
  std::vector<WriterDimension> dims;
  std::vector<WriterMotion> motions;
  std::vector<WriterKeypose> keyposes;  // grouped by motion, in time order
  std::vector<std::int32_t> point_keypose;
  std::vector<std::uint8_t> point_view;
  std::vector<float> features;  // points x dims
};

// Writes `contents` to `path` through a temporary file in the same folder; on success sets
// *content_hash. On failure the temporary file is removed and `path` is untouched.
bool WriteBundle(const std::string& path, const BundleContents& contents,
                 std::string* content_hash, std::string* error);

// The temporary file WriteBundle is writing now ("" when none), for a signal handler that
// must remove it before the process dies.
const char* BundleTempPathInProgress();

}  // namespace sketchmo::builder
