// SPDX-License-Identifier: MIT
// Key-posture extraction (docs/METHOD.md §4): error-bounded curve simplification of a motion's
// root-relative joint trajectories.
#pragma once

#include <vector>

#include "core/skeleton/pose.h"

namespace sketchmo::builder {

struct KeyposeResult {
  std::vector<int> frames;  // kept frame indices, ascending; first and last good frame included
  double max_error_m = 0;   // largest reconstruction error over all good frames, metres
};

// Keeps the frame of largest interpolation error until every good frame is within
// `max_error_m` of the linear interpolation between the kept frames around it. The error of a
// frame is the largest distance, over the 12 joints, between its pelvis-relative position and
// the interpolated one (so the global path of the root does not count: a walk in a straight
// line needs only its changes of posture). Frames with bad[i] are never kept nor measured.
KeyposeResult ExtractKeyposes(const std::vector<Pose3D>& frames, const std::vector<bool>& bad,
                              double max_error_m);

}  // namespace sketchmo::builder
