// SPDX-License-Identifier: MIT
#include "core/projection/projection.h"

#include <cmath>
#include <numbers>

namespace sketchmo {

double ViewAzimuth(int view) { return 2 * std::numbers::pi * (view - 1) / kViewCount; }

Posture2D ProjectPose(const Pose3D& pose, double azimuth) {
  return ProjectPose(pose, azimuth, 0.0);
}

Posture2D ProjectPose(const Pose3D& pose, double azimuth, double elevation) {
  const double ca = std::cos(azimuth), sa = std::sin(azimuth);
  const double ce = std::cos(elevation), se = std::sin(elevation);
  const Point3 root = pose[kPelvis];
  // Camera basis: right = (cos a, 0, -sin a); up = Y tilted towards the viewer by the
  // elevation: up = (-se sin a, ce, -se cos a), orthogonal to right and to the view direction.
  Posture2D out;
  for (int j = 0; j < kJointCount; ++j) {
    const double x = pose[j].x - root.x, y = pose[j].y - root.y, z = pose[j].z - root.z;
    out[j].x = x * ca - z * sa;
    out[j].y = -x * se * sa + y * ce - z * se * ca;
  }
  return out;
}

}  // namespace sketchmo
