// SPDX-License-Identifier: MIT
// Provisional candidates from a partial figure (core/retrieval/partial.h), against a plain
// reference written again here: the same measure computed with explicit centring, over every
// point, with the distinct-motion rule applied by sorting. Both scan kernels (the best this
// machine runs and the portable one) are checked, and against each other.
#include "core/retrieval/partial.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "core/projection/projection.h"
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

// The measure of one point under one labelling of the sketch.
double MeasureAt(const Bundle& b, const Posture2D& sketch, std::uint16_t known, std::size_t point,
                 int labelling) {
  const Posture2D q =
      ProjectPose(b.KeyposePose(b.point_keypose[point]), ViewAzimuth(b.point_view[point]));
  Posture2D s{};
  std::uint16_t mask = 0;
  for (int j = 0; j < kJointCount; ++j) {
    const int src = kLabellingJoint[labelling][j];
    s[j] = sketch[src];
    if (known >> src & 1u) mask |= static_cast<std::uint16_t>(1u << j);
  }
  return ReferenceMeasure(s, q, mask);
}

struct Ref {
  int motion;
  double fine;
};

std::vector<Ref> Reference(const Bundle& b, const Posture2D& sketch, std::uint16_t known) {
  std::vector<double> best(b.motions.size(), 1e30);
  for (std::size_t p = 0; p < b.point_count(); ++p) {
    const int m = b.keyposes[b.point_keypose[p]].motion;
    for (int l = 0; l < 4; ++l) best[m] = std::min(best[m], MeasureAt(b, sketch, known, p, l));
  }
  std::vector<Ref> out;
  for (std::size_t m = 0; m < best.size(); ++m) out.push_back({static_cast<int>(m), best[m]});
  std::sort(out.begin(), out.end(), [](const Ref& x, const Ref& y) { return x.fine < y.fine; });
  return out;
}

// Masks of 8 joints or more: the body and limbs as a visitor draws them, and odd ones (no body,
// one arm's elbow only, a mirrored pair of half limbs) that split the labellings unevenly.
constexpr std::uint16_t kMasks[] = {
    kBody | kArms,
    kBody | kLegs,
    kBody | kArms | kLegs,
    kBody | 1u << kLElbow | 1u << kLHand | 1u << kRKnee | 1u << kRFoot,
    kBody | kArms | 1u << kLKnee | 1u << kLFoot,
    kBody | kLegs | 1u << kRElbow,
    kArms | kLegs,
    kBody | 1u << kLElbow | 1u << kRHand | 1u << kLKnee | 1u << kRFoot,
    kBody | 1u << kRHand | kLegs,
};

class PartialTest : public ::testing::TestWithParam<PartialMatcher::Kernel> {
 protected:
  void SetUp() override {
    bundle_ = testing::MakeSyntheticBundle(30, 6);
    ASSERT_TRUE(IsOk(matcher_.Init(&bundle_, GetParam())));
  }
  Bundle bundle_;
  PartialMatcher matcher_;
};

// A random key posture seen from `azimuth`, jittered and scaled like a sketch.
Posture2D JitteredSketch(const Bundle& b, std::mt19937& rng, double azimuth) {
  std::normal_distribution<double> jitter(0, 0.03);
  const int kp = static_cast<int>(rng() % b.keyposes.size());
  Posture2D sketch = ProjectPose(b.KeyposePose(kp), azimuth);
  for (auto& p : sketch) p = {200 * (p.x + jitter(rng)), 200 * (p.y + jitter(rng))};
  return sketch;
}

// The matcher's candidates against the reference's: the same measures rank by rank, each
// candidate's point and labelling giving its measure, distinct motions.
void ExpectMatchesReference(const Bundle& b, const PartialMatcher& matcher, int trials,
                            unsigned seed) {
  std::mt19937 rng(seed);
  for (int trial = 0; trial < trials; ++trial) {
    const Posture2D sketch = JitteredSketch(b, rng, 0.3 * trial);
    for (std::uint16_t mask : kMasks) {
      std::array<Candidate, 5> got{};
      const int n = matcher.Query(sketch, mask, got);
      const std::vector<Ref> want = Reference(b, sketch, mask);
      ASSERT_EQ(n, 5);
      for (int i = 0; i < n; ++i) {
        // Distances agree to float rounding; ties could swap motions, so compare the measure.
        EXPECT_NEAR(got[i].fine, want[i].fine, 1e-4)
            << "trial " << trial << " mask " << mask << " rank " << i;
        EXPECT_NEAR(got[i].fine, MeasureAt(b, sketch, mask, got[i].point, got[i].labelling), 1e-4)
            << "trial " << trial << " mask " << mask << " rank " << i;
        EXPECT_EQ(b.point_keypose[got[i].point], got[i].keypose);
        EXPECT_EQ(b.point_view[got[i].point], got[i].view);
        EXPECT_EQ(b.keyposes[got[i].keypose].motion, got[i].motion);
      }
      for (int i = 1; i < n; ++i) EXPECT_NE(got[i].motion, got[i - 1].motion);
    }
  }
}

TEST_P(PartialTest, MatchesThePlainReferenceForEveryMaskOfBodyAndTwoLimbsOrMore) {
  ExpectMatchesReference(bundle_, matcher_, 16, 5);
}

// An odd number of key postures and another number of motions (a bundle always holds whole
// blocks: a block is one key posture's kViewCount views).
TEST_P(PartialTest, MatchesThePlainReferenceOnAnotherBundle) {
  const Bundle other = testing::MakeSyntheticBundle(7, 5, 23);
  PartialMatcher matcher;
  ASSERT_TRUE(IsOk(matcher.Init(&other, GetParam())));
  ASSERT_EQ(matcher.point_count(), 7u * 5 * kViewCount);
  ExpectMatchesReference(other, matcher, 8, 9);
}

// QueryKeyposes against the reference by key posture: each key posture at its best point and
// labelling, sorted, at most `cap` of one motion (greedy, as the sink keeps them).
TEST_P(PartialTest, KeyposesMatchThePlainReferenceWithAndWithoutAMotionCap) {
  std::mt19937 rng(17);
  int capped = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const Posture2D sketch = JitteredSketch(bundle_, rng, 0.5 * trial);
    const std::uint16_t mask = trial % 3 == 0 ? kBody | kArms | kLegs : kMasks[trial % 8];
    std::vector<Ref> per_keypose;  // motion and measure of each key posture
    for (std::size_t kp = 0; kp < bundle_.keyposes.size(); ++kp) {
      double best = 1e30;
      for (std::size_t p = kp * kViewCount; p < (kp + 1) * kViewCount; ++p)
        for (int l = 0; l < 4; ++l) best = std::min(best, MeasureAt(bundle_, sketch, mask, p, l));
      per_keypose.push_back({bundle_.keyposes[kp].motion, best});
    }
    std::sort(per_keypose.begin(), per_keypose.end(),
              [](const Ref& x, const Ref& y) { return x.fine < y.fine; });
    for (const int cap : {0, 2}) {
      std::vector<double> want;
      std::vector<int> held(bundle_.motions.size(), 0);
      for (const Ref& r : per_keypose) {
        if (want.size() == 20) break;
        if (cap > 0 && held[static_cast<std::size_t>(r.motion)] == cap) continue;
        ++held[static_cast<std::size_t>(r.motion)];
        want.push_back(r.fine);
      }
      std::array<Candidate, 20> got{};
      ASSERT_EQ(matcher_.QueryKeyposes(sketch, mask, cap, got), 20);
      std::vector<int> motions(bundle_.motions.size(), 0);
      for (int i = 0; i < 20; ++i) {
        EXPECT_NEAR(got[i].fine, want[static_cast<std::size_t>(i)], 1e-4)
            << "trial " << trial << " cap " << cap << " rank " << i;
        EXPECT_NEAR(got[i].fine, MeasureAt(bundle_, sketch, mask, got[i].point, got[i].labelling),
                    1e-4);
        EXPECT_EQ(bundle_.point_keypose[got[i].point], got[i].keypose);
        for (int j = 0; j < i; ++j) EXPECT_NE(got[j].keypose, got[i].keypose);
        ++motions[static_cast<std::size_t>(got[i].motion)];
      }
      const int most = *std::max_element(motions.begin(), motions.end());
      if (cap > 0) {
        EXPECT_LE(most, cap);
      }
      capped += cap == 0 && most > 2;  // the cap had something to do
    }
  }
  EXPECT_GT(capped, 0);
}

TEST_P(PartialTest, FindsTheDrawnPostureFirstFromItsBodyAndArmsAlone) {
  for (int kp = 0; kp < static_cast<int>(bundle_.keyposes.size()); kp += 7) {
    // Drawn from view 3, scaled and moved like a sketch; legs not drawn yet.
    Posture2D sketch = ProjectPose(bundle_.KeyposePose(kp), ViewAzimuth(3));
    for (auto& p : sketch) p = {900 + 300 * p.x, 500 + 300 * p.y};
    std::array<Candidate, 4> got{};
    ASSERT_EQ(matcher_.Query(sketch, kBody | kArms, got), 4);
    EXPECT_EQ(got[0].motion, bundle_.keyposes[kp].motion);
    EXPECT_EQ(got[0].keypose, kp);
    EXPECT_EQ(got[0].view, 3);
    EXPECT_NEAR(got[0].fine, 0, 1e-3);
  }
}

TEST_P(PartialTest, RefusesTooFewJointsAndNonFiniteOnes) {
  Posture2D sketch = ProjectPose(bundle_.KeyposePose(0), 0);
  std::array<Candidate, 4> got{};
  EXPECT_EQ(matcher_.Query(sketch, kBody | 1u << kLElbow | 1u << kLHand, got), 0);  // 6 joints
  sketch[kHead].x = std::nan("");
  EXPECT_EQ(matcher_.Query(sketch, kBody | kArms, got), 0);
  Posture2D flat{};  // every joint on one point
  EXPECT_EQ(matcher_.Query(flat, kBody | kArms | kLegs, got), 0);
}

TEST_P(PartialTest, QueryDoesNotAllocate) {
  const Posture2D sketch = ProjectPose(bundle_.KeyposePose(3), 1.0);
  std::array<Candidate, 4> got{};
  std::array<Candidate, kMaxPool> keyposes{};
  testing::AllocationScope scope;
  for (int i = 0; i < 10; ++i) {
    matcher_.Query(sketch, kBody | kLegs, got);
    matcher_.QueryKeyposes(sketch, kBody | kArms | kLegs, 4, keyposes);
  }
  EXPECT_EQ(scope.Count(), 0u);
}

INSTANTIATE_TEST_SUITE_P(Kernels, PartialTest,
                         ::testing::Values(PartialMatcher::Kernel::kBest,
                                           PartialMatcher::Kernel::kPortable),
                         [](const auto& info) {
                           return info.param == PartialMatcher::Kernel::kBest ? "Best" : "Portable";
                         });

// The kernels round alike (no FMA, the same operations in the same order), so they agree to
// the bit: the same candidates at the same floats.
TEST(PartialKernels, AgreeBitwise) {
  const Bundle bundle = testing::MakeSyntheticBundle(30, 6);
  PartialMatcher best, portable;
  ASSERT_TRUE(IsOk(best.Init(&bundle)));
  ASSERT_TRUE(IsOk(portable.Init(&bundle, PartialMatcher::Kernel::kPortable)));
  EXPECT_STREQ(portable.kernel(), "portable");
#if defined(__x86_64__)
  if (__builtin_cpu_supports("avx2")) {
    EXPECT_STREQ(best.kernel(), "avx2");
  }
#endif
  std::mt19937 rng(31);
  for (int trial = 0; trial < 20; ++trial) {
    const Posture2D sketch = JitteredSketch(bundle, rng, 0.7 * trial);
    for (std::uint16_t mask : kMasks) {
      std::array<Candidate, 8> a{}, b{};
      const int n = best.Query(sketch, mask, a);
      ASSERT_EQ(n, 8);
      ASSERT_EQ(portable.Query(sketch, mask, b), n);
      for (int i = 0; i < n; ++i) {
        EXPECT_EQ(a[i].point, b[i].point);
        EXPECT_EQ(a[i].labelling, b[i].labelling);
        EXPECT_EQ(a[i].fine, b[i].fine);  // bitwise
      }
      // By key posture too (with every joint drawn, its own kernel).
      std::array<Candidate, 24> ka{}, kb{};
      ASSERT_EQ(best.QueryKeyposes(sketch, mask, 3, ka), 24);
      ASSERT_EQ(portable.QueryKeyposes(sketch, mask, 3, kb), 24);
      for (int i = 0; i < 24; ++i) {
        EXPECT_EQ(ka[i].point, kb[i].point);
        EXPECT_EQ(ka[i].labelling, kb[i].labelling);
        EXPECT_EQ(ka[i].fine, kb[i].fine);
      }
    }
  }
}

}  // namespace
}  // namespace sketchmo
