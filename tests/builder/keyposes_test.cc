// SPDX-License-Identifier: MIT
#include "tools/builder/keyposes.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tools/builder/categories.h"

namespace sketchmo::builder {
namespace {

Pose3D Standing() {
  Pose3D p;
  for (int j = 0; j < kJointCount; ++j) p[j] = {0.1 * j, 1.0 + 0.05 * j, 0.0};
  return p;
}

// Independent check: reconstruct every frame by interpolating the kept ones, root-relative.
double ReconstructionError(const std::vector<Pose3D>& f, const std::vector<int>& kept) {
  double worst = 0;
  for (std::size_t s = 0; s + 1 < kept.size(); ++s) {
    const int a = kept[s], b = kept[s + 1];
    for (int i = a; i <= b; ++i) {
      const double t = b == a ? 0 : double(i - a) / (b - a);
      for (int j = 0; j < kJointCount; ++j) {
        auto rel = [&](int frame, auto get) { return get(f[frame][j]) - get(f[frame][kPelvis]); };
        auto x = [](const Point3& p) { return p.x; };
        auto y = [](const Point3& p) { return p.y; };
        auto z = [](const Point3& p) { return p.z; };
        const double dx = rel(a, x) + t * (rel(b, x) - rel(a, x)) - rel(i, x);
        const double dy = rel(a, y) + t * (rel(b, y) - rel(a, y)) - rel(i, y);
        const double dz = rel(a, z) + t * (rel(b, z) - rel(a, z)) - rel(i, z);
        worst = std::max(worst, std::sqrt(dx * dx + dy * dy + dz * dz));
      }
    }
  }
  return worst;
}

// A hand swinging on a circle of radius 0.3 m, 2 turns over 240 frames, while the whole body
// walks along x (which must not count).
std::vector<Pose3D> Swing() {
  std::vector<Pose3D> f;
  for (int i = 0; i < 240; ++i) {
    Pose3D p = Standing();
    const double a = 2 * 2 * M_PI * i / 240;
    p[kLHand] = {p[kLElbow].x + 0.3 * std::cos(a), p[kLElbow].y + 0.3 * std::sin(a), 0};
    for (Point3& q : p) q.x += 0.01 * i;
    f.push_back(p);
  }
  return f;
}

TEST(Keyposes, StillPoseKeepsOnlyTheEnds) {
  std::vector<Pose3D> f(100, Standing());
  for (int i = 0; i < 100; ++i)
    for (Point3& q : f[i]) q.z += 0.02 * i;  // moving root only
  const KeyposeResult r = ExtractKeyposes(f, std::vector<bool>(100, false), 0.01);
  EXPECT_EQ(r.frames, (std::vector<int>{0, 99}));
  EXPECT_NEAR(r.max_error_m, 0.0, 1e-12);
}

TEST(Keyposes, ErrorBoundHoldsAndTightensWithEpsilon) {
  const std::vector<Pose3D> f = Swing();
  const std::vector<bool> bad(f.size(), false);
  std::size_t previous = 0;
  for (double eps : {0.1, 0.05, 0.02, 0.005}) {
    const KeyposeResult r = ExtractKeyposes(f, bad, eps);
    EXPECT_LE(r.max_error_m, eps);
    EXPECT_NEAR(ReconstructionError(f, r.frames), r.max_error_m, 1e-12);
    EXPECT_EQ(r.frames.front(), 0);
    EXPECT_EQ(r.frames.back(), 239);
    EXPECT_GT(r.frames.size(), previous) << eps;
    previous = r.frames.size();
  }
  // A chord of a circle of radius r over angle th deviates r (1 - cos(th/2)); 2 turns with
  // eps = 0.02 need th <= 2 acos(1 - 0.02/0.3) = 0.73 rad, so at least 4 pi / 0.73 = 18 spans.
  EXPECT_GE(ExtractKeyposes(f, bad, 0.02).frames.size(), 18u);
}

TEST(Keyposes, BadFramesAreNeitherKeptNorMeasured) {
  std::vector<Pose3D> f = Swing();
  std::vector<bool> bad(f.size(), false);
  for (int i : {0, 1, 60, 61, 239}) {
    bad[i] = true;
    f[i] = Pose3D{};  // root at the origin, everything collapsed
  }
  const KeyposeResult r = ExtractKeyposes(f, bad, 0.02);
  for (int k : r.frames) EXPECT_FALSE(bad[k]) << k;
  EXPECT_EQ(r.frames.front(), 2);
  EXPECT_EQ(r.frames.back(), 238);
  EXPECT_LE(r.max_error_m, 0.02);
}

TEST(Keyposes, EmptyAndSingleFrame) {
  EXPECT_TRUE(ExtractKeyposes({}, {}, 0.05).frames.empty());
  EXPECT_EQ(ExtractKeyposes({Standing()}, {false}, 0.05).frames, std::vector<int>{0});
}

TEST(Categories, KeywordsGiveCategoryWords) {
  EXPECT_EQ(CategoriesOf("playground - forward jumps, turn around"), "jump");
  EXPECT_EQ(CategoriesOf("Walk"), "walk");
  EXPECT_EQ(CategoriesOf("run/jog, sudden stop"), "run");
  EXPECT_EQ(CategoriesOf("dance - small jetes, pirouette"), "jump dance");
  EXPECT_EQ(CategoriesOf("soccer - kick ball"), "soccer");
  EXPECT_EQ(CategoriesOf("karate - front kick"), "martial_arts");
  // Subject 135's karate trials, named by technique (assets/cmu/index.csv).
  for (const char* karate : {"Empi", "Front Kick", "Gedanbarai", "Heiansyodan", "Mawashigeri",
                             "Oiduki", "Syutouuke", "Yokogeri"})
    EXPECT_EQ(CategoriesOf(karate), "martial_arts") << karate;
  EXPECT_EQ(CategoriesOf("wash windows"), "everyday");
  EXPECT_EQ(CategoriesOf("laugh"), "everyday");  // 14_19, the one shipped trial with no word
  EXPECT_EQ(CategoriesOf("cartwheel"), "acrobatics");
  EXPECT_EQ(CategoriesOf(""), "");
}

}  // namespace
}  // namespace sketchmo::builder
