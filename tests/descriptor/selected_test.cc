// SPDX-License-Identifier: MIT
// ComputeSelected against ComputeDescriptor, its reference: bitwise equal dimensions and the
// same status over random and degenerate postures, selections and parameters; and the engine's
// query features, which it now makes, against the full descriptor's selected entries.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "core/bundle/bundle.h"
#include "core/descriptor/descriptor.h"
#include "core/retrieval/retrieval.h"
#include "core/sketch/sketch.h"
#include "tests/retrieval/synthetic_bundle.h"
#include "tests/support/alloc_counter.h"

namespace sketchmo {
namespace {

constexpr float kSentinel = -7.0f;  // never a descriptor value
constexpr double kPi = std::numbers::pi;

// Postures of several kinds, `kind` chosen by the caller: 0 uniform in [-1, 1]; 1 small
// integers (coincident joints, zero-length lines, values on bin and sector edges); 2 a few
// spots near one another (collapsed bodies, H's fallbacks); 3 uniform at a random scale from
// 1e-300 to 1e300 (underflowing and overflowing squares); 4 all on one point but one joint.
Posture2D MakePosture(std::mt19937& rng, int kind) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> small(-2, 2), spot(0, 3), joint(0, kJointCount - 1);
  Posture2D p;
  switch (kind) {
    case 0:
      for (Point2& q : p) q = {u(rng), u(rng)};
      break;
    case 1:
      for (Point2& q : p) q = {double(small(rng)), double(small(rng))};
      break;
    case 2: {
      const Point2 spots[4] = {{0, 0}, {1, 0}, {0, 1e-12}, {1e-300, 0}};
      for (Point2& q : p) q = spots[spot(rng)];
      break;
    }
    case 3: {
      const double scale = std::pow(10.0, std::uniform_int_distribution<int>(-300, 300)(rng));
      for (Point2& q : p) q = {u(rng) * scale, u(rng) * scale};
      break;
    }
    default: {
      const Point2 at = {u(rng), u(rng)};
      p.fill(at);
      p[joint(rng)] = {at.x + u(rng), at.y + u(rng)};
    }
  }
  return p;
}
constexpr int kPostureKinds = 5;

// Every output of ComputeSelected is the full descriptor's entry, bit for bit, with the same
// status; on a refusal neither output is touched. Returns the number of differing entries.
int CountDifferences(const Posture2D& p, const DescriptorQuantiser& quantiser,
                     const std::vector<int>& dims) {
  SelectedDescriptorPlan plan;
  EXPECT_TRUE(PrepareSelectedPlan(dims, &plan));
  EXPECT_EQ(plan.size(), static_cast<int>(dims.size()));
  Descriptor full;
  full.fill(kSentinel);
  std::vector<float> selected(dims.size() + 1, kSentinel);  // one past the end: never written
  const DescriptorStatus want = ComputeDescriptor(p, quantiser, &full);
  const DescriptorStatus got = ComputeSelected(p, quantiser, plan, selected.data());
  EXPECT_EQ(got, want);
  EXPECT_EQ(selected.back(), kSentinel);
  int differences = 0;
  for (std::size_t i = 0; i < dims.size(); ++i) {
    float expected = kSentinel;
    if (want == DescriptorStatus::kOk && IsJointCoordinateDim(dims[i])) {
      EXPECT_EQ(JointCoordinate(p, dims[i], &expected), DescriptorStatus::kOk);
    } else if (want == DescriptorStatus::kOk) {
      expected = full[dims[i]];
    }
    if (std::bit_cast<std::uint32_t>(selected[i]) != std::bit_cast<std::uint32_t>(expected)) {
      ADD_FAILURE() << DimensionName(dims[i]) << " (output " << i << "): " << selected[i]
                    << " != " << expected;
      ++differences;
    }
  }
  return differences;
}

std::vector<int> AllDims() {
  std::vector<int> dims(kFeatureDimensionCount);  // the 2GPD and the joint coordinates
  std::iota(dims.begin(), dims.end(), 0);
  return dims;
}

// `count` dimensions drawn at random, in random order, repeats allowed when `repeats`.
std::vector<int> RandomDims(std::mt19937& rng, int count, bool repeats) {
  std::vector<int> dims = AllDims();
  std::shuffle(dims.begin(), dims.end(), rng);
  dims.resize(static_cast<std::size_t>(count));
  if (repeats) {
    std::uniform_int_distribution<int> any(0, count - 1);
    for (int i = 0; i < count / 4; ++i) dims[any(rng)] = dims[any(rng)];
  }
  return dims;
}

DescriptorQuantiser Quantiser(const DescriptorParams& params) {
  DescriptorQuantiser q;
  EXPECT_EQ(PrepareQuantiser(params, &q), DescriptorStatus::kOk);
  return q;
}

TEST(SelectedDescriptor, AllDimensionsMatchOverRandomAndDegeneratePostures) {
  const DescriptorQuantiser q = Quantiser({});
  const std::vector<int> dims = AllDims();
  for (unsigned seed = 0; seed < 40; ++seed) {
    std::mt19937 rng(seed);
    for (int trial = 0; trial < 50; ++trial)
      ASSERT_EQ(CountDifferences(MakePosture(rng, trial % kPostureKinds), q, dims), 0)
          << "seed " << seed << " trial " << trial;
  }
}

TEST(SelectedDescriptor, RandomSelectionsMatchInAnyOrderWithRepeats) {
  const DescriptorQuantiser q = Quantiser({});
  std::mt19937 rng(11);
  for (int trial = 0; trial < 600; ++trial) {
    const int count = std::array{1, 2, 81, 200, 805}[trial % 5];
    const std::vector<int> dims = RandomDims(rng, count, trial % 2 == 1);
    ASSERT_EQ(CountDifferences(MakePosture(rng, trial % kPostureKinds), q, dims), 0)
        << "trial " << trial;
  }
}

TEST(SelectedDescriptor, EachDimensionAloneMatches) {
  // One family at a time exercises the plan's family boundaries and the early return when no
  // line is wanted.
  const DescriptorQuantiser q = Quantiser({});
  std::mt19937 rng(3);
  for (int kind = 0; kind < kPostureKinds; ++kind) {
    const Posture2D p = MakePosture(rng, kind);
    for (int d = 0; d < kFeatureDimensionCount; ++d) ASSERT_EQ(CountDifferences(p, q, {d}), 0) << d;
  }
}

TEST(SelectedDescriptor, OtherParametersMatch) {
  DescriptorParams coarse, fine, odd;
  coarse.distance_bins = coarse.angle_bins = 1;
  coarse.direction_sectors = 2;
  fine.distance_bins = fine.angle_bins = DescriptorParams::kMaxBins;
  fine.direction_sectors = DescriptorParams::kMaxSectors;
  odd.distance_bins = 7;
  odd.angle_bins = 5;
  odd.direction_sectors = 4;  // where rounded centres decide geometric ties (DESCRIPTOR.md)
  std::mt19937 rng(8);
  for (const DescriptorParams& params : {coarse, fine, odd}) {
    const DescriptorQuantiser q = Quantiser(params);
    for (int trial = 0; trial < 200; ++trial)
      ASSERT_EQ(CountDifferences(MakePosture(rng, trial % kPostureKinds), q,
                                 RandomDims(rng, 81, false)),
                0);
  }
}

// Two lines at an angle within 1e-17 to 1e-4 rad of a bin edge (k pi / n_a), where the last
// bits of std::atan2 decide the bin: ComputeSelected's approximate angles must defer to it.
TEST(SelectedDescriptor, AnglesNearBinEdgesMatch) {
  std::mt19937 rng(12);
  std::uniform_int_distribution<int> any_pair(0, kLinePairCount - 1);
  std::uniform_real_distribution<double> exponent(-17.0, -4.0), length(0.1, 2.0);
  const std::vector<int> all = AllDims();
  for (const int bins : {16, 7, DescriptorParams::kMaxBins}) {
    DescriptorParams params;
    params.angle_bins = bins;
    const DescriptorQuantiser q = Quantiser(params);
    for (int trial = 0; trial < 3000; ++trial) {
      Posture2D p = MakePosture(rng, 0);
      const int pair = any_pair(rng);
      const JointPair l1 = kLines[LinePairTable()[pair].first];
      JointPair l2 = kLines[LinePairTable()[pair].second];
      // Move an end of the second line that the first does not use, so the first stays put.
      const bool move_from = l2.to == l1.from || l2.to == l1.to;
      if (move_from) std::swap(l2.from, l2.to);
      const int edge = std::uniform_int_distribution<int>(0, bins)(rng);
      const double offset = trial % 7 == 0 ? 0.0
                            : (rng() % 2 ? 1 : -1) * std::pow(10.0, exponent(rng));
      const double theta1 = std::atan2(p[l1.to].y - p[l1.from].y, p[l1.to].x - p[l1.from].x);
      // Reversing l2 (moving its first point) turns its direction by pi.
      const double theta2 = theta1 + (rng() % 2 ? 1 : -1) * (edge * kPi / bins + offset) +
                            (move_from ? kPi : 0.0);
      const double r = length(rng);
      p[l2.to] = {p[l2.from].x + r * std::cos(theta2), p[l2.from].y + r * std::sin(theta2)};
      ASSERT_EQ(CountDifferences(p, q, all), 0) << "bins " << bins << " trial " << trial;
      ASSERT_EQ(CountDifferences(p, q, {kAngleOffset + pair}), 0);
    }
  }
}

TEST(SelectedDescriptor, NonFiniteJointsAreRefusedWhateverTheSelection) {
  const DescriptorQuantiser q = Quantiser({});
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(),
                        std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity()};
  std::mt19937 rng(4);
  for (int joint = 0; joint < kJointCount; ++joint) {
    for (double v : bad) {
      Posture2D p = MakePosture(rng, 0);
      (joint % 2 ? p[joint].x : p[joint].y) = v;
      // The refusal does not depend on whether the wanted dimensions use that joint.
      for (const std::vector<int>& dims :
           {std::vector<int>{}, std::vector<int>{0}, RandomDims(rng, 81, false), AllDims()}) {
        SelectedDescriptorPlan plan;
        ASSERT_TRUE(PrepareSelectedPlan(dims, &plan));
        std::vector<float> out(dims.size() + 1, kSentinel);
        EXPECT_EQ(ComputeSelected(p, q, plan, out.data()), DescriptorStatus::kNonFiniteInput);
        EXPECT_TRUE(std::all_of(out.begin(), out.end(), [](float x) { return x == kSentinel; }));
        EXPECT_EQ(CountDifferences(p, q, dims), 0);
      }
    }
  }
}

TEST(SelectedDescriptor, PlanRefusesOutOfRangeDimensionsAndTooMany) {
  SelectedDescriptorPlan plan;
  ASSERT_TRUE(PrepareSelectedPlan(std::vector<int>{5, 700}, &plan));
  EXPECT_FALSE(PrepareSelectedPlan(std::vector<int>{1, -1}, &plan));
  EXPECT_FALSE(PrepareSelectedPlan(std::vector<int>{kFeatureDimensionCount}, &plan));
  EXPECT_FALSE(PrepareSelectedPlan(std::vector<int>(kFeatureDimensionCount + 1, 0), &plan));
  EXPECT_EQ(plan.size(), 2);  // untouched by the refusals
  ASSERT_TRUE(PrepareSelectedPlan(std::vector<int>(kFeatureDimensionCount, 3), &plan));
  EXPECT_EQ(plan.size(), kFeatureDimensionCount);
  ASSERT_TRUE(PrepareSelectedPlan(std::vector<int>{kDimensionCount, kFeatureDimensionCount - 1}, &plan));
  EXPECT_EQ(plan.size(), 2);
}

// The joint coordinates against values worked by hand: a posture whose H is its head-to-feet
// height, 2 (head at y = 2 above feet at 0), pelvis at (1, 1).
TEST(SelectedDescriptor, JointCoordinatesAreThePelvisRelativeJointsOverTheBodyHeight) {
  Posture2D p{};
  p[kPelvis] = {1, 1};
  p[kSpine] = {1, 1.4};
  p[kNeck] = {1, 1.7};
  p[kHead] = {1, 2};
  p[kLElbow] = {0.7, 1.5};
  p[kLHand] = {0.4, 1.3};
  p[kRElbow] = {1.3, 1.5};
  p[kRHand] = {5.0, 1.3};  // 4 H/2 to the right: clamped to 1
  p[kLKnee] = {0.9, 0.5};
  p[kLFoot] = {0.9, 0};
  p[kRKnee] = {1.1, 0.5};
  p[kRFoot] = {1.1, 0};
  // H = max(|Head - mid feet| = 2, unfolded / 2 = (1 + 1) / 2 = 1) = 2.
  auto value = [&](int joint, int axis) {
    float v = -1;
    EXPECT_EQ(JointCoordinate(p, kJointCoordinateOffset + 2 * (joint - 1) + axis, &v),
              DescriptorStatus::kOk);
    return v;
  };
  EXPECT_FLOAT_EQ(value(kHead, 0), 0.5f);               // (0 / 2 + 1) / 2
  EXPECT_FLOAT_EQ(value(kHead, 1), 0.75f);              // (1 / 2 + 1) / 2
  EXPECT_FLOAT_EQ(value(kLHand, 0), 0.35f);             // (-0.6 / 2 + 1) / 2
  EXPECT_FLOAT_EQ(value(kLFoot, 1), 0.25f);             // (-1 / 2 + 1) / 2
  EXPECT_FLOAT_EQ(value(kRHand, 0), 1.0f);              // (4 / 2 + 1) / 2 = 1.5, clamped
  EXPECT_EQ(DimensionName(kJointCoordinateOffset), "joint_x(Spine)");
  EXPECT_EQ(DimensionName(kFeatureDimensionCount - 1), "joint_y(RFoot)");
  float v = 0;
  EXPECT_EQ(JointCoordinate(p, kDimensionCount - 1, &v), DescriptorStatus::kBadParams);
  // All joints on one point: H = 0, every coordinate 0.5.
  Posture2D point{};
  EXPECT_EQ(JointCoordinate(point, kJointCoordinateOffset + 5, &v), DescriptorStatus::kOk);
  EXPECT_EQ(v, 0.5f);
}

TEST(SelectedDescriptor, ComputingAllocatesNothing) {
  const DescriptorQuantiser q = Quantiser({});
  SelectedDescriptorPlan plan;
  ASSERT_TRUE(PrepareSelectedPlan(AllDims(), &plan));
  std::mt19937 rng(9);
  const Posture2D p = MakePosture(rng, 0);
  std::array<float, kFeatureDimensionCount> out;
  testing::AllocationScope scope;
  for (int i = 0; i < 10; ++i)
    ASSERT_EQ(ComputeSelected(p, q, plan, out.data()), DescriptorStatus::kOk);
  EXPECT_EQ(scope.Count(), 0u);
}

// The default bundle the build makes (cmake/SketchmoPackage.cmake), loaded once; null, and
// the tests that need it skipped, in a build that makes none.
const Bundle* DefaultBundle() {
#ifndef SKETCHMO_DEFAULT_BUNDLE_PATH
  return nullptr;
#else
  static const Bundle* bundle = [] {
    auto* b = new Bundle;
    const Status r = LoadBundle(SKETCHMO_DEFAULT_BUNDLE_PATH, b);
    EXPECT_TRUE(r.ok()) << r.error;
    return r.ok() ? b : nullptr;
  }();
  return bundle;
#endif
}

constexpr bool kHaveDefaultBundle =
#ifdef SKETCHMO_DEFAULT_BUNDLE_PATH
    true;
#else
    false;
#endif

TEST(SelectedDescriptor, DefaultBundleSelectionMatches) {
  if (!kHaveDefaultBundle) GTEST_SKIP() << "this build makes no default bundle";
  const Bundle* bundle = DefaultBundle();
  ASSERT_NE(bundle, nullptr);
  ASSERT_EQ(bundle->dims, static_cast<int>(bundle->selected_dims.size()));
  ASSERT_GT(bundle->dims, 0);
  const DescriptorQuantiser q = Quantiser(bundle->params);
  for (unsigned seed = 0; seed < 20; ++seed) {
    std::mt19937 rng(100 + seed);
    for (int trial = 0; trial < 100; ++trial)
      ASSERT_EQ(CountDifferences(MakePosture(rng, trial % kPostureKinds), q, bundle->selected_dims),
                0);
  }
}

// PrepareQuery's features, against the old path spelt out: the full descriptor of each
// labelling, the bundle's dims picked from it, then the engine's rotation (SetQueryFeatures).
void ExpectQueryFeaturesUnchanged(const Bundle& bundle, unsigned seed) {
  Engine engine;
  const Status init = engine.Init(&bundle);
  ASSERT_TRUE(init.ok()) << init.error;
  const DescriptorQuantiser q = Quantiser(bundle.params);
  std::mt19937 rng(seed);
  std::vector<float> selected(static_cast<std::size_t>(bundle.dims));
  for (int trial = 0; trial < 200; ++trial) {
    const Posture2D p = MakePosture(rng, trial % kPostureKinds);
    SketchQuery got, want;
    ASSERT_EQ(engine.PrepareQuery(p, &got), QueryStatus::kOk);
    const std::array<Posture2D, 4> labellings = LeftRightLabellings(p);
    for (int l = 0; l < kLabellingCount; ++l) {
      Descriptor d;
      ASSERT_EQ(ComputeDescriptor(labellings[l], q, &d), DescriptorStatus::kOk);
      for (int i = 0; i < bundle.dims; ++i) {
        const int dim = bundle.selected_dims[i];
        if (IsJointCoordinateDim(dim)) {
          ASSERT_EQ(JointCoordinate(labellings[l], dim, &selected[i]), DescriptorStatus::kOk);
        } else {
          selected[i] = d[dim];
        }
      }
      engine.SetQueryFeatures(l, selected.data(), &want);
      for (int i = 0; i < bundle.dims; ++i)
        ASSERT_EQ(std::bit_cast<std::uint32_t>(got.features[l][i]),
                  std::bit_cast<std::uint32_t>(want.features[l][i]))
            << "trial " << trial << " labelling " << l << " feature " << i;
    }
  }
  Posture2D bad = MakePosture(rng, 0);
  bad[kLFoot].x = std::numeric_limits<double>::quiet_NaN();
  SketchQuery refused;
  EXPECT_EQ(engine.PrepareQuery(bad, &refused), QueryStatus::kNonFinite);
}

TEST(SelectedDescriptor, EngineQueryFeaturesUnchangedOnTheDefaultBundle) {
  if (!kHaveDefaultBundle) GTEST_SKIP() << "this build makes no default bundle";
  const Bundle* bundle = DefaultBundle();
  ASSERT_NE(bundle, nullptr);
  ExpectQueryFeaturesUnchanged(*bundle, 21);
}

TEST(SelectedDescriptor, EngineQueryFeaturesUnchangedOnASyntheticBundle) {
  ExpectQueryFeaturesUnchanged(testing::MakeSyntheticBundle(6, 5), 22);
}

}  // namespace
}  // namespace sketchmo
