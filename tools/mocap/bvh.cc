// SPDX-License-Identifier: MIT
// BVH reading, naming-convention detection and forward kinematics. See FORMATS.md.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <numbers>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/skeleton/skeleton.h"
#include "tools/mocap/importers.h"
#include "tools/mocap/rotation.h"
#include "tools/mocap/text.h"

namespace sketchmo::mocap::detail {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;
// CMU's ASF length unit (0.45 of an inch per unit, as CMU's FAQ defines it), in metres.
constexpr double kCmuUnit = AsfMetresPerUnit(0.45);

// Where one of the 12 joints is in a BVH hierarchy: a joint's origin, or the End Site that
// closes that joint's chain.
struct BvhJointRef {
  Joint joint;
  std::string_view name;
  bool end_site = false;
  // A point fixed in the joint's local frame, in file units: a stand-in for an End Site that a
  // convention lacks (Daz's head) or a shift to CMU's landmark (Daz's hip). See FORMATS.md.
  std::array<double, 3> local_offset = {0, 0, 0};
};

// One naming convention: the joints it maps, its unit and whether its frame 0 is an added
// reference pose. The rationale for every row is in FORMATS.md.
struct BvhConvention {
  std::string_view format;
  double metres_per_unit;
  bool drops_first_frame;
  std::array<BvhJointRef, kJointCount> joints;
};

constexpr std::array<BvhConvention, 4> kConventions = {{
    {"bvh-motionbuilder",
     kCmuUnit,
     true,
     {{{kPelvis, "Hips"},
       {kSpine, "Spine1"},
       {kNeck, "Neck1"},
       {kHead, "Head", true},
       {kLElbow, "LeftForeArm"},
       {kLHand, "LeftHand"},
       {kRElbow, "RightForeArm"},
       {kRHand, "RightHand"},
       {kLKnee, "LeftLeg"},
       {kLFoot, "LeftFoot"},
       {kRKnee, "RightLeg"},
       {kRFoot, "RightFoot"}}}},
    {"bvh-3dsmax",
     kCmuUnit,
     false,
     {{{kPelvis, "Hips"},
       {kSpine, "Chest2"},
       {kNeck, "Neck"},
       {kHead, "Head", true},
       {kLElbow, "LeftElbow"},
       {kLHand, "LeftWrist"},
       {kRElbow, "RightElbow"},
       {kRHand, "RightWrist"},
       {kLKnee, "LeftKnee"},
       {kLFoot, "LeftAnkle"},
       {kRKnee, "RightKnee"},
       {kRFoot, "RightAnkle"}}}},
    {"bvh-daz",
     0.0105,
     true,
     {{{kPelvis, "hip", false, {0, 10.4, 0}},
       {kSpine, "chest"},
       {kNeck, "neck"},
       {kHead, "head", false, {0, 11.0, 0}},
       {kLElbow, "lForeArm"},
       {kLHand, "lHand"},
       {kRElbow, "rForeArm"},
       {kRHand, "rHand"},
       {kLKnee, "lShin"},
       {kLFoot, "lFoot"},
       {kRKnee, "rShin"},
       {kRFoot, "rFoot"}}}},
    {"bvh-asfnames",
     kCmuUnit,
     false,
     {{{kPelvis, "hip"},
       {kSpine, "thorax"},
       {kNeck, "upperneck"},
       {kHead, "head", true},
       {kLElbow, "lradius"},
       {kLHand, "lwrist"},
       {kRElbow, "rradius"},
       {kRHand, "rwrist"},
       {kLKnee, "ltibia"},
       {kLFoot, "lfoot"},
       {kRKnee, "rtibia"},
       {kRFoot, "rfoot"}}}},
}};

enum Channel : int { kXpos = 0, kYpos, kZpos, kXrot, kYrot, kZrot };

struct BvhJoint {
  std::string name;
  int parent = -1;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  std::vector<int> channels;
  int first_channel = 0;
  bool has_end = false;
  Eigen::Vector3d end_offset = Eigen::Vector3d::Zero();
};

// Tokens across lines, remembering the line of the last token.
class TokenStream {
 public:
  explicit TokenStream(std::string_view text) : lines_(text) {}
  bool Next(std::string_view* token) {
    while (!NextToken(&rest_, token)) {
      if (!lines_.Next(&rest_)) return false;
      line_ = lines_.line_number();
    }
    return true;
  }
  int line() const { return line_; }
  // The cursor after the current line, for line-based reading of the motion block.
  LineCursor* lines() { return &lines_; }
  std::string_view rest_of_line() const { return rest_; }

 private:
  LineCursor lines_;
  std::string_view rest_;
  int line_ = 0;
};

class BvhParser {
 public:
  BvhParser(const std::string& path, std::string_view text, const ImportLimits& limits,
            ImportError* error)
      : path_(path), tokens_(text), limits_(limits), error_(error) {}

  // The hierarchy, read without recursion: `open` holds the joints whose closing brace is still
  // to come, so a deeply nested file costs heap, bounded by limits.max_depth, never stack.
  bool ParseHierarchy(std::vector<BvhJoint>* joints, int* channel_count, int* root_line) {
    std::string_view t;
    if (!tokens_.Next(&t) || t != "HIERARCHY") return Fail("expected HIERARCHY");
    if (!tokens_.Next(&t) || t != "ROOT") return Fail("expected ROOT");
    *root_line = tokens_.line();
    joints_ = joints;
    std::vector<int> open;
    if (!OpenJoint(-1, &open)) return false;
    while (!open.empty()) {
      const int self = open.back();
      if (!tokens_.Next(&t))
        return Fail("file ends inside joint '" + Shown((*joints_)[self].name) + "'");
      if (t == "}") {
        open.pop_back();
      } else if (t == "JOINT") {
        if (static_cast<int>(open.size()) >= limits_.max_depth)
          return Fail("hierarchy deeper than the limit of " + std::to_string(limits_.max_depth) +
                      " joints (--max-depth)");
        if (!OpenJoint(self, &open)) return false;
      } else if (t == "End") {
        Eigen::Vector3d end;
        if (!Expect("Site") || !Expect("{") || !Expect("OFFSET") || !ReadVector(&end) ||
            !Expect("}"))
          return false;
        (*joints_)[self].has_end = true;
        (*joints_)[self].end_offset = end;
      } else {
        return Fail("unexpected '" + Shown(t) + "' in joint '" + Shown((*joints_)[self].name) +
                    "'");
      }
    }
    if (channels_ == 0) return FailAt(*root_line, "the hierarchy has no channels");
    *channel_count = channels_;
    return true;
  }

  bool ParseMotionHeader(int channel_count, int* frames, double* frame_time) {
    std::string_view t;
    if (!tokens_.Next(&t) || t != "MOTION") return Fail("expected MOTION after the hierarchy");
    if (!tokens_.Next(&t) || t != "Frames:") return Fail("expected 'Frames:'");
    if (!tokens_.Next(&t) || !ParseInt(t, frames) || *frames < 0)
      return Fail("bad frame count '" + Shown(t) + "'");
    const int frames_line = tokens_.line();
    std::string_view t2;
    if (!tokens_.Next(&t) || !tokens_.Next(&t2) || t != "Frame" || t2 != "Time:")
      return Fail("expected 'Frame Time:'");
    if (!tokens_.Next(&t) || !ParseDouble(t, frame_time))
      return Fail("bad frame time '" + Shown(t) + "'");
    if (!(*frame_time >= kMinFrameTime && *frame_time <= kMaxFrameTime))
      return Fail("frame time " + Shown(t) + " s is outside the accepted 0.0001 to 1 s");
    std::string_view extra = tokens_.rest_of_line();
    if (NextToken(&extra, &t)) return Fail("unexpected '" + Shown(t) + "' after frame time");
    // Each frame line holds channel_count numbers, each at least one digit and one separator:
    // a claim the rest of the file cannot hold is refused before anything is allocated for it.
    const std::uint64_t need =
        static_cast<std::uint64_t>(*frames) * 2u * static_cast<std::uint64_t>(channel_count);
    const std::uint64_t have = tokens_.lines()->remaining();
    if (*frames > 0 && need > have + 1)
      return FailAt(frames_line, "the header claims " + std::to_string(*frames) + " frames of " +
                                     std::to_string(channel_count) +
                                     " values, which need at least " + std::to_string(need - 1) +
                                     " bytes; the file has " + std::to_string(have) +
                                     " after the header");
    if (*frames > limits_.max_frames)
      return FailAt(frames_line, "the header claims " + std::to_string(*frames) +
                                     " frames, over the limit of " +
                                     std::to_string(limits_.max_frames) + " (--max-frames)");
    return true;
  }

  LineCursor* lines() { return tokens_.lines(); }

 private:
  bool Fail(const std::string& what) { return FailAt(tokens_.line(), what); }
  bool FailAt(int line, const std::string& what) {
    *error_ = {path_, line, what};
    return false;
  }
  bool Expect(std::string_view want) {
    std::string_view t;
    if (!tokens_.Next(&t)) return Fail("file ends where '" + std::string(want) + "' was expected");
    if (t != want) return Fail("expected '" + std::string(want) + "', found '" + Shown(t) + "'");
    return true;
  }
  bool ReadVector(Eigen::Vector3d* v) {
    for (int i = 0; i < 3; ++i) {
      std::string_view t;
      if (!tokens_.Next(&t)) return Fail("file ends inside OFFSET");
      if (!ParseDouble(t, &(*v)[i])) return Fail("bad number '" + Shown(t) + "'");
      if (!InValueRange((*v)[i]))
        return Fail("offset " + Shown(t) + " is out of range (|v| <= 1e6)");
    }
    return true;
  }

  // After "ROOT"/"JOINT": name { OFFSET x y z CHANNELS n ... ; its children and closing brace
  // are read by ParseHierarchy.
  bool OpenJoint(int parent, std::vector<int>* open) {
    std::string_view t;
    if (!tokens_.Next(&t)) return Fail("joint name missing");
    if (static_cast<int>(joints_->size()) >= limits_.max_joints)
      return Fail("more joints than the limit of " + std::to_string(limits_.max_joints) +
                  " (--max-joints)");
    BvhJoint joint;
    joint.name = std::string(t);
    joint.parent = parent;
    const int self = static_cast<int>(joints_->size());
    if (!names_.emplace(joint.name, self).second)
      return Fail("joint '" + Shown(joint.name) + "' defined twice");
    if (!Expect("{") || !Expect("OFFSET") || !ReadVector(&joint.offset) || !Expect("CHANNELS"))
      return false;
    int n = 0;
    if (!tokens_.Next(&t) || !ParseInt(t, &n) || n < 0 || n > 6)
      return Fail("bad channel count '" + Shown(t) + "' (0 to 6)");
    if (channels_ + n > limits_.max_channels)
      return Fail("more channels than the limit of " + std::to_string(limits_.max_channels) +
                  " (--max-channels)");
    for (int i = 0; i < n; ++i) {
      static constexpr std::array<std::string_view, 6> kNames = {
          "Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation"};
      if (!tokens_.Next(&t)) return Fail("file ends inside CHANNELS");
      int c = -1;
      for (int k = 0; k < 6; ++k)
        if (t == kNames[k]) c = k;
      if (c < 0) return Fail("unknown channel '" + Shown(t) + "'");
      joint.channels.push_back(c);
    }
    joint.first_channel = channels_;
    channels_ += n;
    joints_->push_back(std::move(joint));
    open->push_back(self);
    return true;
  }

  const std::string& path_;
  TokenStream tokens_;
  const ImportLimits& limits_;
  ImportError* error_;
  std::vector<BvhJoint>* joints_ = nullptr;
  std::unordered_map<std::string, int> names_;
  int channels_ = 0;
};

int FindJoint(const std::vector<BvhJoint>& joints, std::string_view name) {
  for (size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == name) return static_cast<int>(i);
  return -1;
}

}  // namespace

bool ImportBvh(const std::string& path, std::string_view text, const ImportOptions& options,
               RawMotion* out, ImportError* error) {
  BvhParser parser(path, text, options.limits, error);
  std::vector<BvhJoint> joints;
  int channel_count = 0, root_line = 0;
  if (!parser.ParseHierarchy(&joints, &channel_count, &root_line)) return false;

  // The first convention whose 12 names are all present wins; report the nearest otherwise.
  const BvhConvention* conv = nullptr;
  std::array<int, kJointCount> index{};
  int best_found = -1;
  std::string best_missing, best_format;
  for (const BvhConvention& c : kConventions) {
    int found = 0;
    std::string missing;
    for (const BvhJointRef& ref : c.joints) {
      const int j = FindJoint(joints, ref.name);
      index[ref.joint] = j;
      if (j >= 0 && (!ref.end_site || joints[j].has_end))
        ++found;
      else if (missing.empty())
        missing = std::string(ref.name) + (ref.end_site ? " End Site" : "");
    }
    if (found == kJointCount) {
      conv = &c;
      break;
    }
    if (found > best_found) {
      best_found = found;
      best_missing = missing;
      best_format = std::string(c.format);
    }
  }
  if (!conv) {
    *error = {path, root_line,
              "joint names match no known BVH convention (nearest " + best_format + ", lacks " +
                  best_missing + ")"};
    return false;
  }

  int n_frames = 0;
  double frame_time = 0;
  if (!parser.ParseMotionHeader(channel_count, &n_frames, &frame_time)) return false;

  const size_t nj = joints.size();
  std::vector<double> values(static_cast<size_t>(channel_count));
  std::vector<Eigen::Matrix3d> rot(nj);
  std::vector<Eigen::Vector3d> pos(nj);
  const int drop = conv->drops_first_frame && !options.keep_tpose_frame ? 1 : 0;

  out->format = std::string(conv->format);
  out->file_fps = 1.0 / frame_time;
  out->source_frame_offset = drop;
  out->frames.clear();
  out->bad_frame.clear();
  out->frames.reserve(n_frames > drop ? n_frames - drop : 0);
  out->bad_frame.reserve(out->frames.capacity());

  LineCursor* lines = parser.lines();
  std::string_view line;
  int frame = 0;
  while (lines->Next(&line)) {
    size_t got = 0;
    std::string_view tok;
    while (NextToken(&line, &tok)) {
      if (got < values.size()) {
        if (!ParseDouble(tok, &values[got])) {
          *error = {path, lines->line_number(), "bad number '" + Shown(tok) + "'"};
          return false;
        }
        if (!InValueRange(values[got])) {
          *error = {path, lines->line_number(),
                    "value " + Shown(tok) + " is out of range (|v| <= 1e6)"};
          return false;
        }
      }
      ++got;
    }
    if (got == 0) continue;  // blank lines, including trailing ones
    if (got != values.size()) {
      *error = {path, lines->line_number(),
                "frame " + std::to_string(frame) + " has " + std::to_string(got) +
                    " values, the hierarchy has " + std::to_string(values.size()) + " channels"};
      return false;
    }
    if (frame >= n_frames) {
      *error = {path, lines->line_number(),
                "more frames than the header's Frames: " + std::to_string(n_frames)};
      return false;
    }
    ++frame;
    if (frame <= drop) continue;
    bool root_at_origin = true;
    for (size_t j = 0; j < nj; ++j) {
      const BvhJoint& joint = joints[j];
      Eigen::Vector3d t = joint.offset;
      Eigen::Matrix3d local = Eigen::Matrix3d::Identity();
      bool has_translation = false;
      for (size_t k = 0; k < joint.channels.size(); ++k) {
        const double v = values[joint.first_channel + k];
        const int c = joint.channels[k];
        if (c <= kZpos) {
          t[c] += v;
          has_translation = true;
          if (v != 0.0) root_at_origin = root_at_origin && joint.parent >= 0;
        } else {
          local = local * AxisRotation(c - kXrot, v * kDegree);
        }
      }
      if (joint.parent < 0) {
        if (!has_translation) root_at_origin = false;
        rot[j] = local;
        pos[j] = t;
      } else {
        rot[j] = rot[joint.parent] * local;
        pos[j] = pos[joint.parent] + rot[joint.parent] * t;
      }
    }
    Pose3D pose;
    for (const BvhJointRef& ref : conv->joints) {
      const int j = index[ref.joint];
      const Eigen::Vector3d local =
          ref.end_site
              ? joints[j].end_offset
              : Eigen::Vector3d(ref.local_offset[0], ref.local_offset[1], ref.local_offset[2]);
      const Eigen::Vector3d p = pos[j] + rot[j] * local;
      StorePoint(p, conv->metres_per_unit, &pose[ref.joint]);
    }
    if (!CheckPose(path, lines->line_number(), frame - 1, pose, error)) return false;
    out->frames.push_back(pose);
    out->bad_frame.push_back(root_at_origin);
  }
  if (frame != n_frames) {
    *error = {path, lines->line_number(),
              "truncated: the header says " + std::to_string(n_frames) + " frames, the file has " +
                  std::to_string(frame)};
    return false;
  }
  if (out->frames.empty()) {
    *error = {path, 0, "no frames"};
    return false;
  }
  return true;
}

}  // namespace sketchmo::mocap::detail
