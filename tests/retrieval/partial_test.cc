// SPDX-License-Identifier: MIT
// Provisional candidates from a partial figure (core/retrieval/partial.h), against a plain
// reference written again here: the same measure computed with explicit centring, over every
// point, with the distinct-motion rule applied by sorting.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "core/projection/projection.h"
#include "core/retrieval/partial.h"
#include "core/sketch/sketch.h"
#include "tests/retrieval/synthetic_bundle.h"
#include "tests/support/alloc_counter.h"
#include "tests/support/result_assert.h"

namespace sketchmo {
namespace {

constexpr std::uint16_t kBody = 1u << kPelvis | 1u << kSpine | 1u << kNeck | 1u << kHead;
constexpr std::uint16_t kArms = 1u << kLElbow | 1u << kLHand | 1u << kRElbow | 1u << kRHand;
constexpr std::uint16_t kLegs = 1u << kLKnee | 1u << kLFoot | 1u << kRKnee | 1u << kRFoot;

// Relative RMS residual of the similarity alignment of q onto s over `mask`, centring both.
double ReferenceMeasure(const Posture2D& s, const Posture2D& q, std::uint16_t mask) {
  double sx = 0, sy = 0, qx = 0, qy = 0;
  int n = 0;
  for (int j = 0; j < kJointCount; ++j) {
    if (!(mask >> j & 1u)) continue;
    sx += s[j].x, sy += s[j].y, qx += q[j].x, qy += q[j].y;
    ++n;
  }
  sx /= n, sy /= n, qx /= n, qy /= n;
  double ss = 0, qq = 0, a = 0, b = 0;
  for (int j = 0; j < kJointCount; ++j) {
    if (!(mask >> j & 1u)) continue;
    const double u = s[j].x - sx, v = s[j].y - sy, x = q[j].x - qx, y = q[j].y - qy;
    ss += u * u + v * v;
    qq += x * x + y * y;
    a += u * x + v * y;
    b += v * x - u * y;
  }
  // Best scale and rotation: residual = ss - (a^2 + b^2) / qq.
  return std::sqrt(std::max(0.0, ss - (a * a + b * b) / qq) / ss);
}

struct Ref {
  int motion;
  double fine;
};

std::vector<Ref> Reference(const Bundle& b, const Posture2D& sketch, std::uint16_t known) {
  std::vector<double> best(b.motions.size(), 1e30);
  for (std::size_t p = 0; p < b.point_count(); ++p) {
    const Posture2D q = ProjectPose(b.KeyposePose(b.point_keypose[p]), ViewAzimuth(b.point_view[p]));
    for (int l = 0; l < 4; ++l) {
      Posture2D s{};
      std::uint16_t mask = 0;
      for (int j = 0; j < kJointCount; ++j) {
        const int src = kLabellingJoint[l][j];
        s[j] = sketch[src];
        if (known >> src & 1u) mask |= static_cast<std::uint16_t>(1u << j);
      }
      const int m = b.keyposes[b.point_keypose[p]].motion;
      best[m] = std::min(best[m], ReferenceMeasure(s, q, mask));
    }
  }
  std::vector<Ref> out;
  for (std::size_t m = 0; m < best.size(); ++m) out.push_back({static_cast<int>(m), best[m]});
  std::sort(out.begin(), out.end(), [](const Ref& x, const Ref& y) { return x.fine < y.fine; });
  return out;
}

class PartialTest : public ::testing::Test {
 protected:
  void SetUp() override {
    bundle_ = testing::MakeSyntheticBundle(30, 6);
    ASSERT_TRUE(IsOk(matcher_.Init(&bundle_)));
  }
  Bundle bundle_;
  PartialMatcher matcher_;
};

TEST_F(PartialTest, MatchesThePlainReferenceForEveryMaskOfBodyAndTwoLimbsOrMore) {
  std::mt19937 rng(5);
  std::normal_distribution<double> jitter(0, 0.03);
  const std::uint16_t masks[] = {
      kBody | kArms, kBody | kLegs, kBody | kArms | kLegs,
      kBody | 1u << kLElbow | 1u << kLHand | 1u << kRKnee | 1u << kRFoot,
  };
  for (int trial = 0; trial < 12; ++trial) {
    const int kp = static_cast<int>(rng() % bundle_.keyposes.size());
    Posture2D sketch = ProjectPose(bundle_.KeyposePose(kp), 0.3 * trial);
    for (auto& p : sketch) p = {200 * (p.x + jitter(rng)), 200 * (p.y + jitter(rng))};
    for (std::uint16_t mask : masks) {
      std::array<Candidate, 5> got{};
      const int n = matcher_.Query(sketch, mask, got);
      const std::vector<Ref> want = Reference(bundle_, sketch, mask);
      ASSERT_EQ(n, 5);
      for (int i = 0; i < n; ++i) {
        // Distances agree to float rounding; ties could swap motions, so compare the measure.
        EXPECT_NEAR(got[i].fine, want[i].fine, 1e-4) << "trial " << trial << " rank " << i;
        EXPECT_EQ(bundle_.keyposes[got[i].keypose].motion, got[i].motion);
      }
      for (int i = 1; i < n; ++i) EXPECT_NE(got[i].motion, got[i - 1].motion);
    }
  }
}

TEST_F(PartialTest, FindsTheDrawnPostureFirstFromItsBodyAndArmsAlone) {
  for (int kp = 0; kp < static_cast<int>(bundle_.keyposes.size()); kp += 7) {
    // Drawn from view 3, scaled and moved like a sketch; legs not drawn yet.
    Posture2D sketch = ProjectPose(bundle_.KeyposePose(kp), ViewAzimuth(3));
    for (auto& p : sketch) p = {900 + 300 * p.x, 500 + 300 * p.y};
    std::array<Candidate, 4> got{};
    ASSERT_EQ(matcher_.Query(sketch, kBody | kArms, got), 4);
    EXPECT_EQ(got[0].motion, bundle_.keyposes[kp].motion);
    EXPECT_NEAR(got[0].fine, 0, 1e-3);
  }
}

TEST_F(PartialTest, RefusesTooFewJointsAndNonFiniteOnes) {
  Posture2D sketch = ProjectPose(bundle_.KeyposePose(0), 0);
  std::array<Candidate, 4> got{};
  EXPECT_EQ(matcher_.Query(sketch, kBody | 1u << kLElbow | 1u << kLHand, got), 0);  // 6 joints
  sketch[kHead].x = std::nan("");
  EXPECT_EQ(matcher_.Query(sketch, kBody | kArms, got), 0);
  Posture2D flat{};  // every joint on one point
  EXPECT_EQ(matcher_.Query(flat, kBody | kArms | kLegs, got), 0);
}

TEST_F(PartialTest, QueryDoesNotAllocate) {
  const Posture2D sketch = ProjectPose(bundle_.KeyposePose(3), 1.0);
  std::array<Candidate, 4> got{};
  testing::AllocationScope scope;
  for (int i = 0; i < 10; ++i) matcher_.Query(sketch, kBody | kLegs, got);
  EXPECT_EQ(scope.Count(), 0u);
}

}  // namespace
}  // namespace sketchmo
