// SPDX-License-Identifier: MIT
#include "core/descriptor/descriptor.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "tests/support/alloc_counter.h"

namespace sketchmo {
namespace {

constexpr double kPi = std::numbers::pi;

int Dist(int a, int b) { return kDistanceOffset + JointPairIndex(a, b); }
int DirX(int a, int b) { return kDirectionOffset + 2 * JointPairIndex(a, b); }
int JointLine(int joint, int line) {
  for (int i = 0; i < kJointLineCount; ++i)
    if (JointLineTable()[i].line == line && JointLineTable()[i].joint == joint) return i;
  return -1;
}
int Angle(int l1, int l2) {
  for (int i = 0; i < kLinePairCount; ++i) {
    const LinePair p = LinePairTable()[i];
    if ((p.first == l1 && p.second == l2) || (p.first == l2 && p.second == l1)) return i;
  }
  return -1;
}
int Line(int a, int b) { return FindLine(a, b); }

// Posture A, a "T" with straight legs apart (y up):
//   Pelvis (0,0) Spine (0,1) Neck (0,2) Head (0,3)
//   LElbow (1,2) LHand (2,2)   RElbow (-1,2) RHand (-2,2)
//   LKnee (1,-2) LFoot (1,-4)  RKnee (-1,-2) RFoot (-1,-4)
// H: Head to mid-feet (0,-4) = 7; unfolded = 1+1+1 + (sqrt5 + 2) = 7.236, half 3.618 < 7.
Posture2D PostureA() {
  Posture2D p;
  p[kPelvis] = {0, 0};
  p[kSpine] = {0, 1};
  p[kNeck] = {0, 2};
  p[kHead] = {0, 3};
  p[kLElbow] = {1, 2};
  p[kLHand] = {2, 2};
  p[kRElbow] = {-1, 2};
  p[kRHand] = {-2, 2};
  p[kLKnee] = {1, -2};
  p[kLFoot] = {1, -4};
  p[kRKnee] = {-1, -2};
  p[kRFoot] = {-1, -4};
  return p;
}

// Posture B, legs folded up and a collapsed left forearm:
//   Pelvis (0,0) Spine (0,1) Neck (0,2) Head (0,3)
//   LElbow = LHand = (1,3)     RElbow (-1,2) RHand (-2,2)
//   LKnee (1,1) RKnee (-1,1)   LFoot = RFoot = (0,2)
// Head to mid-feet = 1, but unfolded = 3 + (sqrt2 + sqrt2) = 5.828427, half = 2.914214 = H.
Posture2D PostureB() {
  Posture2D p;
  p[kPelvis] = {0, 0};
  p[kSpine] = {0, 1};
  p[kNeck] = {0, 2};
  p[kHead] = {0, 3};
  p[kLElbow] = {1, 3};
  p[kLHand] = {1, 3};
  p[kRElbow] = {-1, 2};
  p[kRHand] = {-2, 2};
  p[kLKnee] = {1, 1};
  p[kRKnee] = {-1, 1};
  p[kLFoot] = {0, 2};
  p[kRFoot] = {0, 2};
  return p;
}

Posture2D RandomPosture(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Posture2D p;
  for (Point2& q : p) q = {u(rng), u(rng)};
  return p;
}

TEST(DescriptorLayout, FamilyCountsAndUniqueNames) {
  EXPECT_EQ(kJointPairCount, 66);
  EXPECT_EQ(kJointLineCount, 260);
  EXPECT_EQ(kLinePairCount, 325);
  EXPECT_EQ(kFeatureCount, 717);
  EXPECT_EQ(kDimensionCount, 783);
  int dist = 0, dir = 0, jl = 0, ll = 0;
  std::set<std::string> names;
  for (int d = 0; d < kDimensionCount; ++d) {
    const std::string n = DimensionName(d);
    names.insert(n);
    if (n.rfind("jj_dist(", 0) == 0) ++dist;
    if (n.rfind("jj_dir_", 0) == 0) ++dir;
    if (n.rfind("jl_dist(", 0) == 0) ++jl;
    if (n.rfind("ll_angle(", 0) == 0) ++ll;
  }
  EXPECT_EQ(dist, 66);
  EXPECT_EQ(dir, 132);
  EXPECT_EQ(jl, 260);
  EXPECT_EQ(ll, 325);
  EXPECT_EQ(names.size(), 783u);
  EXPECT_EQ(DimensionName(0), "jj_dist(Pelvis,Spine)");
  EXPECT_EQ(DimensionName(kDirectionOffset + 1), "jj_dir_y(Pelvis,Spine)");
  EXPECT_EQ(DimensionName(kJointLineOffset), "jl_dist(Neck;Pelvis->Spine)");
  EXPECT_EQ(DimensionName(kAngleOffset), "ll_angle(Pelvis->Spine,Spine->Neck)");
  EXPECT_EQ(DimensionName(kDimensionCount - 1), "ll_angle(RHand->RFoot,LFoot->RFoot)");
}

TEST(DescriptorLayout, EveryJointLineEntryExcludesTheLinesOwnJoints) {
  for (const JointLineEntry& e : JointLineTable()) {
    EXPECT_NE(e.joint, kLines[e.line].from);
    EXPECT_NE(e.joint, kLines[e.line].to);
  }
}

TEST(DescriptorHandValues, PostureARaw) {
  RawDescriptor r;
  ASSERT_EQ(ComputeRawDescriptor(PostureA(), &r), DescriptorStatus::kOk);
  EXPECT_DOUBLE_EQ(r.body_height, 7.0);
  // jj_dist(Pelvis,Head) = 3/7; (LHand,RFoot): (2,2)-(-1,-4) = sqrt(45)/7 = 0.958315;
  // (LHand,RHand) = 4/7; (Head,LFoot) = sqrt(50)/7 = 1.0102 -> clamped to 1.
  EXPECT_NEAR(r.distance[JointPairIndex(kPelvis, kHead)], 3.0 / 7, 1e-12);
  EXPECT_NEAR(r.distance[JointPairIndex(kLHand, kRFoot)], std::sqrt(45.0) / 7, 1e-12);
  EXPECT_NEAR(r.distance[JointPairIndex(kLHand, kRHand)], 4.0 / 7, 1e-12);
  EXPECT_EQ(r.distance[JointPairIndex(kHead, kLFoot)], 1.0);
  // Directions: Pelvis -> Head = (0,1); LHand -> RFoot = (-3,-6)/sqrt45 = (-0.447214,-0.894427).
  EXPECT_NEAR(r.direction[JointPairIndex(kPelvis, kHead)].x, 0.0, 1e-12);
  EXPECT_NEAR(r.direction[JointPairIndex(kPelvis, kHead)].y, 1.0, 1e-12);
  EXPECT_NEAR(r.direction[JointPairIndex(kLHand, kRFoot)].x, -0.4472135955, 1e-9);
  EXPECT_NEAR(r.direction[JointPairIndex(kLHand, kRFoot)].y, -0.8944271910, 1e-9);
  // Joint-line: Head (0,3) from LElbow->LHand (y = 2) is 1 -> 1/7; LHand (2,2) from
  // Pelvis->Spine (x = 0) is 2 -> 2/7; Pelvis from LFoot->RFoot (y = -4) is 4 -> 4/7.
  EXPECT_NEAR(r.joint_line[JointLine(kHead, Line(kLElbow, kLHand))], 1.0 / 7, 1e-12);
  EXPECT_NEAR(r.joint_line[JointLine(kLHand, Line(kPelvis, kSpine))], 2.0 / 7, 1e-12);
  EXPECT_NEAR(r.joint_line[JointLine(kPelvis, Line(kLFoot, kRFoot))], 4.0 / 7, 1e-12);
  // Angles: (0,1) vs (1,0) = pi/2; Pelvis->Spine vs Head->Spine (0,-2) = pi;
  // Pelvis->LKnee (1,-2) vs LKnee->LFoot (0,-2) = atan(1/2) = 0.463648.
  EXPECT_NEAR(r.angle[Angle(Line(kPelvis, kSpine), Line(kNeck, kLElbow))], kPi / 2, 1e-12);
  EXPECT_NEAR(r.angle[Angle(Line(kPelvis, kSpine), Line(kHead, kSpine))], kPi, 1e-12);
  EXPECT_NEAR(r.angle[Angle(Line(kPelvis, kLKnee), Line(kLKnee, kLFoot))], std::atan(0.5), 1e-12);
}

TEST(DescriptorHandValues, PostureADiscretised) {
  Descriptor d;
  DescriptorParams params;  // 16 / 16 / 16
  ASSERT_EQ(ComputeDescriptor(PostureA(), params, &d), DescriptorStatus::kOk);
  // 3/7 * 16 = 6.86 -> bin 6 -> 7/16; 0.958315 * 16 = 15.33 -> bin 15 -> 1;
  // 4/7 * 16 = 9.14 -> bin 9 -> 10/16; clamped 1 -> last bin -> 1.
  EXPECT_FLOAT_EQ(d[Dist(kPelvis, kHead)], 7.0f / 16);
  EXPECT_FLOAT_EQ(d[Dist(kLHand, kRFoot)], 1.0f);
  EXPECT_FLOAT_EQ(d[Dist(kLHand, kRHand)], 10.0f / 16);
  EXPECT_FLOAT_EQ(d[Dist(kHead, kLFoot)], 1.0f);
  // Pelvis -> Head at pi/2 is sector 4 (of pi/8 each): centre (0,1) -> stored (0.5, 1).
  EXPECT_NEAR(d[DirX(kPelvis, kHead)], 0.5f, 1e-7);
  EXPECT_FLOAT_EQ(d[DirX(kPelvis, kHead) + 1], 1.0f);
  // LHand -> RFoot at atan2(-6,-3) = -2.03444 rad = -5.18 sectors -> sector -5, centre angle
  // -5pi/8: (cos, sin) = (-0.382683, -0.923880) -> stored (0.308658, 0.038060).
  EXPECT_NEAR(d[DirX(kLHand, kRFoot)], 0.308658, 1e-6);
  EXPECT_NEAR(d[DirX(kLHand, kRFoot) + 1], 0.038060, 1e-6);
  // 1/7*16 = 2.29 -> 3/16; 2/7*16 = 4.57 -> 5/16; 4/7*16 = 9.14 -> 10/16.
  EXPECT_FLOAT_EQ(d[kJointLineOffset + JointLine(kHead, Line(kLElbow, kLHand))], 3.0f / 16);
  EXPECT_FLOAT_EQ(d[kJointLineOffset + JointLine(kLHand, Line(kPelvis, kSpine))], 5.0f / 16);
  EXPECT_FLOAT_EQ(d[kJointLineOffset + JointLine(kPelvis, Line(kLFoot, kRFoot))], 10.0f / 16);
  // pi/2 / pi * 16 = 8 exactly: on the edge between bins 7 and 8, goes to bin 8 -> 9/16.
  // pi -> 1 -> last bin -> 1. atan(1/2)/pi * 16 = 2.36 -> bin 2 -> 3/16.
  EXPECT_FLOAT_EQ(d[kAngleOffset + Angle(Line(kPelvis, kSpine), Line(kNeck, kLElbow))], 9.0f / 16);
  EXPECT_FLOAT_EQ(d[kAngleOffset + Angle(Line(kPelvis, kSpine), Line(kHead, kSpine))], 1.0f);
  EXPECT_FLOAT_EQ(d[kAngleOffset + Angle(Line(kPelvis, kLKnee), Line(kLKnee, kLFoot))], 3.0f / 16);
}

TEST(DescriptorHandValues, PostureBRawUsesUnfoldedHeightAndDegenerateRules) {
  RawDescriptor r;
  ASSERT_EQ(ComputeRawDescriptor(PostureB(), &r), DescriptorStatus::kOk);
  const double h = 1.5 + std::sqrt(2.0);  // half of 3 + 2 sqrt2
  EXPECT_NEAR(r.body_height, h, 1e-12);
  EXPECT_NEAR(r.distance[JointPairIndex(kPelvis, kNeck)], 2 / h, 1e-12);  // 0.686292
  // Coincident LElbow/LHand and LFoot/RFoot: distance 0, direction (0,0).
  EXPECT_EQ(r.distance[JointPairIndex(kLElbow, kLHand)], 0.0);
  EXPECT_EQ(r.direction[JointPairIndex(kLElbow, kLHand)].x, 0.0);
  EXPECT_EQ(r.direction[JointPairIndex(kLElbow, kLHand)].y, 0.0);
  EXPECT_EQ(r.direction[JointPairIndex(kLFoot, kRFoot)].y, 0.0);
  // Zero-length line LElbow->LHand: Head's distance to it is its distance to (1,3), i.e. 1/H.
  EXPECT_NEAR(r.joint_line[JointLine(kHead, Line(kLElbow, kLHand))], 1 / h, 1e-12);
  // ... and its angle with any line is pi/2, as is LFoot->RFoot's.
  EXPECT_EQ(r.angle[Angle(Line(kLElbow, kLHand), Line(kPelvis, kSpine))], kPi / 2);
  EXPECT_EQ(r.angle[Angle(Line(kLFoot, kRFoot), Line(kLElbow, kLHand))], kPi / 2);
  // Pelvis from Neck->RElbow (y = 2) is 2 -> 2/H.
  EXPECT_NEAR(r.joint_line[JointLine(kPelvis, Line(kNeck, kRElbow))], 2 / h, 1e-12);
  // Pelvis->LKnee (1,1) at 45 deg, LKnee->LFoot (-1,1) at 135 deg: pi/2.
  EXPECT_NEAR(r.angle[Angle(Line(kPelvis, kLKnee), Line(kLKnee, kLFoot))], kPi / 2, 1e-12);
  // Pelvis -> LKnee direction (1,1)/sqrt2.
  EXPECT_NEAR(r.direction[JointPairIndex(kPelvis, kLKnee)].x, std::sqrt(0.5), 1e-12);
}

TEST(DescriptorHandValues, PostureBDiscretised) {
  Descriptor d;
  ASSERT_EQ(ComputeDescriptor(PostureB(), DescriptorParams{}, &d), DescriptorStatus::kOk);
  // 2/H * 16 = 10.98 -> 11/16; 0 -> bin 0 -> 1/16; 1/H*16 = 5.49 -> 6/16.
  EXPECT_FLOAT_EQ(d[Dist(kPelvis, kNeck)], 11.0f / 16);
  EXPECT_FLOAT_EQ(d[Dist(kLElbow, kLHand)], 1.0f / 16);
  EXPECT_FLOAT_EQ(d[kJointLineOffset + JointLine(kHead, Line(kLElbow, kLHand))], 6.0f / 16);
  // Coincident joints: direction stored as (0.5, 0.5).
  EXPECT_FLOAT_EQ(d[DirX(kLElbow, kLHand)], 0.5f);
  EXPECT_FLOAT_EQ(d[DirX(kLElbow, kLHand) + 1], 0.5f);
  // pi/2 -> 0.5 -> bin 8 -> 9/16.
  EXPECT_FLOAT_EQ(d[kAngleOffset + Angle(Line(kLElbow, kLHand), Line(kPelvis, kSpine))], 9.0f / 16);
  // Pelvis -> LKnee at pi/4 = sector 2: centre (0.707107, 0.707107) -> stored 0.853553.
  EXPECT_NEAR(d[DirX(kPelvis, kLKnee)], 0.853553, 1e-6);
  EXPECT_NEAR(d[DirX(kPelvis, kLKnee) + 1], 0.853553, 1e-6);
}

TEST(DescriptorDiscretisation, BinEdgesGoToTheUpperBin) {
  RawDescriptor r;
  ASSERT_EQ(ComputeRawDescriptor(PostureA(), &r), DescriptorStatus::kOk);
  DescriptorParams params;
  params.distance_bins = 4;
  params.angle_bins = 4;
  params.direction_sectors = 4;
  r.distance[0] = 0.0;        // first edge -> bin 0 -> 0.25
  r.distance[1] = 0.25;       // edge 1/4 -> bin 1 -> 0.5
  r.distance[2] = 0.5;        // edge 2/4 -> bin 2 -> 0.75
  r.distance[3] = 1.0;        // the last bin is closed -> 1
  r.distance[4] = 0.2499999;  // just below the edge -> bin 0 -> 0.25
  r.angle[0] = 0.0;           // -> 0.25
  r.angle[1] = kPi / 2;       // 0.5 exactly -> bin 2 -> 0.75
  r.angle[2] = kPi;           // -> 1
  r.direction[0] = {1, 0};    // sector 0, centre +x -> (1, 0.5)
  r.direction[1] = {0, -1};   // sector -1 (= 3), centre -y -> (0.5, 0)
  r.direction[2] = {-1, 0};   // sector 2, centre -x -> (0, 0.5)
  Descriptor d;
  DescriptorQuantiser q;
  ASSERT_EQ(PrepareQuantiser(params, &q), DescriptorStatus::kOk);
  DiscretiseDescriptor(r, q, &d);
  EXPECT_EQ(d[0], 0.25f);
  EXPECT_EQ(d[1], 0.5f);
  EXPECT_EQ(d[2], 0.75f);
  EXPECT_EQ(d[3], 1.0f);
  EXPECT_EQ(d[4], 0.25f);
  EXPECT_EQ(d[kAngleOffset + 0], 0.25f);
  EXPECT_EQ(d[kAngleOffset + 1], 0.75f);
  EXPECT_EQ(d[kAngleOffset + 2], 1.0f);
  EXPECT_FLOAT_EQ(d[kDirectionOffset + 0], 1.0f);
  EXPECT_NEAR(d[kDirectionOffset + 1], 0.5f, 1e-7);
  EXPECT_NEAR(d[kDirectionOffset + 2], 0.5f, 1e-7);
  EXPECT_FLOAT_EQ(d[kDirectionOffset + 3], 0.0f);
  EXPECT_FLOAT_EQ(d[kDirectionOffset + 4], 0.0f);
  EXPECT_NEAR(d[kDirectionOffset + 5], 0.5f, 1e-7);
}

TEST(DescriptorInvariance, TranslationAndUniformScale) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const Posture2D p = RandomPosture(rng);
    Posture2D q = p;
    const double s = 3.7, tx = 12.5, ty = -40.25;
    for (Point2& v : q) v = {v.x * s + tx, v.y * s + ty};
    RawDescriptor rp, rq;
    ASSERT_EQ(ComputeRawDescriptor(p, &rp), DescriptorStatus::kOk);
    ASSERT_EQ(ComputeRawDescriptor(q, &rq), DescriptorStatus::kOk);
    Descriptor sp, sq;
    ScaleDescriptor(rp, &sp);
    ScaleDescriptor(rq, &sq);
    for (int d = 0; d < kDimensionCount; ++d) ASSERT_NEAR(sp[d], sq[d], 1e-6) << DimensionName(d);
    // Discretised: equal, unless the continuous value sits within 1e-9 of a bin edge.
    Descriptor dp, dq;
    DescriptorQuantiser quantiser;
    ASSERT_EQ(PrepareQuantiser(DescriptorParams{}, &quantiser), DescriptorStatus::kOk);
    DiscretiseDescriptor(rp, quantiser, &dp);
    DiscretiseDescriptor(rq, quantiser, &dq);
    int differing = 0;
    for (int d = 0; d < kDimensionCount; ++d) differing += dp[d] != dq[d];
    EXPECT_EQ(differing, 0);
  }
}

TEST(DescriptorInvariance, ScaleByTwoIsExact) {
  std::mt19937 rng(11);
  const Posture2D p = RandomPosture(rng);
  Posture2D q = p;
  for (Point2& v : q) v = {v.x * 2, v.y * 2};
  Descriptor dp, dq;
  ASSERT_EQ(ComputeDescriptor(p, DescriptorParams{}, &dp), DescriptorStatus::kOk);
  ASSERT_EQ(ComputeDescriptor(q, DescriptorParams{}, &dq), DescriptorStatus::kOk);
  EXPECT_EQ(dp, dq);
}

// Mirror x -> -x and relabel left/right: joint j of the mirror is joint kMirrorJoint[j] of the
// original. Every feature of the mirror is then a predicted feature of the original.
TEST(DescriptorInvariance, MirrorWithSwappedLabelsPermutesFeatures) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 100; ++trial) {
    const Posture2D p = RandomPosture(rng);
    Posture2D q;
    for (int j = 0; j < kJointCount; ++j) q[j] = {-p[kMirrorJoint[j]].x, p[kMirrorJoint[j]].y};
    RawDescriptor rp, rq;
    ASSERT_EQ(ComputeRawDescriptor(p, &rp), DescriptorStatus::kOk);
    ASSERT_EQ(ComputeRawDescriptor(q, &rq), DescriptorStatus::kOk);
    ASSERT_NEAR(rp.body_height, rq.body_height, 1e-12);
    Descriptor dp, dq;
    DescriptorParams params;
    DescriptorQuantiser quantiser;
    ASSERT_EQ(PrepareQuantiser(params, &quantiser), DescriptorStatus::kOk);
    DiscretiseDescriptor(rp, quantiser, &dp);
    DiscretiseDescriptor(rq, quantiser, &dq);
    for (int i = 0; i < kJointPairCount; ++i) {
      const JointPair pr = JointPairTable()[i];
      const int a = kMirrorJoint[pr.from], b = kMirrorJoint[pr.to];
      const int k = JointPairIndex(a, b);
      const double sign = a < b ? 1.0 : -1.0;  // pair stored the other way round: reversed
      EXPECT_NEAR(rq.distance[i], rp.distance[k], 1e-12);
      EXPECT_NEAR(rq.direction[i].x, -sign * rp.direction[k].x, 1e-12);
      EXPECT_NEAR(rq.direction[i].y, sign * rp.direction[k].y, 1e-12);
      EXPECT_EQ(dq[kDistanceOffset + i], dp[kDistanceOffset + k]);
      // Sector centres mirror exactly with an even sector count: stored x -> 1 - x.
      const float px = dp[kDirectionOffset + 2 * k], py = dp[kDirectionOffset + 2 * k + 1];
      EXPECT_NEAR(dq[kDirectionOffset + 2 * i], sign > 0 ? 1 - px : px, 1e-6);
      EXPECT_NEAR(dq[kDirectionOffset + 2 * i + 1], sign > 0 ? py : 1 - py, 1e-6);
    }
    for (int i = 0; i < kJointLineCount; ++i) {
      const JointLineEntry e = JointLineTable()[i];
      const int line = FindLine(kMirrorJoint[kLines[e.line].from], kMirrorJoint[kLines[e.line].to]);
      const int k = JointLine(kMirrorJoint[e.joint], line);
      EXPECT_NEAR(rq.joint_line[i], rp.joint_line[k], 1e-12);
      EXPECT_EQ(dq[kJointLineOffset + i], dp[kJointLineOffset + k]);
    }
    for (int i = 0; i < kLinePairCount; ++i) {
      const LinePair lp = LinePairTable()[i];
      bool rev1 = false, rev2 = false;
      const int l1 =
          FindLine(kMirrorJoint[kLines[lp.first].from], kMirrorJoint[kLines[lp.first].to], &rev1);
      const int l2 =
          FindLine(kMirrorJoint[kLines[lp.second].from], kMirrorJoint[kLines[lp.second].to], &rev2);
      const int k = Angle(l1, l2);
      // One line reversed by the relabelling turns the angle a into pi - a.
      const double expected = rev1 != rev2 ? kPi - rp.angle[k] : rp.angle[k];
      EXPECT_NEAR(rq.angle[i], expected, 1e-9);
      const float pa = dp[kAngleOffset + k];
      const float expected_bin = rev1 != rev2 ? 1.0f + 1.0f / params.angle_bins - pa : pa;
      EXPECT_NEAR(dq[kAngleOffset + i], expected_bin, 1e-6) << DimensionName(kAngleOffset + i);
    }
  }
}

TEST(DescriptorDegenerate, AllJointsOnOnePointIsFinite) {
  Posture2D p;
  for (Point2& v : p) v = {5, 5};
  RawDescriptor r;
  ASSERT_EQ(ComputeRawDescriptor(p, &r), DescriptorStatus::kOk);
  EXPECT_EQ(r.body_height, 0.0);
  Descriptor d;
  ASSERT_EQ(ComputeDescriptor(p, DescriptorParams{}, &d), DescriptorStatus::kOk);
  for (int i = 0; i < kDimensionCount; ++i) {
    ASSERT_TRUE(std::isfinite(d[i])) << DimensionName(i);
    ASSERT_GE(d[i], 0.0f);
    ASSERT_LE(d[i], 1.0f);
  }
  EXPECT_FLOAT_EQ(d[Dist(kHead, kLFoot)], 1.0f / 16);  // distance 0 -> first bin
  EXPECT_FLOAT_EQ(d[kAngleOffset], 9.0f / 16);         // zero-length lines -> pi/2
}

TEST(DescriptorDegenerate, ZeroBodyHeightWithOneLimbOut) {
  // Everything at the origin except the left hand: H falls back to the largest distance.
  Posture2D p;
  p[kLHand] = {0, 3};
  RawDescriptor r;
  ASSERT_EQ(ComputeRawDescriptor(p, &r), DescriptorStatus::kOk);
  EXPECT_DOUBLE_EQ(r.body_height, 3.0);
  EXPECT_DOUBLE_EQ(r.distance[JointPairIndex(kPelvis, kLHand)], 1.0);
  EXPECT_NEAR(r.direction[JointPairIndex(kPelvis, kLHand)].y, 1.0, 1e-12);
}

TEST(DescriptorDegenerate, RandomCollapsedPosturesStayFiniteAndInRange) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> pick(0, 3);
  const Point2 spots[4] = {{0, 0}, {1, 0}, {0, 1e-12}, {1e-300, 0}};
  for (int trial = 0; trial < 500; ++trial) {
    Posture2D p;
    for (Point2& v : p) v = spots[pick(rng)];
    Descriptor d;
    ASSERT_EQ(ComputeDescriptor(p, DescriptorParams{}, &d), DescriptorStatus::kOk);
    for (int i = 0; i < kDimensionCount; ++i) {
      ASSERT_TRUE(std::isfinite(d[i]) && d[i] >= 0.0f && d[i] <= 1.0f) << DimensionName(i);
    }
  }
}

TEST(DescriptorBadInput, NonFiniteCoordinatesAreRejectedAndOutputUntouched) {
  for (double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
        -std::numeric_limits<double>::infinity()}) {
    Posture2D p = PostureA();
    p[kRKnee].y = bad;
    Descriptor d;
    d.fill(-1.0f);
    EXPECT_EQ(ComputeDescriptor(p, DescriptorParams{}, &d), DescriptorStatus::kNonFiniteInput);
    EXPECT_EQ(d[0], -1.0f);
    EXPECT_STREQ(DescriptorStatusMessage(DescriptorStatus::kNonFiniteInput),
                 "joint coordinate is not finite");
  }
}

TEST(DescriptorBadInput, BadParamsAreRejected) {
  Descriptor d;
  DescriptorParams odd;
  odd.direction_sectors = 7;
  EXPECT_EQ(ComputeDescriptor(PostureA(), odd, &d), DescriptorStatus::kBadParams);
  DescriptorParams zero;
  zero.distance_bins = 0;
  EXPECT_EQ(ComputeDescriptor(PostureA(), zero, &d), DescriptorStatus::kBadParams);
  DescriptorParams many;
  many.direction_sectors = 66;
  EXPECT_EQ(ComputeDescriptor(PostureA(), many, &d), DescriptorStatus::kBadParams);
}

TEST(DescriptorAllocation, ComputingADescriptorAllocatesNothing) {
  std::mt19937 rng(1);
  const Posture2D p = RandomPosture(rng);
  Descriptor d;
  RawDescriptor r;
  DescriptorQuantiser quantiser;
  testing::AllocationScope scope;
  ASSERT_EQ(PrepareQuantiser(DescriptorParams{}, &quantiser), DescriptorStatus::kOk);
  for (int i = 0; i < 10; ++i) {
    ASSERT_EQ(ComputeDescriptor(p, quantiser, &d), DescriptorStatus::kOk);
    ASSERT_EQ(ComputeDescriptor(p, DescriptorParams{}, &d), DescriptorStatus::kOk);
    ASSERT_EQ(ComputeRawDescriptor(p, &r), DescriptorStatus::kOk);
    ScaleDescriptor(r, &d);
  }
  EXPECT_EQ(scope.Count(), 0u);
  // The counter itself works: a std::string of this length must allocate.
  testing::AllocationScope check;
  std::string s(100, 'x');
  EXPECT_EQ(s[50], 'x');
  EXPECT_GE(check.Count(), 1u);
}

// A second, plain implementation of the continuous descriptor, written from DESCRIPTOR.md
// without the library's tables or tricks: obvious loops, cross products for joint-line
// distances, acos of normalised dot products for angles (asin of the cross product near 0, pi).
struct ReferenceDescriptor {
  double body_height = 0.0;
  std::vector<double> values;  // the 783 dimensions in DESCRIPTOR.md order, unscaled
};

ReferenceDescriptor ComputeReference(const Posture2D& p) {
  auto dist = [&](int a, int b) { return std::hypot(p[b].x - p[a].x, p[b].y - p[a].y); };
  double longest = 0.0;
  for (int a = 0; a < kJointCount; ++a)
    for (int b = a + 1; b < kJointCount; ++b) longest = std::max(longest, dist(a, b));
  const double feet_x = (p[kLFoot].x + p[kRFoot].x) / 2, feet_y = (p[kLFoot].y + p[kRFoot].y) / 2;
  const double head_to_feet = std::hypot(p[kHead].x - feet_x, p[kHead].y - feet_y);
  const double trunk = dist(kHead, kNeck) + dist(kNeck, kSpine) + dist(kSpine, kPelvis);
  const double legs =
      dist(kPelvis, kLKnee) + dist(kLKnee, kLFoot) + dist(kPelvis, kRKnee) + dist(kRKnee, kRFoot);
  double h = std::max(head_to_feet, (trunk + legs / 2) / 2);
  if (h <= 1e-9 * longest) h = longest;
  ReferenceDescriptor r;
  r.body_height = h;
  auto scaled = [&](double d) { return h > 0.0 ? std::min(d / h, 1.0) : 0.0; };
  for (int a = 0; a < kJointCount; ++a)
    for (int b = a + 1; b < kJointCount; ++b) r.values.push_back(scaled(dist(a, b)));
  for (int a = 0; a < kJointCount; ++a) {
    for (int b = a + 1; b < kJointCount; ++b) {
      const double d = dist(a, b);
      const bool none = d <= 1e-9 * h;
      r.values.push_back(none ? 0.0 : (p[b].x - p[a].x) / d);
      r.values.push_back(none ? 0.0 : (p[b].y - p[a].y) / d);
    }
  }
  auto zero_length = [&](int l) { return dist(kLines[l].from, kLines[l].to) <= 1e-9 * h; };
  for (int l = 0; l < kLineCount; ++l) {
    const Point2 a = p[kLines[l].from], b = p[kLines[l].to];
    for (int j = 0; j < kJointCount; ++j) {
      if (j == kLines[l].from || j == kLines[l].to) continue;
      const Point2 q = p[j];
      if (zero_length(l)) {
        r.values.push_back(scaled(dist(kLines[l].from, j)));
      } else {
        const double cross = (b.x - a.x) * (q.y - a.y) - (b.y - a.y) * (q.x - a.x);
        r.values.push_back(scaled(std::abs(cross) / dist(kLines[l].from, kLines[l].to)));
      }
    }
  }
  for (int l1 = 0; l1 < kLineCount; ++l1) {
    for (int l2 = l1 + 1; l2 < kLineCount; ++l2) {
      if (zero_length(l1) || zero_length(l2)) {
        r.values.push_back(kPi / 2);
        continue;
      }
      const double ux = p[kLines[l1].to].x - p[kLines[l1].from].x;
      const double uy = p[kLines[l1].to].y - p[kLines[l1].from].y;
      const double vx = p[kLines[l2].to].x - p[kLines[l2].from].x;
      const double vy = p[kLines[l2].to].y - p[kLines[l2].from].y;
      const double norms = std::hypot(ux, uy) * std::hypot(vx, vy);
      const double c = (ux * vx + uy * vy) / norms;
      // acos loses half the digits near 0 and pi (parallel lines, common on a grid): there the
      // sine, from the cross product, is the well-conditioned one.
      const double s = std::min(std::abs(ux * vy - uy * vx) / norms, 1.0);
      const double a =
          std::abs(c) < 0.9 ? std::acos(c) : (c > 0 ? std::asin(s) : kPi - std::asin(s));
      r.values.push_back(a);
    }
  }
  return r;
}

// The library's raw descriptor flattened into the same 783-dimension order.
std::vector<double> Flatten(const RawDescriptor& raw) {
  std::vector<double> v(raw.distance.begin(), raw.distance.end());
  for (const Point2& u : raw.direction) {
    v.push_back(u.x);
    v.push_back(u.y);
  }
  v.insert(v.end(), raw.joint_line.begin(), raw.joint_line.end());
  v.insert(v.end(), raw.angle.begin(), raw.angle.end());
  return v;
}

TEST(DescriptorReference, MatchesAPlainSecondImplementation) {
  std::mt19937 rng(2024);
  std::uniform_int_distribution<int> grid(-3, 3);
  int compared = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    Posture2D p = RandomPosture(rng);
    // Every fourth posture on a coarse grid: coincident joints, zero-length lines, right angles.
    if (trial % 4 == 3)
      for (Point2& q : p) q = {double(grid(rng)), double(grid(rng))};
    RawDescriptor raw;
    ASSERT_EQ(ComputeRawDescriptor(p, &raw), DescriptorStatus::kOk);
    const ReferenceDescriptor ref = ComputeReference(p);
    ASSERT_NEAR(raw.body_height, ref.body_height, 1e-12 * ref.body_height);
    const std::vector<double> got = Flatten(raw);
    ASSERT_EQ(got.size(), static_cast<size_t>(kDimensionCount));
    ASSERT_EQ(ref.values.size(), static_cast<size_t>(kDimensionCount));
    for (int d = 0; d < kDimensionCount; ++d) {
      ASSERT_NEAR(got[d], ref.values[d], 1e-9)
          << DimensionName(d) << " trial " << trial << " H " << ref.body_height;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 2000 * kDimensionCount);
}

// The sector search looks at two neighbouring centres only; it must pick what a search over
// every centre picks (largest dot product, first on ties), for every allowed sector count.
TEST(DescriptorDiscretisation, SectorMatchesAFullSearchOverAllCentres) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  RawDescriptor raw;
  ASSERT_EQ(ComputeRawDescriptor(PostureA(), &raw), DescriptorStatus::kOk);
  int checked = 0;
  for (int n = 2; n <= DescriptorParams::kMaxSectors; n += 2) {
    DescriptorParams params;
    params.direction_sectors = n;
    DescriptorQuantiser q;
    ASSERT_EQ(PrepareQuantiser(params, &q), DescriptorStatus::kOk);
    // The centres exactly as PrepareQuantiser rounds them (its tie-breaks depend on them).
    const double width = 2 * kPi / n;
    std::vector<double> cx(n), cy(n);
    for (int s = 0; s < n; ++s) {
      cx[s] = std::cos(s * width);
      cy[s] = std::sin(s * width);
    }
    // Random directions, integer directions (normalised as the raw descriptor does), centres
    // and the boundaries halfway between them.
    std::vector<Point2> dirs;
    for (int i = 0; i < 400; ++i) {
      const double a = angle(rng);
      dirs.push_back({std::cos(a), std::sin(a)});
    }
    for (int x = -4; x <= 4; ++x) {
      for (int y = -4; y <= 4; ++y) {
        if (x == 0 && y == 0) continue;
        const double inv = 1.0 / std::sqrt(double(x * x + y * y));
        dirs.push_back({x * inv, y * inv});
      }
    }
    for (int s = 0; s < 2 * n; ++s) dirs.push_back({std::cos(s * kPi / n), std::sin(s * kPi / n)});
    for (size_t start = 0; start < dirs.size(); start += kJointPairCount) {
      for (int i = 0; i < kJointPairCount; ++i) raw.direction[i] = dirs[(start + i) % dirs.size()];
      Descriptor d;
      DiscretiseDescriptor(raw, q, &d);
      for (int i = 0; i < kJointPairCount; ++i) {
        const Point2 u = raw.direction[i];
        int best = 0;
        double best_dot = -2.0;
        for (int s = 0; s < n; ++s) {
          const double dot = u.x * cx[s] + u.y * cy[s];
          if (dot > best_dot) {
            best_dot = dot;
            best = s;
          }
        }
        ASSERT_EQ(d[kDirectionOffset + 2 * i], static_cast<float>((cx[best] + 1) / 2))
            << "n_s " << n << " direction (" << u.x << ", " << u.y << ")";
        ASSERT_EQ(d[kDirectionOffset + 2 * i + 1], static_cast<float>((cy[best] + 1) / 2))
            << "n_s " << n << " direction (" << u.x << ", " << u.y << ")";
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 32 * 400);
}

}  // namespace
}  // namespace sketchmo
