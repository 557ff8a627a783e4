// SPDX-License-Identifier: MIT
#include "core/sketch/sketch.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "tests/support/alloc_counter.h"

namespace sketchmo {
namespace {

using Stroke = std::vector<Point2>;

// Points every `spacing` px along the polyline through `corners` (screen pixels, y down).
Stroke Dense(std::initializer_list<Point2> corners, double spacing = 2.0) {
  Stroke out;
  const Point2* c = corners.begin();
  for (std::size_t s = 1; s < corners.size(); ++s) {
    const Point2 a = c[s - 1], b = c[s];
    const int steps =
        std::max(1, static_cast<int>(std::ceil(std::hypot(b.x - a.x, b.y - a.y) / spacing)));
    for (int i = 0; i < steps; ++i) {
      const double t = static_cast<double>(i) / steps;
      out.push_back({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)});
    }
  }
  out.push_back(c[corners.size() - 1]);
  return out;
}

Stroke Reversed(Stroke s) {
  std::reverse(s.begin(), s.end());
  return s;
}

std::vector<StrokeView> Views(const std::vector<Stroke>& strokes) {
  std::vector<StrokeView> v;
  for (const Stroke& s : strokes) v.push_back({s.data(), static_cast<int>(s.size())});
  return v;
}

// Screen point (y down) -> the output convention (y up).
Point2 Up(Point2 screen) { return {screen.x, -screen.y}; }
double Dist(Point2 a, Point2 b) { return std::hypot(a.x - b.x, a.y - b.y); }

// The reference figure, head up, body 200 px from (200,100) to (200,300).
// Neck at kNeckFraction of 200 px above the pelvis, Spine at kSpineFraction.
constexpr Point2 kHeadPt{200, 100};
constexpr Point2 kPelvisPt{200, 300};
constexpr Point2 kNeckPt{200, 300 - kNeckFraction * 200};
constexpr Point2 kSpinePt{200, 300 - kSpineFraction * 200};
// Screen-right arm (the left arm by convention), bent at a right angle with the forearm up.
constexpr Point2 kLElbowPt{260, kNeckPt.y};
constexpr Point2 kLHandPt{260, 100};
// Screen-left arm, straight.
constexpr Point2 kRHandPt{130, 210};
// Screen-right leg (the left leg), bent knee; screen-left leg, straight.
constexpr Point2 kLKneePt{240, 370};
constexpr Point2 kLFootPt{235, 450};
constexpr Point2 kRFootPt{160, 450};

Point2 Mid(Point2 a, Point2 b) { return {(a.x + b.x) / 2, (a.y + b.y) / 2}; }

// The four limbs in a fixed order: L arm, R arm, L leg, R leg, each drawn from its root.
std::array<Stroke, 4> ReferenceLimbs() {
  return {Dense({kNeckPt, kLElbowPt, kLHandPt}), Dense({kNeckPt, kRHandPt}),
          Dense({kPelvisPt, kLKneePt, kLFootPt}), Dense({kPelvisPt, kRFootPt})};
}

// Where each joint of the reference figure should land (y up), and how close it must be, px.
struct Expected {
  Posture2D joints;
  std::array<double, kJointCount> tol;
};
Expected ReferenceJoints() {
  Expected e;
  e.joints[kPelvis] = Up(kPelvisPt);
  e.joints[kSpine] = Up(kSpinePt);
  e.joints[kNeck] = Up(kNeckPt);
  e.joints[kHead] = Up(kHeadPt);
  e.joints[kLElbow] = Up(kLElbowPt);
  e.joints[kLHand] = Up(kLHandPt);
  e.joints[kRElbow] = Up(Mid(kNeckPt, kRHandPt));
  e.joints[kRHand] = Up(kRHandPt);
  e.joints[kLKnee] = Up(kLKneePt);
  e.joints[kLFoot] = Up(kLFootPt);
  e.joints[kRKnee] = Up(Mid(kPelvisPt, kRFootPt));
  e.joints[kRFoot] = Up(kRFootPt);
  // Ends and the straight body are exact; a smoothed corner moves by about a sample (~2 px).
  e.tol.fill(1e-6);
  e.tol[kLElbow] = e.tol[kLKnee] = 3.0;
  e.tol[kRElbow] = e.tol[kRKnee] = 1.0;
  return e;
}

void ExpectJoints(const LabelledSketch& got, const Expected& want, double extra_tol = 0.0) {
  for (int j = 0; j < kJointCount; ++j) {
    EXPECT_LE(Dist(got.joints[j], want.joints[j]), want.tol[j] + extra_tol)
        << kJointNames[j] << " at (" << got.joints[j].x << ", " << got.joints[j].y << "), want ("
        << want.joints[j].x << ", " << want.joints[j].y << ")";
  }
}

bool AllFinite(const LabelledSketch& s) {
  for (const Point2& p : s.joints)
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) return false;
  return std::isfinite(s.body_length_px);
}

// What any accepted labelling must say about its strokes: the body, the head and the limbs are
// different strokes; a stroke holds two limbs only as the arms' or the legs' stroke; every
// stroke is used or ignored, not both.
void ExpectConsistent(const LabelledSketch& s, int stroke_count) {
  ASSERT_GE(s.body_stroke, 0);
  ASSERT_LT(s.body_stroke, stroke_count);
  EXPECT_NE(s.head_stroke, s.body_stroke);
  EXPECT_EQ(s.head_stroke < 0, s.head_shape == HeadShape::kBodyEnd);
  std::uint32_t used = 1u << s.body_stroke;
  if (s.head_stroke >= 0) used |= 1u << s.head_stroke;
  for (int limb = 0; limb < kLimbCount; ++limb) {
    const int st = s.stroke_for_limb[limb];
    ASSERT_GE(st, 0);
    ASSERT_LT(st, stroke_count);
    EXPECT_NE(st, s.body_stroke);
    EXPECT_NE(st, s.head_stroke);
    used |= 1u << st;
  }
  EXPECT_EQ(s.stroke_for_limb[kLArm] == s.stroke_for_limb[kRArm], s.arms_stroke >= 0);
  EXPECT_EQ(s.stroke_for_limb[kLLeg] == s.stroke_for_limb[kRLeg], s.legs_stroke >= 0);
  if (s.arms_stroke >= 0) {
    EXPECT_EQ(s.stroke_for_limb[kLArm], s.arms_stroke);
  }
  if (s.legs_stroke >= 0) {
    EXPECT_EQ(s.stroke_for_limb[kLLeg], s.legs_stroke);
  }
  EXPECT_EQ(used & s.ignored_strokes, 0u);
  EXPECT_EQ(used | s.ignored_strokes, (1u << stroke_count) - 1u);
}

SketchStatus Label(const std::vector<Stroke>& strokes, LabelledSketch* out,
                   const SketchParams& params = {}) {
  const std::vector<StrokeView> views = Views(strokes);
  return LabelSketch(views, params, out);
}

// Reference body, then limbs in the order R arm, L leg, L arm, R leg.
std::vector<Stroke> ReferenceSketch() {
  const std::array<Stroke, 4> l = ReferenceLimbs();
  return {Dense({kHeadPt, kPelvisPt}), l[1], l[2], l[0], l[3]};
}

TEST(SketchLabel, BodyDrawnHeadToPelvis) {
  LabelledSketch s;
  ASSERT_EQ(Label(ReferenceSketch(), &s), SketchStatus::kOk);
  ExpectJoints(s, ReferenceJoints());
  EXPECT_EQ(s.body_stroke, 0);
  EXPECT_TRUE(s.head_first);
  EXPECT_NEAR(s.body_length_px, 200.0, 1e-6);
  EXPECT_EQ(s.stroke_for_limb, (std::array<int, 4>{3, 1, 2, 4}));
  EXPECT_EQ(s.root_first, (std::array<bool, 4>{true, true, true, true}));
  EXPECT_EQ(s.straight, (std::array<bool, 4>{false, true, false, true}));
  EXPECT_EQ(s.bad_stroke, -1);
}

TEST(SketchLabel, BodyDrawnPelvisToHead) {
  std::vector<Stroke> strokes = ReferenceSketch();
  strokes[0] = Reversed(strokes[0]);
  LabelledSketch s;
  ASSERT_EQ(Label(strokes, &s), SketchStatus::kOk);
  ExpectJoints(s, ReferenceJoints());
  EXPECT_FALSE(s.head_first);
  EXPECT_EQ(s.stroke_for_limb, (std::array<int, 4>{3, 1, 2, 4}));
}

// Every order of the four limbs, every direction of each, both body directions: 768 sketches.
TEST(SketchLabel, LimbsInEveryOrderAndDirection) {
  const std::array<Stroke, 4> limbs = ReferenceLimbs();
  const Expected want = ReferenceJoints();
  std::array<int, 4> order = {0, 1, 2, 3};
  int checked = 0;
  do {
    for (int mask = 0; mask < 16; ++mask) {
      for (const bool head_first : {true, false}) {
        std::vector<Stroke> strokes = {head_first ? Dense({kHeadPt, kPelvisPt})
                                                  : Dense({kPelvisPt, kHeadPt})};
        for (int k = 0; k < 4; ++k) {
          const Stroke& l = limbs[order[k]];
          strokes.push_back((mask >> k) & 1 ? Reversed(l) : l);
        }
        LabelledSketch s;
        ASSERT_EQ(Label(strokes, &s), SketchStatus::kOk) << "mask " << mask;
        ExpectJoints(s, want);
        EXPECT_EQ(s.head_first, head_first);
        for (int limb = 0; limb < 4; ++limb) {
          const int pos =
              static_cast<int>(std::find(order.begin(), order.end(), limb) - order.begin());
          EXPECT_EQ(s.stroke_for_limb[limb], pos + 1);
          EXPECT_EQ(s.root_first[limb], ((mask >> pos) & 1) == 0);
        }
        ++checked;
      }
    }
  } while (std::next_permutation(order.begin(), order.end()));
  EXPECT_EQ(checked, 768);
}

// Pen jitter: every point moved by up to 1.5 px in x and y (uniform), points every 3 px, 50
// sketches from one fixed seed. Ends are off by at most the jitter (2.2 px); elbows, knees,
// Spine and Neck are asserted within 5 px.
TEST(SketchLabel, WobblyPenLines) {
  std::mt19937 rng(2015);
  std::uniform_real_distribution<double> jitter(-1.5, 1.5);
  const std::array<Stroke, 4> clean_limbs = {
      Dense({kNeckPt, kLElbowPt, kLHandPt}, 3.0), Dense({kNeckPt, kRHandPt}, 3.0),
      Dense({kPelvisPt, kLKneePt, kLFootPt}, 3.0), Dense({kPelvisPt, kRFootPt}, 3.0)};
  const Stroke clean_body = Dense({kHeadPt, kPelvisPt}, 3.0);
  Expected want = ReferenceJoints();
  for (double& t : want.tol) t = 2.2;
  for (const int j : {kSpine, kNeck, kLElbow, kRElbow, kLKnee, kRKnee}) want.tol[j] = 5.0;
  std::array<double, kJointCount> worst{};
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<Stroke> strokes = {clean_body, clean_limbs[2], clean_limbs[0], clean_limbs[3],
                                   clean_limbs[1]};
    for (Stroke& s : strokes)
      for (Point2& p : s) p = {p.x + jitter(rng), p.y + jitter(rng)};
    LabelledSketch s;
    ASSERT_EQ(Label(strokes, &s), SketchStatus::kOk) << "trial " << trial;
    ExpectJoints(s, want);
    for (int j = 0; j < kJointCount; ++j)
      worst[j] = std::max(worst[j], Dist(s.joints[j], want.joints[j]));
    EXPECT_EQ(s.straight, (std::array<bool, 4>{false, true, false, true}));
  }
  for (int j = 0; j < kJointCount; ++j)
    std::printf("wobbly worst %-7s %.2f px\n", std::string(kJointNames[j]).c_str(), worst[j]);
}

// An arm from the neck with a bend of each angle: the elbow is found near the true bend.
TEST(SketchLabel, BentElbowFoundAtTheBend) {
  constexpr double kPi = std::numbers::pi;
  for (const double interior_deg : {30.0, 60.0, 90.0, 120.0, 150.0, 165.0}) {
    // Upper arm 60 px to screen-right, forearm 70 px turning up by (180 - interior) degrees.
    const Point2 elbow{kNeckPt.x + 60, kNeckPt.y};
    const double turn = (180.0 - interior_deg) * kPi / 180.0;
    const Point2 hand{elbow.x + 70 * std::cos(turn), elbow.y - 70 * std::sin(turn)};
    std::vector<Stroke> strokes = ReferenceSketch();
    strokes[3] = Dense({kNeckPt, elbow, hand});
    LabelledSketch s;
    ASSERT_EQ(Label(strokes, &s), SketchStatus::kOk) << interior_deg;
    ASSERT_EQ(s.stroke_for_limb[kLArm], 3) << interior_deg;
    EXPECT_FALSE(s.straight[kLArm]) << interior_deg;
    EXPECT_LE(Dist(s.joints[kLElbow], Up(elbow)), 3.0) << interior_deg;
    EXPECT_LE(Dist(s.joints[kLHand], Up(hand)), 1e-6) << interior_deg;
  }
}

// Straight and nearly straight limbs (a bow of 2% of the length, under the 5% threshold) put
// the elbow/knee at the arc-length middle.
TEST(SketchLabel, StraightLimbsBendAtTheMiddle) {
  std::vector<Stroke> strokes = ReferenceSketch();
  const Point2 hand{kNeckPt.x + 100, kNeckPt.y};
  strokes[3] = Dense({kNeckPt, {kNeckPt.x + 50, kNeckPt.y - 2}, hand});  // bow: 2 px of 100
  strokes[2] = Dense({kPelvisPt, {240, 450}});
  LabelledSketch s;
  ASSERT_EQ(Label(strokes, &s), SketchStatus::kOk);
  EXPECT_EQ(s.straight, (std::array<bool, 4>{true, true, true, true}));
  EXPECT_LE(Dist(s.joints[kLElbow], Up({kNeckPt.x + 50, kNeckPt.y - 2})), 1.0);
  EXPECT_LE(Dist(s.joints[kLKnee], Up({220, 375})), 1.0);
  EXPECT_LE(Dist(s.joints[kRElbow], Up(Mid(kNeckPt, kRHandPt))), 1.0);
  // A bow of 8% of the length is a bend, found at its apex.
  strokes[3] = Dense({kNeckPt, {kNeckPt.x + 50, kNeckPt.y - 8}, hand});
  ASSERT_EQ(Label(strokes, &s), SketchStatus::kOk);
  EXPECT_FALSE(s.straight[kLArm]);
  EXPECT_LE(Dist(s.joints[kLElbow], Up({kNeckPt.x + 50, kNeckPt.y - 8})), 2.0);
}

// The head is where the arms attach, not where the screen's top is: an upside-down figure.
TEST(SketchLabel, UpsideDownFigureFindsTheHeadByItsArms) {
  // Mirror the reference through y = 400 (screen): head at the bottom.
  const auto flip = [](Point2 p) { return Point2{p.x, 800 - p.y}; };
  std::vector<Stroke> strokes = ReferenceSketch();
  for (Stroke& st : strokes)
    for (Point2& p : st) p = flip(p);
  LabelledSketch s;
  ASSERT_EQ(Label(strokes, &s), SketchStatus::kOk);
  EXPECT_TRUE(s.head_first);
  EXPECT_LE(Dist(s.joints[kHead], Up(flip(kHeadPt))), 1e-6);
  EXPECT_LE(Dist(s.joints[kNeck], Up(flip(kNeckPt))), 1e-6);
  // Head down, so "right of the pelvis->neck axis" is screen-left: the screen-right limbs of
  // the reference (still screen-right after the flip) are now the right ones.
  EXPECT_LE(Dist(s.joints[kRHand], Up(flip(kLHandPt))), 1e-6);
  EXPECT_LE(Dist(s.joints[kRFoot], Up(flip(kLFootPt))), 1e-6);
  EXPECT_LE(Dist(s.joints[kLHand], Up(flip(kRHandPt))), 1e-6);
}

// Arms drawn from the very top of a vertical body: both readings fit equally, and the upper end
// of the body is taken as the head.
TEST(SketchLabel, ArmsFromTheHeadEndUseTheUpperEnd) {
  std::vector<Stroke> strokes = {Dense({kPelvisPt, kHeadPt}), Dense({kHeadPt, {260, 180}}),
                                 Dense({kHeadPt, {140, 180}}), Dense({kPelvisPt, kLFootPt}),
                                 Dense({kPelvisPt, kRFootPt})};
  LabelledSketch s;
  ASSERT_EQ(Label(strokes, &s), SketchStatus::kOk);
  EXPECT_FALSE(s.head_first);
  EXPECT_LE(Dist(s.joints[kHead], Up(kHeadPt)), 1e-6);
  EXPECT_EQ(s.stroke_for_limb, (std::array<int, 4>{1, 2, 3, 4}));
}

TEST(SketchLabel, LeftIsScreenRightForAHeadUpFigure) {
  // Both arms to screen-left, one further: the one whose hand is more to the right is "L".
  std::vector<Stroke> strokes = ReferenceSketch();
  strokes[1] = Dense({kNeckPt, {100, 160}});
  strokes[3] = Dense({kNeckPt, {150, 250}});
  LabelledSketch s;
  ASSERT_EQ(Label(strokes, &s), SketchStatus::kOk);
  EXPECT_EQ(s.stroke_for_limb[kLArm], 3);
  EXPECT_EQ(s.stroke_for_limb[kRArm], 1);
  // Identical arms: the stroke drawn first is "L".
  strokes[3] = strokes[1];
  ASSERT_EQ(Label(strokes, &s), SketchStatus::kOk);
  EXPECT_EQ(s.stroke_for_limb[kLArm], 1);
  EXPECT_EQ(s.stroke_for_limb[kRArm], 3);
  // A figure lying with its head to screen-left: "right of the axis" is screen-up.
  std::vector<Stroke> lying = {Dense({{100, 300}, {300, 300}}),
                               Dense({{160.42, 300}, {180, 240}}),  // arm up on the screen
                               Dense({{160.42, 300}, {180, 360}}),  // arm down
                               Dense({{300, 300}, {420, 260}}), Dense({{300, 300}, {420, 340}})};
  ASSERT_EQ(Label(lying, &s), SketchStatus::kOk);
  EXPECT_TRUE(s.head_first);
  EXPECT_EQ(s.stroke_for_limb, (std::array<int, 4>{1, 2, 3, 4}));
}

// ---- refusals -------------------------------------------------------------------------------

void ExpectRefused(const std::vector<Stroke>& strokes, SketchStatus want, int bad_stroke,
                   const SketchParams& params = {}) {
  LabelledSketch s;
  s.joints[kHead] = {1, 2};
  EXPECT_EQ(Label(strokes, &s, params), want) << SketchStatusMessage(want);
  EXPECT_EQ(s.bad_stroke, bad_stroke) << SketchStatusMessage(want);
  EXPECT_TRUE(AllFinite(s));
  EXPECT_EQ(s.joints[kHead].x, 0.0);  // reset, not a stale posture
  EXPECT_EQ(s.stroke_for_limb, (std::array<int, 4>{-1, -1, -1, -1}));
}

TEST(SketchRefuse, WrongStrokeCount) {
  // Fewer than 3 or more than 7 strokes; 3 to 7 are labelled or refused for what they hold.
  std::vector<Stroke> strokes = ReferenceSketch();
  strokes.resize(2);
  ExpectRefused(strokes, SketchStatus::kWrongStrokeCount, -1);
  strokes = ReferenceSketch();
  for (int extra = 0; extra < 3; ++extra) strokes.push_back(strokes[1]);
  ASSERT_EQ(strokes.size(), 8u);
  ExpectRefused(strokes, SketchStatus::kWrongStrokeCount, -1);
  ExpectRefused({}, SketchStatus::kWrongStrokeCount, -1);
  ExpectRefused({ReferenceSketch()[0]}, SketchStatus::kWrongStrokeCount, -1);
}

TEST(SketchRefuse, TooManyPoints) {
  std::vector<Stroke> strokes = ReferenceSketch();
  // The straight right leg again, with the most points allowed.
  Stroke many(kMaxStrokeInputPoints);
  for (int i = 0; i < kMaxStrokeInputPoints; ++i) {
    const double t = static_cast<double>(i) / (kMaxStrokeInputPoints - 1);
    many[i] = {kPelvisPt.x + t * (kRFootPt.x - kPelvisPt.x),
               kPelvisPt.y + t * (kRFootPt.y - kPelvisPt.y)};
  }
  strokes[2] = many;
  LabelledSketch s;
  EXPECT_EQ(Label(strokes, &s), SketchStatus::kOk);  // exactly at the limit: accepted
  strokes[2].push_back(strokes[2].back());
  ExpectRefused(strokes, SketchStatus::kTooManyPoints, 2);
}

TEST(SketchRefuse, NonFinitePoints) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (const Point2 bad :
       {Point2{kNaN, 0}, Point2{0, kNaN}, Point2{kInf, 0}, Point2{0, -kInf}, Point2{2e6, 0}}) {
    for (const int stroke : {0, 4}) {
      std::vector<Stroke> strokes = ReferenceSketch();
      strokes[stroke][3] = bad;
      ExpectRefused(strokes, SketchStatus::kNonFinite, stroke);
    }
  }
}

TEST(SketchRefuse, StrokeTooShort) {
  std::vector<Stroke> strokes = ReferenceSketch();
  // The whole figure shrunk to a 36 px body, under the 40 px minimum: no line can be the body,
  // and the longest one (the body) is blamed.
  std::vector<Stroke> tiny = strokes;
  for (Stroke& st : tiny)
    for (Point2& p : st) p = {200 + 0.18 * (p.x - 200), 300 + 0.18 * (p.y - 300)};
  ExpectRefused(tiny, SketchStatus::kStrokeTooShort, 0);
  // A limb under 10% of the 200 px body (19 px), though above the 8 px minimum.
  tiny = strokes;
  tiny[3] = Dense({kNeckPt, {kNeckPt.x + 19, kNeckPt.y}});
  ExpectRefused(tiny, SketchStatus::kStrokeTooShort, 3);
  // Zero length, a single point, no points, a null pointer in place of a leg: a dot or an
  // empty stroke is ignored, so what is wrong is the missing leg.
  tiny = strokes;
  tiny[2] = Stroke(20, kNeckPt);
  ExpectRefused(tiny, SketchStatus::kLegMissing, -1);
  tiny[2] = Stroke(1, kNeckPt);
  ExpectRefused(tiny, SketchStatus::kLegMissing, -1);
  tiny[2].clear();
  ExpectRefused(tiny, SketchStatus::kLegMissing, -1);
  std::vector<StrokeView> views = Views(strokes);
  views[4] = {nullptr, 10};
  LabelledSketch s;
  EXPECT_EQ(LabelSketch(views, {}, &s), SketchStatus::kLegMissing);
  EXPECT_EQ(s.bad_stroke, -1);
  views[4] = {strokes[4].data(), -3};
  EXPECT_EQ(LabelSketch(views, {}, &s), SketchStatus::kLegMissing);
}

TEST(SketchRefuse, LimbFarFromTheBody) {
  // A leg floating 100 px (50% of the body) to the side of the pelvis.
  std::vector<Stroke> strokes = ReferenceSketch();
  strokes[4] = Dense({{300, 300}, {320, 450}});
  ExpectRefused(strokes, SketchStatus::kStrokeFarFromBody, 4);
  // An arm 75 px (37.5%) from the neck: near no anchor of the chosen reading.
  strokes = ReferenceSketch();
  strokes[1] = Dense({{125, kNeckPt.y}, {60, 200}});
  ExpectRefused(strokes, SketchStatus::kStrokeFarFromBody, 1);
}

TEST(SketchRefuse, LimbsAmbiguous) {
  // Three limbs start at the neck, one at the pelvis.
  std::vector<Stroke> strokes = ReferenceSketch();
  strokes[4] = Dense({kNeckPt, {150, 100}});
  ExpectRefused(strokes, SketchStatus::kLimbsAmbiguous, -1);
  // Three limbs from the neck to the pelvis beside the body, one clear arm: each of the three
  // fits both anchors, and any of them could be the second arm.
  strokes = ReferenceSketch();
  strokes[2] = Dense({{205, kNeckPt.y}, {205, 300}});
  strokes[3] = Dense({{195, kNeckPt.y}, {195, 300}});
  strokes[4] = Dense({{210, kNeckPt.y}, {210, 300}});
  LabelledSketch s;
  EXPECT_EQ(Label(strokes, &s), SketchStatus::kLimbsAmbiguous);
  EXPECT_TRUE(s.bad_stroke >= 2 && s.bad_stroke <= 4) << s.bad_stroke;
  EXPECT_EQ(s.stroke_for_limb, (std::array<int, 4>{-1, -1, -1, -1}));
}

// A limb from the neck to the pelvis, beside the body, fits both anchors; the two arms are
// already clear, so it is the second leg, rooted at the pelvis (it was refused before).
TEST(SketchLabel, LimbFittingBothAnchorsIsDecidedByTheOthers) {
  std::vector<Stroke> strokes = ReferenceSketch();
  strokes[2] = Dense({{205, kNeckPt.y}, {205, 300}});
  LabelledSketch s;
  ASSERT_EQ(Label(strokes, &s), SketchStatus::kOk);
  EXPECT_EQ(s.stroke_for_limb, (std::array<int, 4>{3, 1, 2, 4}));
  EXPECT_FALSE(s.root_first[kLLeg]);
  Expected want = ReferenceJoints();
  want.joints[kLFoot] = Up({205, kNeckPt.y});
  want.joints[kLKnee] = Up({205, (kNeckPt.y + 300) / 2});
  want.tol[kLKnee] = 1.0;
  ExpectJoints(s, want);
}

// An arm started 52 px from the neck hangs to 40 px from the pelvis: the nearest-anchor rule
// made it a third leg (refused before); only as an arm do the limbs split 2 + 2 within reach.
TEST(SketchLabel, ArmHangingToTheHipStartedAwayFromTheBody) {
  std::vector<Stroke> strokes = ReferenceSketch();
  const Point2 root{230, kNeckPt.y + 43}, hand{240, 300};
  ASSERT_GT(Dist(root, kNeckPt), Dist(hand, kPelvisPt));
  strokes[3] = Dense({root, hand});
  LabelledSketch s;
  ASSERT_EQ(Label(strokes, &s), SketchStatus::kOk);
  EXPECT_TRUE(s.head_first);
  EXPECT_EQ(s.stroke_for_limb, (std::array<int, 4>{3, 1, 2, 4}));
  EXPECT_TRUE(s.root_first[kLArm]);
  Expected want = ReferenceJoints();
  want.joints[kLHand] = Up(hand);
  want.joints[kLElbow] = Up(Mid(root, hand));
  want.tol[kLElbow] = 1.0;
  ExpectJoints(s, want);
}

// Side view: both arms hang along the body to the hips, each as near the pelvis as the neck.
// The legs are clear, so these are the arms (refused before).
TEST(SketchLabel, BothArmsHangingAlongTheBody) {
  std::vector<Stroke> strokes = ReferenceSketch();
  const Point2 l_hand{207, 298}, r_hand{193, 298};
  strokes[1] = Dense({{195, kNeckPt.y + 4}, r_hand});
  strokes[3] = Reversed(Dense({{205, kNeckPt.y + 4}, l_hand}));
  LabelledSketch s;
  ASSERT_EQ(Label(strokes, &s), SketchStatus::kOk);
  EXPECT_TRUE(s.head_first);
  EXPECT_EQ(s.stroke_for_limb, (std::array<int, 4>{3, 1, 2, 4}));
  EXPECT_FALSE(s.root_first[kLArm]);
  EXPECT_TRUE(s.root_first[kRArm]);
  Expected want = ReferenceJoints();
  want.joints[kLHand] = Up(l_hand);
  want.joints[kRHand] = Up(r_hand);
  want.joints[kLElbow] = Up(Mid({205, kNeckPt.y + 4}, l_hand));
  want.joints[kRElbow] = Up(Mid({195, kNeckPt.y + 4}, r_hand));
  want.tol[kLElbow] = 1.0;
  ExpectJoints(s, want);
}

TEST(SketchRefuse, HeadAmbiguous) {
  // A level body with two limbs at each end: either end could be the head.
  const std::vector<Stroke> strokes = {
      Dense({{100, 300}, {300, 300}}), Dense({{100, 300}, {40, 250}}),
      Dense({{100, 300}, {40, 350}}), Dense({{300, 300}, {360, 250}}),
      Dense({{300, 300}, {360, 350}})};
  ExpectRefused(strokes, SketchStatus::kHeadAmbiguous, -1);
}

TEST(SketchRefuse, BadParams) {
  SketchParams p;
  p.resample_points = kMaxResampledPoints + 1;
  ExpectRefused(ReferenceSketch(), SketchStatus::kBadParams, -1, p);
  p = {};
  p.straight_fraction = std::numeric_limits<double>::quiet_NaN();
  ExpectRefused(ReferenceSketch(), SketchStatus::kBadParams, -1, p);
  p = {};
  p.min_body_length_px = -1;
  EXPECT_FALSE(p.Validate());
  EXPECT_TRUE(SketchParams{}.Validate());
  const std::vector<Stroke> strokes = ReferenceSketch();
  EXPECT_EQ(LabelSketch(Views(strokes), {}, nullptr), SketchStatus::kBadParams);
}

TEST(SketchRefuse, EveryStatusHasItsOwnSentence) {
  std::set<std::string> seen;
  for (int k = 0; k < kSketchStatusCount; ++k) {
    const std::string m = SketchStatusMessage(static_cast<SketchStatus>(k));
    EXPECT_GT(m.size(), 10u) << k;
    EXPECT_TRUE(std::isupper(static_cast<unsigned char>(m.front()))) << m;
    EXPECT_EQ(m.back(), '.') << m;
    seen.insert(m);
  }
  EXPECT_EQ(seen.size(), static_cast<std::size_t>(kSketchStatusCount));
  EXPECT_NE(std::string(SketchStatusMessage(static_cast<SketchStatus>(200))), "");
  // The paper's rule is gone from what a visitor reads.
  const std::string count = SketchStatusMessage(SketchStatus::kWrongStrokeCount);
  EXPECT_EQ(count.find("five"), std::string::npos) << count;
  EXPECT_NE(count.find("3 to 7"), std::string::npos) << count;
  // Numbers are kept for reports: the version 1 statuses have their old values.
  EXPECT_EQ(static_cast<int>(SketchStatus::kStrokeFarFromBody), 5);
  EXPECT_EQ(static_cast<int>(SketchStatus::kBadParams), 8);
}

// ---- garbage --------------------------------------------------------------------------------

TEST(SketchGarbage, RandomStrokesNeverCrashNorYieldNaN) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coord(-500.0, 1500.0);
  std::uniform_int_distribution<int> count(0, 40), kind(0, 9), strokes_n(3, 7);
  int ok = 0, total = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::vector<Stroke> strokes(static_cast<std::size_t>(strokes_n(rng)));
    for (Stroke& s : strokes) {
      const int k = kind(rng);
      s.resize(count(rng));
      for (Point2& p : s) p = {coord(rng), coord(rng)};
      if (k == 0 && !s.empty()) std::fill(s.begin(), s.end(), s[0]);  // zero length
      if (k == 1 && !s.empty()) s[s.size() / 2].x = std::numeric_limits<double>::quiet_NaN();
      if (k == 2 && s.size() > 1) s[1] = s[0];  // duplicate points
    }
    LabelledSketch out;
    const SketchStatus st = Label(strokes, &out);
    EXPECT_LT(static_cast<int>(st), kSketchStatusCount);
    ASSERT_TRUE(AllFinite(out)) << "trial " << trial;
    if (st == SketchStatus::kOk) {
      ++ok;
      ExpectConsistent(out, static_cast<int>(strokes.size()));
    }
    ++total;
  }
  std::printf("garbage: %d of %d random sketches labelled, the rest refused\n", ok, total);
}

// Reference sketches with every limb moved and bent at random: whatever the verdict, the output
// is finite, and a labelled sketch uses each limb stroke once.
TEST(SketchGarbage, DistortedFiguresNeverYieldNaN) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> shift(-90.0, 90.0);
  std::array<int, kSketchStatusCount> by_status{};
  for (int trial = 0; trial < 3000; ++trial) {
    std::vector<Stroke> strokes = ReferenceSketch();
    for (std::size_t i = 1; i < strokes.size(); ++i) {
      const Point2 a{strokes[i].front().x + shift(rng), strokes[i].front().y + shift(rng)};
      const Point2 b{strokes[i].back().x + shift(rng), strokes[i].back().y + shift(rng)};
      const Point2 m{(a.x + b.x) / 2 + shift(rng), (a.y + b.y) / 2 + shift(rng)};
      strokes[i] = trial % 2 ? Dense({a, m, b}) : Dense({b, m, a});
    }
    LabelledSketch out;
    const SketchStatus st = Label(strokes, &out);
    ++by_status[static_cast<int>(st)];
    ASSERT_TRUE(AllFinite(out)) << "trial " << trial;
    if (st == SketchStatus::kOk) ExpectConsistent(out, static_cast<int>(strokes.size()));
  }
  EXPECT_GT(by_status[static_cast<int>(SketchStatus::kOk)], 0);
  for (std::size_t k = 0; k < by_status.size(); ++k)
    std::printf("distorted: %-60s %d\n", SketchStatusMessage(static_cast<SketchStatus>(k)),
                by_status[k]);
}

TEST(SketchGarbage, DegenerateButValidShapes) {
  // A limb that doubles back on itself (ends together) and a loop-shaped body.
  std::vector<Stroke> strokes = ReferenceSketch();
  strokes[1] = Dense({kNeckPt, {140, 200}, {kNeckPt.x - 5, kNeckPt.y + 1}});
  LabelledSketch s;
  const SketchStatus st = Label(strokes, &s);
  EXPECT_TRUE(AllFinite(s));
  EXPECT_TRUE(st == SketchStatus::kOk || st == SketchStatus::kLimbsAmbiguous);
  strokes = ReferenceSketch();
  strokes[0] = Dense({kHeadPt, {260, 200}, {200, 300}, {140, 200}, kHeadPt});
  Label(strokes, &s);
  EXPECT_TRUE(AllFinite(s));
}

// ---- natural habits (labelling version 2) -----------------------------------------------------

// A closed loop of `points` corners around `centre`, starting at angle `start` (radians), in
// either sense, `turns` times round.
Stroke Loop(Point2 centre, double radius, double start, bool clockwise, double turns = 1.0,
            int points = 32) {
  Stroke out;
  const int total = static_cast<int>(points * turns);
  for (int i = 0; i <= total; ++i) {
    const double a = start + (clockwise ? -1 : 1) * 2 * std::numbers::pi * i / points;
    out.push_back({centre.x + radius * std::cos(a), centre.y + radius * std::sin(a)});
  }
  return out;
}

// A dense zigzag filling a square of half-side `r` around `centre`.
Stroke Scribble(Point2 centre, double r) {
  std::vector<Point2> corners;
  for (int i = 0; i < 9; ++i)
    corners.push_back({centre.x + (i % 2 ? r : -r), centre.y - r + r * i / 4.0});
  Stroke out;
  for (std::size_t i = 1; i < corners.size(); ++i) {
    const Stroke part = Dense({corners[i - 1], corners[i]});
    out.insert(out.end(), part.begin(), part.end() - 1);
  }
  out.push_back(corners.back());
  return out;
}

// Both arms as one stroke through the neck, from the left hand; both legs as one inverted V.
Stroke ArmsStroke() { return Dense({kLHandPt, kLElbowPt, kNeckPt, kRHandPt}); }
Stroke LegsStroke() { return Dense({kLFootPt, kLKneePt, kPelvisPt, kRFootPt}); }

// Every permutation of `strokes`, each stroke either way round (2^n directions; every
// `mask_step`-th of them), labelled and checked by `check` with the permutation (order[k] =
// which original stroke is drawn k-th) and the directions (bit k: the k-th drawn is reversed).
template <typename Check>
int EveryOrderAndDirection(const std::vector<Stroke>& strokes, Check check,
                           unsigned mask_step = 1) {
  std::vector<int> order(strokes.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  int checked = 0;
  do {
    for (unsigned mask = 0; mask < (1u << strokes.size()); mask += mask_step) {
      std::vector<Stroke> drawn;
      for (std::size_t k = 0; k < order.size(); ++k) {
        const Stroke& s = strokes[static_cast<std::size_t>(order[k])];
        drawn.push_back((mask >> k) & 1 ? Reversed(s) : s);
      }
      LabelledSketch out;
      const SketchStatus st = Label(drawn, &out);
      check(st, out, order, mask);
      ++checked;
    }
  } while (std::next_permutation(order.begin(), order.end()));
  return checked;
}

int PositionOf(const std::vector<int>& order, int stroke) {
  return static_cast<int>(std::find(order.begin(), order.end(), stroke) - order.begin());
}

// Reference joints with the head drawn as a shape: its centre is the Head, found to a pixel or
// two after smoothing; the body's joints keep their fractions of the way pelvis -> head centre.
Expected ShapeHeadJoints() {
  Expected want = ReferenceJoints();
  want.tol[kHead] = 1.5;
  want.tol[kSpine] = want.tol[kNeck] = 1.0;
  return want;
}

TEST(SketchNatural, HeadLoopInEveryOrderAndManyDirections) {
  // Loop of radius 20 around the head point; the body starts at its lower edge.
  const std::vector<Stroke> strokes = {
      Loop(kHeadPt, 20, 0.3, false), Dense({{200, 120}, kPelvisPt}),
      ReferenceLimbs()[0],           ReferenceLimbs()[1],
      ReferenceLimbs()[2],           ReferenceLimbs()[3]};
  const Expected want = ShapeHeadJoints();
  int ok = 0;
  const int checked = EveryOrderAndDirection(
      strokes,
      [&](SketchStatus st, const LabelledSketch& s, const std::vector<int>& order, unsigned mask) {
        ASSERT_EQ(st, SketchStatus::kOk) << "mask " << mask;
        ExpectJoints(s, want);
        EXPECT_EQ(s.head_stroke, PositionOf(order, 0));
        EXPECT_EQ(s.head_shape, HeadShape::kLoop);
        EXPECT_EQ(s.body_stroke, PositionOf(order, 1));
        EXPECT_EQ(s.head_first, ((mask >> PositionOf(order, 1)) & 1) == 0);
        EXPECT_EQ(s.stroke_for_limb[kLArm], PositionOf(order, 2));
        EXPECT_EQ(s.stroke_for_limb[kRLeg], PositionOf(order, 5));
        EXPECT_EQ(s.arms_stroke, -1);
        EXPECT_EQ(s.ignored_strokes, 0u);
        ExpectConsistent(s, 6);
        ++ok;
      },
      /*mask_step=*/5);
  EXPECT_EQ(checked, 720 * 13);  // masks 0, 5, .., 60: each stroke reversed in some
  EXPECT_EQ(ok, checked);
}

TEST(SketchNatural, HeadLoopShapes) {
  const Expected want = ShapeHeadJoints();
  // Nearly closed (a gap of a tenth), drawn past closing (1.15 turns), an oval, clockwise.
  const std::array<Stroke, 4> loops = {Loop(kHeadPt, 20, 1.0, false, 0.9),
                                       Loop(kHeadPt, 20, 2.0, true, 1.15),
                                       Loop(kHeadPt, 20, 4.0, true), Loop(kHeadPt, 20, 5.0, false)};
  for (std::size_t k = 0; k < loops.size(); ++k) {
    std::vector<Stroke> strokes = ReferenceSketch();
    Stroke loop = loops[k];
    if (k == 2)
      for (Point2& p : loop) p.x = kHeadPt.x + 1.4 * (p.x - kHeadPt.x);  // an oval, 1.4 : 1
    strokes.push_back(loop);
    strokes[0] = Dense({{200, 120}, kPelvisPt});
    LabelledSketch s;
    ASSERT_EQ(Label(strokes, &s), SketchStatus::kOk) << k;
    EXPECT_EQ(s.head_stroke, 5) << k;
    EXPECT_EQ(s.head_shape, HeadShape::kLoop) << k;
    ExpectJoints(s, want);
  }
  // The body drawn on into the loop, to its centre: the Head is still the loop's centre.
  std::vector<Stroke> strokes = ReferenceSketch();
  strokes.push_back(Loop(kHeadPt, 20, 0.0, false));
  LabelledSketch s;
  ASSERT_EQ(Label(strokes, &s), SketchStatus::kOk);
  ExpectJoints(s, want);
}

// A figure seen from above or bent towards the viewer has a short torso, and the body line
// that starts at its head loop's edge is shorter still, by the loop's radius. Measured against
// the line alone, the loop was too big to be its head (then a limb or a second head, and the
// figure refused: kHeadFarFromBody here, kLimbsAmbiguous or kStrokeFarFromBody in the
// evaluation's head-loop habit), and a line under min_body_length_px no body at all. The body
// is measured on to the loop's centre.
TEST(SketchNatural, HeadLoopOnAShortTorso) {
  struct Figure {
    Point2 pelvis, head;
    double radius;
  };
  // The loop's diagonal (68 px) is over the body line (56 px); the body line (34 px) is under
  // min_body_length_px (40), the body on to the loop's centre (50 px) is not.
  const std::array<Figure, 2> figures = {Figure{{500, 500}, {500, 420}, 24},
                                         Figure{{500, 480}, {500, 430}, 16}};
  for (std::size_t k = 0; k < figures.size(); ++k) {
    const Figure& f = figures[k];
    const double body = f.pelvis.y - f.head.y;  // pelvis -> head centre, straight up
    const Point2 neck{f.pelvis.x, f.pelvis.y - kNeckFraction * body};
    const Point2 spine{f.pelvis.x, f.pelvis.y - kSpineFraction * body};
    // Arms from a few pixels off the neck (the attachment gap), legs long and from the pelvis.
    const Point2 root{neck.x + 3, neck.y + 4};
    const Point2 l_hand{neck.x + 75, neck.y + 30}, r_hand{neck.x - 70, neck.y + 40};
    const Point2 l_elbow{neck.x + 40, neck.y - 5};
    const Point2 l_foot{f.pelvis.x + 45, f.pelvis.y + 150},
        r_foot{f.pelvis.x - 40, f.pelvis.y + 150};
    const Point2 l_knee{f.pelvis.x + 35, f.pelvis.y + 75};
    const std::vector<Stroke> strokes = {
        Loop(f.head, f.radius, 1.2, true, 0.95), Dense({{f.head.x, f.head.y + f.radius}, f.pelvis}),
        Dense({root, l_elbow, l_hand}),          Dense({root, r_hand}),
        Dense({f.pelvis, l_knee, l_foot}),       Dense({f.pelvis, r_foot})};
    LabelledSketch s;
    ASSERT_EQ(Label(strokes, &s), SketchStatus::kOk) << k;
    EXPECT_EQ(s.head_stroke, 0) << k;
    EXPECT_EQ(s.head_shape, HeadShape::kLoop) << k;
    EXPECT_EQ(s.body_stroke, 1) << k;
    EXPECT_EQ(s.stroke_for_limb[kLArm], 2) << k;
    EXPECT_EQ(s.stroke_for_limb[kRArm], 3) << k;
    EXPECT_EQ(s.stroke_for_limb[kLLeg], 4) << k;
    EXPECT_EQ(s.stroke_for_limb[kRLeg], 5) << k;
    ExpectConsistent(s, 6);
    // In joint order; the tolerances of the reference figure with a shape head.
    const std::array<Point2, kJointCount> drawn = {f.pelvis,
                                                   spine,
                                                   neck,
                                                   f.head,
                                                   l_elbow,
                                                   l_hand,
                                                   Mid(root, r_hand),
                                                   r_hand,
                                                   l_knee,
                                                   l_foot,
                                                   Mid(f.pelvis, r_foot),
                                                   r_foot};
    Expected want = ShapeHeadJoints();
    for (int j = 0; j < kJointCount; ++j) want.joints[j] = Up(drawn[j]);
    ExpectJoints(s, want);
  }
}

TEST(SketchNatural, HeadDotAndScribble) {
  const Expected want = ShapeHeadJoints();
  // A filled dot of radius 3 (a tight spiral) touching the body's top end.
  Stroke dot;
  for (int i = 0; i <= 30; ++i) {
    const double a = 6 * std::numbers::pi * i / 30, r = 3.0 * i / 30;
    dot.push_back({kHeadPt.x + r * std::cos(a), kHeadPt.y + r * std::sin(a)});
  }
  for (const bool before : {true, false}) {
    std::vector<Stroke> strokes = ReferenceSketch();
    strokes[0] = Dense({{200, 103}, kPelvisPt});
    strokes.insert(before ? strokes.begin() : strokes.end(), dot);
    LabelledSketch s;
    ASSERT_EQ(Label(strokes, &s), SketchStatus::kOk);
    EXPECT_EQ(s.head_shape, HeadShape::kDot);
    EXPECT_EQ(s.head_stroke, before ? 0 : 5);
    ExpectJoints(s, want);
  }
  // A scribble of half-side 12 above the body.
  std::vector<Stroke> strokes = ReferenceSketch();
  strokes[0] = Dense({{200, 112}, kPelvisPt});
  strokes.insert(strokes.begin() + 2, Scribble(kHeadPt, 12));
  LabelledSketch s;
  ASSERT_EQ(Label(strokes, &s), SketchStatus::kOk);
  EXPECT_EQ(s.head_shape, HeadShape::kScribble);
  EXPECT_EQ(s.head_stroke, 2);
  ExpectJoints(s, want);
  // A tap far from the head end (a blip at the foot) is ignored, not taken as the head.
  strokes = ReferenceSketch();
  strokes.push_back(Stroke(3, {400, 500}));
  ASSERT_EQ(Label(strokes, &s), SketchStatus::kOk);
  EXPECT_EQ(s.head_shape, HeadShape::kBodyEnd);
  EXPECT_EQ(s.ignored_strokes, 1u << 5);
  ExpectJoints(s, ReferenceJoints());
}

// Arms as one stroke through the neck: each half is an arm, the elbow of each half found as for
// a separate arm.
Expected PairJoints() {
  Expected want = ReferenceJoints();
  want.tol[kLElbow] = want.tol[kLKnee] = 4.0;
  want.tol[kRElbow] = want.tol[kRKnee] = 4.0;
  return want;
}

TEST(SketchNatural, ArmsAsOneStrokeInEveryOrderAndDirection) {
  const std::array<Stroke, 4> l = ReferenceLimbs();
  const std::vector<Stroke> strokes = {Dense({kHeadPt, kPelvisPt}), ArmsStroke(), l[2], l[3]};
  const Expected want = PairJoints();
  const int checked = EveryOrderAndDirection(
      strokes,
      [&](SketchStatus st, const LabelledSketch& s, const std::vector<int>& order, unsigned mask) {
        ASSERT_EQ(st, SketchStatus::kOk) << "mask " << mask;
        ExpectJoints(s, want);
        EXPECT_EQ(s.body_stroke, PositionOf(order, 0));
        EXPECT_EQ(s.arms_stroke, PositionOf(order, 1));
        EXPECT_EQ(s.stroke_for_limb[kLArm], s.arms_stroke);
        EXPECT_EQ(s.stroke_for_limb[kRArm], s.arms_stroke);
        EXPECT_EQ(s.legs_stroke, -1);
        // The half drawn away from the neck is drawn from its root.
        const bool from_left_hand = ((mask >> PositionOf(order, 1)) & 1) == 0;
        EXPECT_EQ(s.root_first[kLArm], !from_left_hand);
        EXPECT_EQ(s.root_first[kRArm], from_left_hand);
        ExpectConsistent(s, 4);
      });
  EXPECT_EQ(checked, 24 * 16);
}

TEST(SketchNatural, LegsAsOneStrokeInEveryOrderAndDirection) {
  const std::array<Stroke, 4> l = ReferenceLimbs();
  const std::vector<Stroke> strokes = {Dense({kHeadPt, kPelvisPt}), l[0], l[1], LegsStroke()};
  const Expected want = PairJoints();
  const int checked = EveryOrderAndDirection(
      strokes,
      [&](SketchStatus st, const LabelledSketch& s, const std::vector<int>& order, unsigned mask) {
        ASSERT_EQ(st, SketchStatus::kOk) << "mask " << mask;
        ExpectJoints(s, want);
        EXPECT_EQ(s.legs_stroke, PositionOf(order, 3));
        EXPECT_EQ(s.stroke_for_limb[kLLeg], s.legs_stroke);
        EXPECT_EQ(s.arms_stroke, -1);
        ExpectConsistent(s, 4);
      });
  EXPECT_EQ(checked, 24 * 16);
}

TEST(SketchNatural, ThreeStrokesAndMixesInEveryOrderAndDirection) {
  const Expected pair = PairJoints();
  // Body, arms, legs: the fewest strokes.
  int checked = EveryOrderAndDirection(
      {Dense({kHeadPt, kPelvisPt}), ArmsStroke(), LegsStroke()},
      [&](SketchStatus st, const LabelledSketch& s, const std::vector<int>& order, unsigned mask) {
        ASSERT_EQ(st, SketchStatus::kOk) << "mask " << mask;
        ExpectJoints(s, pair);
        EXPECT_EQ(s.body_stroke, PositionOf(order, 0));
        EXPECT_EQ(s.arms_stroke, PositionOf(order, 1));
        EXPECT_EQ(s.legs_stroke, PositionOf(order, 2));
        ExpectConsistent(s, 3);
      });
  EXPECT_EQ(checked, 6 * 8);
  // Head loop, body from its edge, arms as one stroke, legs separately.
  Expected want = pair;
  want.tol[kHead] = 1.5;
  want.tol[kSpine] = want.tol[kNeck] = 1.0;
  const std::array<Stroke, 4> l = ReferenceLimbs();
  checked = EveryOrderAndDirection(
      {Loop(kHeadPt, 20, 2.0, true), Dense({{200, 120}, kPelvisPt}), ArmsStroke(), l[2], l[3]},
      [&](SketchStatus st, const LabelledSketch& s, const std::vector<int>& order, unsigned mask) {
        ASSERT_EQ(st, SketchStatus::kOk) << "mask " << mask;
        ExpectJoints(s, want);
        EXPECT_EQ(s.head_stroke, PositionOf(order, 0));
        EXPECT_EQ(s.arms_stroke, PositionOf(order, 2));
        ExpectConsistent(s, 5);
      });
  EXPECT_EQ(checked, 120 * 32);
  // Seven strokes: head loop, a blip, body, four limbs.
  std::vector<Stroke> seven = ReferenceSketch();
  seven[0] = Dense({{200, 120}, kPelvisPt});
  seven.insert(seven.begin() + 1, Loop(kHeadPt, 20, 1.0, false));
  seven.push_back(Stroke(2, {330, 120}));
  LabelledSketch s;
  ASSERT_EQ(Label(seven, &s), SketchStatus::kOk);
  EXPECT_EQ(s.ignored_strokes, 1u << 6);
  ExpectJoints(s, want);
}

// Two arms drawn as one stroke with both hands together make a closed loop; it is still the
// arms (it is far too large to be the head of this body, and it crosses the neck).
TEST(SketchNatural, ArmsStrokeClosedLikeALoop) {
  const Point2 hands{200, 300};
  std::vector<Stroke> strokes = {Dense({kHeadPt, kPelvisPt}),
                                 Dense({hands, {250, 230}, kNeckPt, {150, 230}, {195, 300}}),
                                 ReferenceLimbs()[2], ReferenceLimbs()[3]};
  LabelledSketch s;
  ASSERT_EQ(Label(strokes, &s), SketchStatus::kOk);
  EXPECT_EQ(s.arms_stroke, 1);
  EXPECT_EQ(s.head_stroke, -1);
  EXPECT_LE(Dist(s.joints[kHead], Up(kHeadPt)), 1e-6);
}

// ---- natural refusals -----------------------------------------------------------------------

TEST(SketchNaturalRefuse, TheHeadIsBlamedAsAHeadNeverAsALimb) {
  // A head loop floating 150 px above the body's top.
  std::vector<Stroke> strokes = ReferenceSketch();
  strokes.push_back(Loop({200, -50}, 20, 0.0, false));
  ExpectRefused(strokes, SketchStatus::kHeadFarFromBody, 5);
  // A second head away from the first.
  strokes = ReferenceSketch();
  strokes[0] = Dense({{200, 120}, kPelvisPt});
  strokes.insert(strokes.begin(), Loop(kHeadPt, 20, 0.0, false));
  strokes.push_back(Loop({420, 120}, 20, 0.0, true));
  ExpectRefused(strokes, SketchStatus::kExtraHead, 6);
  // Wherever a loop is put, it is never "an arm that does not touch the body".
  for (int x = -200; x <= 600; x += 50) {
    for (int y = -100; y <= 600; y += 50) {
      strokes = ReferenceSketch();
      strokes.push_back(Loop({double(x), double(y)}, 20, 0.0, false));
      LabelledSketch s;
      const SketchStatus st = Label(strokes, &s);
      if (s.bad_stroke == 5) {
        EXPECT_NE(st, SketchStatus::kStrokeFarFromBody) << x << "," << y;
        EXPECT_NE(st, SketchStatus::kLimbsAmbiguous) << x << "," << y;
      }
      EXPECT_TRUE(AllFinite(s));
    }
  }
}

TEST(SketchNaturalRefuse, MissingAndExtraParts) {
  const std::array<Stroke, 4> l = ReferenceLimbs();
  const Stroke body = Dense({kHeadPt, kPelvisPt});
  ExpectRefused({body, l[0], l[1], l[2]}, SketchStatus::kLegMissing, -1);
  ExpectRefused({body, l[2], LegsStroke()}, SketchStatus::kArmMissing, -1);
  ExpectRefused({l[3], body, ArmsStroke()}, SketchStatus::kLegMissing, -1);
  ExpectRefused({body, Loop(kHeadPt, 20, 0, false), l[3]}, SketchStatus::kArmMissing, -1);
  // Six lines: one more than a body and four limbs.
  std::vector<Stroke> six = ReferenceSketch();
  six.push_back(Dense({kPelvisPt, {300, 420}}));
  ExpectRefused(six, SketchStatus::kTooManyLines, -1);
  // No line at all: loops and dots only, or every stroke on one point.
  ExpectRefused({Loop(kHeadPt, 20, 0, false), Loop({300, 300}, 30, 0, true), Stroke(4, kNeckPt)},
                SketchStatus::kNoBody, -1);
  ExpectRefused(std::vector<Stroke>(5, Stroke(10, kNeckPt)), SketchStatus::kNoBody, -1);
  // A NaN in the head loop is the pen's fault, said before anything else.
  std::vector<Stroke> nan = ReferenceSketch();
  nan.push_back(Loop(kHeadPt, 20, 0, false));
  nan[5][4].x = std::numeric_limits<double>::quiet_NaN();
  ExpectRefused(nan, SketchStatus::kNonFinite, 5);
}

// ---- progress while drawing -----------------------------------------------------------------

TEST(SketchProgressTest, StrokeByStrokeNaturalFigure) {
  const std::array<Stroke, 4> l = ReferenceLimbs();
  const std::vector<Stroke> all = {Loop(kHeadPt, 20, 0.5, false), Dense({{200, 120}, kPelvisPt}),
                                   ArmsStroke(), l[3], l[2]};
  struct Step {
    bool head, body;
    int arms, legs;
    bool complete;
    const char* prompt;
  };
  const std::array<Step, 6> steps = {{
      {false, false, 0, 0, false, "Draw the body: one line from the head down to the hips."},
      {true, false, 0, 0, false, "Now draw the body: one line from the head down to the hips."},
      {true, true, 0, 0, false, "Now draw the arms and the legs."},
      {true, true, 2, 0, false, "Now draw the legs from the hips."},
      {true, true, 2, 1, false, "Now draw the other leg."},
      {true, true, 2, 2, true, "Your figure is complete."},
  }};
  for (std::size_t k = 0; k <= all.size(); ++k) {
    const std::vector<Stroke> so_far(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(k));
    const std::vector<StrokeView> views = Views(so_far);
    SketchProgress p;
    ASSERT_EQ(ReadSketchProgress(views, {}, &p), SketchStatus::kOk) << k;
    const Step& want = steps[k];
    EXPECT_EQ(p.has_head, want.head) << k;
    EXPECT_EQ(p.has_body, want.body) << k;
    EXPECT_EQ(p.arms, want.arms) << k;
    EXPECT_EQ(p.legs, want.legs) << k;
    EXPECT_EQ(p.complete, want.complete) << k;
    EXPECT_EQ(std::string(SketchProgressPrompt(p)), want.prompt) << k;
    EXPECT_TRUE(AllFinite(p.labelling));
    // The provisional joints that are known are where the full figure puts them.
    const Expected full = PairJoints();
    for (int j = 0; j < kJointCount; ++j) {
      if (!((p.known_joints >> j) & 1)) {
        EXPECT_EQ(p.labelling.joints[j].x, 0.0) << k << " " << kJointNames[j];
        continue;
      }
      EXPECT_LE(Dist(p.labelling.joints[j], full.joints[j]), full.tol[j] + 1.5)
          << k << " " << kJointNames[j];
    }
    const int limbs_known =
        std::popcount(static_cast<unsigned>(p.known_joints)) - (want.body ? 4 : 0);
    EXPECT_EQ(limbs_known, 2 * (want.arms + want.legs)) << k;
  }
  // Complete: the labelling is LabelSketch's, joint for joint.
  SketchProgress p;
  ReadSketchProgress(Views(all), {}, &p);
  LabelledSketch s;
  ASSERT_EQ(Label(all, &s), SketchStatus::kOk);
  for (int j = 0; j < kJointCount; ++j) {
    EXPECT_EQ(p.labelling.joints[j].x, s.joints[j].x);
    EXPECT_EQ(p.labelling.joints[j].y, s.joints[j].y);
  }
  EXPECT_EQ(p.known_joints, (1u << kJointCount) - 1u);
}

TEST(SketchProgressTest, PaperStyleAndProblems) {
  const std::vector<Stroke> paper = ReferenceSketch();  // body, R arm, L leg, L arm, R leg
  const std::array<std::array<int, 2>, 6> counts = {
      {{0, 0}, {0, 0}, {1, 0}, {1, 1}, {2, 1}, {2, 2}}};
  for (std::size_t k = 0; k <= paper.size(); ++k) {
    const std::vector<Stroke> so_far(paper.begin(), paper.begin() + static_cast<std::ptrdiff_t>(k));
    SketchProgress p;
    ASSERT_EQ(ReadSketchProgress(Views(so_far), {}, &p), SketchStatus::kOk) << k;
    EXPECT_EQ(p.has_body, k >= 1) << k;
    EXPECT_EQ(p.arms, counts[k][0]) << k;
    EXPECT_EQ(p.legs, counts[k][1]) << k;
    EXPECT_EQ(p.complete, k == 5) << k;
  }
  // A single right arm (its hand to screen-left) is placed as the right arm.
  SketchProgress p;
  ReadSketchProgress(Views({paper[0], paper[1]}), {}, &p);
  EXPECT_EQ(p.labelling.stroke_for_limb[kRArm], 1);
  EXPECT_EQ(p.labelling.stroke_for_limb[kLArm], -1);
  EXPECT_LE(Dist(p.labelling.joints[kRHand], Up(kRHandPt)), 1e-6);
  EXPECT_EQ(std::string(SketchProgressPrompt(p)), "Now draw the other arm and the legs.");
  // Something already wrong: a line far from the body.
  EXPECT_EQ(ReadSketchProgress(Views({paper[0], Dense({{500, 500}, {560, 560}})}), {}, &p),
            SketchStatus::kStrokeFarFromBody);
  EXPECT_EQ(p.labelling.bad_stroke, 1);
  EXPECT_EQ(std::string(SketchProgressPrompt(p)),
            SketchStatusMessage(SketchStatus::kStrokeFarFromBody));
  // Complete but refused: the verdict is LabelSketch's.
  std::vector<Stroke> ambiguous = {Dense({{100, 300}, {300, 300}}), Dense({{100, 300}, {40, 250}}),
                                   Dense({{100, 300}, {40, 350}}), Dense({{300, 300}, {360, 250}}),
                                   Dense({{300, 300}, {360, 350}})};
  EXPECT_EQ(ReadSketchProgress(Views(ambiguous), {}, &p), SketchStatus::kHeadAmbiguous);
  EXPECT_FALSE(p.complete);
  // Too many strokes, bad parameters, no output.
  std::vector<Stroke> eight(8, paper[1]);
  EXPECT_EQ(ReadSketchProgress(Views(eight), {}, &p), SketchStatus::kWrongStrokeCount);
  SketchParams bad;
  bad.loop_fill = 0;
  EXPECT_EQ(ReadSketchProgress(Views(paper), bad, &p), SketchStatus::kBadParams);
  EXPECT_EQ(ReadSketchProgress(Views(paper), {}, nullptr), SketchStatus::kBadParams);
}

TEST(SketchAlloc, NaturalFiguresAndProgressDoNotAllocate) {
  const std::array<Stroke, 4> l = ReferenceLimbs();
  const std::vector<Stroke> natural = {Loop(kHeadPt, 20, 0.5, false),
                                       Dense({{200, 120}, kPelvisPt}), ArmsStroke(), LegsStroke()};
  const std::vector<Stroke> partial = {natural[1], l[0]};
  const std::vector<StrokeView> a = Views(natural), b = Views(partial);
  LabelledSketch s;
  SketchProgress p, q;
  testing::AllocationScope scope;
  const SketchStatus st = LabelSketch(a, {}, &s);
  ReadSketchProgress(a, {}, &p);
  ReadSketchProgress(b, {}, &q);
  EXPECT_EQ(scope.Count(), 0u);
  EXPECT_EQ(st, SketchStatus::kOk);
  EXPECT_TRUE(p.complete);
  EXPECT_EQ(q.arms, 1);
}

// ---- the four labellings and allocation -----------------------------------------------------

TEST(SketchLabellings, FourPermutations) {
  Posture2D p;
  for (int j = 0; j < kJointCount; ++j) p[j] = {static_cast<double>(j), 100.0 + j};
  const std::array<Posture2D, 4> l = LeftRightLabellings(p);
  const auto same = [](Point2 a, Point2 b) { return a.x == b.x && a.y == b.y; };
  for (int j = 0; j < kJointCount; ++j) EXPECT_TRUE(same(l[0][j], p[j]));
  for (const int j : {kPelvis, kSpine, kNeck, kHead})
    for (int k = 0; k < 4; ++k) EXPECT_TRUE(same(l[k][j], p[j]));
  EXPECT_TRUE(same(l[1][kLElbow], p[kRElbow]) && same(l[1][kLHand], p[kRHand]));
  EXPECT_TRUE(same(l[1][kRElbow], p[kLElbow]) && same(l[1][kRHand], p[kLHand]));
  EXPECT_TRUE(same(l[1][kLKnee], p[kLKnee]) && same(l[1][kRFoot], p[kRFoot]));
  EXPECT_TRUE(same(l[2][kLKnee], p[kRKnee]) && same(l[2][kLFoot], p[kRFoot]));
  EXPECT_TRUE(same(l[2][kRKnee], p[kLKnee]) && same(l[2][kRFoot], p[kLFoot]));
  EXPECT_TRUE(same(l[2][kLHand], p[kLHand]) && same(l[2][kRElbow], p[kRElbow]));
  for (int j = 0; j < kJointCount; ++j) EXPECT_TRUE(same(l[3][j], p[kMirrorJoint[j]]));
  EXPECT_EQ(kLabellingJoint[3], kMirrorJoint);
  // Each labelling is a permutation and an involution.
  for (const auto& table : kLabellingJoint) {
    std::set<int> image(table.begin(), table.end());
    EXPECT_EQ(image.size(), static_cast<std::size_t>(kJointCount));
    for (int j = 0; j < kJointCount; ++j) EXPECT_EQ(table[table[j]], j);
  }
}

TEST(SketchAlloc, LabelSketchDoesNotAllocate) {
  const std::vector<Stroke> good = ReferenceSketch();
  std::vector<Stroke> bad = good;
  bad[4][2].y = std::numeric_limits<double>::quiet_NaN();
  const std::vector<StrokeView> good_views = Views(good), bad_views = Views(bad);
  LabelledSketch s;
  std::array<Posture2D, 4> labellings;
  testing::AllocationScope scope;
  const SketchStatus a = LabelSketch(good_views, {}, &s);
  labellings = LeftRightLabellings(s.joints);
  const SketchStatus b = LabelSketch(bad_views, {}, &s);
  EXPECT_EQ(scope.Count(), 0u);
  EXPECT_EQ(a, SketchStatus::kOk);
  EXPECT_EQ(b, SketchStatus::kNonFinite);
  EXPECT_EQ(labellings[1][kLHand].x, kRHandPt.x);
}

// ---- the measured fractions -----------------------------------------------------------------

// Bone lengths by name from an ASF file's :bonedata; empty when the file is missing or its
// :version is not 1.10.
std::map<std::string, double> ReadAsfLengths(const std::string& path) {
  std::ifstream in(path);
  std::map<std::string, double> lengths;
  std::string token, version, bone;
  bool in_bones = false;
  while (in >> token) {
    if (token == ":version") in >> version;
    if (token == ":bonedata") in_bones = true;
    if (token == ":hierarchy") in_bones = false;
    if (!in_bones) continue;
    if (token == "name") in >> bone;
    if (token == "length") in >> lengths[bone];
  }
  if (version != "1.10") lengths.clear();
  return lengths;
}

TEST(SketchFractions, SpineAndNeckFractionsMatchTheCmuSkeletons) {
  const std::array<const char*, 6> chain = {"lowerback", "upperback", "thorax",
                                            "lowerneck", "upperneck", "head"};
  double spine_sum = 0, neck_sum = 0;
  int subjects = 0;
  for (const char* id :
       {"01", "02", "05", "07", "09", "11", "55", "87", "93", "104", "131", "135"}) {
    const std::map<std::string, double> len =
        ReadAsfLengths(std::string(SKETCHMO_SOURCE_DIR) + "/tests/data/sketch/" + id + ".asf");
    ASSERT_EQ(len.size(), 30u) << id;  // 30 bones in every CMU skeleton
    std::array<double, 6> l{};
    for (int i = 0; i < 6; ++i) {
      ASSERT_TRUE(len.count(chain[i])) << id << " " << chain[i];
      l[i] = len.at(chain[i]);
      ASSERT_GT(l[i], 0.0);
    }
    const double total = l[0] + l[1] + l[2] + l[3] + l[4] + l[5];
    const double spine = (l[0] + l[1]) / total, neck = (l[0] + l[1] + l[2] + l[3]) / total;
    EXPECT_NEAR(spine, kSpineFraction, 0.04) << id;  // every subject within ~2.5 s.d.
    EXPECT_NEAR(neck, kNeckFraction, 0.04) << id;
    spine_sum += spine;
    neck_sum += neck;
    ++subjects;
  }
  ASSERT_EQ(subjects, 12);
  EXPECT_NEAR(spine_sum / subjects, kSpineFraction, 1e-3);
  EXPECT_NEAR(neck_sum / subjects, kNeckFraction, 1e-3);
  std::printf("measured: spine %.5f neck %.5f\n", spine_sum / subjects, neck_sum / subjects);
}

}  // namespace
}  // namespace sketchmo
