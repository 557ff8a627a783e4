// SPDX-License-Identifier: MIT
#include "tools/export/clip_export.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "formats/file_io/file_io.h"
#include "tools/mocap/text.h"

namespace sketchmo::exporter {
namespace {

namespace fs = std::filesystem;
using mocap::detail::EqualsNoCase;
using mocap::detail::Trim;

// CMU's BVH unit (0.0254 / 0.45 m), the unit of the MotionBuilder convention the stick uses.
constexpr double kMetresPerUnit = 0.0254 / 0.45;

// The stick's joints in the MotionBuilder convention's names (tools/mocap/FORMATS.md).
constexpr std::array<const char*, kJointCount> kStickNames = {
    "Hips",         "Spine1",    "Neck1",   "Head",     "LeftForeArm", "LeftHand",
    "RightForeArm", "RightHand", "LeftLeg", "LeftFoot", "RightLeg",    "RightFoot"};

std::string Num(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.6f", v);
  return buf;
}

// Enough digits that 1 / Frame Time gives the rate back to 1e-9.
std::string FrameTime(double fps) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.12g", 1.0 / fps);
  return buf;
}

// a - b in BVH units.
Point3 Delta(const Point3& a, const Point3& b) {
  return {(a.x - b.x) / kMetresPerUnit, (a.y - b.y) / kMetresPerUnit,
          (a.z - b.z) / kMetresPerUnit};
}

bool HasChild(int j) {
  for (int c = 0; c < kJointCount; ++c)
    if (kParent[c] == j) return true;
  return false;
}

void WriteStickJoint(int j, const Pose3D& rest, int depth, std::string* out) {
  const std::string pad(static_cast<std::size_t>(depth) * 2, ' ');
  const Point3 offset = kParent[j] < 0 ? Point3{} : Delta(rest[j], rest[kParent[j]]);
  *out += pad + (kParent[j] < 0 ? "ROOT " : "JOINT ") + kStickNames[j] + "\n" + pad + "{\n";
  *out += pad + "  OFFSET " + Num(offset.x) + " " + Num(offset.y) + " " + Num(offset.z) + "\n";
  *out += pad + "  CHANNELS 3 Xposition Yposition Zposition\n";
  if (HasChild(j)) {
    for (int c = 0; c < kJointCount; ++c)
      if (kParent[c] == j) WriteStickJoint(c, rest, depth + 1, out);
  } else {
    // A zero End Site: the importer's Head is the Head joint's End Site.
    *out += pad + "  End Site\n" + pad + "  {\n" + pad + "    OFFSET 0.000000 0.000000 0.000000\n" +
            pad + "  }\n";
  }
  *out += pad + "}\n";
}

// Joints in the order their channels appear: depth first, children in index order.
void ChannelOrder(int j, std::vector<int>* order) {
  order->push_back(j);
  for (int c = 0; c < kJointCount; ++c)
    if (kParent[c] == j) ChannelOrder(c, order);
}

}  // namespace

Result<FrameRange> FramesOfSpan(const Span& span, double fps, int count) {
  if (count <= 0 || !(fps > 0)) return Result<FrameRange>::Fail("the motion has no frames");
  if (!std::isfinite(span.from_s) || !std::isfinite(span.to_s) || span.to_s < span.from_s)
    return Result<FrameRange>::Fail("the span must be two finite times, from <= to");
  const double first = std::round(span.from_s * fps), last = std::round(span.to_s * fps);
  if (last < 0 || first > count - 1)
    return Result<FrameRange>::Fail("the span " + Num(span.from_s) + " s to " + Num(span.to_s) +
                                    " s lies outside the motion (0 s to " +
                                    Num((count - 1) / fps) + " s)");
  FrameRange r;
  r.first = static_cast<int>(std::max(0.0, first));
  r.last = static_cast<int>(std::min<double>(count - 1, last));
  return Result<FrameRange>::Ok(r);
}

Result<std::string> CutBvhText(std::string_view text, const std::string& name,
                               int reference_frames, const FrameRange& range) {
  mocap::detail::LineCursor cursor(text);
  std::string header;
  std::string_view line;
  bool motion = false;
  while (cursor.Next(&line)) {
    if (EqualsNoCase(Trim(line), "MOTION")) {
      motion = true;
      break;
    }
    header += std::string(line) + "\n";
  }
  if (!motion) return Result<std::string>::Fail(name + ":0: no MOTION section");
  std::string frame_time;
  bool frames_seen = false;
  while (cursor.Next(&line)) {
    const std::string_view t = Trim(line);
    if (t.empty()) continue;
    if (!frames_seen && t.substr(0, 7) == "Frames:") {
      frames_seen = true;
    } else if (frames_seen && t.substr(0, 11) == "Frame Time:") {
      frame_time = std::string(t);
      break;
    } else {
      return Result<std::string>::Fail(name + ":" + std::to_string(cursor.line_number()) +
                                       ": expected 'Frames:' then 'Frame Time:' after MOTION");
    }
  }
  if (frame_time.empty())
    return Result<std::string>::Fail(name + ":0: no 'Frame Time:' line after MOTION");
  const int wanted_last = reference_frames + range.last;
  std::string frames;
  int index = 0, written = 0;
  while (index <= wanted_last && cursor.Next(&line)) {
    if (Trim(line).empty()) continue;
    if (index < reference_frames || index >= reference_frames + range.first) {
      frames += std::string(Trim(line)) + "\n";
      ++written;
    }
    ++index;
  }
  if (index <= wanted_last)
    return Result<std::string>::Fail(name + ":0: the file has " + std::to_string(index) +
                                     " frames, the cut needs " + std::to_string(wanted_last + 1));
  return Result<std::string>::Ok(header + "MOTION\nFrames: " + std::to_string(written) + "\n" +
                                 frame_time + "\n" + frames);
}

std::string StickBvh(const std::vector<Pose3D>& frames, double fps) {
  const Pose3D rest = frames.empty() ? Pose3D{} : frames.front();
  std::string out = "HIERARCHY\n";
  WriteStickJoint(kPelvis, rest, 0, &out);
  std::vector<int> order;
  ChannelOrder(kPelvis, &order);
  out += "MOTION\nFrames: " + std::to_string(frames.size() + 1) + "\nFrame Time: " +
         FrameTime(fps) + "\n";
  // The reference frame: every channel 0, i.e. the rest pose (the first frame, pelvis at the
  // origin); readers of CMU's MotionBuilder conversions drop a file's frame 0.
  for (std::size_t i = 0; i < order.size() * 3; ++i) {
    if (i) out += ' ';
    out += '0';
  }
  out += '\n';
  for (const Pose3D& p : frames) {
    std::string row;
    for (int j : order) {
      // Root: its position. Others: the move of the joint from its rest offset to its parent.
      Point3 d = Delta(p[j], Point3{});
      if (kParent[j] >= 0) {
        const Point3 now = Delta(p[j], p[kParent[j]]), at_rest = Delta(rest[j], rest[kParent[j]]);
        d = {now.x - at_rest.x, now.y - at_rest.y, now.z - at_rest.z};
      }
      if (!row.empty()) row += ' ';
      row += Num(d.x) + " " + Num(d.y) + " " + Num(d.z);
    }
    out += row + "\n";
  }
  return out;
}

std::vector<Pose3D> PlaybackFrames(const Bundle& bundle, int motion, const FrameRange& range) {
  const BundleMotion& m = bundle.motions[static_cast<std::size_t>(motion)];
  std::vector<Pose3D> out;
  for (int f = range.first; f <= range.last; ++f) {
    const std::size_t base = (m.first_playback_frame + static_cast<std::size_t>(f)) * kJointCount * 3;
    Pose3D p;
    for (int j = 0; j < kJointCount; ++j)
      p[j] = {bundle.playback[base + j * 3], bundle.playback[base + j * 3 + 1],
              bundle.playback[base + j * 3 + 2]};
    out.push_back(p);
  }
  return out;
}

Result<std::string> FindSourceFile(const std::string& source_dir, const BundleMotion& motion) {
  const fs::path dir(source_dir);
  const std::string sub = motion.source_format == "amc" ? "amc" : "bvh";
  std::string tried;
  for (const fs::path& p : {dir / motion.source_file, dir / sub / motion.source_file}) {
    if (file_io::CheckRegularFile(p.string()).ok()) return Result<std::string>::Ok(p.string());
    if (!tried.empty()) tried += ", ";
    tried += p.string();
  }
  return Result<std::string>::Fail("motion " + motion.name + ": source file " +
                                   motion.source_file + " not found (looked for " + tried + ")");
}

Result<std::string> ReadMotionText(const std::string& path) {
  const Status regular = file_io::CheckRegularFile(path);
  if (!regular.ok()) return Result<std::string>::Fail(regular.error);
  std::string text;
  mocap::ImportError error;
  if (!mocap::detail::ReadWholeFile(path, mocap::ImportLimits{}, &text, &error))
    return Result<std::string>::Fail(error.ToString());
  return Result<std::string>::Ok(std::move(text));
}

Result<Found> FoundInAnswer(const nlohmann::json& answer, int rank) {
  if (!answer.is_object()) return Result<Found>::Fail("an answer must be a JSON object");
  if (answer.contains("ok") && answer["ok"] == false)
    return Result<Found>::Fail("the query was refused: " +
                               answer.value("error", std::string("no reason given")));
  const std::size_t i = static_cast<std::size_t>(rank - 1);
  Found found;
  if (answer.contains("motions") && answer["motions"].is_array() && !answer["motions"].empty()) {
    const nlohmann::json& list = answer["motions"];
    if (rank < 1 || i >= list.size())
      return Result<Found>::Fail("rank " + std::to_string(rank) + ": the answer lists " +
                                 std::to_string(list.size()) + " motions");
    const nlohmann::json& m = list[i];
    if (!m.is_object() || !m.contains("motion") || !m["motion"].is_string() ||
        !m.contains("times_s") || !m["times_s"].is_array())
      return Result<Found>::Fail("motions entry " + std::to_string(rank) +
                                 " needs \"motion\" and \"times_s\"");
    found.motion = m["motion"].get<std::string>();
    for (const nlohmann::json& t : m["times_s"])
      if (t.is_number()) found.times_s.push_back(t.get<double>());
    if (found.times_s.empty())
      return Result<Found>::Fail("motions entry " + std::to_string(rank) + " has no time");
    return Result<Found>::Ok(found);
  }
  if (!answer.contains("candidates") || !answer["candidates"].is_array() ||
      answer["candidates"].empty() || !answer["candidates"][0].is_array())
    return Result<Found>::Fail("the answer has neither \"motions\" nor \"candidates\"");
  const nlohmann::json& list = answer["candidates"][0];
  if (rank < 1 || i >= list.size())
    return Result<Found>::Fail("rank " + std::to_string(rank) + ": the answer lists " +
                               std::to_string(list.size()) + " candidates");
  const nlohmann::json& c = list[i];
  if (!c.is_object() || !c.contains("motion") || !c["motion"].is_string() ||
      !c.contains("time_s") || !c["time_s"].is_number())
    return Result<Found>::Fail("candidate " + std::to_string(rank) +
                               " needs \"motion\" and \"time_s\"");
  found.motion = c["motion"].get<std::string>();
  found.times_s.push_back(c["time_s"].get<double>());
  return Result<Found>::Ok(found);
}

}  // namespace sketchmo::exporter
