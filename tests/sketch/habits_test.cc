// SPDX-License-Identifier: MIT
// Natural drawing habits (issue 11) on real postures: key frames of the shipped corpus, seen
// and distorted by the evaluation's simulator (tools/eval/simulator.h), then drawn by a visitor
// with one habit (or a mix). Each row is compared with the paper style drawn by the same pen
// from the same distorted joints, so only the habit differs. A sketch is "right" when every
// labelled joint, for the best of the four left/right labellings, lies within kRightFraction of
// the figure's height from the joint it was drawn from.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "core/sketch/sketch.h"
#include "tests/support/alloc_counter.h"
#include "tools/eval/simulator.h"
#include "tools/mocap/motion.h"

namespace sketchmo {
namespace {

using eval::Rng;
using Stroke = std::vector<Point2>;
constexpr double kPi = std::numbers::pi;
constexpr double kRightFraction = 0.15;

Point2 Add(Point2 a, Point2 b) { return {a.x + b.x, a.y + b.y}; }
Point2 Sub(Point2 a, Point2 b) { return {a.x - b.x, a.y - b.y}; }
Point2 Scale(Point2 a, double k) { return {a.x * k, a.y * k}; }
double Dist(Point2 a, Point2 b) { return std::hypot(a.x - b.x, a.y - b.y); }
Point2 Unit(Point2 v) {
  const double n = std::hypot(v.x, v.y);
  return n > 0 ? Scale(v, 1.0 / n) : Point2{0, -1};
}

// The visitor's pen: samples every 3 px along a polyline, ends run on by up to 6% of the
// stroke, a smooth tremor of about a pixel (AR(1), as the evaluation's simulator).
Stroke Pen(std::vector<Point2> corners, Rng& rng) {
  double total = 0;
  for (std::size_t i = 1; i < corners.size(); ++i) total += Dist(corners[i - 1], corners[i]);
  if (corners.size() >= 2 && total > 0) {
    const Point2 a = Unit(Sub(corners[0], corners[1]));
    const Point2 b = Unit(Sub(corners.back(), corners[corners.size() - 2]));
    corners.front() = Add(corners.front(), Scale(a, rng.Uniform(0, 0.06) * total));
    corners.back() = Add(corners.back(), Scale(b, rng.Uniform(0, 0.06) * total));
  }
  Stroke out;
  for (std::size_t i = 1; i < corners.size(); ++i) {
    const double len = Dist(corners[i - 1], corners[i]);
    const int steps = std::max(1, static_cast<int>(len / 3.0));
    for (int k = 0; k < steps; ++k)
      out.push_back(Add(corners[i - 1], Scale(Sub(corners[i], corners[i - 1]), double(k) / steps)));
  }
  out.push_back(corners.back());
  Point2 noise{};
  for (Point2& p : out) {
    noise = {0.8 * noise.x + 0.6 * rng.Normal(), 0.8 * noise.y + 0.6 * rng.Normal()};
    p = Add(p, noise);
  }
  return out;
}

Stroke Reversed(Stroke s) {
  std::reverse(s.begin(), s.end());
  return s;
}

enum Habit : unsigned {
  kHeadLoop = 1u << 0,
  kHeadDot = 1u << 1,
  kHeadScribble = 1u << 2,
  kBodyAnywhere = 1u << 3,
  kArmsOneStroke = 1u << 4,
  kLegsOneStroke = 1u << 5,
};

struct Row {
  const char* name;
  unsigned habits;  // kMixed: each habit at random
};
constexpr unsigned kMixed = 1u << 31;

// The strokes of one figure (joints in screen pixels, y down), drawn with `habits`. Each part
// draws from its own generator seeded from `seed`, so that two rows drawn from the same seed
// differ only by their habits (paired rows: less noise between them).
std::vector<Stroke> DrawFigure(const Posture2D& j, double height, unsigned habits,
                               std::uint64_t seed) {
  Rng head_rng(seed * 8 + 1), body_rng(seed * 8 + 2), arms_rng(seed * 8 + 3),
      legs_rng(seed * 8 + 4), order_rng(seed * 8 + 5);
  Rng* part = &head_rng;
  std::vector<Stroke> limbs, extra;
  const auto gap = [&] {  // limbs start near, not on, the body
    Rng& rng = *part;
    const double a = rng.Uniform(0, 2 * kPi), r = rng.Uniform(0, 0.03) * height;
    return Point2{r * std::cos(a), r * std::sin(a)};
  };
  // Head: the body line stops at the head shape's edge, towards the neck.
  Rng& rng = head_rng;
  Point2 body_top = j[kHead];
  const Point2 down = Unit(Sub(j[kNeck], j[kHead]));
  const double neck_len = Dist(j[kNeck], j[kHead]);
  if (habits & kHeadLoop) {
    const double r = std::min(rng.Uniform(0.05, 0.09) * height, 0.8 * neck_len);
    const double aspect = rng.Uniform(0.8, 1.2), start = rng.Uniform(0, 2 * kPi);
    const double turns = rng.Uniform(0.92, 1.12), sense = rng.Chance(0.5) ? 1 : -1;
    std::vector<Point2> loop;
    for (int i = 0; i <= 40; ++i) {
      const double a = start + sense * turns * 2 * kPi * i / 40;
      loop.push_back({j[kHead].x + r * aspect * std::cos(a), j[kHead].y + r * std::sin(a)});
    }
    extra.push_back(Pen(loop, rng));
    body_top = Add(j[kHead], Scale(down, r));
  } else if (habits & kHeadDot) {
    const double r = rng.Uniform(2, 5);
    std::vector<Point2> dot;
    for (int i = 0; i <= 30; ++i) {
      const double a = 6 * kPi * i / 30, rr = r * i / 30;
      dot.push_back({j[kHead].x + rr * std::cos(a), j[kHead].y + rr * std::sin(a)});
    }
    extra.push_back(Pen(dot, rng));
    body_top = Add(j[kHead], Scale(down, r));
  } else if (habits & kHeadScribble) {
    const double r = std::min(rng.Uniform(0.04, 0.07) * height, 0.8 * neck_len);
    std::vector<Point2> zig;
    for (int i = 0; i < 10; ++i)
      zig.push_back({j[kHead].x + (i % 2 ? r : -r), j[kHead].y - r + 2 * r * i / 9.0});
    extra.push_back(Pen(zig, rng));
    body_top = Add(j[kHead], Scale(down, r));
  }
  Stroke body = Pen({body_top, j[kNeck], j[kSpine], j[kPelvis]}, body_rng);
  if (body_rng.Chance(0.5)) body = Reversed(body);
  part = &arms_rng;
  if (habits & kArmsOneStroke) {
    const Point2 neck = Add(j[kNeck], gap());
    limbs.push_back(Pen({j[kLHand], j[kLElbow], neck, j[kRElbow], j[kRHand]}, arms_rng));
  } else {
    limbs.push_back(Pen({Add(j[kNeck], gap()), j[kLElbow], j[kLHand]}, arms_rng));
    limbs.push_back(Pen({Add(j[kNeck], gap()), j[kRElbow], j[kRHand]}, arms_rng));
  }
  part = &legs_rng;
  if (habits & kLegsOneStroke) {
    const Point2 pelvis = Add(j[kPelvis], gap());
    limbs.push_back(Pen({j[kLFoot], j[kLKnee], pelvis, j[kRKnee], j[kRFoot]}, legs_rng));
  } else {
    limbs.push_back(Pen({Add(j[kPelvis], gap()), j[kLKnee], j[kLFoot]}, legs_rng));
    limbs.push_back(Pen({Add(j[kPelvis], gap()), j[kRKnee], j[kRFoot]}, legs_rng));
  }
  for (Stroke& l : limbs)
    if (order_rng.Chance(0.5)) l = Reversed(l);
  // Limbs and head in a random order; the body first, unless it may go anywhere.
  std::vector<Stroke> rest = limbs;
  rest.insert(rest.end(), extra.begin(), extra.end());
  for (std::size_t i = rest.size(); i > 1; --i)
    std::swap(rest[i - 1], rest[order_rng.Below(int(i))]);
  const std::size_t at = (habits & kBodyAnywhere) ? order_rng.Below(int(rest.size()) + 1) : 0;
  rest.insert(rest.begin() + static_cast<std::ptrdiff_t>(at), body);
  return rest;
}

std::vector<StrokeView> Views(const std::vector<Stroke>& strokes) {
  std::vector<StrokeView> v;
  for (const Stroke& s : strokes) v.push_back({s.data(), static_cast<int>(s.size())});
  return v;
}

// Largest joint error over the best of the four labellings, in pixels (`want` y up).
double WorstJointError(const Posture2D& got, const Posture2D& want) {
  double best = 1e300;
  for (const Posture2D& l : LeftRightLabellings(got)) {
    double worst = 0;
    for (int k = 0; k < kJointCount; ++k) worst = std::max(worst, Dist(l[k], want[k]));
    best = std::min(best, worst);
  }
  return best;
}

struct Tally {
  int drawn = 0, refused = 0, right = 0;
  double error_sum = 0;  // over labelled sketches, in figure heights
  std::array<int, kSketchStatusCount> by_status{};
  double RefusedPct() const { return 100.0 * refused / std::max(drawn, 1); }
  double RightPct() const { return 100.0 * right / std::max(drawn, 1); }
};

// Key frames of the shipped corpus: every 20th frame of each AMC trial.
std::vector<Pose3D> CorpusPoses() {
  std::vector<Pose3D> poses;
  for (const char* id : {"01_01", "02_01", "05_11", "07_05", "09_06", "104_41", "11_01", "131_04",
                         "135_06", "55_02", "87_03", "93_04"}) {
    const auto r = mocap::ImportMotionFile(
        std::string(SKETCHMO_SOURCE_DIR) + "/assets/cmu/amc/" + id + ".amc.gz", 120.0);
    if (!r.ok()) continue;
    const mocap::RawMotion& m = *r.value;
    for (std::size_t f = 0; f < m.frames.size(); f += 20)
      if (!m.bad_frame[f]) poses.push_back(m.frames[f]);
  }
  return poses;
}

TEST(SketchHabits, NaturalDrawingsAreUnderstoodAsWellAsThePaperStyle) {
  const std::vector<Pose3D> poses = CorpusPoses();
  ASSERT_GT(poses.size(), 200u);
  const std::array<Row, 10> rows = {{{"paper (simulator strokes)", 0},
                                     {"paper (same pen)", 0},
                                     {"head loop", kHeadLoop},
                                     {"head dot", kHeadDot},
                                     {"head scribble", kHeadScribble},
                                     {"body anywhere", kBodyAnywhere},
                                     {"arms one stroke", kArmsOneStroke},
                                     {"legs one stroke", kLegsOneStroke},
                                     {"arms+legs, 3 strokes", kArmsOneStroke | kLegsOneStroke},
                                     {"mixed", kMixed}}};
  std::array<Tally, rows.size()> tally{};
  Rng rng(20150104);
  const eval::SimulatorParams sim;
  std::size_t allocations = 0;
  double label_us_sum = 0, label_us_max = 0, progress_us_sum = 0, progress_us_max = 0;
  int progress_calls = 0;
  for (const Pose3D& pose : poses) {
    const double azimuth = rng.Uniform(0, 2 * kPi), elevation = rng.Uniform(0, 15) * kPi / 180;
    const eval::SimulatedSketch s = eval::SimulateSketch(pose, azimuth, elevation, sim, rng);
    const std::uint64_t pose_seed = rng.Next();
    Posture2D screen;
    for (int k = 0; k < kJointCount; ++k) screen[k] = {s.drawn[k].x, -s.drawn[k].y};
    const double height =
        Dist(s.drawn[kHead], s.drawn[kPelvis]) +
        0.5 * (Dist(s.drawn[kPelvis], s.drawn[kLKnee]) + Dist(s.drawn[kLKnee], s.drawn[kLFoot]) +
               Dist(s.drawn[kPelvis], s.drawn[kRKnee]) + Dist(s.drawn[kRKnee], s.drawn[kRFoot]));
    for (std::size_t r = 0; r < rows.size(); ++r) {
      unsigned habits = rows[r].habits;
      if (habits == kMixed) {
        habits = 0;
        for (const unsigned h : {kBodyAnywhere, kArmsOneStroke, kLegsOneStroke})
          if (rng.Chance(0.5)) habits |= h;
        const int head = rng.Below(4);
        if (head > 0) habits |= head == 1 ? kHeadLoop : head == 2 ? kHeadDot : kHeadScribble;
      }
      const std::vector<Stroke> strokes =
          r == 0 ? s.strokes : DrawFigure(screen, height, habits, pose_seed);
      const std::vector<StrokeView> views = Views(strokes);
      LabelledSketch out;
      const testing::AllocationScope scope;
      const auto t0 = std::chrono::steady_clock::now();
      const SketchStatus st = LabelSketch(views, {}, &out);
      const auto t1 = std::chrono::steady_clock::now();
      // As the kiosk would: progress after every stroke; the last one agrees with LabelSketch.
      SketchProgress progress;
      for (std::size_t k = 1; k <= views.size(); ++k) {
        const auto p0 = std::chrono::steady_clock::now();
        ReadSketchProgress({views.data(), k}, {}, &progress);
        const double us =
            std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - p0)
                .count();
        progress_us_max = std::max(progress_us_max, us);
        progress_us_sum += us;
        ++progress_calls;
      }
      allocations += scope.Count();
      const double label_us = std::chrono::duration<double, std::micro>(t1 - t0).count();
      label_us_max = std::max(label_us_max, label_us);
      label_us_sum += label_us;
      EXPECT_EQ(progress.complete, st == SketchStatus::kOk) << rows[r].name;
      Tally& t = tally[r];
      ++t.drawn;
      ++t.by_status[static_cast<int>(st)];
      if (st != SketchStatus::kOk) {
        ++t.refused;
        continue;
      }
      const double err = WorstJointError(out.joints, s.drawn) / height;
      t.error_sum += err;
      if (err <= kRightFraction) ++t.right;
    }
  }
  EXPECT_EQ(allocations, 0u);
  const int labelled = static_cast<int>(poses.size() * rows.size());
  std::printf(
      "LabelSketch: mean %.1f us, max %.1f us; ReadSketchProgress: mean %.1f us, max %.1f "
      "us (%d calls)\n",
      label_us_sum / labelled, label_us_max, progress_us_sum / progress_calls, progress_us_max,
      progress_calls);
  std::printf("%-28s %6s %8s %8s %10s\n", "habit", "drawn", "refused", "right", "mean err");
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const Tally& t = tally[r];
    std::printf("%-28s %6d %7.2f%% %7.2f%% %9.4f H\n", rows[r].name, t.drawn, t.RefusedPct(),
                t.RightPct(), t.error_sum / std::max(t.drawn - t.refused, 1));
    for (int k = 1; k < kSketchStatusCount; ++k)
      if (t.by_status[k] > 0)
        std::printf("    %4d  %s\n", t.by_status[k], SketchStatusMessage(SketchStatus(k)));
  }
  const Tally& paper = tally[1];
  int refused = 0, drawn = 0;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    EXPECT_GE(tally[r].RightPct(), paper.RightPct() - 1.0) << rows[r].name;
    refused += tally[r].refused;
    drawn += tally[r].drawn;
  }
  EXPECT_LE(100.0 * refused / drawn, 1.0);
}

}  // namespace
}  // namespace sketchmo
