// SPDX-License-Identifier: MIT
#include "tools/export/amc_to_bvh.h"

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "tools/mocap/asf.h"
#include "tools/mocap/text.h"

namespace sketchmo::exporter {
namespace {

using mocap::detail::EqualsNoCase;
using mocap::detail::LineCursor;
using mocap::detail::NextToken;
using mocap::detail::ParseDouble;
using mocap::detail::ParseInt;
using mocap::detail::Trim;

constexpr double kPi = 3.14159265358979323846;
// The asfnames convention's unit (CMU's `length 0.45`): lengths are rescaled to it.
constexpr double kCmuMetresPerUnit = 0.0254 / 0.45;

using mocap::AsfBone;
using mocap::AsfSkeleton;

Eigen::Matrix3d AboutAxis(int axis, double radians) {
  return Eigen::AngleAxisd(radians, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
}

// The importer's skeleton, refused where a plain BVH joint cannot express it.
Result<AsfSkeleton> ReadAsf(std::string_view text, const std::string& name) {
  AsfSkeleton s;
  mocap::ImportError error;
  if (!mocap::ParseAsf(name, text, mocap::ImportLimits{}, &s, &error))
    return Result<AsfSkeleton>::Fail(error.ToString());
  for (const AsfBone& bone : s.bones)
    for (int d : bone.dofs)
      // CMU's bones only rotate; a translating bone has no plain BVH joint equivalent here.
      if (d >= 3)
        return Result<AsfSkeleton>::Fail(name + ":" + std::to_string(bone.line) + ": bone '" +
                                         bone.name + "' translates: not exported");
  return Result<AsfSkeleton>::Ok(std::move(s));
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

Eigen::Vector3d BoneVector(const AsfBone& bone) { return bone.direction * bone.length; }

void WriteJoint(const AsfSkeleton& s, int b, double scale, int depth, std::vector<int>* order,
                std::string* out) {
  const std::string pad(static_cast<std::size_t>(depth) * 2, ' ');
  const AsfBone& bone = s.bones[static_cast<std::size_t>(b)];
  // A joint sits at its bone's start, the end of its parent bone (the root has no length).
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  if (bone.parent >= 0)
    offset = BoneVector(s.bones[static_cast<std::size_t>(bone.parent)]) * scale;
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
    *out += pad + "  End Site\n" + pad + "  {\n" + pad + "    OFFSET " + Vec(BoneVector(bone) * scale) +
            "\n" + pad + "  }\n";
  *out += pad + "}\n";
}

}  // namespace

Result<std::string> FindAsfFor(const std::string& amc_path) {
  return mocap::FindAsfForAmc(amc_path);
}

Result<std::string> AmcToBvh(std::string_view asf_text, const std::string& asf_name,
                             std::string_view amc_text, const std::string& amc_name,
                             const FrameRange& range, double fps) {
  using R = Result<std::string>;
  Result<AsfSkeleton> read = ReadAsf(asf_text, asf_name);
  if (!read.ok()) return R::Fail(read.error);
  const AsfSkeleton& s = *read.value;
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

  double angle = s.angle_scale;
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
      const AsfBone& bone = s.bones[static_cast<std::size_t>(b)];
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
    const int b = EqualsNoCase(segment, "root") ? -1 : mocap::FindAsfBone(s, segment);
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
