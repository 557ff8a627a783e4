// SPDX-License-Identifier: MIT
// The evaluation's parts: the generator, the sketch simulator (through the kiosk's LabelSketch),
// the 3D acceptance measure, the view offset and the baseline features.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>

#include "core/projection/projection.h"
#include "core/sketch/sketch.h"
#include "tests/support/result_assert.h"
#include "tools/eval/evaluation.h"
#include "tools/eval/report.h"
#include "tools/eval/simulator.h"

namespace sketchmo::eval {
namespace {

constexpr double kPi = std::numbers::pi;

// A figure standing in the x-y plane (facing +z), arms out and bent down, legs apart and bent.
Pose3D Figure() {
  return {{{0, 1.0, 0},
           {0, 1.25, 0},
           {0, 1.5, 0},
           {0, 1.75, 0},
           {0.3, 1.45, 0.05},
           {0.55, 1.2, 0.1},
           {-0.3, 1.45, 0},
           {-0.5, 1.65, 0},
           {0.15, 0.55, 0.1},
           {0.25, 0.1, 0},
           {-0.15, 0.55, 0},
           {-0.2, 0.1, -0.1}}};
}

Pose3D TurnAboutY(const Pose3D& p, double a) {
  Pose3D out = p;
  for (int j = 0; j < kJointCount; ++j)
    out[j] = {std::cos(a) * p[j].x + std::sin(a) * p[j].z, p[j].y,
              -std::sin(a) * p[j].x + std::cos(a) * p[j].z};
  return out;
}

TEST(EvalRngTest, SameSeedSameStreamAndRanges) {
  Rng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 1000; ++i) {
    const std::uint64_t x = a.Next();
    EXPECT_EQ(x, b.Next());
    differs |= x != c.Next();
  }
  EXPECT_TRUE(differs);
  Rng r(7);
  double sum = 0, sq = 0;
  std::set<int> below;
  for (int i = 0; i < 20000; ++i) {
    const double u = r.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    const double n = r.Normal();
    sum += n;
    sq += n * n;
    const int k = r.Below(5);
    ASSERT_GE(k, 0);
    ASSERT_LT(k, 5);
    below.insert(k);
  }
  EXPECT_NEAR(sum / 20000, 0.0, 0.03);
  EXPECT_NEAR(sq / 20000, 1.0, 0.05);
  EXPECT_EQ(below.size(), 5u);
}

TEST(EvalSimulatorTest, ChainHeightIsSpinePlusMeanLeg) {
  // Spine 0.75; legs: |(0.15,-0.45,0.1)| + |(0.1,-0.45,-0.1)| and |(-0.15,-0.45,0)| +
  // |(-0.05,-0.45,-0.1)|.
  const double l = std::sqrt(0.0225 + 0.2025 + 0.01) + std::sqrt(0.01 + 0.2025 + 0.01);
  const double r = std::sqrt(0.0225 + 0.2025) + std::sqrt(0.0025 + 0.2025 + 0.01);
  EXPECT_NEAR(ChainHeight(Figure()), 0.75 + (l + r) / 2, 1e-12);
}

TEST(EvalSimulatorTest, ExactSketchIsTheProjectionAndLabelsBack) {
  Rng rng(1);
  const SimulatedSketch s = SimulateSketch(Figure(), 0.0, 0.0, SimulatorParams::Exact(), rng);
  ASSERT_EQ(s.strokes.size(), 5u);
  EXPECT_FALSE(s.mirrored_arms || s.mirrored_legs);
  // The body stroke runs pelvis -> head (no reversal), limbs in the order LArm RArm LLeg RLeg.
  EXPECT_NEAR(s.strokes[0].front().x, s.drawn[kPelvis].x, 1e-9);
  EXPECT_NEAR(-s.strokes[0].front().y, s.drawn[kPelvis].y, 1e-9);
  EXPECT_NEAR(s.strokes[0].back().x, s.drawn[kHead].x, 1e-9);
  EXPECT_NEAR(-s.strokes[2].back().y, s.drawn[kRHand].y, 1e-9);
  // Drawn = projection scaled: the head-pelvis distance is the scale times 0.75 m.
  const double scale =
      std::hypot(s.drawn[kHead].x - s.drawn[kPelvis].x, s.drawn[kHead].y - s.drawn[kPelvis].y) /
      0.75;
  for (int j = 0; j < kJointCount; ++j) {
    EXPECT_NEAR(s.drawn[j].x - s.drawn[kPelvis].x, scale * s.projected[j].x, 1e-9) << j;
    EXPECT_NEAR(s.drawn[j].y - s.drawn[kPelvis].y, scale * s.projected[j].y, 1e-9) << j;
  }
  // The kiosk's labeller finds the drawn hands, feet, elbows and knees (up to left/right).
  std::vector<StrokeView> views;
  for (const auto& st : s.strokes) views.push_back({st.data(), static_cast<int>(st.size())});
  LabelledSketch out;
  ASSERT_EQ(LabelSketch(views, SketchParams{}, &out), SketchStatus::kOk);
  double best = 1e9;
  for (const Posture2D& l : LeftRightLabellings(out.joints)) {
    double worst = 0;
    for (int j : {kPelvis, kHead, kLElbow, kLHand, kRElbow, kRHand, kLKnee, kLFoot, kRKnee, kRFoot})
      worst = std::max(worst, std::hypot(l[j].x - s.drawn[j].x, l[j].y - s.drawn[j].y));
    best = std::min(best, worst);
  }
  EXPECT_LT(best, 0.03 * scale);  // smoothing rounds the elbow/knee corners a little
}

TEST(EvalSimulatorTest, DeterministicFinitePointsAndBodyFirst) {
  SimulatorParams sp;
  sp.lr_confusion = 0.5;
  Rng a(9), b(9);
  int reversed = 0, mirrored = 0;
  for (int i = 0; i < 50; ++i) {
    const SimulatedSketch x = SimulateSketch(Figure(), 0.3 * i, 0.1, sp, a);
    const SimulatedSketch y = SimulateSketch(Figure(), 0.3 * i, 0.1, sp, b);
    ASSERT_EQ(x.strokes.size(), 5u);
    for (std::size_t k = 0; k < 5; ++k) {
      ASSERT_EQ(x.strokes[k].size(), y.strokes[k].size());
      ASSERT_GE(x.strokes[k].size(), 2u);
      for (std::size_t p = 0; p < x.strokes[k].size(); ++p) {
        ASSERT_EQ(x.strokes[k][p].x, y.strokes[k][p].x);
        ASSERT_TRUE(std::isfinite(x.strokes[k][p].x) && std::isfinite(x.strokes[k][p].y));
        ASSERT_GE(x.strokes[k][p].x, 0);  // on the canvas
        ASSERT_LE(x.strokes[k][p].y, 1080);
      }
    }
    // Stroke 0 is the body: one of its ends is near the drawn head, the other near the pelvis.
    const Point2 f = x.strokes[0].front(), e = x.strokes[0].back();
    const double dh = std::min(std::hypot(f.x - x.drawn[kHead].x, -f.y - x.drawn[kHead].y),
                               std::hypot(e.x - x.drawn[kHead].x, -e.y - x.drawn[kHead].y));
    EXPECT_LT(dh, 60);
    reversed += std::hypot(f.x - x.drawn[kHead].x, -f.y - x.drawn[kHead].y) == dh;
    mirrored += x.mirrored_arms || x.mirrored_legs;
  }
  EXPECT_GT(reversed, 10);  // both directions occur
  EXPECT_LT(reversed, 40);
  EXPECT_GT(mirrored, 10);
  EXPECT_LT(mirrored, 40);
}

// FNV-1a over the stroke count, each stroke's size and the bits of every point: any change
// to a paper-style draw (an extra random number, a reordered step) changes it.
std::uint64_t StrokeHash(const std::vector<SimulatedSketch>& sketches) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  auto mix = [&](std::uint64_t v) {
    for (int b = 0; b < 8; ++b) h = (h ^ ((v >> (8 * b)) & 0xff)) * 0x100000001b3ull;
  };
  for (const SimulatedSketch& s : sketches) {
    mix(s.strokes.size());
    for (const auto& st : s.strokes) {
      mix(st.size());
      for (const Point2& p : st) {
        std::uint64_t x, y;
        std::memcpy(&x, &p.x, 8);
        std::memcpy(&y, &p.y, 8);
        mix(x), mix(y);
      }
    }
  }
  return h;
}

std::vector<SimulatedSketch> PaperSketches(const SimulatorParams& sp) {
  std::vector<SimulatedSketch> out;
  for (int i = 0; i < 64; ++i) {
    Rng rng(1000 + static_cast<std::uint64_t>(i));
    out.push_back(SimulateSketch(TurnAboutY(Figure(), 0.1 * i), 0.37 * i, 0.03 * (i % 7), sp, rng));
  }
  return out;
}

// Recorded from the simulator of version 1 (commit fa97ba5) before the drawing habits were
// added: the paper style must stay bit-identical so that the published figures reproduce.
TEST(EvalSimulatorTest, PaperStyleIsBitIdenticalToVersion1) {
  EXPECT_EQ(StrokeHash(PaperSketches(SimulatorParams{})), 5072489266177193820ull);
  SimulatorParams confused;
  confused.lr_confusion = 0.5;
  EXPECT_EQ(StrokeHash(PaperSketches(confused)), 2063036712853740400ull);
  EXPECT_EQ(StrokeHash(PaperSketches(SimulatorParams::Exact())), 3714000475843233533ull);
}

// Strokes are y down, the drawn joints y up.
double Dist(Point2 stroke_point, Point2 drawn) {
  return std::hypot(stroke_point.x - drawn.x, -stroke_point.y - drawn.y);
}
double Nearest(const std::vector<Point2>& stroke, Point2 drawn) {
  double best = 1e18;
  for (const Point2& p : stroke) best = std::min(best, Dist(p, drawn));
  return best;
}

// Habits with nothing that blurs the geometry: the shapes can then be checked exactly.
SimulatorParams Clean(HabitRow row) {
  SimulatorParams sp;
  sp.habits = HabitsOf(row);
  sp.tremor_px = 0;
  sp.overshoot = 0;
  sp.corner_rounding = 0;
  return sp;
}

TEST(EvalHabitTest, HabitsOffDrawNoRandomNumbers) {
  // Shapes changed, every chance 0: still the paper style, bit for bit.
  SimulatorParams sp;
  sp.habits.loop_radius_max = 0.5;
  sp.habits.loop_gap_deg_max = 90;
  EXPECT_FALSE(sp.habits.Any());
  EXPECT_EQ(StrokeHash(PaperSketches(sp)), 5072489266177193820ull);
  EXPECT_EQ(StrokeHash(PaperSketches(SimulatorParams{})), StrokeHash(PaperSketches([] {
              SimulatorParams p;
              p.habits = HabitsOf(HabitRow::kPaper);
              return p;
            }())));
}

TEST(EvalHabitTest, StrokeCountsPerHabit) {
  const std::pair<HabitRow, std::size_t> expected[] = {{HabitRow::kPaper, 5},
                                                       {HabitRow::kHeadLoop, 6},
                                                       {HabitRow::kHeadDot, 6},
                                                       {HabitRow::kBodyNotFirst, 5},
                                                       {HabitRow::kArmsOneStroke, 4},
                                                       {HabitRow::kLegsOneStroke, 4},
                                                       {HabitRow::kArmsAndLegsOneStroke, 3}};
  for (const auto& [row, count] : expected) {
    SimulatorParams sp;
    sp.habits = HabitsOf(row);
    for (int i = 0; i < 40; ++i) {
      Rng rng(static_cast<std::uint64_t>(i));
      const SimulatedSketch s = SimulateSketch(Figure(), 0.4 * i, -0.2 + 0.01 * i, sp, rng);
      ASSERT_EQ(s.strokes.size(), count) << HabitName(row);
      for (const auto& st : s.strokes) {
        ASSERT_GE(st.size(), 2u);
        for (const Point2& p : st) ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y));
      }
      if (row == HabitRow::kBodyNotFirst) {
        ASSERT_GE(s.body_stroke, 1);  // after at least one limb
      } else {
        ASSERT_EQ(s.body_stroke, s.head_stroke + 1) << HabitName(row);  // the head just before
      }
    }
  }
}

TEST(EvalHabitTest, HeadLoopClosesWithinItsGapAndTheBodyStartsAtItsEdge) {
  const SimulatorParams sp = Clean(HabitRow::kHeadLoop);
  int reversed = 0;
  for (int i = 0; i < 60; ++i) {
    Rng rng(100 + static_cast<std::uint64_t>(i));
    const SimulatedSketch s = SimulateSketch(TurnAboutY(Figure(), 0.3 * i), 0.2 * i, 0.1, sp, rng);
    ASSERT_EQ(s.head, HeadStyle::kLoop);
    ASSERT_GE(s.head_stroke, 0);
    const std::vector<Point2>& loop = s.strokes[static_cast<std::size_t>(s.head_stroke)];
    const Point2 c = s.drawn[kHead];
    const double r = s.head_radius_px;
    EXPECT_GT(r, 0);
    EXPECT_LE(r, sp.habits.loop_radius_max * s.height_px + 1e-9);
    EXPECT_LE(s.loop_gap_deg, sp.habits.loop_gap_deg_max);
    // Every point on the oval round the Head joint: between r and r x (1 + ovalness), less
    // the sag of a 5-degree chord between two vertices.
    for (const Point2& p : loop) {
      ASSERT_GE(Dist(p, c), r * std::cos(2.5 * kPi / 180) - 1e-6);
      ASSERT_LE(Dist(p, c), r * (1 + sp.habits.loop_ovalness) + 1e-6);
    }
    // The opening: the ends are no farther apart than the chord of the gap on the long axis,
    // and the loop turns through 360 - gap degrees (summed angle about the centre).
    const double chord =
        2 * r * (1 + sp.habits.loop_ovalness) * std::sin(s.loop_gap_deg * kPi / 360);
    EXPECT_LE(Dist(loop.front(), {loop.back().x, -loop.back().y}), chord + 1e-6);
    double turned = 0;
    for (std::size_t k = 1; k < loop.size(); ++k) {
      const double a0 = std::atan2(-loop[k - 1].y - c.y, loop[k - 1].x - c.x);
      const double a1 = std::atan2(-loop[k].y - c.y, loop[k].x - c.x);
      turned += std::remainder(a1 - a0, 2 * kPi);
    }
    // (The gap is in the oval's parameter; seen from the centre it is within its ovalness.)
    EXPECT_NEAR(std::abs(turned) * 180 / kPi, 360 - s.loop_gap_deg,
                sp.habits.loop_ovalness * s.loop_gap_deg + 0.5);
    reversed += turned < 0;
    // The body: one end at the pelvis, the other on the loop's edge towards the neck.
    const std::vector<Point2>& body = s.strokes[static_cast<std::size_t>(s.body_stroke)];
    const Point2 head_end =
        Dist(body.front(), c) < Dist(body.back(), c) ? body.front() : body.back();
    const Point2 pelvis_end =
        Dist(body.front(), c) < Dist(body.back(), c) ? body.back() : body.front();
    EXPECT_NEAR(Dist(pelvis_end, s.drawn[kPelvis]), 0, 1e-6);
    EXPECT_GE(Dist(head_end, c), r - 1e-6);
    EXPECT_LE(Dist(head_end, c), r * (1 + sp.habits.loop_ovalness) + 1e-6);
    EXPECT_LT(Dist(head_end, s.drawn[kNeck]), Dist(s.drawn[kHead], s.drawn[kNeck]));
  }
  EXPECT_GT(reversed, 10);  // both directions round the head
  EXPECT_LT(reversed, 50);
}

TEST(EvalHabitTest, HeadDotIsASmallFilledScribble) {
  const SimulatorParams sp = Clean(HabitRow::kHeadDot);
  for (int i = 0; i < 20; ++i) {
    Rng rng(200 + static_cast<std::uint64_t>(i));
    const SimulatedSketch s = SimulateSketch(Figure(), 0.3 * i, 0.0, sp, rng);
    ASSERT_EQ(s.head, HeadStyle::kDot);
    const std::vector<Point2>& dot = s.strokes[static_cast<std::size_t>(s.head_stroke)];
    const double r = s.head_radius_px;
    EXPECT_LE(r, sp.habits.dot_radius_max * s.height_px + 1e-9);
    double near = 1e9, far = 0;
    for (const Point2& p : dot) {
      near = std::min(near, Dist(p, s.drawn[kHead]));
      far = std::max(far, Dist(p, s.drawn[kHead]));
    }
    EXPECT_LT(near, 0.1 * r + 1e-6);                  // filled: it reaches the centre ...
    EXPECT_NEAR(far, r, 1e-6);                        // ... and the edge
    EXPECT_GT(dot.size() * sp.step_px, 2 * kPi * r);  // more ink than an outline: filled
  }
}

TEST(EvalHabitTest, ArmsAndLegsAsOneStrokeThroughNeckAndPelvis) {
  SimulatorParams sp = Clean(HabitRow::kArmsAndLegsOneStroke);
  int arms_from_left = 0;
  for (int i = 0; i < 60; ++i) {
    Rng rng(300 + static_cast<std::uint64_t>(i));
    const SimulatedSketch s = SimulateSketch(TurnAboutY(Figure(), 0.2 * i), 0.1 * i, 0.1, sp, rng);
    ASSERT_GE(s.arms_stroke, 0);
    ASSERT_GE(s.legs_stroke, 0);
    const std::vector<Point2>& arms = s.strokes[static_cast<std::size_t>(s.arms_stroke)];
    const std::vector<Point2>& legs = s.strokes[static_cast<std::size_t>(s.legs_stroke)];
    const Posture2D& d = s.drawn;
    // Ends at the hands (either direction); through the neck within the attachment gap (plus
    // half a pen step, the samples' spacing).
    const double gap = sp.attach_gap * s.height_px + sp.step_px / 2 + 1e-6;
    const bool from_left = Dist(arms.front(), d[kLHand]) < 1e-6;
    arms_from_left += from_left;
    EXPECT_NEAR(Dist(arms.front(), d[from_left ? kLHand : kRHand]), 0, 1e-6);
    EXPECT_NEAR(Dist(arms.back(), d[from_left ? kRHand : kLHand]), 0, 1e-6);
    EXPECT_LE(Nearest(arms, d[kNeck]), gap);
    EXPECT_LE(Nearest(arms, d[kLElbow]), sp.step_px);
    EXPECT_LE(Nearest(arms, d[kRElbow]), sp.step_px);
    const bool legs_from_left = Dist(legs.front(), d[kLFoot]) < 1e-6;
    EXPECT_NEAR(Dist(legs.front(), d[legs_from_left ? kLFoot : kRFoot]), 0, 1e-6);
    EXPECT_NEAR(Dist(legs.back(), d[legs_from_left ? kRFoot : kLFoot]), 0, 1e-6);
    EXPECT_LE(Nearest(legs, d[kPelvis]), gap);
    // An inverted V: the stroke's highest point is near the pelvis, above both feet.
    const Point2 top =
        *std::min_element(legs.begin(), legs.end(), [](Point2 a, Point2 b) { return a.y < b.y; });
    EXPECT_LE(Dist(top, d[kPelvis]), gap + 1e-6);
    EXPECT_GT(-top.y, std::max(d[kLFoot].y, d[kRFoot].y));
  }
  EXPECT_GT(arms_from_left, 15);  // both directions
  EXPECT_LT(arms_from_left, 45);
  // With the default distortions the neck corner is rounded and the hand trembles: the stroke
  // still passes within the gap, an eighth of the shorter upper arm and 4 s.d. of tremor.
  sp = SimulatorParams{};
  sp.habits = HabitsOf(HabitRow::kArmsOneStroke);
  for (int i = 0; i < 40; ++i) {
    Rng rng(400 + static_cast<std::uint64_t>(i));
    const SimulatedSketch s = SimulateSketch(Figure(), 0.15 * i, 0.0, sp, rng);
    const Posture2D& d = s.drawn;
    const double upper = std::min(std::hypot(d[kLElbow].x - d[kNeck].x, d[kLElbow].y - d[kNeck].y),
                                  std::hypot(d[kRElbow].x - d[kNeck].x, d[kRElbow].y - d[kNeck].y));
    EXPECT_LE(Nearest(s.strokes[static_cast<std::size_t>(s.arms_stroke)], d[kNeck]),
              sp.attach_gap * s.height_px + upper * sp.corner_rounding / 2 + 4 * sp.tremor_px +
                  sp.step_px);
  }
}

TEST(EvalHabitTest, BodyAtEveryPlaceAndNaturalMixFrequencies) {
  SimulatorParams sp;
  sp.habits = HabitsOf(HabitRow::kBodyNotFirst);
  std::set<int> places;
  for (int i = 0; i < 80; ++i) {
    Rng rng(500 + static_cast<std::uint64_t>(i));
    places.insert(SimulateSketch(Figure(), 0.1 * i, 0.0, sp, rng).body_stroke);
  }
  EXPECT_EQ(places, (std::set<int>{1, 2, 3, 4}));
  // The natural mix: every stroke count from 3 to 6, each habit near its chance.
  sp.habits = HabitsOf(HabitRow::kNatural);
  constexpr int kN = 2000;
  int loops = 0, dots = 0, later = 0, arms = 0, legs = 0;
  std::set<std::size_t> counts;
  for (int i = 0; i < kN; ++i) {
    Rng rng(600 + static_cast<std::uint64_t>(i));
    const SimulatedSketch s = SimulateSketch(Figure(), 0.01 * i, 0.0, sp, rng);
    counts.insert(s.strokes.size());
    loops += s.head == HeadStyle::kLoop;
    dots += s.head == HeadStyle::kDot;
    later += (s.head_stroke >= 0 ? s.head_stroke : s.body_stroke) > 0;  // a limb came first
    arms += s.arms_stroke >= 0;
    legs += s.legs_stroke >= 0;
  }
  EXPECT_EQ(counts, (std::set<std::size_t>{3, 4, 5, 6}));
  const double tol = 3 * std::sqrt(0.25 / kN);  // 3 s.d. at worst
  EXPECT_NEAR(static_cast<double>(loops) / kN, 0.55, tol);
  EXPECT_NEAR(static_cast<double>(dots) / kN, 0.45 * 0.2, tol);
  EXPECT_NEAR(static_cast<double>(arms) / kN, 0.3, tol);
  EXPECT_NEAR(static_cast<double>(legs) / kN, 0.35, tol);
  EXPECT_NEAR(static_cast<double>(later) / kN, 0.3, tol);
  HabitRow row;
  for (const HabitRow r : kHabitRows) {
    ASSERT_TRUE(HabitFromName(HabitName(r), &row));
    EXPECT_EQ(row, r);
  }
  EXPECT_FALSE(HabitFromName("stickman", &row));
}

TEST(EvalSimulatorTest, ElevationAndAzimuthReachTheProjection) {
  Rng rng(3);
  const SimulatedSketch s = SimulateSketch(Figure(), 1.0, 0.2, SimulatorParams::Exact(), rng);
  const Posture2D p = ProjectPose(Figure(), 1.0, 0.2);
  for (int j = 0; j < kJointCount; ++j) {
    EXPECT_DOUBLE_EQ(s.projected[j].x, p[j].x);
    EXPECT_DOUBLE_EQ(s.projected[j].y, p[j].y);
  }
}

TEST(EvalPoseErrorTest, InvariantToRootAndYawAndLabelling) {
  const Pose3D a = Figure();
  EXPECT_NEAR(PoseError(a, a, false), 0, 1e-12);
  Pose3D moved = TurnAboutY(a, 1.3);
  for (Point3& p : moved) p = {p.x + 4, p.y + 0.2, p.z - 7};
  EXPECT_NEAR(PoseError(a, moved, false), 0, 1e-9);
  Pose3D swapped;  // the legs' labels exchanged: the same figure, another labelling
  for (int j = 0; j < kJointCount; ++j) swapped[j] = a[kLabellingJoint[2][j]];
  EXPECT_NEAR(PoseError(a, swapped, true), 0, 1e-12);
  EXPECT_GT(PoseError(a, swapped, false), 0.05);
}

TEST(EvalPoseErrorTest, KnownOffsetInBodyHeights) {
  const Pose3D a = Figure();
  Pose3D b = a;
  for (int j = 1; j < kJointCount; ++j) b[j].y += 0.1;  // every joint but the root, straight up
  // Vertical offsets cannot be turned away: the mean error is 11/12 x 0.1 m.
  EXPECT_NEAR(PoseError(a, b, false), 11.0 / 12 * 0.1 / ChainHeight(a), 1e-9);
}

TEST(EvalPoseErrorTest, ViewErrorSeesOnlyTheDrawing) {
  const Pose3D a = Figure();
  EXPECT_NEAR(ViewError(a, ViewAzimuth(3), 0, a, 3), 0, 1e-12);
  EXPECT_GT(ViewError(a, ViewAzimuth(3), 0, a, 4), 0.02);
  // Seen from the side (view 3 looks along x), a depth change in x is invisible in 2D.
  Pose3D deeper = a;
  deeper[kLHand].x += 0.3;
  EXPECT_NEAR(ViewError(a, ViewAzimuth(3), 0, deeper, 3), 0, 1e-12);
  EXPECT_GT(PoseError(a, deeper, true), 0.01);
}

TEST(EvalViewOffsetTest, DistanceFromNearestView) {
  const double deg = kPi / 180;
  EXPECT_NEAR(ViewOffsetDeg(0), 0, 1e-9);
  EXPECT_NEAR(ViewOffsetDeg(22.5 * deg), 22.5, 1e-9);
  EXPECT_NEAR(ViewOffsetDeg(50 * deg), 5, 1e-9);
  EXPECT_NEAR(ViewOffsetDeg(-10 * deg), 10, 1e-9);
  EXPECT_NEAR(ViewOffsetDeg(ViewAzimuth(7) + 3 * deg), 3, 1e-9);
}

TEST(EvalBaselineFeaturesTest, LimbDirectionsAndJointCoordinates) {
  Posture2D p{};
  // Pelvis (0,0) Spine (0,1) Neck (0,2) Head (0,3); LElbow (1,2) LHand (2,2) RElbow = RHand
  // (-1,2) (a zero-length forearm); legs straight down to (+-1,-4).
  p[kSpine] = {0, 1}, p[kNeck] = {0, 2}, p[kHead] = {0, 3};
  p[kLElbow] = {1, 2}, p[kLHand] = {2, 2}, p[kRElbow] = {-1, 2}, p[kRHand] = {-1, 2};
  p[kLKnee] = {1, -2}, p[kLFoot] = {1, -4}, p[kRKnee] = {-1, -2}, p[kRFoot] = {-1, -4};
  float d[kLimbDirectionDims];
  LimbDirectionFeatures(p, d);
  EXPECT_FLOAT_EQ(d[0], 0.5f);  // Pelvis -> Spine is (0, 1) -> (0.5, 1)
  EXPECT_FLOAT_EQ(d[1], 1.0f);
  EXPECT_FLOAT_EQ(d[8], 1.0f);  // LElbow -> LHand is (1, 0)
  EXPECT_FLOAT_EQ(d[9], 0.5f);
  EXPECT_FLOAT_EQ(d[12], 0.5f);  // RElbow -> RHand has no length: (0, 0)
  EXPECT_FLOAT_EQ(d[13], 0.5f);
  EXPECT_FLOAT_EQ(d[17], 0.0f);  // LKnee -> LFoot points down
  float c[kJointCoordinateDims];
  JointCoordinateFeatures(p, c);
  // H = Head to mid-feet = 7: Head (0, 3/7) -> (0.5, (3/7 + 1) / 2).
  EXPECT_FLOAT_EQ(c[2 * kHead], 0.5f);
  EXPECT_NEAR(c[2 * kHead + 1], (3.0 / 7 + 1) / 2, 1e-6);
  EXPECT_NEAR(c[2 * kLHand], (2.0 / 7 + 1) / 2, 1e-6);
}

TEST(EvalReportTest, PercentWithInterval) {
  EXPECT_EQ(Percent(0, 0), "-");
  EXPECT_EQ(Percent(953, 1000), "95.3");
  EXPECT_EQ(Percent(500, 100, false), "500.0");
  EXPECT_EQ(Percent(50, 100, true), "50.0 ±9.8");
}

}  // namespace
}  // namespace sketchmo::eval

namespace sketchmo::eval {
namespace {

// A tiny run written and read back: the CSV carries its version and every summary figure.
TEST(EvalReportTest, WritesAndReadsBackResults) {
  ReportInput in;
  in.command = "sketchmo-eval --test";
  in.categories = {"walk", ""};
  SingleQuery a, b;
  a.motion = 0, a.labelled = true, a.view_offset_deg = 1;
  b.motion = 1, b.labelled = false, b.view_offset_deg = 20;
  in.singles = {a, b};
  SequenceQuery s;
  s.motion = 0, s.labelled = true;
  in.sequences = {s};
  MethodResult m;
  m.name = "default", m.dims = 81;
  SingleOutcome hit;
  hit.top1 = hit.top4 = true, hit.best_error = hit.first_error = 0.04;
  m.single = {hit, SingleOutcome{}};
  m.seq_rank = {2};
  in.methods = {m};
  in.sweep = {m};
  const std::string dir =
      (std::filesystem::temp_directory_path() / ("sketchmo-eval-test-" + std::to_string(getpid())))
          .string();
  ASSERT_TRUE(IsOk(WriteReport(dir, in)));
  const Result<ResultsFile> read = ReadResults(dir + "/results.csv");
  ASSERT_TRUE(read.ok()) << read.error;
  const std::vector<ResultRow>& rows = read.value->rows;
  auto value = [&](const std::string& section, const std::string& group,
                   const std::string& metric) {
    for (const ResultRow& r : rows)
      if (r.section == section && r.group == group && r.metric == metric) return r.value;
    return -1.0;
  };
  EXPECT_DOUBLE_EQ(value("summary", "all", "single_top4"), 0.5);
  EXPECT_DOUBLE_EQ(value("summary", "all", "refused"), 0.5);
  EXPECT_DOUBLE_EQ(value("summary", "all", "sequence_top1"), 0.0);
  EXPECT_DOUBLE_EQ(value("summary", "all", "sequence_top4"), 1.0);
  EXPECT_DOUBLE_EQ(value("summary", "all", "single_top4@0.05"), 0.5);
  EXPECT_DOUBLE_EQ(value("category", "walk", "single_top1"), 1.0);
  EXPECT_DOUBLE_EQ(value("category", "other", "single_top1"), 0.0);
  EXPECT_DOUBLE_EQ(value("view_offset", "18.0-22.5", "single_top4"), 0.0);
  EXPECT_TRUE(std::filesystem::exists(dir + "/sweep.svg"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/view_offset.svg"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/report.md"));
  // Version 1 files (same columns, fewer rows) still read; an unknown version is refused.
  EXPECT_EQ(read.value->version, 2);
  {
    std::ofstream f(dir + "/v1.csv");
    f << "# sketchmo-eval results 1\nsection,method,dims,group,n,metric,value\n"
         "summary,default,81,all,10,single_top4,0.9\n";
  }
  const Result<ResultsFile> old = ReadResults(dir + "/v1.csv");
  ASSERT_TRUE(old.ok()) << old.error;
  EXPECT_EQ(old.value->version, 1);
  ASSERT_EQ(old.value->rows.size(), 1u);
  EXPECT_DOUBLE_EQ(old.value->rows[0].value, 0.9);
  {
    std::ofstream f(dir + "/v3.csv");
    f << "# sketchmo-eval results 3\nsection,method,dims,group,n,metric,value\n";
  }
  const Result<ResultsFile> v3 = ReadResults(dir + "/v3.csv");
  EXPECT_FALSE(v3.ok());
  EXPECT_EQ(v3.error, dir + "/v3.csv:1: results version 3, this reader reads 1 to 2");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace sketchmo::eval

namespace sketchmo::eval {
namespace {

// A pose that differs from Figure() by `lift` metres on every joint but the pelvis.
Pose3D Lifted(double lift) {
  Pose3D p = Figure();
  for (int j = 1; j < kJointCount; ++j) p[j].y += lift;
  return p;
}

// A bundle of two motions with hand-made key postures (no features: only the 3D tests use it).
Bundle TinyBundle(const std::vector<std::vector<std::pair<double, Pose3D>>>& motions) {
  Bundle b;
  for (const auto& keys : motions) {
    BundleMotion m;
    m.first_keypose = static_cast<int>(b.keyposes.size());
    m.keypose_count = static_cast<int>(keys.size());
    for (const auto& [t, pose] : keys) {
      BundleKeypose k;
      k.motion = static_cast<int>(b.motions.size());
      k.time_s = t;
      for (int j = 0; j < kJointCount; ++j) {
        k.pose[3 * j] = static_cast<float>(pose[j].x);
        k.pose[3 * j + 1] = static_cast<float>(pose[j].y);
        k.pose[3 * j + 2] = static_cast<float>(pose[j].z);
      }
      b.keyposes.push_back(k);
    }
    b.motions.push_back(m);
  }
  return b;
}

TEST(EvalSequenceTest, MotionHoldsEveryDrawnPostureInOrder) {
  // 0.5 m lifts are far beyond 0.1 body heights; 0.01 m is well within.
  const Pose3D a = Figure(), b = Lifted(0.5), c = Lifted(1.0);
  ASSERT_GT(PoseError(a, b, true), 0.2);
  ASSERT_LT(PoseError(a, Lifted(0.01), true), 0.02);
  // Motion 0: a then b. Motion 1: b then a (the key postures stored out of time order, which
  // the test must not trust). Motion 2: a only.
  const Bundle bundle = TinyBundle({{{0.0, a}, {1.0, b}}, {{2.0, a}, {0.5, b}}, {{0.0, a}}});
  EXPECT_TRUE(MotionHoldsInOrder(bundle, 0, {a, b}, 0.1));
  EXPECT_FALSE(MotionHoldsInOrder(bundle, 0, {b, a}, 0.1));
  EXPECT_TRUE(MotionHoldsInOrder(bundle, 1, {b, a}, 0.1));
  EXPECT_FALSE(MotionHoldsInOrder(bundle, 1, {a, b}, 0.1));
  EXPECT_TRUE(MotionHoldsInOrder(bundle, 2, {Lifted(0.01), a}, 0.1));  // one key for both
  EXPECT_FALSE(MotionHoldsInOrder(bundle, 0, {a, c}, 0.1));            // c is nowhere
  EXPECT_FALSE(MotionHoldsInOrder(bundle, 7, {a}, 0.1));               // no such motion
}

TEST(EvalSequenceTest, RandomMatchShareCountsAcceptableDraws) {
  // 1 key posture like the query among 4: a quarter of uniform draws match.
  const Bundle bundle =
      TinyBundle({{{0.0, Figure()}, {1.0, Lifted(0.5)}, {2.0, Lifted(1.0)}, {3.0, Lifted(1.5)}}});
  Rng rng(5), again(5);
  const double share = RandomMatchShare(bundle, Figure(), 4000, 0.1, rng);
  EXPECT_NEAR(share, 0.25, 3 * std::sqrt(0.25 * 0.75 / 4000));
  EXPECT_EQ(share, RandomMatchShare(bundle, Figure(), 4000, 0.1, again));  // per seed
  EXPECT_EQ(RandomMatchShare(bundle, Lifted(3.0), 100, 0.1, rng), 0.0);
}

// The new tallies on a hand-made case: 4 single queries (one refused, two rare) and 3
// sequences of 2 and 3 sketches, written and read back.
TEST(EvalReportTest, StrictRareSequenceAndHabitTallies) {
  ReportInput in;
  in.command = "sketchmo-eval --test";
  in.categories = {"walk"};
  std::vector<SingleQuery> q(4);
  for (SingleQuery& x : q) x.labelled = true, x.strokes = 5;
  q[1].rare = q[2].rare = true;
  q[3].labelled = false;
  q[3].strokes = 3;
  in.singles = q;
  std::vector<SequenceQuery> s(3);
  s[0].frames = {1, 2};
  s[1].frames = {1, 2, 3};
  s[2].frames = {4, 5, 6};
  for (SequenceQuery& x : s) x.labelled = true;
  in.sequences = s;
  MethodResult m;
  m.name = "default", m.dims = 81;
  m.single.resize(4);
  // Query 0: first candidate at 0.09 (top-1 at 0.10, not at 0.08), another at 0.07.
  m.single[0].top1 = m.single[0].top4 = true, m.single[0].tight4 = true;
  m.single[0].first_error = 0.09, m.single[0].best_error = 0.07;
  // Query 1 (rare): top-4 only, at 0.10 only.
  m.single[1].top4 = true, m.single[1].first_error = 0.3, m.single[1].best_error = 0.095;
  // Query 2 (rare): first candidate at 0.05.
  m.single[2].top1 = m.single[2].top4 = m.single[2].tight1 = m.single[2].tight4 = true;
  m.single[2].first_error = m.single[2].best_error = 0.05;
  m.seq_rank = {1, 0, 3};
  m.seq_equiv_rank = {1, 2, 0};
  in.methods = {m};
  TuneRow habit{"default", "natural", TallyOf(in.singles, in.sequences, m), 0, "none"};
  in.habits = {habit};
  const Tally& t = habit.tally;
  EXPECT_EQ(t.tight1, 1);
  EXPECT_EQ(t.tight4, 2);
  EXPECT_EQ(t.rare_n, 2);
  EXPECT_EQ(t.rare1, 1);
  EXPECT_EQ(t.rare4, 2);
  EXPECT_EQ(t.strokes_min, 3);
  EXPECT_EQ(t.strokes_max, 5);
  EXPECT_EQ(t.seq4, 2);
  EXPECT_EQ(t.seq_equiv1, 1);
  EXPECT_EQ(t.seq_equiv4, 2);
  const std::string dir =
      (std::filesystem::temp_directory_path() / ("sketchmo-eval-tally-" + std::to_string(getpid())))
          .string();
  ASSERT_TRUE(IsOk(WriteReport(dir, in)));
  const Result<ResultsFile> read = ReadResults(dir + "/results.csv");
  ASSERT_TRUE(read.ok()) << read.error;
  const std::vector<ResultRow>& rows = read.value->rows;
  auto value = [&](const std::string& section, const std::string& group, const std::string& metric,
                   int* n = nullptr) {
    for (const ResultRow& r : rows)
      if (r.section == section && r.group == group && r.metric == metric) {
        if (n) *n = r.n;
        return r.value;
      }
    return -1.0;
  };
  int n = 0;
  EXPECT_DOUBLE_EQ(value("summary", "all", "single_top1_at_strict"), 0.25);
  EXPECT_DOUBLE_EQ(value("summary", "all", "single_top4_at_strict"), 0.5);
  EXPECT_DOUBLE_EQ(value("summary", "all", "single_top1@0.08"), 0.25);  // from the errors
  EXPECT_DOUBLE_EQ(value("summary", "all", "single_top4@0.08"), 0.5);
  EXPECT_DOUBLE_EQ(value("summary", "all", "rare_top1", &n), 0.5);
  EXPECT_EQ(n, 2);
  EXPECT_DOUBLE_EQ(value("summary", "all", "rare_top4"), 1.0);
  EXPECT_NEAR(value("summary", "all", "sequence_top4"), 2.0 / 3, 1e-5);
  EXPECT_NEAR(value("summary", "all", "sequence_equiv_top1"), 1.0 / 3, 1e-5);
  EXPECT_NEAR(value("summary", "all", "sequence_equiv_top4"), 2.0 / 3, 1e-5);
  EXPECT_DOUBLE_EQ(value("sequence_length", "2", "sequence_top1", &n), 1.0);
  EXPECT_EQ(n, 1);
  EXPECT_DOUBLE_EQ(value("sequence_length", "3", "sequence_equiv_top4", &n), 0.5);
  EXPECT_EQ(n, 2);
  EXPECT_DOUBLE_EQ(value("habit", "natural", "refused"), 0.25);
  EXPECT_DOUBLE_EQ(value("protocol", "all", "rare_queries"), 0.5);
  std::ifstream md(dir + "/report.md");
  const std::string text((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("## Drawing habits"), std::string::npos);
  EXPECT_NE(text.find("Largest drop from the natural row in single top-4: 0.0 points (-); "
                      "refused over all habit rows: 25.0 %."),
            std::string::npos);
  EXPECT_NE(
      text.find("| natural | 3-5 | 50.0 | 75.0 | 25.0 / 50.0 | 50.0 / 100.0 | 25.0 | 33.3 / 66.7 | "
                "33.3 / 66.7 |"),
      std::string::npos)
      << text;
  EXPECT_NE(text.find("| default | descriptor | 50.0 / 75.0 | 25.0 / 50.0 | 50.0 / 100.0 (2) |"),
            std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace sketchmo::eval

namespace sketchmo::eval {
namespace {

// One motion of 60 playback frames (the figure turning and lifting its arm), key postures
// every 10 frames: enough for MakeSingleQueries.
Bundle PlaybackBundle() {
  std::vector<std::pair<double, Pose3D>> keys;
  Bundle b;
  BundleMotion m;
  m.playback_fps = 30;
  m.playback_frames = 60;
  for (int f = 0; f < 60; ++f) {
    Pose3D p = TurnAboutY(Figure(), 0.05 * f);
    p[kLHand].y += 0.01 * f;
    for (const Point3& j : p)
      b.playback.insert(b.playback.end(), {static_cast<float>(j.x), static_cast<float>(j.y),
                                           static_cast<float>(j.z)});
    if (f % 10 == 0) keys.push_back({f / 30.0, p});
  }
  Bundle k = TinyBundle({keys});
  b.keyposes = k.keyposes;
  m.first_keypose = 0;
  m.keypose_count = static_cast<int>(keys.size());
  b.motions = {m};
  return b;
}

TEST(EvalQueriesTest, ElevationRangeAndHabitsChangeNothingElse) {
  const Bundle bundle = PlaybackBundle();
  EvalOptions o;
  o.queries = 300;
  const std::vector<SingleQuery> v2 = MakeSingleQueries(bundle, o);
  ASSERT_EQ(v2.size(), 300u);
  int below = 0;
  for (const SingleQuery& q : v2) {
    ASSERT_GE(q.elevation * 180 / kPi, -15 - 1e-9);
    ASSERT_LT(q.elevation * 180 / kPi, 25);
    below += q.elevation < 0;
    EXPECT_EQ(q.strokes, 5);
    EXPECT_EQ(q.rare, q.random_match_share < o.rare_share);
  }
  EXPECT_NEAR(below / 300.0, 15.0 / 40, 0.1);  // the default range reaches below the figure
  // Version 1's range: the same frames and azimuths, elevations in [0, 15).
  EvalOptions v1 = o;
  v1.sim.elevation_min_deg = 0, v1.sim.elevation_max_deg = 15;
  EvalOptions natural = o;
  natural.sim.habits = HabitsOf(HabitRow::kNatural);
  const std::vector<SingleQuery> a = MakeSingleQueries(bundle, v1);
  const std::vector<SingleQuery> n = MakeSingleQueries(bundle, natural);
  std::set<int> counts;
  for (std::size_t i = 0; i < v2.size(); ++i) {
    EXPECT_EQ(a[i].frame, v2[i].frame);
    EXPECT_EQ(a[i].azimuth, v2[i].azimuth);
    EXPECT_GE(a[i].elevation, 0);
    EXPECT_LT(a[i].elevation * 180 / kPi, 15);
    EXPECT_EQ(n[i].frame, v2[i].frame);  // a habit changes the strokes only
    EXPECT_EQ(n[i].elevation, v2[i].elevation);
    EXPECT_EQ(n[i].random_match_share, v2[i].random_match_share);  // rarity: its own stream
    counts.insert(n[i].strokes);
  }
  EXPECT_EQ(counts, (std::set<int>{3, 4, 5, 6}));
  // Sequences keep their frames' poses for the posture-equivalent test.
  o.sequences = 20;
  for (const SequenceQuery& s : MakeSequenceQueries(bundle, o)) {
    ASSERT_EQ(s.poses.size(), s.frames.size());
    EXPECT_TRUE(MotionHoldsInOrder(bundle, 0, s.poses, 0.1));  // key postures every 1/3 s
  }
}

}  // namespace
}  // namespace sketchmo::eval
