// SPDX-License-Identifier: MIT
// The ASF skeleton as the importer reads it (FORMATS.md "ASF"), for the importer's own forward
// kinematics and for tools that need the skeleton itself (sketchmo-export writes an AMC clip as
// a BVH of the ASF's bones). One parser, so that an exported skeleton is the one imported.
#pragma once

#include <Eigen/Core>
#include <array>
#include <numbers>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "tools/mocap/motion.h"

namespace sketchmo::mocap {

struct AsfBone {
  std::string name;
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();  // unit vector, ASF axes
  double length = 0;                                    // file units
  Eigen::Vector3d axis_angles = Eigen::Vector3d::Zero();
  std::array<int, 3> axis_order = {0, 1, 2};
  // C = Euler(axis, ORDER) and its inverse: the bone's local frame.
  Eigen::Matrix3d c = Eigen::Matrix3d::Identity(), c_inv = Eigen::Matrix3d::Identity();
  std::vector<int> dofs;  // in the order AMC lists the values: 0..2 = rx ry rz, 3..5 = tx ty tz
  int parent = -1;        // bone index; -1 = the root
  int line = 0;           // of its `begin` in the ASF
  bool has_length = false, has_direction = false;
};

struct AsfSkeleton {
  double metres_per_unit = 0.0254 / 0.45;  // CMU's `:units length 0.45`
  double angle_scale = std::numbers::pi / 180;  // radians per file angle unit
  std::vector<int> root_order;  // dofs of the AMC root line, e.g. TX TY TZ RX RY RZ
  std::array<int, 3> root_axis_order = {0, 1, 2};
  Eigen::Vector3d root_position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d root_c = Eigen::Matrix3d::Identity(), root_c_inv = Eigen::Matrix3d::Identity();
  std::vector<AsfBone> bones;                       // in file order
  std::unordered_map<std::string, int> bone_index;  // name -> index in bones
  std::vector<int> fk_order;                        // bones, parents before children
};

// The bone's index, or -1.
int FindAsfBone(const AsfSkeleton& skeleton, std::string_view name);

// Parses an ASF's text (FORMATS.md "ASF"), checking the limits; `path` names it in errors.
// Which ASF an AMC uses: FindAsfForAmc (motion.h).
bool ParseAsf(const std::string& path, std::string_view text, const ImportLimits& limits,
              AsfSkeleton* out, ImportError* error);

}  // namespace sketchmo::mocap
