// SPDX-License-Identifier: MIT
// The engine on a synthetic bundle built in memory with the real descriptor and projection:
// every expectation is computed here independently (brute force over all points and the four
// labellings), so the tests check the k-d tree, the diversification and the sequence DP.
#include "core/retrieval/retrieval.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>

#include "core/projection/projection.h"
#include "core/sketch/sketch.h"
#include "tests/retrieval/synthetic_bundle.h"
#include "tests/support/alloc_counter.h"
#include "tests/support/result_assert.h"

namespace sketchmo {
namespace {

constexpr int kMotions = 30, kKeyposes = 20;

using testing::RandomPose;

Bundle MakeBundle() { return testing::MakeSyntheticBundle(kMotions, kKeyposes); }

class RetrievalTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    bundle_ = new Bundle(MakeBundle());
    engine_ = new Engine;
    ASSERT_TRUE(IsOk(engine_->Init(bundle_)));
    scratch_ = new QueryScratch(engine_->MakeScratch());
  }
  static void TearDownTestSuite() {
    delete scratch_;
    delete engine_;
    delete bundle_;
  }
  static Posture2D KeyposeSeenFrom(int keypose, int view) {
    return ProjectPose(bundle_->KeyposePose(keypose), ViewAzimuth(view));
  }
  // The query's selected features in each labelling, computed here from the posture.
  static std::array<std::vector<float>, 4> ReferenceQuery(const Posture2D& sketch) {
    std::array<std::vector<float>, 4> out;
    const auto labellings = LeftRightLabellings(sketch);
    for (int l = 0; l < 4; ++l) {
      Descriptor d;
      EXPECT_EQ(ComputeDescriptor(labellings[l], bundle_->params, &d), DescriptorStatus::kOk);
      for (int dim : bundle_->selected_dims) out[l].push_back(d[dim]);
    }
    return out;
  }
  // Reference: per motion, the least distance over its points and the four labellings.
  static std::vector<float> ReferenceDistinct(const Posture2D& sketch) {
    const auto q = ReferenceQuery(sketch);
    std::map<int, float> best;
    for (std::size_t p = 0; p < bundle_->point_count(); ++p) {
      for (int l = 0; l < kLabellingCount; ++l) {
        double d2 = 0;
        for (int i = 0; i < bundle_->dims; ++i) {
          const double diff = bundle_->features[p * bundle_->dims + i] - q[l][i];
          d2 += diff * diff;
        }
        const int m = bundle_->keyposes[bundle_->point_keypose[p]].motion;
        const float d = static_cast<float>(std::sqrt(d2));
        if (!best.count(m) || d < best[m]) best[m] = d;
      }
    }
    std::vector<float> out;
    for (const auto& [m, d] : best) out.push_back(d);
    std::sort(out.begin(), out.end());
    return out;
  }
  static Bundle* bundle_;
  static Engine* engine_;
  static QueryScratch* scratch_;
};
Bundle* RetrievalTest::bundle_ = nullptr;
Engine* RetrievalTest::engine_ = nullptr;
QueryScratch* RetrievalTest::scratch_ = nullptr;

TEST_F(RetrievalTest, APostureFromTheBundleFindsItsMotionFirstInItsView) {
  for (int kp : {0, 47, 333, 599}) {
    for (int view : {1, 3, 6}) {
      SketchQuery q;
      ASSERT_EQ(engine_->PrepareQuery(KeyposeSeenFrom(kp, view), &q), QueryStatus::kOk);
      for (bool brute : {false, true}) {
        std::array<Candidate, 4> c;
        QueryOptions o;
        o.brute_force = brute;
        ASSERT_EQ(engine_->QueryPosture(q, o, c), 4);
        EXPECT_EQ(c[0].motion, bundle_->keyposes[kp].motion);
        EXPECT_EQ(c[0].keypose, kp);
        EXPECT_FLOAT_EQ(c[0].distance, 0.0f);
        // A pose and its mirror image in the opposite view are the same under relabelling.
        EXPECT_TRUE(c[0].view == view || c[0].view == (view + 3) % 8 + 1) << c[0].view;
      }
    }
  }
}

TEST_F(RetrievalTest, DiversifiedCandidatesMatchTheReferenceAndAreDistinctMotions) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 25; ++trial) {
    const Posture2D sketch = ProjectPose(RandomPose(rng), trial * 0.7);
    SketchQuery q;
    ASSERT_EQ(engine_->PrepareQuery(sketch, &q), QueryStatus::kOk);
    const std::vector<float> ref = ReferenceDistinct(sketch);
    for (bool brute : {false, true}) {
      std::array<Candidate, 10> c;
      QueryOptions o;
      o.top_k = 10;
      o.brute_force = brute;
      o.method = QueryOptions::RankMethod::kDescriptor;
      ASSERT_EQ(engine_->QueryPosture(q, o, c), 10);
      std::set<int> motions;
      for (int i = 0; i < 10; ++i) {
        EXPECT_NEAR(c[i].distance, ref[i], 1e-4) << "rank " << i << (brute ? " brute" : " tree");
        motions.insert(c[i].motion);
      }
      EXPECT_EQ(motions.size(), 10u);
    }
  }
}

TEST_F(RetrievalTest, SeveralPerMotionGivesTheNearestPointsWhateverTheirMotion) {
  std::mt19937 rng(8);
  const Posture2D sketch = ProjectPose(RandomPose(rng), 1.0);
  SketchQuery q;
  ASSERT_EQ(engine_->PrepareQuery(sketch, &q), QueryStatus::kOk);
  const auto ref = ReferenceQuery(sketch);
  std::vector<float> all;
  for (std::uint32_t p = 0; p < bundle_->point_count(); ++p) {
    float best = 1e30f;
    for (int l = 0; l < kLabellingCount; ++l) {
      double d2 = 0;
      for (int i = 0; i < bundle_->dims; ++i) {
        const double diff = bundle_->features[p * bundle_->dims + i] - ref[l][i];
        d2 += diff * diff;
      }
      best = std::min(best, static_cast<float>(std::sqrt(d2)));
    }
    all.push_back(best);
  }
  std::sort(all.begin(), all.end());
  std::array<Candidate, 16> c;
  QueryOptions o;
  o.top_k = 16;
  o.distinct_motions = false;
  o.method = QueryOptions::RankMethod::kDescriptor;
  ASSERT_EQ(engine_->QueryPosture(q, o, c), 16);
  for (int i = 0; i < 16; ++i) EXPECT_NEAR(c[i].distance, all[i], 1e-4);
}

TEST_F(RetrievalTest, LeftRightSwappedSketchGivesTheSameAnswer) {
  std::mt19937 rng(9);
  for (int trial = 0; trial < 10; ++trial) {
    const Posture2D sketch = ProjectPose(RandomPose(rng), trial);
    for (int l = 1; l < 4; ++l) {
      Posture2D swapped;
      for (int j = 0; j < kJointCount; ++j) swapped[j] = sketch[kLabellingJoint[l][j]];
      SketchQuery a, b;
      ASSERT_EQ(engine_->PrepareQuery(sketch, &a), QueryStatus::kOk);
      ASSERT_EQ(engine_->PrepareQuery(swapped, &b), QueryStatus::kOk);
      std::array<Candidate, 4> ca, cb;
      ASSERT_EQ(engine_->QueryPosture(a, QueryOptions{}, ca), 4);
      ASSERT_EQ(engine_->QueryPosture(b, QueryOptions{}, cb), 4);
      for (int i = 0; i < 4; ++i) {
        EXPECT_EQ(ca[i].point, cb[i].point);
        EXPECT_FLOAT_EQ(ca[i].distance, cb[i].distance);
      }
    }
  }
}

TEST_F(RetrievalTest, QueryAllocatesNothingAfterSetUp) {
  const Posture2D sketch = KeyposeSeenFrom(10, 2);
  SketchQuery q;
  std::array<Candidate, 8> c;
  QueryOptions o;
  o.top_k = 8;
  Engine split;  // its scans split over a helper thread, made by Init
  ASSERT_TRUE(IsOk(split.Init(bundle_, {.search_threads = 2})));
  testing::AllocationScope scope;
  for (int i = 0; i < 20; ++i) {
    ASSERT_EQ(engine_->PrepareQuery(sketch, &q), QueryStatus::kOk);
    ASSERT_EQ(engine_->QueryPosture(q, o, c), 8);
    ASSERT_EQ(split.QueryPosture(q, o, c), 8);
  }
  EXPECT_EQ(scope.Count(), 0u);
}

TEST_F(RetrievalTest, FeaturesGivenInBundleOrderFindTheirPoint) {
  // A query made of index point 1234's stored features (bundle order) finds that point at 0.
  SketchQuery q;
  for (int l = 0; l < kLabellingCount; ++l)
    engine_->SetQueryFeatures(l, &bundle_->features[1234 * bundle_->dims], &q);
  std::array<Candidate, 1> c;
  QueryOptions o;
  o.top_k = 1;
  o.distinct_motions = false;
  ASSERT_EQ(engine_->QueryPosture(q, o, c), 1);
  EXPECT_EQ(c[0].point, 1234u);
  EXPECT_EQ(c[0].distance, 0.0f);
}

TEST_F(RetrievalTest, NonFinitePostureIsRefused) {
  Posture2D p = KeyposeSeenFrom(1, 1);
  p[kHead].x = std::nan("");
  SketchQuery q;
  EXPECT_EQ(engine_->PrepareQuery(p, &q), QueryStatus::kNonFinite);
}

TEST_F(RetrievalTest, SequenceInOrderFindsItsMotionFirstAndReversedDoesNot) {
  for (int m : {3, 17, 28}) {
    const int first = m * kKeyposes;
    std::vector<SketchQuery> seq(3);
    const int kps[3] = {first + 2, first + 9, first + 15};
    for (int i = 0; i < 3; ++i)
      ASSERT_EQ(engine_->PrepareQuery(KeyposeSeenFrom(kps[i], 2), &seq[i]), QueryStatus::kOk);
    std::array<SequenceMatch, 4> out;
    QueryStatus status;
    ASSERT_GE(engine_->QuerySequence(seq, {}, SequenceOptions{}, *scratch_, out, &status), 1);
    ASSERT_EQ(status, QueryStatus::kOk);
    EXPECT_EQ(out[0].motion, m);
    EXPECT_EQ(out[0].matched, 3);
    EXPECT_NEAR(out[0].cost, 0.0f, 1e-5);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(out[0].keypose[i], kps[i]);

    // Random poses are all about equally far from each other, so the default radius (the
    // 64th nearest point) admits nearly everything here; with a radius that admits only near
    // points the reversed order must not be a full match. (The real-bundle test in
    // tests/builder uses the defaults.)
    std::reverse(seq.begin(), seq.end());
    SequenceOptions strict;
    strict.candidates_per_sketch = 8;
    strict.found_slack = 1.0;
    strict.scan_found = 0;  // the radius alone (the scan's 64 best hold most of this bundle)
    const int n = engine_->QuerySequence(seq, {}, strict, *scratch_, out, &status);
    for (int i = 0; i < n; ++i) {
      if (out[i].motion == m) {
        EXPECT_LT(out[i].matched, 3) << "reversed order matched fully: " << out[i].keypose[0]
                                     << "/" << out[i].view[0] << " " << out[i].distance[0] << ", "
                                     << out[i].keypose[1] << "/" << out[i].view[1] << " "
                                     << out[i].distance[1] << ", " << out[i].keypose[2] << "/"
                                     << out[i].view[2] << " " << out[i].distance[2];
      }
    }
    EXPECT_FALSE(n > 0 && out[0].motion == m && out[0].matched == 3);
  }
}

TEST_F(RetrievalTest, ASketchFoundNowhereGivesAFlaggedPartialMatch) {
  const int m = 11, first = m * kKeyposes;
  std::vector<SketchQuery> seq(3);
  std::mt19937 rng(99);
  ASSERT_EQ(engine_->PrepareQuery(KeyposeSeenFrom(first + 3, 5), &seq[0]), QueryStatus::kOk);
  ASSERT_EQ(engine_->PrepareQuery(ProjectPose(RandomPose(rng), 0.4), &seq[1]), QueryStatus::kOk);
  ASSERT_EQ(engine_->PrepareQuery(KeyposeSeenFrom(first + 14, 5), &seq[2]), QueryStatus::kOk);
  SequenceOptions strict;
  strict.candidates_per_sketch = 8;
  strict.found_slack = 1.0;
  strict.scan_found = 0;  // else the scan finds the random sketch somewhere in every motion
  strict.top_k = 64;
  std::array<SequenceMatch, 64> out;
  QueryStatus status;
  const int n = engine_->QuerySequence(seq, {}, strict, *scratch_, out, &status);
  ASSERT_EQ(status, QueryStatus::kOk);
  const SequenceMatch* mine = nullptr;
  for (int i = 0; i < n; ++i) {
    if (out[i].motion == m) mine = &out[i];
    if (i > 0) {  // ranked: more sketches found first, then cost
      EXPECT_TRUE(out[i - 1].matched > out[i].matched ||
                  (out[i - 1].matched == out[i].matched && out[i - 1].cost <= out[i].cost));
    }
  }
  ASSERT_NE(mine, nullptr);
  EXPECT_EQ(mine->matched, 2);
  EXPECT_EQ(mine->keypose[0], first + 3);
  EXPECT_EQ(mine->keypose[1], -1);
  EXPECT_EQ(mine->keypose[2], first + 14);
  EXPECT_NEAR(mine->cost, 0.0f, 1e-5);
}

TEST_F(RetrievalTest, APickPinsTheSequenceToItsMotionAndKeypose) {
  const int m = 5, first = m * kKeyposes;
  std::vector<SketchQuery> seq(2);
  ASSERT_EQ(engine_->PrepareQuery(KeyposeSeenFrom(first + 4, 7), &seq[0]), QueryStatus::kOk);
  ASSERT_EQ(engine_->PrepareQuery(KeyposeSeenFrom(first + 12, 7), &seq[1]), QueryStatus::kOk);
  const Pick pick{0, static_cast<std::uint32_t>((first + 4) * 8 + 6)};
  std::array<SequenceMatch, 4> out;
  QueryStatus status;
  ASSERT_EQ(
      engine_->QuerySequence(seq, std::span(&pick, 1), SequenceOptions{}, *scratch_, out, &status),
      1);
  EXPECT_EQ(out[0].motion, m);
  EXPECT_EQ(out[0].keypose[0], first + 4);
  EXPECT_EQ(out[0].view[0], 7);
  EXPECT_EQ(out[0].keypose[1], first + 12);
}

TEST_F(RetrievalTest, SequenceRejectsBadInput) {
  std::vector<SketchQuery> none;
  std::array<SequenceMatch, 4> out;
  QueryStatus status;
  EXPECT_EQ(engine_->QuerySequence(none, {}, SequenceOptions{}, *scratch_, out, &status), 0);
  EXPECT_EQ(status, QueryStatus::kTooManySketches);
  std::vector<SketchQuery> two(2);
  const Pick bad{5, 0};
  EXPECT_EQ(
      engine_->QuerySequence(two, std::span(&bad, 1), SequenceOptions{}, *scratch_, out, &status),
      0);
  EXPECT_EQ(status, QueryStatus::kBadOptions);
}

TEST_F(RetrievalTest, MorePicksThanSketchSlotsAreRefusedNotOverflowed) {
  // 513 picks once overflowed CandidateMotions' fixed array (ASan: stack-buffer-overflow).
  std::vector<SketchQuery> seq(2);
  ASSERT_EQ(engine_->PrepareQuery(KeyposeSeenFrom(40, 1), &seq[0]), QueryStatus::kOk);
  ASSERT_EQ(engine_->PrepareQuery(KeyposeSeenFrom(45, 1), &seq[1]), QueryStatus::kOk);
  std::array<SequenceMatch, 4> out;
  QueryStatus status;
  for (const auto method :
       {QueryOptions::RankMethod::kDescriptor, QueryOptions::RankMethod::kReranked}) {
    SequenceOptions o;
    o.method = method;
    for (std::size_t count : {9u, 513u, 2000u}) {
      const std::vector<Pick> picks(count, Pick{0, 40 * 8});
      EXPECT_EQ(engine_->QuerySequence(seq, picks, o, *scratch_, out, &status), 0);
      EXPECT_EQ(status, QueryStatus::kTooManyPicks) << count;
    }
    // kMaxSequence picks (repeats of one) are fine and pin the motion.
    const std::vector<Pick> eight(kMaxSequence, Pick{0, 40 * 8});
    ASSERT_EQ(engine_->QuerySequence(seq, eight, o, *scratch_, out, &status), 1);
    EXPECT_EQ(status, QueryStatus::kOk);
    EXPECT_EQ(out[0].motion, 2);
    EXPECT_EQ(out[0].keypose[0], 40);
  }
}

TEST_F(RetrievalTest, AnEmptyScratchIsRefused) {
  std::vector<SketchQuery> seq(2);
  std::array<SequenceMatch, 4> out;
  QueryStatus status;
  QueryScratch empty;
  EXPECT_EQ(engine_->QuerySequence(seq, {}, SequenceOptions{}, empty, out, &status), 0);
  EXPECT_EQ(status, QueryStatus::kBadScratch);
}

TEST_F(RetrievalTest, SequenceQueryAllocatesNothing) {
  std::vector<SketchQuery> seq(3);
  for (int i = 0; i < 3; ++i)
    ASSERT_EQ(engine_->PrepareQuery(KeyposeSeenFrom(100 + 5 * i, 3), &seq[i]), QueryStatus::kOk);
  std::array<SequenceMatch, 4> out;
  QueryStatus status;
  testing::AllocationScope scope;
  for (int i = 0; i < 5; ++i)
    ASSERT_GE(engine_->QuerySequence(seq, {}, SequenceOptions{}, *scratch_, out, &status), 1);
  EXPECT_EQ(scope.Count(), 0u);
  EXPECT_EQ(out[0].motion, 5);
}

}  // namespace
}  // namespace sketchmo
