// SPDX-License-Identifier: MIT
// Orthographic projection of a 3D pose onto a vertical plane (docs/METHOD.md §4). The builder
// projects every key posture to the 8 database views; the evaluation uses any azimuth.
#pragma once

#include "core/skeleton/pose.h"

namespace sketchmo {

inline constexpr int kViewCount = 8;

// Azimuth in radians of database view k in [1, 8]: D_k = (sin a, 0, cos a), a = 2pi(k-1)/8.
double ViewAzimuth(int view);

// The pose seen from direction (sin a, 0, cos a) towards the origin, Y up, after moving the
// pelvis to the origin: x' = p . (cos a, 0, -sin a), y' = p.y. Seen from a + pi, x' flips sign
// (mirror images), which is what makes D_k and D_k+4 mirrors of each other.
Posture2D ProjectPose(const Pose3D& pose, double azimuth);

// The same, with a small elevation (radians, positive = camera above): the camera direction
// is tilted up by `elevation` before projecting. Used by the sketch simulator.
Posture2D ProjectPose(const Pose3D& pose, double azimuth, double elevation);

}  // namespace sketchmo
