// SPDX-License-Identifier: MIT
#include "tools/export/amc_to_bvh.h"

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "formats/file_io/file_io.h"
#include "tools/mocap/text.h"

namespace sketchmo::exporter {
namespace {

namespace fs = std::filesystem;
using mocap::detail::EqualsNoCase;
using mocap::detail::LineCursor;
using mocap::detail::NextToken;
using mocap::detail::ParseDouble;
using mocap::detail::ParseInt;
using mocap::detail::Trim;

constexpr double kPi = 3.14159265358979323846;
// The asfnames convention's unit (CMU's `length 0.45`): lengths are rescaled to it.
constexpr double kCmuMetresPerUnit = 0.0254 / 0.45;

Eigen::Matrix3d AboutAxis(int axis, double radians) {
  return Eigen::AngleAxisd(radians, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
}

// "XYZ" -> axes in the order applied, about fixed axes (the ASF reading of FORMATS.md).
bool AxisOrder(std::string_view t, std::array<int, 3>* order) {
  if (t.size() != 3) return false;
  for (int i = 0; i < 3; ++i) {
    const char c = static_cast<char>(t[i] | 0x20);
    if (c < 'x' || c > 'z') return false;
    (*order)[i] = c - 'x';
  }
  return (*order)[0] != (*order)[1] && (*order)[1] != (*order)[2] && (*order)[0] != (*order)[2];
}

Eigen::Matrix3d Euler(const std::array<int, 3>& order, const Eigen::Vector3d& radians) {
  return AboutAxis(order[2], radians[order[2]]) * AboutAxis(order[1], radians[order[1]]) *
         AboutAxis(order[0], radians[order[0]]);
}

// rx ry rz tx ty tz -> 0..5.
int Dof(std::string_view t) {
  static constexpr std::array<std::string_view, 6> kNames = {"rx", "ry", "rz", "tx", "ty", "tz"};
  for (int i = 0; i < 6; ++i)
    if (EqualsNoCase(t, kNames[i])) return i;
  return -1;
}

struct Bone {
  std::string name;
  Eigen::Vector3d vector = Eigen::Vector3d::Zero();  // length * direction, file units
  Eigen::Matrix3d c = Eigen::Matrix3d::Identity();
  std::vector<int> dofs;
  int parent = -2;  // -1: the root; -2: not in the hierarchy yet
};

struct Skeleton {
  double metres_per_unit = kCmuMetresPerUnit;
  double angle = kPi / 180;
  std::vector<int> root_order;
  Eigen::Vector3d root_position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d root_c = Eigen::Matrix3d::Identity();
  std::vector<Bone> bones;
};

int FindBone(const Skeleton& s, std::string_view name) {
  for (std::size_t i = 0; i < s.bones.size(); ++i)
    if (s.bones[i].name == name) return static_cast<int>(i);
  return -1;
}

bool Numbers(std::string_view* rest, int n, double* out) {
  for (int i = 0; i < n; ++i) {
    std::string_view t;
    if (!NextToken(rest, &t) || !ParseDouble(t, &out[i])) return false;
  }
  return true;
}

// The parts of an ASF the kinematics need. The importer has already accepted this file when it
// went into the bundle, so errors here are short.
Result<Skeleton> ReadAsf(std::string_view text, const std::string& name) {
  using R = Result<Skeleton>;
  Skeleton s;
  LineCursor lines(text);
  std::string_view line, section;
  Eigen::Vector3d root_orientation = Eigen::Vector3d::Zero();
  std::array<int, 3> root_axis = {0, 1, 2};
  Bone bone;
  Eigen::Vector3d direction = Eigen::Vector3d::Zero(), axis_angles = Eigen::Vector3d::Zero();
  std::array<int, 3> axis_order = {0, 1, 2};
  double length = 0;
  bool in_bone = false;
  auto fail = [&](const std::string& what) {
    return R::Fail(name + ":" + std::to_string(lines.line_number()) + ": " + what);
  };
  while (lines.Next(&line)) {
    line = Trim(line);
    if (line.empty() || line[0] == '#') continue;
    std::string_view rest = line, key;
    NextToken(&rest, &key);
    if (key[0] == ':') {
      section = key;
      if (!EqualsNoCase(key, ":units")) continue;
      rest = Trim(rest);
      if (rest.empty()) continue;
      NextToken(&rest, &key);
    }
    double v[3];
    if (EqualsNoCase(section, ":units")) {
      std::string_view value;
      NextToken(&rest, &value);
      if (EqualsNoCase(key, "length")) {
        if (!ParseDouble(value, &v[0]) || !(v[0] > 0)) return fail("bad length unit");
        s.metres_per_unit = 0.0254 / v[0];
      } else if (EqualsNoCase(key, "angle")) {
        s.angle = EqualsNoCase(value, "rad") ? 1.0 : kPi / 180;
      }
    } else if (EqualsNoCase(section, ":root")) {
      if (EqualsNoCase(key, "order")) {
        std::string_view t;
        while (NextToken(&rest, &t)) {
          if (Dof(t) < 0) return fail("unknown root channel");
          s.root_order.push_back(Dof(t));
        }
      } else if (EqualsNoCase(key, "axis")) {
        std::string_view t;
        if (!NextToken(&rest, &t) || !AxisOrder(t, &root_axis)) return fail("bad root axis");
      } else if (EqualsNoCase(key, "position") || EqualsNoCase(key, "orientation")) {
        if (!Numbers(&rest, 3, v)) return fail("expected 3 numbers");
        (EqualsNoCase(key, "position") ? s.root_position : root_orientation) = {v[0], v[1], v[2]};
      }
    } else if (EqualsNoCase(section, ":bonedata")) {
      if (EqualsNoCase(key, "begin")) {
        bone = Bone{};
        direction = axis_angles = Eigen::Vector3d::Zero();
        axis_order = {0, 1, 2};
        length = 0;
        in_bone = true;
      } else if (EqualsNoCase(key, "end") && in_bone) {
        bone.vector = direction * length;
        bone.c = Euler(axis_order, axis_angles * s.angle);
        if (bone.name.empty() || FindBone(s, bone.name) >= 0) return fail("bad or repeated bone");
        s.bones.push_back(bone);
        in_bone = false;
      } else if (in_bone && EqualsNoCase(key, "name")) {
        std::string_view n;
        NextToken(&rest, &n);
        bone.name = std::string(n);
      } else if (in_bone && EqualsNoCase(key, "direction")) {
        if (!Numbers(&rest, 3, v)) return fail("expected 3 numbers");
        direction = {v[0], v[1], v[2]};
      } else if (in_bone && EqualsNoCase(key, "length")) {
        if (!Numbers(&rest, 1, &length)) return fail("bad length");
      } else if (in_bone && EqualsNoCase(key, "axis")) {
        std::string_view t;
        if (!Numbers(&rest, 3, v) || !NextToken(&rest, &t) || !AxisOrder(t, &axis_order))
          return fail("bad axis");
        axis_angles = {v[0], v[1], v[2]};
      } else if (in_bone && EqualsNoCase(key, "dof")) {
        std::string_view t;
        while (NextToken(&rest, &t)) {
          const int d = Dof(t);
          if (d < 0) return fail("unknown dof");
          // CMU's bones only rotate; a translating bone has no plain BVH joint equivalent here.
          if (d >= 3) return fail("bone '" + bone.name + "' translates: not exported");
          bone.dofs.push_back(d);
        }
      }
    } else if (EqualsNoCase(section, ":hierarchy")) {
      if (EqualsNoCase(key, "begin") || EqualsNoCase(key, "end")) continue;
      const int p = EqualsNoCase(key, "root") ? -1 : FindBone(s, key);
      if (p == -1 && !EqualsNoCase(key, "root")) return fail("unknown bone in the hierarchy");
      std::string_view child;
      while (NextToken(&rest, &child)) {
        const int c = FindBone(s, child);
        if (c < 0 || s.bones[c].parent != -2) return fail("bad hierarchy line");
        s.bones[c].parent = p;
      }
    }
  }
  for (const Bone& b : s.bones)
    if (b.parent == -2) return R::Fail(name + ":0: bone '" + b.name + "' is not in the hierarchy");
  s.root_c = Euler(root_axis, root_orientation * s.angle);
  return R::Ok(std::move(s));
}

std::string Num(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.6f", v);
  return buf;
}

std::string Vec(const Eigen::Vector3d& v) { return Num(v.x()) + " " + Num(v.y()) + " " + Num(v.z()); }

// R = Rz(a) Ry(b) Rx(c), degrees in BVH channel order "Zrotation Yrotation Xrotation".
std::string ZyxDegrees(const Eigen::Matrix3d& r) {
  const double b = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  const double a = std::atan2(r(1, 0), r(0, 0)), c = std::atan2(r(2, 1), r(2, 2));
  return Num(a * 180 / kPi) + " " + Num(b * 180 / kPi) + " " + Num(c * 180 / kPi);
}

void WriteJoint(const Skeleton& s, int b, double scale, int depth, std::vector<int>* order,
                std::string* out) {
  const std::string pad(static_cast<std::size_t>(depth) * 2, ' ');
  const Bone& bone = s.bones[static_cast<std::size_t>(b)];
  // A joint sits at its bone's start, the end of its parent bone (the root has no length).
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  if (bone.parent >= 0) offset = s.bones[static_cast<std::size_t>(bone.parent)].vector * scale;
  *out += pad + "JOINT " + bone.name + "\n" + pad + "{\n" + pad + "  OFFSET " + Vec(offset) +
          "\n" + pad + "  CHANNELS 3 Zrotation Yrotation Xrotation\n";
  order->push_back(b);
  bool leaf = true;
  for (std::size_t c = 0; c < s.bones.size(); ++c) {
    if (s.bones[c].parent != b) continue;
    leaf = false;
    WriteJoint(s, static_cast<int>(c), scale, depth + 1, order, out);
  }
  if (leaf)
    *out += pad + "  End Site\n" + pad + "  {\n" + pad + "    OFFSET " + Vec(bone.vector * scale) +
            "\n" + pad + "  }\n";
  *out += pad + "}\n";
}

}  // namespace

Result<std::string> FindAsfFor(const std::string& amc_path) {
  const fs::path amc(amc_path);
  const std::string file = amc.filename().string();
  const std::string subject = file.substr(0, file.find('_'));
  std::string tried;
  for (const fs::path& dir : {amc.parent_path(), amc.parent_path() / ".." / "asf"}) {
    for (const char* ext : {".asf", ".asf.gz"}) {
      const fs::path p = dir / (subject + ext);
      if (file_io::CheckRegularFile(p.string()).ok()) return Result<std::string>::Ok(p.string());
      if (!tried.empty()) tried += ", ";
      tried += p.string();
    }
  }
  return Result<std::string>::Fail(amc_path + ":0: no skeleton for subject " + subject +
                                   ": looked for " + tried);
}

Result<std::string> AmcToBvh(std::string_view asf_text, const std::string& asf_name,
                             std::string_view amc_text, const std::string& amc_name,
                             const FrameRange& range, double fps) {
  using R = Result<std::string>;
  Result<Skeleton> read = ReadAsf(asf_text, asf_name);
  if (!read.ok()) return R::Fail(read.error);
  const Skeleton& s = *read.value;
  const double scale = s.metres_per_unit / kCmuMetresPerUnit;

  // "hip" is the root's name in the asfnames convention (tools/mocap/FORMATS.md).
  std::string out = "HIERARCHY\nROOT hip\n{\n  OFFSET 0.000000 0.000000 0.000000\n"
                    "  CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n";
  std::vector<int> order;
  for (std::size_t b = 0; b < s.bones.size(); ++b)
    if (s.bones[b].parent == -1) WriteJoint(s, static_cast<int>(b), scale, 1, &order, &out);
  out += "}\nMOTION\nFrames: " + std::to_string(range.count()) + "\nFrame Time: ";
  char frame_time[48];
  std::snprintf(frame_time, sizeof frame_time, "%.12g", 1.0 / fps);
  out += std::string(frame_time) + "\n";

  double angle = s.angle;
  std::vector<std::vector<double>> values(s.bones.size());
  std::vector<double> root_values;
  int frame = -1, written = 0;
  auto emit = [&]() {
    Eigen::Vector3d t = s.root_position;
    Eigen::Matrix3d root_rot = Eigen::Matrix3d::Identity();
    for (std::size_t i = 0; i < s.root_order.size() && i < root_values.size(); ++i) {
      const int d = s.root_order[i];
      if (d >= 3)
        t[d - 3] += root_values[i];
      else
        root_rot = AboutAxis(d, root_values[i] * angle) * root_rot;
    }
    root_rot = s.root_c * root_rot * s.root_c.transpose();
    std::string row = Vec(t * scale);
    row += ' ';
    row += ZyxDegrees(root_rot);
    for (int b : order) {
      const Bone& bone = s.bones[static_cast<std::size_t>(b)];
      Eigen::Matrix3d motion = Eigen::Matrix3d::Identity();
      const std::vector<double>& v = values[static_cast<std::size_t>(b)];
      for (std::size_t i = 0; i < bone.dofs.size() && i < v.size(); ++i)
        motion = AboutAxis(bone.dofs[i], v[i] * angle) * motion;
      // Global R = R_parent C M C^-1, so the joint's own rotation is C M C^-1.
      row += ' ';
      row += ZyxDegrees(bone.c * motion * bone.c.transpose());
    }
    out += row;
    out += '\n';
    ++written;
  };
  LineCursor lines(amc_text);
  std::string_view line;
  while (lines.Next(&line)) {
    line = Trim(line);
    if (line.empty() || line[0] == '#') continue;
    if (line[0] == ':') {
      if (EqualsNoCase(line, ":RADIANS")) angle = 1.0;
      if (EqualsNoCase(line, ":DEGREES")) angle = kPi / 180;
      continue;
    }
    int number = 0;
    if (ParseInt(line, &number)) {
      if (frame >= range.first && frame <= range.last) emit();
      if (++frame > range.last) break;
      for (auto& v : values) v.clear();
      root_values.clear();
      continue;
    }
    if (frame < range.first) continue;
    std::string_view rest = line, segment, t;
    NextToken(&rest, &segment);
    const int b = EqualsNoCase(segment, "root") ? -1 : FindBone(s, segment);
    if (b == -1 && !EqualsNoCase(segment, "root"))
      return R::Fail(amc_name + ":" + std::to_string(lines.line_number()) + ": unknown segment '" +
                     std::string(segment) + "'");
    std::vector<double>& v = b < 0 ? root_values : values[static_cast<std::size_t>(b)];
    while (NextToken(&rest, &t)) {
      double x = 0;
      if (!ParseDouble(t, &x))
        return R::Fail(amc_name + ":" + std::to_string(lines.line_number()) + ": bad number '" +
                       std::string(t) + "'");
      v.push_back(x);
    }
  }
  if (frame >= range.first && frame <= range.last) emit();
  if (written != range.count())
    return R::Fail(amc_name + ":0: the file has " + std::to_string(frame + 1) +
                   " frames, the cut needs " + std::to_string(range.last + 1));
  return R::Ok(std::move(out));
}

}  // namespace sketchmo::exporter
