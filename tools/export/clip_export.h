// SPDX-License-Identifier: MIT
// Writing a found clip as BVH (EXPORT.md beside this file): the span of a bundle motion on the
// source file's own skeleton (a BVH source's hierarchy and frame lines, cut, not resampled), or
// on the 12-joint stick skeleton from the bundle's playback frames.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "core/bundle/bundle.h"
#include "core/result/result.h"
#include "core/skeleton/pose.h"

namespace sketchmo::exporter {

// A span of a motion in seconds from its first recorded frame (the bundle's time_s).
struct Span {
  double from_s = 0;
  double to_s = 0;
};

// Inclusive range of frame indices among `count` frames at `fps`.
struct FrameRange {
  int first = 0;
  int last = 0;
  int count() const { return last - first + 1; }
};

// The frames [round(from_s * fps), round(to_s * fps)], clamped to [0, count - 1]. Fails when
// the motion has no frames or the span lies wholly outside it.
Result<FrameRange> FramesOfSpan(const Span& span, double fps, int count);

// Cuts a BVH file's text: everything before MOTION verbatim, `Frames:` set to the number
// written, `Frame Time:` verbatim, then the file's first `reference_frames` frame lines (an added
// T-pose that the importer drops again) and the frame lines at file index
// reference_frames + range.first .. reference_frames + range.last. `name` is for errors.
Result<std::string> CutBvhText(std::string_view text, const std::string& name,
                               int reference_frames, const FrameRange& range);

// The 12-joint stick skeleton as BVH (MotionBuilder joint names, CMU units, position channels
// on every joint; a reference frame first). frames: metres, Y up.
std::string StickBvh(const std::vector<Pose3D>& frames, double fps);

// The bundle's playback frames of motion `motion` in `range`.
std::vector<Pose3D> PlaybackFrames(const Bundle& bundle, int motion, const FrameRange& range);

// Where a bundle motion's source file is, under `source_dir`: <dir>/<source_file>, else
// <dir>/amc/<source_file> or <dir>/bvh/<source_file> by its format (the assets/cmu layout).
// Fails naming every place tried.
Result<std::string> FindSourceFile(const std::string& source_dir, const BundleMotion& motion);

// The whole text of a motion file, inflated when the name ends in ".gz".
Result<std::string> ReadMotionText(const std::string& path);

// What an answer line of sketchmo-query points at: a motion and the key-posture times.
struct Found {
  std::string motion;
  std::vector<double> times_s;
};
// The `rank`-th (1-based) entry of the answer: of "motions" when the answer has any (the
// matched times), else of the first sketch's "candidates" (its time_s).
Result<Found> FoundInAnswer(const nlohmann::json& answer, int rank);

}  // namespace sketchmo::exporter
