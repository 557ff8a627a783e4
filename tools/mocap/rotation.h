// SPDX-License-Identifier: MIT
// Internal to sketchmo_mocap: elementary rotations for forward kinematics.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace sketchmo::mocap::detail {

// Rotation by `radians` about axis 0 (x), 1 (y) or 2 (z), right-handed.
inline Eigen::Matrix3d AxisRotation(int axis, double radians) {
  const double c = std::cos(radians), s = std::sin(radians);
  Eigen::Matrix3d m;
  switch (axis) {
    case 0:
      m << 1, 0, 0, 0, c, -s, 0, s, c;
      break;
    case 1:
      m << c, 0, s, 0, 1, 0, -s, 0, c;
      break;
    default:
      m << c, -s, 0, s, c, 0, 0, 0, 1;
      break;
  }
  return m;
}

inline void StorePoint(const Eigen::Vector3d& v, double scale, Point3* p) {
  p->x = v.x() * scale;
  p->y = v.y() * scale;
  p->z = v.z() * scale;
}

}  // namespace sketchmo::mocap::detail
