// SPDX-License-Identifier: MIT
#include "core/raster/raster.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "tests/raster/test_canvas.h"
#include "tests/support/alloc_counter.h"

namespace sketchmo::raster {
namespace {

using testing::GuardedCanvas;

constexpr Rgba kWhite{255, 255, 255, 255};
constexpr Rgba kClear{0, 0, 0, 0};
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInfF = std::numeric_limits<float>::infinity();
constexpr double kPi = std::numbers::pi;

// On a transparent canvas an opaque white shape leaves its coverage in the alpha channel.

TEST(RasterLine, HorizontalLineCoverageProfile) {
  GuardedCanvas g(64, 40);
  ASSERT_TRUE(DrawLine(g.canvas(), {10, 20.5f}, {50, 20.5f}, 4, kWhite).ok());
  // Radius 2 about y = 20.5; row centres are 0, 1, 2, 3 away: coverage 2.5 - d clamped.
  const int expected[] = {0, 128, 255, 255, 255, 128, 0};
  for (int i = 0; i < 7; ++i) EXPECT_EQ(g.A(30, 17 + i), expected[i]) << "row " << 17 + i;
  EXPECT_EQ(g.R(30, 20), 255);  // straight alpha: the colour itself, not darkened
  // Round caps: (51.5, 20.5) is 1.5 from the end (full), (52.5, 20.5) 2.5 (none);
  // (51.5, 19.5) is sqrt(3.25) = 1.80278 away: 2.5 - 1.80278 = 0.69722 -> 178.
  EXPECT_EQ(g.A(51, 20), 255);
  EXPECT_EQ(g.A(52, 20), 0);
  EXPECT_EQ(g.A(51, 19), 178);
  EXPECT_EQ(g.A(8, 20), 255);
  EXPECT_EQ(g.A(7, 20), 0);
  EXPECT_TRUE(g.GuardsIntact());
}

TEST(RasterDisc, AreaIsPiRSquaredWithinOnePercent) {
  for (float r : {5.0f, 12.3f, 40.0f}) {
    GuardedCanvas g(100, 100);
    ASSERT_TRUE(FillDisc(g.canvas(), {50.3f, 49.7f}, r, kWhite).ok());
    const double area = kPi * r * r;
    EXPECT_NEAR(g.Sum(3), area, 0.01 * area) << "r = " << r;
    EXPECT_EQ(g.A(50, 49), 255);
    EXPECT_EQ(g.A(50 + static_cast<int>(r) + 2, 49), 0);
  }
}

TEST(RasterLine, ZeroLengthSegmentIsADisc) {
  GuardedCanvas line(40, 40), disc(40, 40);
  ASSERT_TRUE(DrawLine(line.canvas(), {20.2f, 19.6f}, {20.2f, 19.6f}, 11, kWhite).ok());
  ASSERT_TRUE(FillDisc(disc.canvas(), {20.2f, 19.6f}, 5.5f, kWhite).ok());
  EXPECT_EQ(line.bytes(), disc.bytes());
  EXPECT_NEAR(line.Sum(3), kPi * 5.5 * 5.5, 0.01 * kPi * 5.5 * 5.5);
}

TEST(RasterClip, LinesCompletelyOffCanvasWriteNothing) {
  GuardedCanvas g(50, 50);
  const std::vector<std::uint8_t> before = g.bytes();
  const Canvas c = g.canvas();
  EXPECT_TRUE(DrawLine(c, {-100, -100}, {-10, -40}, 8, kWhite).ok());
  EXPECT_TRUE(DrawLine(c, {60, 10}, {200, 30}, 8, kWhite).ok());
  // Radius 5 ending at y = -6: row 0's centre is 6.5 away, beyond the 5.5 reach.
  EXPECT_TRUE(DrawLine(c, {10, -20}, {40, -6}, 10, kWhite).ok());
  EXPECT_TRUE(DrawLine(c, {-1e9f, 1e9f}, {1e9f, 2e9f}, 8, kWhite).ok());
  EXPECT_TRUE(FillDisc(c, {-6, 25}, 5, kWhite).ok());
  EXPECT_TRUE(DrawRing(c, {80, 80}, 20, 3, kWhite).ok());
  EXPECT_TRUE(FillRect(c, {50, 0, 10, 10}, kWhite).ok());
  const StrokePoint stroke[] = {{-50, 60, 4}, {100, 70, 8}, {120, -10, 2}};
  EXPECT_TRUE(DrawPolyline(c, stroke, kWhite).ok());
  EXPECT_EQ(g.bytes(), before);
}

TEST(RasterClip, ShapesAcrossEveryEdgeStayInside) {
  GuardedCanvas g(40, 30);
  const Canvas c = g.canvas();
  ASSERT_TRUE(DrawLine(c, {-20, 15}, {60, 15}, 9, kWhite).ok());
  ASSERT_TRUE(DrawLine(c, {20, -20}, {20, 50}, 9, kWhite).ok());
  ASSERT_TRUE(DrawLine(c, {-5, -5}, {45, 35}, 5, kWhite).ok());
  ASSERT_TRUE(FillDisc(c, {0, 0}, 10, kWhite).ok());
  ASSERT_TRUE(FillDisc(c, {40, 30}, 10, kWhite).ok());
  ASSERT_TRUE(DrawRing(c, {40, 0}, 12, 4, kWhite).ok());
  ASSERT_TRUE(FillRect(c, {-3.5f, 25.5f, 100, 100}, kWhite).ok());
  const StrokePoint stroke[] = {{-10, 5, 6}, {45, 8, 12}, {-10, 28, 3}};
  ASSERT_TRUE(DrawPolyline(c, stroke, kWhite).ok());
  ASSERT_TRUE(DrawLine(c, {-1e30f, 3}, {1e30f, 3}, 3, kWhite).ok());
  EXPECT_TRUE(g.GuardsIntact());
  // The edge pixels themselves were drawn.
  EXPECT_EQ(g.A(0, 0), 255);
  EXPECT_EQ(g.A(39, 29), 255);
  EXPECT_EQ(g.A(0, 15), 255);
  EXPECT_EQ(g.A(39, 15), 255);
  EXPECT_EQ(g.A(20, 0), 255);
  EXPECT_EQ(g.A(20, 29), 255);
  EXPECT_EQ(g.A(39, 0), 0);  // inside the ring's hole
  EXPECT_EQ(g.A(39, 10), 255);
}

TEST(RasterClip, FarAwayEndpointsDrawTheSameAsNearOnes) {
  GuardedCanvas far(100, 40), near(100, 40);
  ASSERT_TRUE(DrawLine(far.canvas(), {-1e9f, 20.5f}, {1e9f, 20.5f}, 4, kWhite).ok());
  ASSERT_TRUE(DrawLine(near.canvas(), {-10, 20.5f}, {110, 20.5f}, 4, kWhite).ok());
  EXPECT_EQ(far.bytes(), near.bytes());
  GuardedCanvas far_diag(100, 100), near_diag(100, 100);
  ASSERT_TRUE(DrawLine(far_diag.canvas(), {-1e7f, -1e7f}, {1e7f, 1e7f}, 6, kWhite).ok());
  ASSERT_TRUE(DrawLine(near_diag.canvas(), {-20, -20}, {120, 120}, 6, kWhite).ok());
  int worst = 0;
  for (int y = 0; y < 100; ++y)
    for (int x = 0; x < 100; ++x)
      worst = std::max(worst, std::abs(far_diag.A(x, y) - near_diag.A(x, y)));
  EXPECT_LE(worst, 2);
  EXPECT_EQ(far_diag.A(50, 50), 255);
}

TEST(RasterBadInput, NonFiniteCoordinatesAreIgnored) {
  for (float bad : {kNaN, kInfF, -kInfF}) {
    GuardedCanvas g(30, 30);
    const std::vector<std::uint8_t> before = g.bytes();
    const Canvas c = g.canvas();
    EXPECT_EQ(DrawLine(c, {bad, 3}, {10, 10}, 4, kWhite).status, RasterStatus::kNonFiniteInput);
    EXPECT_EQ(DrawLine(c, {3, 3}, {10, bad}, 4, kWhite).status, RasterStatus::kNonFiniteInput);
    EXPECT_EQ(FillDisc(c, {bad, bad}, 4, kWhite).status, RasterStatus::kNonFiniteInput);
    EXPECT_EQ(DrawRing(c, {10, bad}, 4, 1, kWhite).status, RasterStatus::kNonFiniteInput);
    EXPECT_EQ(FillRect(c, {0, 0, bad, 5}, kWhite).status, RasterStatus::kNonFiniteInput);
    const StrokePoint stroke[] = {{1, 1, 2}, {5, 5, 2}, {bad, 9, 2}, {20, 20, 2}};
    const RasterResult r = DrawPolyline(c, stroke, kWhite);
    EXPECT_EQ(r.status, RasterStatus::kNonFiniteInput);
    EXPECT_EQ(r.index, 2);  // where: the first bad point
    const Vec2 pts[] = {{1, 1}, {bad, 2}};
    EXPECT_EQ(DrawPolyline(c, pts, 3, kWhite).index, 1);
    const Capsule caps[] = {{{1, 1}, {2, 2}, 1, 1}, {{1, 1}, {2, bad}, 1, 1}};
    EXPECT_EQ(FillCapsules(c, caps, kWhite).index, 1);
    EXPECT_EQ(g.bytes(), before);
  }
  EXPECT_STREQ(RasterStatusMessage(RasterStatus::kNonFiniteInput), "coordinate is not finite");
}

TEST(RasterBadInput, BadSizesAreRejected) {
  GuardedCanvas g(30, 30);
  const std::vector<std::uint8_t> before = g.bytes();
  const Canvas c = g.canvas();
  EXPECT_EQ(DrawLine(c, {1, 1}, {9, 9}, -1, kWhite).status, RasterStatus::kBadSize);
  EXPECT_EQ(DrawLine(c, {1, 1}, {9, 9}, kNaN, kWhite).status, RasterStatus::kBadSize);
  EXPECT_EQ(FillDisc(c, {1, 1}, 1e6f, kWhite).status, RasterStatus::kBadSize);
  EXPECT_EQ(DrawRing(c, {1, 1}, 5, -1, kWhite).status, RasterStatus::kBadSize);
  const StrokePoint stroke[] = {{1, 1, 2}, {5, 5, -2}};
  EXPECT_EQ(DrawPolyline(c, stroke, kWhite).index, 1);
  EXPECT_EQ(g.bytes(), before);
}

TEST(RasterBadInput, BadCanvasIsRejected) {
  std::uint8_t px[64] = {};
  EXPECT_EQ(Clear(Canvas{nullptr, 4, 4, 16}, kWhite).status, RasterStatus::kBadCanvas);
  EXPECT_EQ(Clear(Canvas{px, 0, 4, 16}, kWhite).status, RasterStatus::kBadCanvas);
  EXPECT_EQ(Clear(Canvas{px, 4, 4, 15}, kWhite).status, RasterStatus::kBadCanvas);
  EXPECT_EQ(DrawLine(Canvas{px, 4, -1, 16}, {0, 0}, {1, 1}, 1, kWhite).status,
            RasterStatus::kBadCanvas);
  EXPECT_EQ(px[0], 0);
  EXPECT_TRUE(ValidateCanvas(Canvas{px, 4, 4, 16}).ok());
}

TEST(RasterBlend, HalfAlphaOverKnownBackgrounds) {
  const Rgba red_half{255, 0, 0, 128};
  struct Case {
    Rgba background, expected;
  };
  // Opaque blue: a = 128/255, so r = 255 a = 128, b = 255 (1 - a) = 127, alpha stays 255.
  // Transparent: the straight colour is kept and the alpha becomes 128.
  // Half-transparent blue: weights 128 (src) and 128 * 127 / 255 (dst) over 255 * 191.75:
  //   alpha 192, r = 255 * 128 / 191.75 = 170, b = 255 * 63.75 / 191.75 = 85.
  const Case cases[] = {{{0, 0, 255, 255}, {128, 0, 127, 255}},
                        {{0, 0, 0, 0}, {255, 0, 0, 128}},
                        {{0, 0, 255, 128}, {170, 0, 85, 192}}};
  for (const Case& k : cases) {
    GuardedCanvas g(4, 4, k.background);
    ASSERT_TRUE(FillRect(g.canvas(), {0, 0, 4, 4}, red_half).ok());
    const std::uint8_t* p = g.At(2, 1);
    EXPECT_EQ(p[0], k.expected.r);
    EXPECT_EQ(p[1], k.expected.g);
    EXPECT_EQ(p[2], k.expected.b);
    EXPECT_EQ(p[3], k.expected.a);
  }
  // An opaque colour at full coverage replaces the pixel exactly.
  GuardedCanvas g(4, 4, {9, 99, 199, 77});
  ASSERT_TRUE(FillRect(g.canvas(), {0, 0, 4, 4}, {12, 34, 56, 255}).ok());
  EXPECT_EQ(g.At(3, 3)[0], 12);
  EXPECT_EQ(g.At(3, 3)[1], 34);
  EXPECT_EQ(g.At(3, 3)[2], 56);
  EXPECT_EQ(g.At(3, 3)[3], 255);
}

TEST(RasterRect, FractionalEdgesGetAreaCoverage) {
  GuardedCanvas g(20, 12);
  ASSERT_TRUE(FillRect(g.canvas(), {10.25f, 5.5f, 3.5f, 2}, kWhite).ok());
  // Columns 10..13 covered 0.75, 1, 1, 0.75; rows 5..7 covered 0.5, 1, 0.5.
  EXPECT_EQ(g.A(10, 5), 96);  // 0.375
  EXPECT_EQ(g.A(11, 5), 128);
  EXPECT_EQ(g.A(10, 6), 191);  // 0.75
  EXPECT_EQ(g.A(11, 6), 255);
  EXPECT_EQ(g.A(13, 7), 96);
  EXPECT_EQ(g.A(14, 6), 0);
  EXPECT_EQ(g.A(9, 6), 0);
  EXPECT_EQ(g.A(11, 4), 0);
  EXPECT_EQ(g.A(11, 8), 0);
  EXPECT_NEAR(g.Sum(3), 7.0, 0.02);
  EXPECT_TRUE(FillRect(g.canvas(), {3, 3, 0, 5}, kWhite).ok());  // empty: nothing
  EXPECT_EQ(g.A(3, 4), 0);
}

TEST(RasterRing, BandCoverageAndArea) {
  GuardedCanvas g(100, 100);
  ASSERT_TRUE(DrawRing(g.canvas(), {50.5f, 50.5f}, 20, 3, kWhite).ok());
  EXPECT_EQ(g.A(50, 50), 0);    // centre: in the hole
  EXPECT_EQ(g.A(68, 50), 255);  // 18 from the centre: inside the band [17, 20]
  EXPECT_EQ(g.A(67, 50), 128);  // 17: the inner edge, half
  EXPECT_EQ(g.A(70, 50), 128);  // 20: the outer edge, half
  EXPECT_EQ(g.A(71, 50), 0);
  const double area = kPi * (20 * 20 - 17 * 17);
  EXPECT_NEAR(g.Sum(3), area, 0.01 * area);
}

TEST(RasterClear, FillsEveryPixelAndNoPadding) {
  GuardedCanvas g(13, 7);
  ASSERT_TRUE(Clear(g.canvas(), {1, 2, 3, 4}).ok());
  for (int y = 0; y < 7; ++y)
    for (int x = 0; x < 13; ++x) {
      ASSERT_EQ(g.At(x, y)[0], 1);
      ASSERT_EQ(g.At(x, y)[3], 4);
    }
  EXPECT_TRUE(g.GuardsIntact());
}

TEST(RasterCrop, DrawingIntoACropStaysInIt) {
  GuardedCanvas g(40, 40);
  const Canvas crop = Crop(g.canvas(), {10, 5, 20, 100});
  EXPECT_EQ(crop.width, 20);
  EXPECT_EQ(crop.height, 35);
  ASSERT_TRUE(FillDisc(crop, {0, 0}, 60, kWhite).ok());
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 40; ++x) {
      const bool inside = x >= 10 && x < 30 && y >= 5;
      ASSERT_EQ(g.A(x, y), inside ? 255 : 0) << x << "," << y;
    }
  const Canvas none = Crop(g.canvas(), {50, 0, 10, 10});
  EXPECT_EQ(none.width, 0);
  EXPECT_EQ(FillDisc(none, {0, 0}, 5, kWhite).status, RasterStatus::kBadCanvas);
  EXPECT_TRUE(g.GuardsIntact());
}

TEST(RasterPolyline, TranslucentJoinsAreBlendedOnce) {
  const Rgba ink{0, 0, 0, 128};
  // One segment over white: full coverage gives 255 * 127 / 255 = 127, the darkest possible.
  GuardedCanvas single(80, 60, kWhite);
  ASSERT_TRUE(DrawLine(single.canvas(), {10, 10}, {40, 40}, 12, ink).ok());
  std::uint8_t single_min = 255;
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < 80; ++x) single_min = std::min(single_min, single.R(x, y));
  EXPECT_EQ(single_min, 127);

  const Vec2 corner[] = {{10, 10}, {40, 40}, {70, 10}};
  // Also a sharp turn and an arc of many short segments.
  std::vector<Vec2> arc;
  for (int i = 0; i <= 100; ++i) {
    const double t = kPi * i / 100;
    arc.push_back(
        {static_cast<float>(40 + 20 * std::cos(t)), static_cast<float>(30 + 20 * std::sin(t))});
  }
  const Vec2 hairpin[] = {{10, 30}, {70, 32}, {12, 36}};
  for (std::span<const Vec2> pts : {std::span<const Vec2>(corner), std::span<const Vec2>(arc),
                                    std::span<const Vec2>(hairpin)}) {
    GuardedCanvas g(80, 60, kWhite);
    ASSERT_TRUE(DrawPolyline(g.canvas(), pts, 12, ink).ok());
    std::uint8_t darkest = 255;
    for (int y = 0; y < 60; ++y)
      for (int x = 0; x < 80; ++x) darkest = std::min(darkest, g.R(x, y));
    EXPECT_EQ(darkest, single_min);
  }
  // Drawn as separate lines, the corner's join is blended twice: 127 * 127 / 255 = 63.
  GuardedCanvas naive(80, 60, kWhite);
  ASSERT_TRUE(DrawLine(naive.canvas(), corner[0], corner[1], 12, ink).ok());
  ASSERT_TRUE(DrawLine(naive.canvas(), corner[1], corner[2], 12, ink).ok());
  EXPECT_EQ(naive.R(40, 39), 63);
}

TEST(RasterPolyline, WidthVariesAlongTheStroke) {
  GuardedCanvas g(100, 60);
  const StrokePoint stroke[] = {{10, 30.5f, 4}, {90, 30.5f, 12}};
  ASSERT_TRUE(DrawPolyline(g.canvas(), stroke, kWhite).ok());
  auto column = [&](int x) {
    double s = 0;
    for (int y = 0; y < 60; ++y) s += g.A(x, y) / 255.0;
    return s;
  };
  // The straight sides are tangent to both end discs (k = (2 - 6) / 80 = -0.05): at s along the
  // axis a pixel t away has coverage 2.5 + 0.05 s - 0.99875 t. At s = 10.5 the rows at t = 3
  // get 0.0288 (7/255), at s = 40.5 the rows at t = 4 get 0.5300 (135/255).
  EXPECT_NEAR(column(20), 5 + 2 * 7 / 255.0, 1e-9);
  EXPECT_NEAR(column(50), 7 + 2 * 135 / 255.0, 1e-9);
  EXPECT_TRUE(g.GuardsIntact());
}

TEST(RasterPolyline, OnePointIsADiscAndNoneIsNothing) {
  GuardedCanvas poly(30, 30), disc(30, 30);
  const StrokePoint one[] = {{15, 14.5f, 9}};
  ASSERT_TRUE(DrawPolyline(poly.canvas(), one, kWhite).ok());
  ASSERT_TRUE(FillDisc(disc.canvas(), {15, 14.5f}, 4.5f, kWhite).ok());
  EXPECT_EQ(poly.bytes(), disc.bytes());
  GuardedCanvas empty(30, 30);
  const std::vector<std::uint8_t> before = empty.bytes();
  EXPECT_TRUE(DrawPolyline(empty.canvas(), std::span<const StrokePoint>(), kWhite).ok());
  EXPECT_EQ(empty.bytes(), before);
}

TEST(RasterCapsules, TaperedSegmentContainedInItsBigEndIsThatDisc) {
  GuardedCanvas caps(40, 40), disc(40, 40);
  const Capsule inside[] = {{{20, 20}, {22, 20}, 8, 3}};  // 2 apart, radii differ by 5
  ASSERT_TRUE(FillCapsules(caps.canvas(), inside, kWhite).ok());
  ASSERT_TRUE(FillDisc(disc.canvas(), {20, 20}, 8, kWhite).ok());
  EXPECT_EQ(caps.bytes(), disc.bytes());
}

// Outside a tapered segment, the distance to it is the smallest |p - c(t)| - r(t) over the discs
// interpolated along it; found by search, that checks the tangent-side formula pixel by pixel
// wherever the coverage is partial or zero.
TEST(RasterCapsules, TaperedCoverageMatchesDistanceToDiscs) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<float> pos(5, 55), rad(0, 12);
  for (int trial = 0; trial < 20; ++trial) {
    const Capsule c{{pos(rng), pos(rng)}, {pos(rng), pos(rng)}, rad(rng), rad(rng)};
    GuardedCanvas g(60, 60);
    ASSERT_TRUE(FillCapsules(g.canvas(), std::span<const Capsule>(&c, 1), kWhite).ok());
    int checked = 0;
    for (int y = 0; y < 60; ++y)
      for (int x = 0; x < 60; ++x) {
        const double px = x + 0.5, py = y + 0.5;
        auto f = [&](double t) {
          const double cx = c.a.x + t * (c.b.x - c.a.x), cy = c.a.y + t * (c.b.y - c.a.y);
          return std::hypot(px - cx, py - cy) - (c.ra + t * (c.rb - c.ra));
        };
        // f is convex in t (a norm of an affine map minus an affine map): ternary search.
        double lo = 0, hi = 1;
        for (int i = 0; i < 40; ++i) {
          const double m1 = lo + (hi - lo) / 3, m2 = hi - (hi - lo) / 3;
          if (f(m1) < f(m2)) {
            hi = m2;
          } else {
            lo = m1;
          }
        }
        const double d = std::min({f(0), f(1), f(0.5 * (lo + hi))});
        if (d < 0.02) continue;  // inside: the sampled minimum is not the distance there
        const double expected = std::clamp(0.5 - d, 0.0, 1.0) * 255;
        ASSERT_NEAR(g.A(x, y), expected, 1.5) << trial << " at " << x << "," << y;
        ++checked;
      }
    EXPECT_GT(checked, 100);
  }
}

// Random shapes, many partly or far off a small odd-sized canvas: nothing outside is written.
TEST(RasterClip, RandomShapesNeverWriteOutside) {
  std::mt19937 rng(29);
  std::uniform_real_distribution<float> pos(-80, 160), rad(0, 40), far(-1e8f, 1e8f);
  for (int size : {1, 2, 37}) {
    GuardedCanvas g(size, size + 2);
    const Canvas c = g.canvas();
    for (int i = 0; i < 300; ++i) {
      const Vec2 a{pos(rng), pos(rng)};
      const Vec2 b = i % 5 == 0 ? Vec2{far(rng), far(rng)} : Vec2{pos(rng), pos(rng)};
      const Rgba col{static_cast<std::uint8_t>(i), 80, 160, static_cast<std::uint8_t>(i * 7)};
      ASSERT_TRUE(DrawLine(c, a, b, rad(rng), col).ok());
      ASSERT_TRUE(FillDisc(c, a, rad(rng), col).ok());
      ASSERT_TRUE(DrawRing(c, b, rad(rng), rad(rng) / 4, col).ok());
      ASSERT_TRUE(FillRect(c, {a.x, a.y, b.x - a.x, b.y - a.y}, col).ok());
      const StrokePoint stroke[] = {{a.x, a.y, rad(rng)}, {b.x, b.y, rad(rng)}, {a.y, a.x, 0}};
      ASSERT_TRUE(DrawPolyline(c, stroke, col).ok());
    }
    EXPECT_TRUE(g.GuardsIntact()) << size;
  }
}

TEST(RasterAllocation, DrawingAllocatesNothing) {
  GuardedCanvas g(200, 150);
  const Canvas c = g.canvas();
  std::vector<StrokePoint> stroke;
  for (int i = 0; i < 300; ++i) {
    stroke.push_back({static_cast<float>(10 + i * 0.6),
                      static_cast<float>(75 + 40 * std::sin(i * 0.05)),
                      static_cast<float>(2 + (i % 7))});
  }
  const Capsule caps[] = {{{10, 10}, {100, 120}, 3, 6}};
  sketchmo::testing::AllocationScope scope;
  ASSERT_TRUE(Clear(c, {10, 20, 30, 255}).ok());
  ASSERT_TRUE(FillRect(c, {5.5f, 6.5f, 100, 20}, {200, 0, 0, 128}).ok());
  ASSERT_TRUE(DrawLine(c, {0, 0}, {199, 149}, 7, kWhite).ok());
  ASSERT_TRUE(FillDisc(c, {100, 75}, 30, {0, 255, 0, 200}).ok());
  ASSERT_TRUE(DrawRing(c, {100, 75}, 40, 4, kWhite).ok());
  ASSERT_TRUE(DrawPolyline(c, stroke, {0, 0, 255, 100}).ok());
  ASSERT_TRUE(FillCapsules(c, caps, kWhite).ok());
  EXPECT_EQ(scope.Count(), 0u);
}

}  // namespace
}  // namespace sketchmo::raster
