// SPDX-License-Identifier: MIT
// CMU ASF (skeleton) and AMC (motion) reading and forward kinematics. See FORMATS.md.
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <numbers>
#include <string>
#include <vector>

#include "core/skeleton/skeleton.h"
#include "tools/mocap/asf.h"
#include "tools/mocap/importers.h"
#include "tools/mocap/rotation.h"
#include "tools/mocap/text.h"

namespace sketchmo::mocap::detail {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;
// Accepted `:units length` values (CMU: 0.45); outside, metres per unit would be absurd.
constexpr double kMinLengthUnit = 1e-3, kMaxLengthUnit = 1e3;

// A degree of freedom: rotation (0..2 = rx, ry, rz) or translation (3..5 = tx, ty, tz).
bool ParseDof(std::string_view token, int* dof) {
  static constexpr std::array<std::string_view, 6> kNames = {"rx", "ry", "rz", "tx", "ty", "tz"};
  for (int i = 0; i < 6; ++i) {
    if (EqualsNoCase(token, kNames[i])) {
      *dof = i;
      return true;
    }
  }
  return false;
}

// "XYZ" -> {0, 1, 2}: the axes in the order their rotations are applied.
bool ParseAxisOrder(std::string_view token, std::array<int, 3>* order) {
  if (token.size() != 3) return false;
  for (int i = 0; i < 3; ++i) {
    const char c = token[i];
    if (c == 'X' || c == 'x')
      (*order)[i] = 0;
    else if (c == 'Y' || c == 'y')
      (*order)[i] = 1;
    else if (c == 'Z' || c == 'z')
      (*order)[i] = 2;
    else
      return false;
  }
  return (*order)[0] != (*order)[1] && (*order)[1] != (*order)[2] && (*order)[0] != (*order)[2];
}

// Rotation that applies angles[order[0]] first, then the second, then the third (fixed axes).
Eigen::Matrix3d EulerRotation(const std::array<int, 3>& order, const Eigen::Vector3d& radians) {
  return AxisRotation(order[2], radians[order[2]]) * AxisRotation(order[1], radians[order[1]]) *
         AxisRotation(order[0], radians[order[0]]);
}

int FindBone(const AsfSkeleton& s, std::string_view name) { return FindAsfBone(s, name); }

class AsfParser {
 public:
  AsfParser(const std::string& path, std::string_view text, const ImportLimits& limits)
      : path_(path), lines_(text), limits_(limits) {}

  bool Parse(AsfSkeleton* s, ImportError* error) {
    error_ = error;
    std::string_view line;
    std::string_view section;
    bool seen_bonedata = false, seen_hierarchy = false, seen_root = false;
    while (lines_.Next(&line)) {
      line = Trim(line);
      if (line.empty() || line[0] == '#') continue;
      std::string_view rest = line, key;
      NextToken(&rest, &key);
      if (key[0] == ':') {
        section = key;
        if (EqualsNoCase(key, ":units")) {
          // Values may follow on the same line or on the next lines.
          if (!ParseUnitsPair(rest, s)) return false;
        } else if (EqualsNoCase(key, ":bonedata")) {
          seen_bonedata = true;
        } else if (EqualsNoCase(key, ":hierarchy")) {
          seen_hierarchy = true;
        } else if (EqualsNoCase(key, ":root")) {
          seen_root = true;
        }
        continue;
      }
      if (EqualsNoCase(section, ":units")) {
        if (!ParseUnitsPair(line, s)) return false;
      } else if (EqualsNoCase(section, ":root")) {
        if (!ParseRootLine(key, rest, s)) return false;
      } else if (EqualsNoCase(section, ":bonedata")) {
        if (EqualsNoCase(key, "begin")) {
          if (!ParseBone(s)) return false;
        } else {
          return Fail("expected 'begin' in :bonedata, found '" + Shown(key) + "'");
        }
      } else if (EqualsNoCase(section, ":hierarchy")) {
        if (EqualsNoCase(key, "begin") || EqualsNoCase(key, "end")) continue;
        if (!ParseHierarchyLine(key, rest, s)) return false;
      }
      // :version, :name, :documentation and unknown sections carry nothing we use.
    }
    if (!seen_root || !seen_bonedata || !seen_hierarchy || s->root_order.empty())
      return FailAt(0, "ASF lacks its :root order, :bonedata or :hierarchy section");
    return Finish(s);
  }

 private:
  bool Fail(const std::string& what) { return FailAt(lines_.line_number(), what); }
  bool FailAt(int line, const std::string& what) {
    *error_ = {path_, line, what};
    return false;
  }

  bool ReadNumbers(std::string_view* rest, int n, double* out) {
    for (int i = 0; i < n; ++i) {
      std::string_view t;
      if (!NextToken(rest, &t)) return Fail("expected " + std::to_string(n) + " numbers");
      if (!ParseDouble(t, &out[i])) return Fail("bad number '" + Shown(t) + "'");
      if (!InValueRange(out[i])) return Fail("value " + Shown(t) + " is out of range (|v| <= 1e6)");
    }
    return true;
  }

  bool ParseUnitsPair(std::string_view line, AsfSkeleton* s) {
    std::string_view key, value;
    if (!NextToken(&line, &key)) return true;
    if (!NextToken(&line, &value)) return Fail("unit '" + Shown(key) + "' has no value");
    if (EqualsNoCase(key, "length")) {
      double l = 0;
      if (!ParseDouble(value, &l) || !(l >= kMinLengthUnit && l <= kMaxLengthUnit))
        return Fail("bad length unit '" + Shown(value) + "' (0.001 to 1000)");
      s->metres_per_unit = AsfMetresPerUnit(l);
    } else if (EqualsNoCase(key, "angle")) {
      if (EqualsNoCase(value, "deg"))
        s->angle_scale = kDegree;
      else if (EqualsNoCase(value, "rad"))
        s->angle_scale = 1.0;
      else
        return Fail("unknown angle unit '" + Shown(value) + "'");
    }
    return true;  // mass and unknown units do not matter here
  }

  bool ParseRootLine(std::string_view key, std::string_view rest, AsfSkeleton* s) {
    if (EqualsNoCase(key, "order")) {
      std::string_view t;
      while (NextToken(&rest, &t)) {
        int dof = 0;
        if (!ParseDof(t, &dof)) return Fail("unknown root channel '" + Shown(t) + "'");
        if (s->root_order.size() == 6) return Fail("more than 6 root channels");
        s->root_order.push_back(dof);
      }
    } else if (EqualsNoCase(key, "axis")) {
      std::string_view t;
      if (!NextToken(&rest, &t) || !ParseAxisOrder(t, &s->root_axis_order))
        return Fail("bad root axis order");
    } else if (EqualsNoCase(key, "position")) {
      double v[3];
      if (!ReadNumbers(&rest, 3, v)) return false;
      s->root_position = {v[0], v[1], v[2]};
    } else if (EqualsNoCase(key, "orientation")) {
      double v[3];
      if (!ReadNumbers(&rest, 3, v)) return false;
      root_orientation_ = {v[0], v[1], v[2]};
    }
    return true;
  }

  bool ParseBone(AsfSkeleton* s) {
    AsfBone bone;
    bone.line = lines_.line_number();
    std::string_view line;
    while (lines_.Next(&line)) {
      line = Trim(line);
      if (line.empty() || line[0] == '#') continue;
      std::string_view rest = line, key;
      NextToken(&rest, &key);
      if (EqualsNoCase(key, "end")) {
        if (bone.name.empty()) return Fail("bone without a name");
        if (!bone.has_length || !bone.has_direction)
          return Fail("bone '" + Shown(bone.name) + "' lacks its length or direction");
        if (FindBone(*s, bone.name) >= 0)
          return Fail("bone '" + Shown(bone.name) + "' defined twice");
        if (static_cast<int>(s->bones.size()) >= limits_.max_joints)
          return Fail("more bones than the limit of " + std::to_string(limits_.max_joints) +
                      " (--max-joints)");
        dofs_ += static_cast<int>(bone.dofs.size());
        if (dofs_ > limits_.max_channels)
          return Fail("more dofs than the limit of " + std::to_string(limits_.max_channels) +
                      " (--max-channels)");
        s->bone_index.emplace(bone.name, static_cast<int>(s->bones.size()));
        s->bones.push_back(std::move(bone));
        return true;
      }
      if (EqualsNoCase(key, "name")) {
        std::string_view n;
        if (!NextToken(&rest, &n)) return Fail("bone name missing");
        bone.name = std::string(n);
      } else if (EqualsNoCase(key, "direction")) {
        double v[3];
        if (!ReadNumbers(&rest, 3, v)) return false;
        bone.direction = {v[0], v[1], v[2]};
        bone.has_direction = true;
      } else if (EqualsNoCase(key, "length")) {
        if (!ReadNumbers(&rest, 1, &bone.length)) return false;
        if (bone.length < 0) return Fail("negative bone length in bone '" + Shown(bone.name) + "'");
        bone.has_length = true;
      } else if (EqualsNoCase(key, "axis")) {
        double v[3];
        if (!ReadNumbers(&rest, 3, v)) return false;
        bone.axis_angles = {v[0], v[1], v[2]};
        std::string_view order;
        if (!NextToken(&rest, &order) || !ParseAxisOrder(order, &bone.axis_order))
          return Fail("bad axis order in bone '" + Shown(bone.name) + "'");
      } else if (EqualsNoCase(key, "dof")) {
        std::string_view t;
        while (NextToken(&rest, &t)) {
          int dof = 0;
          if (!ParseDof(t, &dof)) return Fail("unsupported dof '" + Shown(t) + "'");
          if (bone.dofs.size() == 6)
            return Fail("more than 6 dofs in bone '" + Shown(bone.name) + "'");
          bone.dofs.push_back(dof);
        }
      }
      // id, limits (and their continuation lines), bodymass, cofmass: not needed.
    }
    return Fail("file ends inside a bone's begin/end block");
  }

  bool ParseHierarchyLine(std::string_view parent, std::string_view rest, AsfSkeleton* s) {
    int p = -1;
    if (!EqualsNoCase(parent, "root")) {
      p = FindBone(*s, parent);
      if (p < 0) return Fail("hierarchy names unknown bone '" + Shown(parent) + "'");
    }
    std::string_view child;
    while (NextToken(&rest, &child)) {
      const int c = FindBone(*s, child);
      if (c < 0) return Fail("hierarchy names unknown bone '" + Shown(child) + "'");
      if (linked_.size() < s->bones.size()) linked_.resize(s->bones.size(), false);
      if (linked_[c]) return Fail("bone '" + Shown(child) + "' has two parents");
      linked_[c] = true;
      s->bones[c].parent = p;
    }
    return true;
  }

  bool Finish(AsfSkeleton* s) {
    linked_.resize(s->bones.size(), false);
    for (size_t i = 0; i < s->bones.size(); ++i) {
      if (!linked_[i])
        return FailAt(s->bones[i].line, "bone '" + s->bones[i].name + "' is not in the hierarchy");
      AsfBone& b = s->bones[i];
      b.c = EulerRotation(b.axis_order, b.axis_angles * s->angle_scale);
      b.c_inv = b.c.transpose();
    }
    s->root_c = EulerRotation(s->root_axis_order, root_orientation_ * s->angle_scale);
    s->root_c_inv = s->root_c.transpose();
    // Parents before children, breadth first from the root, without recursion. A bone the walk
    // never reaches has a parent (it is linked) but no path to the root: it sits on a cycle.
    std::vector<std::vector<int>> children(s->bones.size());
    std::vector<int> depth(s->bones.size(), 0);
    for (size_t i = 0; i < s->bones.size(); ++i)
      if (s->bones[i].parent >= 0) children[s->bones[i].parent].push_back(static_cast<int>(i));
    for (size_t i = 0; i < s->bones.size(); ++i) {
      if (s->bones[i].parent >= 0) continue;
      depth[i] = 2;  // the root is the chain's first joint
      s->fk_order.push_back(static_cast<int>(i));
    }
    for (size_t next = 0; next < s->fk_order.size(); ++next) {
      const int b = s->fk_order[next];
      if (depth[b] > limits_.max_depth)
        return FailAt(s->bones[b].line, "bone '" + Shown(s->bones[b].name) + "' is " +
                                            std::to_string(depth[b]) +
                                            " joints deep, over the limit of " +
                                            std::to_string(limits_.max_depth) + " (--max-depth)");
      for (int c : children[b]) {
        depth[c] = depth[b] + 1;
        s->fk_order.push_back(c);
      }
    }
    if (s->fk_order.size() != s->bones.size()) {
      for (size_t i = 0; i < s->bones.size(); ++i)
        if (depth[i] == 0)
          return FailAt(
              0, "ASF hierarchy has a cycle (through bone '" + Shown(s->bones[i].name) + "')");
    }
    return true;
  }

  const std::string& path_;
  LineCursor lines_;
  ImportError* error_ = nullptr;
  Eigen::Vector3d root_orientation_ = Eigen::Vector3d::Zero();
  std::vector<bool> linked_;
  const ImportLimits& limits_;
  int dofs_ = 0;
};

// Where each of the 12 joints sits in a CMU ASF skeleton (docs/METHOD.md §4): the end of a bone,
// except the pelvis, which is the root.
struct AsfJointRef {
  Joint joint;
  std::string_view bone;
};
constexpr std::array<AsfJointRef, kJointCount - 1> kAsfJoints = {{
    {kSpine, "upperback"},
    {kNeck, "lowerneck"},
    {kHead, "head"},
    {kLElbow, "lhumerus"},
    {kLHand, "lradius"},
    {kRElbow, "rhumerus"},
    {kRHand, "rradius"},
    {kLKnee, "lfemur"},
    {kLFoot, "ltibia"},
    {kRKnee, "rfemur"},
    {kRFoot, "rtibia"},
}};

}  // namespace

bool ImportAmc(const std::string& amc_path, std::string_view amc_text, const std::string& asf_path,
               std::string_view asf_text, const ImportOptions& options, RawMotion* out,
               ImportError* error) {
  AsfSkeleton skel;
  if (!ParseAsf(asf_path, asf_text, options.limits, &skel, error)) return false;
  for (const std::string& name : options.zero_length_bones) {
    const int b = FindBone(skel, name);
    if (b < 0) {
      *error = {asf_path, 0, "no bone '" + name + "' to set to zero length"};
      return false;
    }
    skel.bones[b].length = 0;
  }
  std::array<int, kJointCount> joint_bone{};
  joint_bone[kPelvis] = -1;
  for (const AsfJointRef& ref : kAsfJoints) {
    joint_bone[ref.joint] = FindBone(skel, ref.bone);
    if (joint_bone[ref.joint] < 0) {
      *error = {asf_path, 0,
                "ASF lacks bone '" + std::string(ref.bone) + "' needed for joint " +
                    std::string(kJointNames[ref.joint])};
      return false;
    }
  }

  const int n_bones = static_cast<int>(skel.bones.size());
  std::vector<double> values(static_cast<size_t>(n_bones) * 6, 0.0);
  std::array<double, 6> root_values{};
  std::vector<int> seen(n_bones, -1);
  int root_seen = -1;
  int dof_bones = 0;
  for (const AsfBone& b : skel.bones) dof_bones += b.dofs.empty() ? 0 : 1;

  std::vector<Eigen::Matrix3d> rot(n_bones);
  std::vector<Eigen::Vector3d> end(n_bones);
  double angle_scale = skel.angle_scale;
  const double m = skel.metres_per_unit;

  out->format = "amc";
  out->file_fps = 0;
  out->source_frame_offset = 0;
  out->frames.clear();
  out->bad_frame.clear();

  int frame_index = -1;  // count of frame headers seen, minus one
  int frame_line = 0;
  int frame_bones = 0;
  int hint = 0;

  auto finish_frame = [&]() -> bool {
    if (root_seen != frame_index || frame_bones != dof_bones) {
      *error = {amc_path, frame_line,
                "frame lists " + std::to_string(frame_bones + (root_seen == frame_index)) +
                    " segments, the ASF needs " + std::to_string(dof_bones + 1)};
      return false;
    }
    Eigen::Vector3d t = skel.root_position;
    for (size_t i = 0; i < skel.root_order.size(); ++i) {
      const int d = skel.root_order[i];
      if (d >= 3) t[d - 3] = root_values[i] + skel.root_position[d - 3];
    }
    // Root rotation: the listed rotation channels applied in the listed order.
    Eigen::Matrix3d root_rot = Eigen::Matrix3d::Identity();
    for (size_t i = 0; i < skel.root_order.size(); ++i) {
      const int d = skel.root_order[i];
      if (d < 3) root_rot = AxisRotation(d, root_values[i] * angle_scale) * root_rot;
    }
    root_rot = skel.root_c * root_rot * skel.root_c_inv;
    for (int b : skel.fk_order) {
      const AsfBone& bone = skel.bones[b];
      Eigen::Matrix3d local = Eigen::Matrix3d::Identity();
      Eigen::Vector3d shift = Eigen::Vector3d::Zero();
      const double* v = &values[static_cast<size_t>(b) * 6];
      for (size_t i = 0; i < bone.dofs.size(); ++i) {
        if (bone.dofs[i] < 3)
          local = AxisRotation(bone.dofs[i], v[i] * angle_scale) * local;
        else
          shift[bone.dofs[i] - 3] = v[i];
      }
      const Eigen::Matrix3d& parent_rot = bone.parent < 0 ? root_rot : rot[bone.parent];
      const Eigen::Vector3d& start = bone.parent < 0 ? t : end[bone.parent];
      rot[b] = parent_rot * bone.c * local * bone.c_inv;
      end[b] = start + rot[b] * (bone.direction * bone.length + shift);
    }
    Pose3D pose;
    StorePoint(t, m, &pose[kPelvis]);
    for (const AsfJointRef& ref : kAsfJoints)
      StorePoint(end[joint_bone[ref.joint]], m, &pose[ref.joint]);
    if (!CheckPose(amc_path, frame_line, frame_index, pose, error)) return false;
    out->frames.push_back(pose);
    bool at_origin = true;
    for (size_t i = 0; i < skel.root_order.size(); ++i)
      if (skel.root_order[i] >= 3 && root_values[i] != 0.0) at_origin = false;
    out->bad_frame.push_back(at_origin);
    return true;
  };

  LineCursor lines(amc_text);
  std::string_view line;
  while (lines.Next(&line)) {
    line = Trim(line);
    if (line.empty() || line[0] == '#') continue;
    if (line[0] == ':') {
      if (EqualsNoCase(line, ":degrees"))
        angle_scale = kDegree;
      else if (EqualsNoCase(line, ":radians"))
        angle_scale = 1.0;
      continue;  // :FULLY-SPECIFIED and other header flags
    }
    std::string_view rest = line, name;
    NextToken(&rest, &name);
    const char c0 = name[0];
    if (c0 >= '0' && c0 <= '9') {
      int number = 0;
      if (!ParseInt(name, &number) || !Trim(rest).empty()) {
        *error = {amc_path, lines.line_number(), "bad frame number '" + Shown(line) + "'"};
        return false;
      }
      if (frame_index >= 0 && !finish_frame()) return false;
      if (frame_index + 1 >= options.limits.max_frames) {
        *error = {amc_path, lines.line_number(),
                  "more frames than the limit of " + std::to_string(options.limits.max_frames) +
                      " (--max-frames)"};
        return false;
      }
      ++frame_index;
      frame_line = lines.line_number();
      frame_bones = 0;
      continue;
    }
    if (frame_index < 0) {
      *error = {amc_path, lines.line_number(), "segment data before the first frame number"};
      return false;
    }
    double* dst;
    size_t want;
    if (name == "root") {
      if (root_seen == frame_index) {
        *error = {amc_path, lines.line_number(), "root listed twice in one frame"};
        return false;
      }
      root_seen = frame_index;
      dst = root_values.data();
      want = skel.root_order.size();
    } else {
      int b = -1;
      if (hint < n_bones && skel.bones[hint].name == name)
        b = hint;
      else
        b = FindBone(skel, name);
      if (b < 0) {
        *error = {amc_path, lines.line_number(),
                  "unknown segment '" + Shown(name) + "' (not in " + asf_path + ")"};
        return false;
      }
      hint = b + 1;
      if (seen[b] == frame_index) {
        *error = {amc_path, lines.line_number(),
                  "segment '" + Shown(name) + "' listed twice in one frame"};
        return false;
      }
      seen[b] = frame_index;
      if (!skel.bones[b].dofs.empty()) ++frame_bones;
      dst = &values[static_cast<size_t>(b) * 6];
      want = skel.bones[b].dofs.size();
    }
    size_t got = 0;
    std::string_view tok;
    while (NextToken(&rest, &tok)) {
      if (got < want) {
        if (!ParseDouble(tok, &dst[got])) {
          *error = {amc_path, lines.line_number(), "bad number '" + Shown(tok) + "'"};
          return false;
        }
        if (!InValueRange(dst[got])) {
          *error = {amc_path, lines.line_number(),
                    "value " + Shown(tok) + " is out of range (|v| <= 1e6)"};
          return false;
        }
      }
      ++got;
    }
    if (got != want) {
      *error = {amc_path, lines.line_number(),
                "segment '" + Shown(name) + "' has " + std::to_string(got) +
                    " values, the ASF gives it " + std::to_string(want) + " dofs"};
      return false;
    }
  }
  if (frame_index < 0) {
    *error = {amc_path, 0, "no frames"};
    return false;
  }
  return finish_frame();
}

}  // namespace sketchmo::mocap::detail

namespace sketchmo::mocap {

int FindAsfBone(const AsfSkeleton& s, std::string_view name) {
  const auto it = s.bone_index.find(std::string(name));
  return it == s.bone_index.end() ? -1 : it->second;
}

bool ParseAsf(const std::string& path, std::string_view text, const ImportLimits& limits,
              AsfSkeleton* out, ImportError* error) {
  *out = AsfSkeleton{};
  return detail::AsfParser(path, text, limits).Parse(out, error);
}

}  // namespace sketchmo::mocap
