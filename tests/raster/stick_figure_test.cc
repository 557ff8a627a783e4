// SPDX-License-Identifier: MIT
#include "core/raster/stick_figure.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "tests/raster/test_canvas.h"
#include "tests/support/alloc_counter.h"

namespace sketchmo::raster {
namespace {

using testing::GuardedCanvas;

constexpr double kPi = std::numbers::pi;

// A "T" with straight legs apart, y up, in joint order Pelvis, Spine, Neck, Head, LElbow, LHand,
// RElbow, RHand, LKnee, LFoot, RKnee, RFoot.
Posture2D TPose() {
  constexpr double kXY[kJointCount][2] = {{0, 0},  {0, 1},  {0, 2},  {0, 3},  {1, 2},   {2, 2},
                                          {-1, 2}, {-2, 2}, {1, -2}, {1, -4}, {-1, -2}, {-1, -4}};
  Posture2D p;
  for (int j = 0; j < kJointCount; ++j) p[j] = {kXY[j][0], kXY[j][1]};
  return p;
}

// Pixel bounds of everything with alpha > 0; empty (x0 > x1) when nothing was drawn.
RectI Touched(const GuardedCanvas& g) {
  int x0 = g.width(), y0 = g.height(), x1 = -1, y1 = -1;
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x)
      if (g.A(x, y) > 0) {
        x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
      }
  return {x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

TEST(StickFigureFit, HandWorkedScaleAndOffsets) {
  StickFigureStyle style;
  style.line_width = 6;
  style.head_fraction = 0.05f;
  style.margin = 0.05f;
  FigureFit fit;
  ASSERT_TRUE(FitFigure({-1, 0, 1, 4}, {100, 50, 200, 400}, style, &fit).ok());
  // margin 10; room 200 - 20 - 2 = 178 by 400 - 20 - 2 = 378; head 0.05 * 4 = 0.2 units.
  // Limits: (178 - 6) / 2 = 86, (378 - 6) / 4 = 93, 178 / 2.4 = 74.17, 378 / 4.4 = 85.9.
  // (head_fraction and margin are floats, 0.05f being 0.05 to 1.5e-8 relative.)
  EXPECT_NEAR(fit.scale, 178 / 2.4, 1e-5);
  EXPECT_NEAR(fit.head_radius, 178 / 2.4 * 0.2, 1e-4);
  EXPECT_NEAR(fit.offset_x, 200, 1e-9);                  // centre x 0 -> 100 + 200 / 2
  EXPECT_NEAR(fit.offset_y, 250 + 2 * 178 / 2.4, 1e-5);  // centre y 2 -> 50 + 400 / 2
}

TEST(StickFigureFit, TooSmallAndBadStyle) {
  FigureFit fit;
  StickFigureStyle style;
  style.line_width = 6;
  EXPECT_EQ(FitFigure({0, 0, 1, 1}, {0, 0, 5, 5}, style, &fit).status,
            RasterStatus::kTargetTooSmall);
  EXPECT_EQ(FitFigure({0, 0, 1, 1}, {0, 0, 0, 50}, style, &fit).status,
            RasterStatus::kTargetTooSmall);
  style.margin = 0.5f;
  EXPECT_EQ(FitFigure({0, 0, 1, 1}, {0, 0, 100, 100}, style, &fit).status, RasterStatus::kBadSize);
  EXPECT_STREQ(RasterStatusMessage(RasterStatus::kTargetTooSmall),
               "target rectangle is too small for the figure");
}

TEST(StickFigure, FittedFigureStaysInsideTheRectangleLessItsMargin) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  std::uniform_int_distribution<int> side(30, 240);
  for (int trial = 0; trial < 150; ++trial) {
    Posture2D p = trial == 0 ? TPose() : Posture2D{};
    if (trial > 0)
      for (Point2& q : p) q = {u(rng), u(rng) * (trial % 3 + 1)};
    const RectI target{side(rng) / 4, side(rng) / 4, side(rng), side(rng)};
    StickFigureStyle style;
    style.line_width = static_cast<float>(1 + trial % 9);
    style.head_fraction = trial % 2 ? 0.0f : 0.08f;
    style.margin = 0.1f;
    GuardedCanvas g(320, 320);
    const RasterResult r = DrawStickFigure(g.canvas(), p, target, style);
    if (r.status == RasterStatus::kTargetTooSmall) continue;
    ASSERT_TRUE(r.ok()) << RasterStatusMessage(r.status);
    const double m = style.margin * std::min(target.w, target.h);
    const RectI t = Touched(g);
    ASSERT_GT(t.w, 0);
    EXPECT_GE(t.x, target.x + m - 1e-9) << trial;
    EXPECT_GE(t.y, target.y + m - 1e-9) << trial;
    EXPECT_LE(t.x + t.w, target.x + target.w - m + 1e-9) << trial;
    EXPECT_LE(t.y + t.h, target.y + target.h - m + 1e-9) << trial;
    EXPECT_TRUE(g.GuardsIntact());
    // With no head the padding is the same everywhere, so the figure reaches the margin on
    // both ends of the axis that limits the scale (up to the 1 px AA border and rounding).
    if (style.head_fraction == 0.0f) {
      const double gap_x = (target.w - 2 * m) - t.w, gap_y = (target.h - 2 * m) - t.h;
      EXPECT_LE(std::min(gap_x, gap_y), 4.0) << trial;
    }
  }
}

TEST(StickFigure, LeftAndRightLimbsTakeTheirColours) {
  StickFigureStyle style;
  style.body = {255, 255, 255, 255};
  style.left = {0, 0, 255, 255};
  style.right = {255, 0, 0, 255};
  style.line_width = 8;
  const RectI target{0, 0, 200, 300};
  FigureFit fit;
  ASSERT_TRUE(FitFigure(PostureBounds(TPose()), target, style, &fit).ok());
  auto at = [&](double x, double y) {
    return std::pair<int, int>{static_cast<int>(fit.offset_x + fit.scale * x),
                               static_cast<int>(fit.offset_y - fit.scale * y)};
  };
  for (bool sides : {true, false}) {
    style.colour_sides = sides;
    GuardedCanvas g(200, 300, {0, 0, 0, 255});
    ASSERT_TRUE(DrawStickFigure(g.canvas(), TPose(), target, style).ok());
    const auto [lx, ly] = at(1.5, 2);  // middle of the left forearm
    const auto [rx, ry] = at(-1, -3);  // middle of the right shin
    const auto [bx, by] = at(0, 0.5);  // middle of Pelvis -> Spine
    EXPECT_EQ(g.R(lx, ly), sides ? 0 : 255);
    EXPECT_EQ(g.At(lx, ly)[2], 255);
    EXPECT_EQ(g.R(rx, ry), 255);
    EXPECT_EQ(g.At(rx, ry)[2], sides ? 0 : 255);
    EXPECT_EQ(g.At(bx, by)[1], 255);
    const auto [hx, hy] = at(0, 3);  // the head disc
    EXPECT_EQ(g.At(hx, hy)[1], 255);
    const auto [ox, oy] = at(1.5, 0);  // between the arm and the leg: background
    EXPECT_EQ(g.R(ox, oy), 0);
  }
}

TEST(StickFigure, TranslucentSingleColourFigureHasNoDarkJoints) {
  StickFigureStyle style;
  style.colour_sides = false;
  style.body = {0, 0, 0, 128};
  style.line_width = 10;
  GuardedCanvas g(200, 300, {255, 255, 255, 255});
  ASSERT_TRUE(DrawStickFigure(g.canvas(), TPose(), {0, 0, 200, 300}, style).ok());
  std::uint8_t darkest = 255;
  for (int y = 0; y < 300; ++y)
    for (int x = 0; x < 200; ++x) darkest = std::min(darkest, g.R(x, y));
  EXPECT_EQ(darkest, 127);  // one blend of 50% black over white, even where bones meet
}

TEST(StickFigure, NonFinitePostureDrawsNothing) {
  GuardedCanvas g(100, 100);
  const std::vector<std::uint8_t> before = g.bytes();
  Posture2D p = TPose();
  p[kRKnee].x = std::numeric_limits<double>::quiet_NaN();
  const RasterResult r = DrawStickFigure(g.canvas(), p, {0, 0, 100, 100}, StickFigureStyle{});
  EXPECT_EQ(r.status, RasterStatus::kNonFiniteInput);
  EXPECT_EQ(r.index, kRKnee);
  p[kRKnee].x = std::numeric_limits<double>::infinity();
  EXPECT_EQ(DrawStickFigure(g.canvas(), p, {0, 0, 100, 100}, StickFigureStyle{}).index, kRKnee);
  EXPECT_EQ(g.bytes(), before);
}

TEST(StickFigure, TargetPartlyOffCanvasIsClipped) {
  GuardedCanvas g(150, 100);
  ASSERT_TRUE(DrawStickFigure(g.canvas(), TPose(), {-100, -50, 300, 300}, {}).ok());
  EXPECT_TRUE(g.GuardsIntact());
  EXPECT_GT(g.Sum(3), 100.0);  // the part on the canvas was drawn
  GuardedCanvas off(50, 50);
  const std::vector<std::uint8_t> before = off.bytes();
  EXPECT_TRUE(DrawStickFigure(off.canvas(), TPose(), {60, 0, 100, 100}, {}).ok());
  EXPECT_EQ(off.bytes(), before);
}

TEST(StickFigure, AllJointsOnOnePointIsADotAtTheCentre) {
  GuardedCanvas g(60, 40);
  Posture2D p;
  for (Point2& q : p) q = {7, 7};
  StickFigureStyle style;
  style.line_width = 6;
  style.colour_sides = false;  // one union: three groups would blend their AA edges thrice
  ASSERT_TRUE(DrawStickFigure(g.canvas(), p, {0, 0, 60, 40}, style).ok());
  EXPECT_EQ(g.A(30, 20), 255);
  EXPECT_EQ(g.A(29, 19), 255);
  EXPECT_EQ(g.A(34, 20), 0);  // radius 3 disc around (30, 20): 4.5 away
  EXPECT_NEAR(g.Sum(3), kPi * 9, 0.03 * kPi * 9);
}

TEST(OrbitProjection, FrontSideAndTopViews) {
  Pose3D pose;
  for (Point3& q : pose) q = {1, 2, 3};  // pelvis at (1, 2, 3)
  pose[kLHand] = {2, 2, 3};              // +X
  pose[kHead] = {1, 3, 3};               // +Y
  pose[kLFoot] = {1, 2, 4};              // +Z, towards the azimuth-0 camera
  struct Case {
    double az, el;
    Point2 hand, head, foot;
  };
  const double h = std::sqrt(0.5);
  const Case cases[] = {
      {0, 0, {1, 0}, {0, 1}, {0, 0}},         // front: X right, Y up
      {kPi / 2, 0, {0, 0}, {0, 1}, {-1, 0}},  // from +X: right is -Z
      {0, kPi / 2, {1, 0}, {0, 0}, {0, -1}},  // from above: up on screen is -Z
      {kPi / 4, 0, {h, 0}, {0, 1}, {-h, 0}},  // the builder's view D_2
      {0, kPi / 4, {1, 0}, {0, h}, {0, -h}},  // 45 degrees above
  };
  for (const Case& k : cases) {
    Posture2D out;
    ASSERT_TRUE(ProjectOrbit(pose, {k.az, k.el}, &out).ok());
    EXPECT_NEAR(out[kPelvis].x, 0, 1e-12);
    EXPECT_NEAR(out[kPelvis].y, 0, 1e-12);
    EXPECT_NEAR(out[kLHand].x, k.hand.x, 1e-12) << k.az << " " << k.el;
    EXPECT_NEAR(out[kLHand].y, k.hand.y, 1e-12);
    EXPECT_NEAR(out[kHead].x, k.head.x, 1e-12);
    EXPECT_NEAR(out[kHead].y, k.head.y, 1e-12);
    EXPECT_NEAR(out[kLFoot].x, k.foot.x, 1e-12);
    EXPECT_NEAR(out[kLFoot].y, k.foot.y, 1e-12);
  }
}

TEST(OrbitProjection, NonFiniteInputLeavesOutputUntouched) {
  Pose3D pose{};
  pose[kLKnee].z = std::numeric_limits<double>::quiet_NaN();
  Posture2D out;
  out[0] = {-5, -5};
  EXPECT_EQ(ProjectOrbit(pose, {}, &out).index, kLKnee);
  pose[kLKnee].z = 0;
  EXPECT_EQ(ProjectOrbit(pose, {std::numeric_limits<double>::infinity(), 0}, &out).status,
            RasterStatus::kNonFiniteInput);
  EXPECT_EQ(out[0].x, -5);
}

TEST(StickFigureBounds, PostureBoundsAndUnion) {
  const Bounds2 b = PostureBounds(TPose());
  EXPECT_EQ(b.x0, -2);
  EXPECT_EQ(b.x1, 2);
  EXPECT_EQ(b.y0, -4);
  EXPECT_EQ(b.y1, 3);
  const Bounds2 u = Union(b, {-1, -9, 5, 0});
  EXPECT_EQ(u.x0, -2);
  EXPECT_EQ(u.y0, -9);
  EXPECT_EQ(u.x1, 5);
  EXPECT_EQ(u.y1, 3);
}

TEST(StickFigureAllocation, FitProjectAndDrawAllocateNothing) {
  GuardedCanvas g(300, 300);
  Pose3D pose;
  for (int j = 0; j < kJointCount; ++j) pose[j] = {0.1 * j, 0.2 * (j % 5), -0.05 * j};
  sketchmo::testing::AllocationScope scope;
  Posture2D p;
  ASSERT_TRUE(ProjectOrbit(pose, {0.3, 0.2}, &p).ok());
  FigureFit fit;
  ASSERT_TRUE(FitFigure(PostureBounds(p), {0, 0, 300, 300}, {}, &fit).ok());
  ASSERT_TRUE(DrawStickFigure(g.canvas(), p, fit, {0, 0, 300, 300}, {}).ok());
  ASSERT_TRUE(DrawStickFigure(g.canvas(), TPose(), {10, 10, 200, 280}, {}).ok());
  EXPECT_EQ(scope.Count(), 0u);
}

// Four orbit views, a pressure stroke and a ring on one canvas: each draws inside its own
// cell and nothing outside the canvas. Set SKETCHMO_RASTER_PPM to a folder to also get the
// picture to look at.
TEST(StickFigureVisual, SampleSceneDrawsEveryPartInItsCell) {
  GuardedCanvas g(640, 360, {20, 24, 32, 255});
  Pose3D pose;
  pose[kPelvis] = {0, 1, 0};
  pose[kSpine] = {0, 1.3, 0};
  pose[kNeck] = {0, 1.55, 0};
  pose[kHead] = {0, 1.8, 0};
  pose[kLElbow] = {0.3, 1.35, 0.1};
  pose[kLHand] = {0.45, 1.6, 0.2};
  pose[kRElbow] = {-0.25, 1.3, 0};
  pose[kRHand] = {-0.3, 1.05, 0.1};
  pose[kLKnee] = {0.12, 0.55, 0.15};
  pose[kLFoot] = {0.1, 0.1, 0};
  pose[kRKnee] = {-0.12, 0.55, -0.05};
  pose[kRFoot] = {-0.2, 0.1, -0.2};
  for (int k = 0; k < 4; ++k) {
    Posture2D p;
    ASSERT_TRUE(ProjectOrbit(pose, {k * kPi / 4, 0.3}, &p).ok());
    StickFigureStyle style;
    style.line_width = 5;
    ASSERT_TRUE(DrawStickFigure(g.canvas(), p, {k * 160, 0, 160, 240}, style).ok());
  }
  std::vector<StrokePoint> stroke;
  for (int i = 0; i < 300; ++i) {
    const double t = i / 299.0;
    stroke.push_back({static_cast<float>(20 + 600 * t),
                      static_cast<float>(300 + 40 * std::sin(12 * t)),
                      static_cast<float>(2 + 10 * std::sin(kPi * t))});
  }
  ASSERT_TRUE(DrawPolyline(g.canvas(), stroke, {255, 255, 255, 140}).ok());
  ASSERT_TRUE(DrawRing(g.canvas(), {600, 40}, 25, 3, {255, 220, 0, 255}).ok());
  EXPECT_TRUE(g.GuardsIntact());
  // Every figure cell has figure pixels (brighter than the background's red of 20).
  for (int k = 0; k < 4; ++k) {
    int lit = 0;
    for (int y = 0; y < 240; ++y)
      for (int x = k * 160; x < (k + 1) * 160; ++x) lit += g.R(x, y) > 60;
    EXPECT_GT(lit, 500) << "cell " << k;
  }
  EXPECT_GT(g.R(320, 289), 100);  // the stroke at t = 0.5: y = 300 + 40 sin(6) = 288.8
  if (const char* dir = std::getenv("SKETCHMO_RASTER_PPM"))
    g.WritePpm(std::string(dir) + "/raster_sample.ppm");
}

}  // namespace
}  // namespace sketchmo::raster
