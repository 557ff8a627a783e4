// SPDX-License-Identifier: MIT
// The re-ranking stage: its answers against brute force with the same fine measure over every
// point, the view refinement against known views, and no allocation on the query path.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

#include "core/projection/projection.h"
#include "core/retrieval/consensus.h"
#include "core/retrieval/partial.h"
#include "core/retrieval/retrieval.h"
#include "core/retrieval/view_fit.h"
#include "core/sketch/sketch.h"
#include "tests/retrieval/synthetic_bundle.h"
#include "tests/support/alloc_counter.h"
#include "tests/support/result_assert.h"

namespace sketchmo {
namespace {

// 4 motions x 8 key postures x 8 views = 256 points = kMaxPool: a pool of every point.
class RerankTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    bundle_ = new Bundle(testing::MakeSyntheticBundle(4, 8, 23));
    engine_ = new Engine;
    ASSERT_TRUE(IsOk(engine_->Init(bundle_)));
    ASSERT_EQ(bundle_->point_count(), static_cast<std::size_t>(kMaxPool));
  }
  static void TearDownTestSuite() {
    delete engine_;
    delete bundle_;
  }
  static Bundle* bundle_;
  static Engine* engine_;
};
Bundle* RerankTest::bundle_ = nullptr;
Engine* RerankTest::engine_ = nullptr;

// A sketch-like query: a random key posture from a random view, every joint moved a little.
Posture2D NoisyView(const Bundle& b, std::mt19937& rng) {
  std::uniform_int_distribution<int> kp(0, static_cast<int>(b.keyposes.size()) - 1);
  std::uniform_real_distribution<double> az(0, 6.283), el(-0.25, 0.4), jitter(-0.04, 0.04);
  Posture2D p = ProjectPose(b.KeyposePose(kp(rng)), az(rng), el(rng));
  for (auto& q : p) q = {q.x + jitter(rng), q.y + jitter(rng)};
  return p;
}

TEST_F(RerankTest, PoolOfEveryPointEqualsBruteForceByTheFineMeasure) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 30; ++trial) {
    SketchQuery q;
    ASSERT_EQ(engine_->PrepareQuery(NoisyView(*bundle_, rng), &q), QueryStatus::kOk);
    ASSERT_TRUE(q.has_joints);
    // Reference: the fine measure at every point, best per point and per motion.
    std::vector<float> all;
    std::map<int, float> per_motion;
    for (std::uint32_t p = 0; p < bundle_->point_count(); ++p) {
      const float e = engine_->FineFit(q, p).error;
      all.push_back(e);
      const int m = engine_->MotionOfPoint(p);
      if (!per_motion.count(m) || e < per_motion[m]) per_motion[m] = e;
    }
    std::sort(all.begin(), all.end());
    std::vector<float> motions;
    for (const auto& [m, e] : per_motion) motions.push_back(e);
    std::sort(motions.begin(), motions.end());
    for (bool brute : {false, true}) {
      QueryOptions o;
      o.consensus.sigma = 0;  // fit order: the consensus is checked below
      o.pool = kMaxPool;
      o.pool_per_keypose = false;
      o.brute_force = brute;
      o.top_k = 16;
      o.distinct_motions = false;
      std::array<Candidate, 16> c;
      ASSERT_EQ(engine_->QueryPosture(q, o, c), 16);
      for (int i = 0; i < 16; ++i) {
        EXPECT_EQ(c[i].fine, all[i]) << "rank " << i;
        EXPECT_EQ(c[i].fine, engine_->FineFit(q, c[i].point).error);
      }
      o.distinct_motions = true;
      o.top_k = 4;
      ASSERT_EQ(engine_->QueryPosture(q, o, c), 4);
      for (int i = 0; i < 4; ++i) EXPECT_EQ(c[i].fine, motions[i]) << "motion rank " << i;
    }
  }
}

TEST_F(RerankTest, NoCandidateOfThePoolIsDroppedForAWorseOne) {
  // A pool of 32 key postures in fit order: every pooled entry the answer leaves out is no
  // better by the fine measure than the last one it keeps.
  std::mt19937 rng(4);
  for (int trial = 0; trial < 30; ++trial) {
    SketchQuery q;
    ASSERT_EQ(engine_->PrepareQuery(NoisyView(*bundle_, rng), &q), QueryStatus::kOk);
    QueryOptions o;
    o.consensus.sigma = 0;
    o.distinct_motions = false;
    o.top_k = 8;
    std::array<Candidate, 8> c;
    ASSERT_EQ(engine_->QueryPosture(q, o, c), 8);
    for (int i = 1; i < 8; ++i) EXPECT_LE(c[i - 1].fine, c[i].fine);
    for (int i = 0; i < 8; ++i) EXPECT_EQ(c[i].fine, engine_->FineFit(q, c[i].point).error);
    // The bundle's 32 key postures fit in the pool: it holds each at its nearest view, so no such
    // view left out of the answer beats its 8th entry.
    QueryOptions pool = o;
    pool.method = QueryOptions::RankMethod::kDescriptor;
    pool.top_k = kMaxTopK;
    std::array<Candidate, kMaxTopK> d;
    const int n = engine_->QueryPosture(q, pool, d);
    std::map<int, std::uint32_t> nearest_view;  // key posture -> its nearest point
    for (int i = n - 1; i >= 0; --i) nearest_view[d[i].keypose] = d[i].point;
    int left_out = 0;
    for (const auto& [kp, point] : nearest_view) {
      if (std::any_of(c.begin(), c.end(), [&](const Candidate& x) { return x.point == point; }))
        continue;
      ++left_out;
      EXPECT_GE(engine_->FineFit(q, point).error, c[7].fine) << "key posture " << kp;
    }
    EXPECT_GT(left_out, 0);
  }
}

TEST_F(RerankTest, TheScanJoinsThePoolAndNothingOfTheUnionIsDroppedForAWorseOne) {
  // A pool of 4 key postures by descriptor and the 8 best by the full-joint scan: the answer in
  // fit order is the union's (each key posture at the point its search gave) best by the fine
  // measure, and the scan's key postures the descriptor pool missed do enter it.
  PartialMatcher scan;
  ASSERT_TRUE(IsOk(scan.Init(bundle_)));
  std::mt19937 rng(8);
  int from_scan = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const Posture2D sketch = NoisyView(*bundle_, rng);
    SketchQuery q;
    ASSERT_EQ(engine_->PrepareQuery(sketch, &q), QueryStatus::kOk);
    QueryOptions desc;
    desc.method = QueryOptions::RankMethod::kDescriptor;
    desc.distinct_motions = false;
    desc.top_k = kMaxTopK;
    std::array<Candidate, kMaxTopK> d;
    const int nd = engine_->QueryPosture(q, desc, d);
    std::map<int, std::uint32_t> pool;  // key posture -> point
    for (int i = 0; i < nd && pool.size() < 4; ++i) pool.emplace(d[i].keypose, d[i].point);
    ASSERT_EQ(pool.size(), 4u);
    std::map<int, std::uint32_t> both = pool;
    std::array<Candidate, 8> s;
    ASSERT_EQ(scan.QueryKeyposes(sketch, (1u << kJointCount) - 1, 0, s), 8);
    std::vector<float> scan_only;
    for (const Candidate& c : s) {
      if (!both.emplace(c.keypose, c.point).second) continue;
      scan_only.push_back(engine_->FineFit(q, c.point).error);
    }
    std::vector<float> want;
    for (const auto& [kp, point] : both) want.push_back(engine_->FineFit(q, point).error);
    std::sort(want.begin(), want.end());
    QueryOptions o;
    o.consensus.sigma = 0;
    o.distinct_motions = false;
    o.pool = 4;
    o.scan_pool = 8;
    o.top_k = 4;  // the pool is at least top_k
    std::array<Candidate, 4> c;
    ASSERT_EQ(engine_->QueryPosture(q, o, c), 4);
    for (int i = 0; i < 4; ++i) {
      EXPECT_EQ(c[i].fine, want[static_cast<std::size_t>(i)]) << "trial " << trial << " rank " << i;
      EXPECT_EQ(c[i].point, both.at(c[i].keypose)) << "trial " << trial << " rank " << i;
      EXPECT_EQ(c[i].fine, engine_->FineFit(q, c[i].point).error);
      from_scan += std::find(scan_only.begin(), scan_only.end(), c[i].fine) != scan_only.end();
    }
    // Without the scan, the pool is the descriptor's 4 alone.
    o.scan_pool = 0;
    ASSERT_EQ(engine_->QueryPosture(q, o, c), 4);
    for (int i = 0; i < 4; ++i) EXPECT_TRUE(pool.count(c[i].keypose)) << "trial " << trial;
  }
  EXPECT_GT(from_scan, 0);  // the scan added answers the descriptor pool lacked
}

TEST_F(RerankTest, TheEngineKeepsTheScanOnABundleOfItsSize) {
  ASSERT_NE(engine_->scan(), nullptr);  // 256 points, below kScanPoolMaxPoints
  EXPECT_EQ(engine_->scan()->point_count(), bundle_->point_count());
  EXPECT_GT(QueryOptions{}.scan_pool, 0);
}

TEST_F(RerankTest, ConsensusEqualsItsOrderOverTheFullyFittedPool) {
  // A pool of every point, each fitted without bounds, sorted as the engine sorts (squared
  // fit, then point), then ConsensusOrder: the engine, which skips the entries its bounds
  // show cannot matter, must give the same candidates.
  std::mt19937 rng(6);
  int reordered = 0;
  for (int trial = 0; trial < 30; ++trial) {
    SketchQuery q;
    ASSERT_EQ(engine_->PrepareQuery(NoisyView(*bundle_, rng), &q), QueryStatus::kOk);
    struct Fitted {
      float d2;
      std::uint32_t point;
      ViewFit fit;
    };
    std::vector<Fitted> all;
    for (std::uint32_t p = 0; p < bundle_->point_count(); ++p) {
      const ViewFit f = engine_->FineFit(q, p);
      all.push_back({f.error * f.error, p, f});
    }
    std::sort(all.begin(), all.end(), [](const Fitted& a, const Fitted& b) {
      return a.d2 != b.d2 ? a.d2 < b.d2 : a.point < b.point;
    });
    std::vector<PoseShape> shapes(bundle_->keyposes.size());
    for (std::size_t k = 0; k < shapes.size(); ++k)
      PreparePoseShape(bundle_->KeyposePose(static_cast<int>(k)), &shapes[k]);
    std::vector<ConsensusItem> items;
    for (const Fitted& f : all)
      items.push_back({f.fit.error, engine_->MotionOfPoint(f.point),
                       &shapes[bundle_->point_keypose[f.point]]});
    for (int variant = 0; variant < 4; ++variant) {
      const bool distinct = variant % 2 == 0;
      QueryOptions o;
      // The default noise, and a wide one under which many entries vote (this bundle's random
      // postures are far apart and the queries fit closely, so by default most answers have one
      // plausible entry).
      if (variant >= 2) o.consensus = {.sigma = 0.1, .sigma_per_fit = 1e9};
      o.pool = kMaxPool;
      o.pool_per_keypose = false;
      o.distinct_motions = distinct;
      o.top_k = distinct ? 4 : 8;
      std::array<int, 8> want{};
      const int n = ConsensusOrder(items, o.top_k, distinct, o.consensus, want);
      std::array<Candidate, 8> c;
      ASSERT_EQ(engine_->QueryPosture(q, o, c), n);
      for (int i = 0; i < n; ++i) {
        EXPECT_EQ(c[i].point, all[want[i]].point) << "trial " << trial << " rank " << i;
        EXPECT_EQ(c[i].fine, all[want[i]].fit.error);
      }
      reordered += want[0] != 0;
    }
  }
  EXPECT_GT(reordered, 0);  // the consensus changed some answer, so the check has teeth
}

TEST_F(RerankTest, ViewRefinementRecoversAKnownAzimuthAndElevation) {
  const double lattice_az = kFitAzimuthHalfRange / 32, lattice_el = 0.6 * 3.14159265 / 180;
  for (const auto& [kp, view, d_az, el] : std::vector<std::tuple<int, int, double, double>>{
           {3, 2, 0.2, 0.25}, {10, 5, -0.3, -0.2}, {21, 8, 0.05, 0.4}, {30, 1, -0.12, 0.0}}) {
    SketchQuery q;
    const double az = ViewAzimuth(view) + d_az;
    ASSERT_EQ(engine_->PrepareQuery(ProjectPose(bundle_->KeyposePose(kp), az, el), &q),
              QueryStatus::kOk);
    const ViewFit fit = engine_->FineFit(q, static_cast<std::uint32_t>(kp * 8 + view - 1));
    EXPECT_NEAR(fit.azimuth, az, lattice_az) << kp;
    EXPECT_NEAR(fit.elevation, el, lattice_el) << kp;
    EXPECT_LT(fit.error, 0.005) << kp;
    EXPECT_EQ(fit.labelling, 0) << kp;
  }
}

TEST_F(RerankTest, ScaleRotationAndTranslationOfTheSketchDoNotMatter) {
  const Posture2D base = ProjectPose(bundle_->KeyposePose(12), ViewAzimuth(4) + 0.1, 0.1);
  Posture2D moved;
  const double c = std::cos(0.3), s = std::sin(0.3);
  for (int j = 0; j < kJointCount; ++j)
    moved[j] = {300 * (c * base[j].x - s * base[j].y) + 50,
                300 * (s * base[j].x + c * base[j].y) - 20};
  SketchQuery a, b;
  ASSERT_EQ(engine_->PrepareQuery(base, &a), QueryStatus::kOk);
  ASSERT_EQ(engine_->PrepareQuery(moved, &b), QueryStatus::kOk);
  for (std::uint32_t p : {12u * 8 + 3, 5u * 8, 20u * 8 + 6})
    EXPECT_NEAR(engine_->FineFit(a, p).error, engine_->FineFit(b, p).error, 1e-5) << p;
}

// The across-bone error, written plainly: the pose projected at the fitted view, the best
// scale and rotation found by least squares in real arithmetic, then each bone's difference
// from the sketch's measured across the mapped bone.
double PlainAcrossBoneError(const Posture2D& sketch, const Pose3D& pose, const ViewFit& fit) {
  const Posture2D q = ProjectPose(pose, fit.azimuth, fit.elevation);
  double sx = 0, sy = 0, qx = 0, qy = 0;
  for (int j = 0; j < kJointCount; ++j) sx += sketch[j].x, sy += sketch[j].y, qx += q[j].x, qy += q[j].y;
  sx /= kJointCount, sy /= kJointCount, qx /= kJointCount, qy /= kJointCount;
  // The least squares of sum |s_j - (a q_j + b perp(q_j))|^2, q and s centred:
  // a = sum (s.q) / sum |q|^2, b = sum (q x s) / sum |q|^2.
  double dot = 0, cross = 0, qq = 0;
  for (int j = 0; j < kJointCount; ++j) {
    const double ax = sketch[j].x - sx, ay = sketch[j].y - sy, bx = q[j].x - qx, by = q[j].y - qy;
    dot += ax * bx + ay * by;
    cross += bx * ay - by * ax;
    qq += bx * bx + by * by;
  }
  const double a = dot / qq, b = cross / qq;
  auto len = [&](int i, int j) {
    return std::hypot(sketch[i].x - sketch[j].x, sketch[i].y - sketch[j].y);
  };
  const double height = len(kHead, kNeck) + len(kNeck, kSpine) + len(kSpine, kPelvis) +
                        (len(kPelvis, kLKnee) + len(kLKnee, kLFoot) + len(kPelvis, kRKnee) +
                         len(kRKnee, kRFoot)) / 2;
  double sum = 0;
  for (const JointPair& bone : kBones) {
    const double vx = q[bone.to].x - q[bone.from].x, vy = q[bone.to].y - q[bone.from].y;
    const double mx = a * vx - b * vy, my = a * vy + b * vx;  // mapped by the similarity
    const double dx = sketch[bone.to].x - sketch[bone.from].x - mx;
    const double dy = sketch[bone.to].y - sketch[bone.from].y - my;
    const double across = (mx * dy - my * dx) / std::hypot(mx, my);
    sum += across * across;
  }
  return std::sqrt(sum / kBoneCount) / height;
}

TEST_F(RerankTest, TheAcrossBoneErrorMatchesAPlainComputationAndIgnoresLength) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    const Posture2D sketch = NoisyView(*bundle_, rng);
    SketchQuery q;
    ASSERT_EQ(engine_->PrepareQuery(sketch, &q), QueryStatus::kOk);
    const int kp = trial * 7 % static_cast<int>(bundle_->keyposes.size());
    PoseShape shape;
    PreparePoseShape(bundle_->KeyposePose(kp), &shape);
    ViewFit fit;
    ASSERT_TRUE(FitView(q.joints, shape, ViewAzimuth(trial % 8 + 1), 1e9f, &fit));
    const auto labelled = LeftRightLabellings(sketch);
    EXPECT_NEAR(AcrossBoneError(q.joints, shape, fit),
                PlainAcrossBoneError(labelled[static_cast<std::size_t>(fit.labelling)],
                                     bundle_->KeyposePose(kp), fit),
                1e-6)
        << trial;
    // The fine measure is FitView's error plus the weighted bone term, never below FitView's.
    ViewFit posture;
    ASSERT_TRUE(FitPosture(q.joints, shape, ViewAzimuth(trial % 8 + 1), 1e9f, &posture));
    EXPECT_NEAR(posture.error, fit.error + kBoneWeight * AcrossBoneError(q.joints, shape, fit),
                1e-6);
    EXPECT_GE(posture.error, fit.error);
  }
  // A key posture's exact projection has no bone error (but for the view lattice's step); a forearm drawn 30% too long moves
  // the hand along the bone and costs far less than the same move across it.
  const Pose3D pose = bundle_->KeyposePose(9);
  const Posture2D exact = ProjectPose(pose, 0.3, 0.1);
  PoseShape shape;
  PreparePoseShape(pose, &shape);
  auto bone_error = [&](const Posture2D& p) {
    SketchQuery q;
    EXPECT_EQ(engine_->PrepareQuery(p, &q), QueryStatus::kOk);
    ViewFit fit;
    EXPECT_TRUE(FitView(q.joints, shape, 0.3, 1e9f, &fit));
    EXPECT_EQ(fit.labelling, 0);
    return AcrossBoneError(q.joints, shape, fit);
  };
  EXPECT_LT(bone_error(exact), 1e-3);
  const double fx = exact[kLHand].x - exact[kLElbow].x, fy = exact[kLHand].y - exact[kLElbow].y;
  Posture2D along = exact, across = exact;
  along[kLHand] = {exact[kLHand].x + 0.3 * fx, exact[kLHand].y + 0.3 * fy};
  across[kLHand] = {exact[kLHand].x - 0.3 * fy, exact[kLHand].y + 0.3 * fx};
  EXPECT_LT(3 * bone_error(along), bone_error(across));
}

TEST_F(RerankTest, FeaturesMadeElsewhereAreRankedByDescriptor) {
  SketchQuery q;
  for (int l = 0; l < kLabellingCount; ++l)
    engine_->SetQueryFeatures(l, &bundle_->features[77 * bundle_->dims], &q);
  EXPECT_FALSE(q.has_joints);
  std::array<Candidate, 1> c;
  QueryOptions o;
  o.top_k = 1;
  o.distinct_motions = false;
  ASSERT_EQ(engine_->QueryPosture(q, o, c), 1);
  EXPECT_EQ(c[0].point, 77u);
  EXPECT_EQ(c[0].fine, -1.0f);
}

TEST_F(RerankTest, RerankedQueryAllocatesNothing) {
  std::mt19937 rng(5);
  const Posture2D sketch = NoisyView(*bundle_, rng);
  SketchQuery q;
  std::array<Candidate, 4> c;
  QueryOptions o, scanned;
  o.pool = kMaxPool;
  scanned.pool = 16;
  scanned.scan_pool = 64;
  scanned.scan_per_motion = 8;
  testing::AllocationScope scope;
  for (int i = 0; i < 10; ++i) {
    ASSERT_EQ(engine_->PrepareQuery(sketch, &q), QueryStatus::kOk);
    ASSERT_EQ(engine_->QueryPosture(q, o, c), 4);
    ASSERT_EQ(engine_->QueryPosture(q, scanned, c), 4);
  }
  EXPECT_EQ(scope.Count(), 0u);
  EXPECT_GE(c[0].fine, 0.0f);
}

}  // namespace
}  // namespace sketchmo
