// SPDX-License-Identifier: MIT
// Plain point types for postures: a 3D pose (motion capture, metres, Y up) and a 2D posture
// (a projection or a sketch, y up). Indexed by Joint.
#pragma once

#include <array>

#include "core/skeleton/skeleton.h"

namespace sketchmo {

struct Point2 {
  double x = 0.0;
  double y = 0.0;
};

struct Point3 {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
};

// A 2D posture: one point per joint, y pointing up, any unit.
using Posture2D = std::array<Point2, kJointCount>;

// A 3D pose: one point per joint, in metres, Y up (the CMU convention after import).
using Pose3D = std::array<Point3, kJointCount>;

}  // namespace sketchmo
