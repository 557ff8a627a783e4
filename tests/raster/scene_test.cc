// SPDX-License-Identifier: MIT
// The playback scene's primitives (soft ellipses, faded unions) and the floor, shadow and
// trails, checked on pixel values.
#include "core/raster/scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tests/raster/test_canvas.h"
#include "tests/support/alloc_counter.h"

namespace sketchmo::raster {
namespace {

using testing::GuardedCanvas;

constexpr Rgba kWhite{255, 255, 255, 255};
constexpr Rgba kGround{40, 40, 40, 255};

// On a transparent canvas an opaque white shape leaves its coverage in the alpha channel.

TEST(RasterSoftEllipse, FullySoftFadesLinearlyFromTheCentre) {
  GuardedCanvas g(100, 60);
  ASSERT_TRUE(FillSoftEllipse(g.canvas(), {50.5f, 30.5f}, 20, 10, 1.0f, kWhite).ok());
  EXPECT_EQ(g.A(50, 30), 255);       // q = 0
  EXPECT_NEAR(g.A(60, 30), 128, 1);  // q = 10 / 20 = 0.5
  EXPECT_NEAR(g.A(50, 35), 128, 1);  // q = 5 / 10 = 0.5
  EXPECT_NEAR(g.A(65, 30), 64, 1);   // q = 0.75: 0.25 -> 63.75
  EXPECT_EQ(g.A(70, 30), 0);         // on the rim
  EXPECT_EQ(g.A(50, 40), 0);
  EXPECT_EQ(g.A(80, 30), 0);  // outside
  EXPECT_TRUE(g.GuardsIntact());
}

TEST(RasterSoftEllipse, HardEdgeHasAOnePixelRamp) {
  GuardedCanvas g(100, 60);
  ASSERT_TRUE(FillSoftEllipse(g.canvas(), {50.5f, 30.5f}, 20, 10, 0.0f, kWhite).ok());
  // soft = 1 / min(rx, ry) = 0.1: full up to q = 0.9.
  EXPECT_EQ(g.A(65, 30), 255);       // q = 0.75
  EXPECT_NEAR(g.A(69, 30), 128, 1);  // q = 0.95: 0.05 / 0.1
  EXPECT_EQ(g.A(50, 38), 255);       // q = 0.8
  EXPECT_NEAR(g.A(50, 39), 255, 1);  // q = 0.9: just full
  EXPECT_EQ(g.A(50, 40), 0);         // q = 1: the rim
}

TEST(RasterSoftEllipse, TranslucentShadowDarkensAnOpaqueFloor) {
  GuardedCanvas g(60, 60, kGround);
  ASSERT_TRUE(FillSoftEllipse(g.canvas(), {30.5f, 30.5f}, 20, 20, 1.0f, {0, 0, 0, 128}).ok());
  EXPECT_EQ(g.R(30, 30), 20);  // 40 * (255 - 128) / 255 = 19.9
  EXPECT_EQ(g.A(30, 30), 255);
  EXPECT_EQ(g.R(55, 30), 40);  // outside: the floor as it was
}

TEST(RasterSoftEllipse, BadInput) {
  GuardedCanvas g(20, 20);
  EXPECT_EQ(FillSoftEllipse(g.canvas(), {NAN, 1}, 5, 5, 0.5f, kWhite).status,
            RasterStatus::kNonFiniteInput);
  EXPECT_EQ(FillSoftEllipse(g.canvas(), {5, 5}, 5, 5, 1.5f, kWhite).status, RasterStatus::kBadSize);
  EXPECT_TRUE(FillSoftEllipse(g.canvas(), {5, 5}, 0, 5, 0.5f, kWhite).ok());
  EXPECT_EQ(g.Sum(3), 0.0);
}

TEST(RasterFadedCapsules, CoverageScaledByTheFalloff) {
  GuardedCanvas g(120, 60);
  const Capsule line{{0, 30.5f}, {120, 30.5f}, 2, 2};
  ASSERT_TRUE(FillCapsulesFaded(g.canvas(), {&line, 1}, kWhite, {{60.5f, 30.5f}, 20, 20}).ok());
  EXPECT_EQ(g.A(60, 30), 255);       // the centre
  EXPECT_NEAR(g.A(70, 30), 128, 1);  // q = 0.5
  EXPECT_NEAR(g.A(50, 30), 128, 1);
  EXPECT_EQ(g.A(80, 30), 0);   // the rim
  EXPECT_EQ(g.A(100, 30), 0);  // the line goes on, the falloff does not
  EXPECT_EQ(g.A(60, 33), 0);   // beside the line
  EXPECT_TRUE(g.GuardsIntact());
}

TEST(RasterFadedCapsules, CrossingLinesBlendOnce) {
  GuardedCanvas g(60, 60, kGround);
  const Capsule cross[2] = {{{0, 30.5f}, {60, 30.5f}, 2, 2}, {{30.5f, 0}, {30.5f, 60}, 2, 2}};
  ASSERT_TRUE(
      FillCapsulesFaded(g.canvas(), cross, {255, 255, 255, 100}, {{30.5f, 30.5f}, 10000, 10000})
          .ok());
  // Where they cross and where only one passes, the same blend: 40 + 215 * 100 / 255 (the
  // falloff is ~1 everywhere here).
  EXPECT_EQ(g.R(30, 30), g.R(45, 30));
  EXPECT_EQ(g.R(30, 30), g.R(30, 15));
  EXPECT_NEAR(g.R(30, 30), 124, 1);
}

TEST(RasterVeil, SameAsAFullCanvasRectangle) {
  // Opaque pixels (the fast path) and translucent ones (the exact blend), against FillRect.
  for (Rgba background : {Rgba{40, 90, 200, 255}, Rgba{40, 90, 200, 128}}) {
    GuardedCanvas veiled(70, 9, background), filled(70, 9, background);
    ASSERT_TRUE(FillDisc(veiled.canvas(), {20, 4}, 6, {250, 10, 10, 255}).ok());
    ASSERT_TRUE(FillDisc(filled.canvas(), {20, 4}, 6, {250, 10, 10, 255}).ok());
    const Rgba veil{22, 26, 34, 170};
    ASSERT_TRUE(Veil(veiled.canvas(), veil).ok());
    ASSERT_TRUE(FillRect(filled.canvas(), {0, 0, 70, 9}, veil).ok());
    EXPECT_EQ(veiled.bytes(), filled.bytes());
    EXPECT_TRUE(veiled.GuardsIntact());
  }
  GuardedCanvas g(4, 4, {40, 90, 200, 255});
  ASSERT_TRUE(Veil(g.canvas(), {0, 0, 0, 255}).ok());
  EXPECT_EQ(g.R(2, 2), 0);
  EXPECT_EQ(g.A(2, 2), 255);
  // (255 * 0 + 40 * 127 + 127) / 255 -> 20 for a half-black veil.
  GuardedCanvas h(4, 4, {40, 90, 200, 255});
  ASSERT_TRUE(Veil(h.canvas(), {0, 0, 0, 128}).ok());
  EXPECT_EQ(h.R(1, 1), 20);
}

// A person standing at (1, *, -2) facing +Z: feet on y = 0, pelvis at 1 m, head at 1.7 m.
Pose3D Standing(double x = 1.0, double z = -2.0, double lift = 0.0) {
  Pose3D p{};
  auto at = [&](int j, double dx, double y) { p[j] = {x + dx, y + lift, z}; };
  at(kPelvis, 0, 1.0);
  at(kSpine, 0, 1.2);
  at(kNeck, 0, 1.5);
  at(kHead, 0, 1.7);
  at(kLElbow, 0.3, 1.3);
  at(kLHand, 0.5, 1.2);
  at(kRElbow, -0.3, 1.3);
  at(kRHand, -0.5, 1.2);
  at(kLKnee, 0.1, 0.5);
  at(kLFoot, 0.1, 0.0);
  at(kRKnee, -0.1, 0.5);
  at(kRFoot, -0.1, 0.0);
  return p;
}

// 100 pixels a metre, the pelvis at pixel (200, 150).
constexpr FigureFit kFit{100, 200, 150, 6};

FloorStyle ShadowOnly() {
  FloorStyle s;
  s.grid.a = 0;
  return s;
}

FloorStyle GridOnly() {
  FloorStyle s;
  s.shadow.a = 0;
  s.grid = {255, 255, 255, 255};
  return s;
}

TEST(PlaybackFloor, ShadowLiesUnderTheFeet) {
  GuardedCanvas g(400, 300, kGround);
  const Pose3D pose = Standing();
  const OrbitCamera cam{0.0, 0.3};
  ASSERT_TRUE(DrawFloor(g.canvas(), pose, 0.0, kFit, cam, {0, 0, 400, 300}, ShadowOnly()).ok());
  // The feet on screen: x = 200 -+ 10, y = 150 + 100 * ce (1 m below the pelvis, foreshortened
  // by the elevation, ce = cos 0.3).
  const double foot_y = 150 + 100 * std::cos(0.3);
  EXPECT_LT(g.R(200, static_cast<int>(foot_y)), 30);  // darkened below the figure
  EXPECT_LT(g.R(190, static_cast<int>(foot_y)), 35);
  EXPECT_EQ(g.R(200, 60), 40);                        // the head's height: no shadow
  EXPECT_EQ(g.R(200, 150), 40);                       // the pelvis
  EXPECT_EQ(g.R(300, static_cast<int>(foot_y)), 40);  // a metre aside: beyond the 0.4 m shadow
  FloorPlacement at;
  ASSERT_TRUE(PlaceFloor(pose, 0.0, kFit, cam, ShadowOnly(), &at).ok());
  EXPECT_NEAR(at.centre.x, 200.0, 1e-3);
  EXPECT_NEAR(at.centre.y, foot_y, 1e-3);
  EXPECT_NEAR(at.shadow_rx, 40.0, 1e-3);
  EXPECT_NEAR(at.shadow_ry, 40.0 * std::sin(0.3), 1e-3);
  EXPECT_EQ(at.shadow_alpha, 120);
  EXPECT_TRUE(g.GuardsIntact());
}

TEST(PlaybackFloor, ShadowSpreadsAndFadesAsTheFigureRises) {
  FloorPlacement ground, air;
  const OrbitCamera cam{0.0, 0.3};
  ASSERT_TRUE(PlaceFloor(Standing(), 0.0, kFit, cam, {}, &ground).ok());
  ASSERT_TRUE(PlaceFloor(Standing(1, -2, 1.0), 0.0, kFit, cam, {}, &air).ok());
  EXPECT_DOUBLE_EQ(air.lift_m, 1.0);
  EXPECT_NEAR(air.shadow_rx, ground.shadow_rx * 1.8, 1e-3);
  EXPECT_EQ(air.shadow_alpha, 40);  // 120 / (1 + 2)
  // The floor stays where it was: one metre further below the (raised) pelvis.
  EXPECT_NEAR(air.centre.y - ground.centre.y, 100 * std::cos(0.3), 1e-3);
}

TEST(PlaybackFloor, GridTurnsWithTheOrbit) {
  // Seen from azimuth 0 the world lines x = k * 0.5 m are vertical on the screen: the line
  // x = 1.5 m is 50 px right of the pelvis (x = 1 m), at pixel column 250, over many rows.
  const Pose3D pose = Standing();
  auto lit_rows = [&](double azimuth, int column) {
    GuardedCanvas g(400, 300, kGround);
    EXPECT_TRUE(
        DrawFloor(g.canvas(), pose, 0.0, kFit, {azimuth, 0.5}, {0, 0, 400, 300}, GridOnly()).ok());
    int n = 0;
    for (int y = 0; y < 300; ++y) n += g.R(column, y) > 45;
    return n;
  };
  const int straight = lit_rows(0.0, 250);
  EXPECT_GT(straight, 60);  // 2 x 3 m x 100 px x sin 0.5, faded at the ends
  // Turned by 30 degrees the lines run slanted: the column crosses them in a few rows each.
  const int turned = lit_rows(std::numbers::pi / 6, 250);
  EXPECT_LT(turned, straight / 3);
  // A quarter turn brings the other family of lines (z = k * 0.5 m) to the vertical: the
  // line z = -2.5 m (0.5 m behind the figure) is 50 px left of it... or right, seen from +X.
  const int quarter =
      std::max(lit_rows(std::numbers::pi / 2, 250), lit_rows(std::numbers::pi / 2, 150));
  EXPECT_GT(quarter, 60);
}

TEST(PlaybackFloor, GridFadesTowardsItsRim) {
  GuardedCanvas g(400, 300, kGround);
  ASSERT_TRUE(
      DrawFloor(g.canvas(), Standing(), 0.0, kFit, {0.0, 0.5}, {0, 0, 400, 300}, GridOnly()).ok());
  FloorPlacement at;
  ASSERT_TRUE(PlaceFloor(Standing(), 0.0, kFit, {0.0, 0.5}, GridOnly(), &at).ok());
  const int row = static_cast<int>(at.centre.y);
  // Lines at columns 250 (0.5 m out) and 400 - 1 (beyond 2 m): brighter near the figure.
  EXPECT_GT(g.R(250, row), g.R(350, row));
  EXPECT_GT(g.R(350, row), 40);
}

TEST(PlaybackFloor, ClippedAndBadInput) {
  GuardedCanvas g(400, 300, kGround);
  ASSERT_TRUE(
      DrawFloor(g.canvas(), Standing(), 0.0, kFit, {0.0, 0.3}, {0, 0, 400, 200}, ShadowOnly())
          .ok());
  for (int y = 200; y < 300; ++y) ASSERT_EQ(g.R(200, y), 40) << y;  // the shadow is below 200
  Pose3D bad = Standing();
  bad[kLHand].y = NAN;
  const RasterResult r = DrawFloor(g.canvas(), bad, 0.0, kFit, {0.0, 0.3}, {0, 0, 400, 300}, {});
  EXPECT_EQ(r.status, RasterStatus::kNonFiniteInput);
  EXPECT_EQ(r.index, kLHand);
  FloorStyle zero_cell;
  zero_cell.cell_m = 0;
  EXPECT_EQ(DrawFloor(g.canvas(), Standing(), 0.0, kFit, {}, {0, 0, 400, 300}, zero_cell).status,
            RasterStatus::kBadSize);
}

TEST(PlaybackTrail, TaperedStrokeAlongThePath) {
  GuardedCanvas g(400, 300);
  // A hand moving right along 1 m at the pelvis' height, seen from the front.
  Point3 path[11];
  for (int i = 0; i <= 10; ++i) path[i] = {1.0 + 0.1 * i, 1.0, -2.0};
  ASSERT_TRUE(
      DrawTrail(g.canvas(), path, {1, 1, -2}, kFit, {0, 0}, {0, 0, 400, 300}, 10, kWhite).ok());
  // From pixel (200, 150) (oldest, width 0) to (300, 150) (newest, width 10).
  EXPECT_EQ(g.A(298, 150), 255);
  EXPECT_EQ(g.A(298, 153), 255);  // ~5 px half width near the new end: row centre 3.5 away
  EXPECT_EQ(g.A(298, 156), 0);    // 5.5 away
  EXPECT_EQ(g.A(210, 154), 0);    // thin near the old end
  EXPECT_GT(g.A(250, 150), 200);
  EXPECT_EQ(g.A(250, 170), 0);
  EXPECT_EQ(g.A(150, 150), 0);
  // One point, or none: nothing.
  GuardedCanvas h(400, 300);
  ASSERT_TRUE(
      DrawTrail(h.canvas(), {path, 1}, {1, 1, -2}, kFit, {0, 0}, {0, 0, 400, 300}, 10, kWhite)
          .ok());
  EXPECT_EQ(h.Sum(3), 0.0);
  Point3 too_long[kMaxTrailPoints + 1]{};
  EXPECT_EQ(DrawTrail(h.canvas(), too_long, {}, kFit, {0, 0}, {0, 0, 400, 300}, 10, kWhite).status,
            RasterStatus::kBadSize);
}

TEST(PlaybackSceneAllocation, FloorAndTrailAllocateNothing) {
  GuardedCanvas g(400, 300, kGround);
  Point3 path[20];
  for (int i = 0; i < 20; ++i) path[i] = {1.0 + 0.05 * i, 1.0, -2.0};
  sketchmo::testing::AllocationScope scope;
  ASSERT_TRUE(DrawFloor(g.canvas(), Standing(), 0.0, kFit, {0.4, 0.3}, {0, 0, 400, 300}, {}).ok());
  ASSERT_TRUE(
      DrawTrail(g.canvas(), path, {1, 1, -2}, kFit, {0.4, 0.3}, {0, 0, 400, 300}, 8, kWhite).ok());
  ASSERT_TRUE(FillSoftEllipse(g.canvas(), {100, 100}, 50, 20, 0.5f, kWhite).ok());
  EXPECT_EQ(scope.Count(), 0u);
}

}  // namespace
}  // namespace sketchmo::raster
