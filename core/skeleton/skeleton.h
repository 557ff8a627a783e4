// SPDX-License-Identifier: MIT
// The 12-joint skeleton of docs/METHOD.md §1 as compile-time tables: joints, the tree, the 11 bones,
// the 26 directed lines, and the left/right mirror map. Everything else indexes these tables.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

namespace sketchmo {

inline constexpr int kJointCount = 12;
inline constexpr int kBoneCount = 11;
inline constexpr int kLineCount = 26;

// Joint indices, in the documented order (the descriptor's dimension order follows it).
enum Joint : std::uint8_t {
  kPelvis = 0,
  kSpine,
  kNeck,
  kHead,
  kLElbow,
  kLHand,
  kRElbow,
  kRHand,
  kLKnee,
  kLFoot,
  kRKnee,
  kRFoot,
};

inline constexpr std::array<std::string_view, kJointCount> kJointNames = {
    "Pelvis", "Spine", "Neck",  "Head",  "LElbow", "LHand",
    "RElbow", "RHand", "LKnee", "LFoot", "RKnee",  "RFoot"};

// Parent of each joint in the tree rooted at the pelvis (-1 for the root). Arms hang from the
// neck and legs from the pelvis: there are no shoulder or hip joints.
inline constexpr std::array<int, kJointCount> kParent = {-1,     kPelvis, kSpine, kNeck,
                                                         kNeck,  kLElbow, kNeck,  kRElbow,
                                                         kPelvis, kLKnee, kPelvis, kRKnee};

// A directed segment between two joints.
struct JointPair {
  std::uint8_t from;
  std::uint8_t to;
};

// Bones, parent -> child, in docs/METHOD.md's order.
inline constexpr std::array<JointPair, kBoneCount> kBones = {{{kPelvis, kSpine},
                                                              {kSpine, kNeck},
                                                              {kNeck, kHead},
                                                              {kNeck, kLElbow},
                                                              {kLElbow, kLHand},
                                                              {kNeck, kRElbow},
                                                              {kRElbow, kRHand},
                                                              {kPelvis, kLKnee},
                                                              {kLKnee, kLFoot},
                                                              {kPelvis, kRKnee},
                                                              {kRKnee, kRFoot}}};

inline constexpr std::array<std::uint8_t, 5> kEndSites = {kHead, kLHand, kRHand, kLFoot, kRFoot};

// The 26 directed lines: 11 bones, then 5 end site -> grandparent, then the 10 pairs of end
// sites directed from the earlier to the later in kEndSites order.
inline constexpr std::array<JointPair, kLineCount> kLines = {{
    // bones
    {kPelvis, kSpine},
    {kSpine, kNeck},
    {kNeck, kHead},
    {kNeck, kLElbow},
    {kLElbow, kLHand},
    {kNeck, kRElbow},
    {kRElbow, kRHand},
    {kPelvis, kLKnee},
    {kLKnee, kLFoot},
    {kPelvis, kRKnee},
    {kRKnee, kRFoot},
    // end site -> the joint two steps up
    {kHead, kSpine},
    {kLHand, kNeck},
    {kRHand, kNeck},
    {kLFoot, kPelvis},
    {kRFoot, kPelvis},
    // end site pairs
    {kHead, kLHand},
    {kHead, kRHand},
    {kHead, kLFoot},
    {kHead, kRFoot},
    {kLHand, kRHand},
    {kLHand, kLFoot},
    {kLHand, kRFoot},
    {kRHand, kLFoot},
    {kRHand, kRFoot},
    {kLFoot, kRFoot},
}};

// The joint that a left/right mirror puts in place of each joint.
inline constexpr std::array<std::uint8_t, kJointCount> kMirrorJoint = {
    kPelvis, kSpine, kNeck, kHead, kRElbow, kRHand, kLElbow, kLHand, kRKnee, kRFoot, kLKnee, kLFoot};

// Index of the line (a, b) or (b, a) in kLines; -1 when there is none. `reversed` is set when
// the table holds it as (b, a).
constexpr int FindLine(int a, int b, bool* reversed = nullptr) {
  for (int i = 0; i < kLineCount; ++i) {
    if (kLines[i].from == a && kLines[i].to == b) {
      if (reversed) *reversed = false;
      return i;
    }
    if (kLines[i].from == b && kLines[i].to == a) {
      if (reversed) *reversed = true;
      return i;
    }
  }
  return -1;
}

// Compile-time checks that the tables agree with each other.
namespace skeleton_checks {
constexpr bool BonesMatchParents() {
  for (const JointPair& b : kBones) {
    if (kParent[b.to] != b.from) return false;
  }
  return true;
}
constexpr bool LinesAreDistinct() {
  for (int i = 0; i < kLineCount; ++i) {
    for (int j = i + 1; j < kLineCount; ++j) {
      const JointPair a = kLines[i], b = kLines[j];
      if ((a.from == b.from && a.to == b.to) || (a.from == b.to && a.to == b.from)) return false;
    }
  }
  return true;
}
constexpr bool MirrorIsInvolution() {
  for (int j = 0; j < kJointCount; ++j) {
    if (kMirrorJoint[kMirrorJoint[j]] != j) return false;
  }
  return true;
}
constexpr bool MirrorMapsLinesToLines() {
  for (const JointPair& l : kLines) {
    if (FindLine(kMirrorJoint[l.from], kMirrorJoint[l.to]) < 0) return false;
  }
  return true;
}
static_assert(BonesMatchParents());
static_assert(LinesAreDistinct());
static_assert(MirrorIsInvolution());
static_assert(MirrorMapsLinesToLines());
}  // namespace skeleton_checks

}  // namespace sketchmo
