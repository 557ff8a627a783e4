// SPDX-License-Identifier: MIT
// The exact sequence search (SequenceOptions::method = kReranked) against an exhaustive
// reference on small bundles: every point's found test and fine cost computed here, every
// ordered choice of found points enumerated per motion.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include "core/projection/projection.h"
#include "core/retrieval/partial.h"
#include "core/retrieval/retrieval.h"
#include "tests/retrieval/synthetic_bundle.h"
#include "tests/support/alloc_counter.h"
#include "tests/support/result_assert.h"

namespace sketchmo {
namespace {

constexpr float kSkip = 1000.0f;  // the engine's price of a sketch left out (retrieval.cc)

bool NeighbourViews(int a, int b) {
  const int d = std::abs(a - b);
  return d <= 1 || d == 7;
}

struct Reference {
  int motion;
  int matched;
  float cost;
};

// Per motion: the best ordered match by exhaustive search over the found points, with the
// engine's rules (strictly later key postures, each later view next to the previous matched
// one, every sketch left out costs kSkip).
std::vector<Reference> ExhaustiveReference(const Engine& engine, std::span<const SketchQuery> seq,
                                           const SequenceOptions& o) {
  const Bundle& b = engine.bundle();
  const int n = static_cast<int>(seq.size());
  // The found radius: the candidates_per_sketch-th nearest point by descriptor, times slack.
  std::vector<std::vector<float>> d(n, std::vector<float>(b.point_count()));
  std::vector<float> radius(n);
  for (int i = 0; i < n; ++i) {
    for (std::uint32_t p = 0; p < b.point_count(); ++p) {
      float best = 1e30f;
      for (int l = 0; l < kLabellingCount; ++l) {
        double s = 0;
        const float* f = engine.index().Point(p);
        for (int k = 0; k < b.dims; ++k)
          s += (f[k] - seq[i].features[l][k]) * (f[k] - seq[i].features[l][k]);
        best = std::min(best, static_cast<float>(std::sqrt(s)));
      }
      d[i][p] = best;
    }
    std::vector<float> sorted = d[i];
    std::sort(sorted.begin(), sorted.end());
    radius[i] = sorted[o.candidates_per_sketch - 1] * static_cast<float>(o.found_slack);
  }
  // Found: within the radius, and among the found_cap nearest of those (distance, then point).
  // 1e-6 relative: the engine's distances are float sums in another order.
  std::vector<std::vector<bool>> is_found(n, std::vector<bool>(b.point_count(), false));
  for (int i = 0; i < n; ++i) {
    std::vector<std::pair<float, std::uint32_t>> within;
    for (std::uint32_t p = 0; p < b.point_count(); ++p)
      if (d[i][p] <= radius[i] * (1 + 1e-6f)) within.push_back({d[i][p], p});
    std::sort(within.begin(), within.end());
    if (o.found_cap > 0 && within.size() > static_cast<std::size_t>(o.found_cap))
      within.resize(static_cast<std::size_t>(o.found_cap));
    for (const auto& [dist, p] : within) is_found[i][p] = true;
    // scan_found: the full-joint scan's best key postures (each at its best point) too.
    // partial_test checks the scan itself against a plain reference.
    if (o.scan_found > 0 && seq[i].has_joints && engine.scan()) {
      Posture2D drawn;
      for (int j = 0; j < kJointCount; ++j)
        drawn[j] = {seq[i].joints.centred[0][2 * j], seq[i].joints.centred[0][2 * j + 1]};
      std::vector<Candidate> scanned(static_cast<std::size_t>(o.scan_found));
      const int count = engine.scan()->QueryKeyposes(drawn, (1u << kJointCount) - 1, 0, scanned);
      for (int c = 0; c < count; ++c) is_found[i][scanned[static_cast<std::size_t>(c)].point] = true;
    }
  }
  std::vector<Reference> out;
  for (std::size_t mi = 0; mi < b.motions.size(); ++mi) {
    const BundleMotion& m = b.motions[mi];
    const std::uint32_t first = static_cast<std::uint32_t>(m.first_keypose) * 8;
    const std::uint32_t end = first + static_cast<std::uint32_t>(m.keypose_count) * 8;
    // found[i]: (point, cost) of sketch i in this motion.
    std::vector<std::vector<std::pair<std::uint32_t, float>>> found(n);
    bool any = false;
    for (int i = 0; i < n; ++i) {
      for (std::uint32_t p = first; p < end; ++p) {
        if (is_found[i][p]) {
          found[i].push_back({p, engine.FineFit(seq[i], p).error});
          any = true;
        }
      }
    }
    if (!any) continue;
    // complete_fine: a sketch found nowhere in this motion is found where it fits within it.
    for (int i = 0; i < n && o.complete_fine > 0; ++i) {
      if (!found[i].empty() || !seq[i].has_joints) continue;
      for (std::uint32_t p = first; p < end; ++p) {
        const float error = engine.FineFit(seq[i], p).error;
        if (error <= o.complete_fine) found[i].push_back({p, error});
      }
    }
    float best = 1e30f;
    int best_matched = 0;
    // The view rule: kOneCamera takes each of the 8 pairs of neighbouring views in turn (every
    // matched view one of the pair), the other two each later view against the previous one.
    int window = -1;
    const auto allowed = [&](int view, int last_view) {
      if (window >= 0) return view - 1 == window || view - 1 == (window + 1) % 8;
      if (last_view <= 0) return true;
      return o.views == SequenceOptions::ViewRule::kSame ? view == last_view
                                                          : NeighbourViews(view, last_view);
    };
    std::function<void(int, int, int, float, int)> walk = [&](int i, int last_kp, int last_view,
                                                              float cost, int matched) {
      if (i == n) {
        const float total = cost + kSkip * (n - matched);
        if (matched > 0 && total < best) {
          best = total;
          best_matched = matched;
        }
        return;
      }
      walk(i + 1, last_kp, last_view, cost, matched);  // sketch i left out
      for (const auto& [p, c] : found[i]) {
        const int kp = static_cast<int>(p / 8), view = static_cast<int>(p % 8) + 1;
        if (kp <= last_kp) continue;
        if (!allowed(view, last_view)) continue;
        walk(i + 1, kp, view, cost + c, matched + 1);
      }
    };
    if (o.views == SequenceOptions::ViewRule::kOneCamera) {
      for (window = 0; window < 8; ++window) walk(0, -1, 0, 0.0f, 0);
    } else {
      walk(0, -1, 0, 0.0f, 0);
    }
    out.push_back({static_cast<int>(mi), best_matched, best - kSkip * (n - best_matched)});
  }
  std::sort(out.begin(), out.end(), [](const Reference& a, const Reference& b) {
    if (a.matched != b.matched) return a.matched > b.matched;
    return a.cost != b.cost ? a.cost < b.cost : a.motion < b.motion;
  });
  return out;
}

// Trial `trial`'s sketches on a synthetic bundle of key posture count `keyposes` per motion:
// 2 to 4 key postures of one motion in order, seen from one random view with joint jitter;
// every fourth trial draws its second sketch from a random motion. Returns the motion drawn.
int DrawSequence(const Engine& engine, int keyposes, int trial, std::mt19937& rng,
                 std::vector<SketchQuery>* seq) {
  const Bundle& bundle = engine.bundle();
  std::uniform_int_distribution<int> pick_motion(0, static_cast<int>(bundle.motions.size()) - 1);
  std::uniform_real_distribution<double> az(0, 6.283), jitter(-0.03, 0.03);
  const int n = 2 + trial % 3;
  const int motion = pick_motion(rng);
  const BundleMotion& m = bundle.motions[static_cast<std::size_t>(motion)];
  const double a = az(rng);
  seq->assign(static_cast<std::size_t>(n), SketchQuery{});
  for (int i = 0; i < n; ++i) {
    const int kp = trial % 4 == 3 && i == 1
                       ? pick_motion(rng) * keyposes + i
                       : m.first_keypose + i * (m.keypose_count - 1) / (n - 1);
    Posture2D p = ProjectPose(bundle.KeyposePose(kp), a, 0.1);
    for (auto& q : p) q = {q.x + jitter(rng), q.y + jitter(rng)};
    EXPECT_EQ(engine.PrepareQuery(p, &(*seq)[static_cast<std::size_t>(i)]), QueryStatus::kOk);
  }
  return motion;
}

TEST(ExactSequences, MatchAnExhaustiveReferenceOnSmallBundles) {
  using Rule = SequenceOptions::ViewRule;
  for (const auto& [motions, keyposes, seed, rule] :
       std::vector<std::tuple<int, int, unsigned, Rule>>{{12, 10, 31, Rule::kNeighbours},
                                                          {20, 6, 32, Rule::kNeighbours},
                                                          {12, 10, 33, Rule::kSame},
                                                          {12, 10, 34, Rule::kOneCamera},
                                                          {20, 6, 35, Rule::kOneCamera}}) {
    SCOPED_TRACE(static_cast<int>(rule));
    const Bundle bundle = testing::MakeSyntheticBundle(motions, keyposes, seed);
    Engine engine;
    ASSERT_TRUE(IsOk(engine.Init(&bundle)));
    QueryScratch scratch = engine.MakeScratch();
    std::mt19937 rng(seed);
    for (int trial = 0; trial < 12; ++trial) {
      std::vector<SketchQuery> seq;
      DrawSequence(engine, keyposes, trial, rng, &seq);
      const int n = static_cast<int>(seq.size());
      SequenceOptions o;
      o.top_k = kMaxTopK;
      o.candidates_per_sketch = 8;  // a small radius: few motions hold every sketch
      o.views = rule;
      const std::vector<Reference> ref = ExhaustiveReference(engine, seq, o);
      std::array<SequenceMatch, kMaxTopK> out;
      QueryStatus status;
      const int found = engine.QuerySequence(seq, {}, o, scratch, out, &status);
      ASSERT_EQ(status, QueryStatus::kOk);
      ASSERT_EQ(found, static_cast<int>(std::min<std::size_t>(ref.size(), kMaxTopK)))
          << "trial " << trial;
      for (int r = 0; r < found; ++r) {
        EXPECT_EQ(out[r].matched, ref[r].matched) << "trial " << trial << " rank " << r;
        EXPECT_NEAR(out[r].cost, ref[r].cost, 2e-3) << "trial " << trial << " rank " << r;
        float sum = 0;
        for (int i = 0; i < n; ++i)
          if (out[r].keypose[i] >= 0) sum += out[r].distance[i];
        EXPECT_NEAR(out[r].cost, sum, 1e-4);
      }
      // The motion drawn is found fully when every sketch came from it.
      if (trial % 4 != 3) {
        ASSERT_GE(found, 1);
        EXPECT_EQ(out[0].matched, n);
      }
    }
  }
}

// The search fits motions from the least lower bound on and stops, and leaves out cells, once
// nothing more can enter the top_k: its first k matches must be, field by field, those of a
// list long enough that nothing is left out (top_k 64 > every motion), and the reference's,
// with and without a cap on the points found per sketch.
TEST(ExactSequences, AShortListIsTheHeadOfTheFullOne) {
  for (const auto& [motions, keyposes, seed] :
       std::vector<std::tuple<int, int, unsigned>>{{24, 10, 51}, {40, 6, 52}}) {
    const Bundle bundle = testing::MakeSyntheticBundle(motions, keyposes, seed);
    Engine engine;
    ASSERT_TRUE(IsOk(engine.Init(&bundle)));
    QueryScratch scratch = engine.MakeScratch();
    std::mt19937 rng(seed);
    int compared = 0;
    for (int trial = 0; trial < 16; ++trial) {
      std::vector<SketchQuery> seq;
      DrawSequence(engine, keyposes, trial, rng, &seq);
      for (const auto& [candidates, slack, cap, complete] :
           std::vector<std::tuple<int, double, int, float>>{{8, 1.1, 0, 0.0f},
                                                            {16, 1.5, 0, 0.0f},
                                                            {32, 2.0, 0, 0.0f},
                                                            {16, 2.0, 40, 0.0f},
                                                            {8, 1.1, 0, 0.06f},
                                                            {8, 1.1, 40, 0.15f}}) {
        SequenceOptions o;
        o.candidates_per_sketch = candidates;
        o.found_slack = slack;
        o.found_cap = cap;
        o.complete_fine = complete;
        o.top_k = kMaxTopK;
        std::array<SequenceMatch, kMaxTopK> full, head;
        QueryStatus status;
        const int all = engine.QuerySequence(seq, {}, o, scratch, full, &status);
        ASSERT_EQ(status, QueryStatus::kOk);
        const std::vector<Reference> ref = ExhaustiveReference(engine, seq, o);
        ASSERT_EQ(all, static_cast<int>(ref.size())) << "trial " << trial;
        for (int k = 1; k <= 4; ++k) {
          o.top_k = k;
          const int got = engine.QuerySequence(seq, {}, o, scratch, head, &status);
          ASSERT_EQ(got, std::min(k, all)) << "trial " << trial << " top " << k;
          for (int r = 0; r < got; ++r) {
            const SequenceMatch &a = head[r], &b = full[r];
            EXPECT_EQ(a.motion, b.motion) << "trial " << trial << " top " << k << " rank " << r;
            EXPECT_EQ(a.matched, ref[r].matched);
            EXPECT_NEAR(a.cost, ref[r].cost, 2e-3);
            EXPECT_EQ(a.matched, b.matched);
            EXPECT_EQ(a.cost, b.cost);
            EXPECT_EQ(a.keypose, b.keypose);
            EXPECT_EQ(a.view, b.view);
            EXPECT_EQ(a.distance, b.distance);
          }
          compared += got;
        }
      }
    }
    EXPECT_GT(compared, 16 * 4 * 6);  // most lists hold 4 motions
  }
}

// complete_fine, and the scan's key postures (scan_found), turn the drawn motion from a
// partial match into a full one when one of its sketches lies past the found radius: here the
// single nearest point, and the middle sketch drawn with a large jitter, so that its nearest
// point is often in another motion.
TEST(ExactSequences, CompletionAndTheScanFindTheSketchesAMotionLacks) {
  const Bundle bundle = testing::MakeSyntheticBundle(30, 8, 61);
  Engine engine;
  ASSERT_TRUE(IsOk(engine.Init(&bundle)));
  QueryScratch scratch = engine.MakeScratch();
  std::mt19937 rng(61);
  std::uniform_int_distribution<int> pick_motion(0, static_cast<int>(bundle.motions.size()) - 1);
  std::uniform_real_distribution<double> az(0, 6.283), small(-0.02, 0.02), large(-0.15, 0.15);
  int completed = 0, partial_before = 0, scan_completed = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const int motion = pick_motion(rng);
    const BundleMotion& m = bundle.motions[static_cast<std::size_t>(motion)];
    const double a = az(rng);
    std::vector<SketchQuery> seq(3);
    for (int i = 0; i < 3; ++i) {
      Posture2D p = ProjectPose(bundle.KeyposePose(m.first_keypose + i * (m.keypose_count - 1) / 2), a);
      for (auto& q : p) q = {q.x + (i == 1 ? large : small)(rng), q.y + (i == 1 ? large : small)(rng)};
      ASSERT_EQ(engine.PrepareQuery(p, &seq[static_cast<std::size_t>(i)]), QueryStatus::kOk);
    }
    const auto matched = [&](float complete, int scan_found) {
      SequenceOptions o;
      o.candidates_per_sketch = 1;
      o.found_slack = 1.0;
      o.top_k = kMaxTopK;
      o.complete_fine = complete;
      o.scan_found = scan_found;
      std::array<SequenceMatch, kMaxTopK> out;
      QueryStatus status;
      const int found = engine.QuerySequence(seq, {}, o, scratch, out, &status);
      EXPECT_EQ(status, QueryStatus::kOk);
      for (int r = 0; r < found; ++r)
        if (out[r].motion == motion) return out[r].matched;
      return 0;
    };
    const int before = matched(0.0f, 0), after = matched(1.0f, 0);
    const int scanned = matched(0.0f, 8);
    EXPECT_GE(after, before) << "trial " << trial;
    EXPECT_GE(scanned, before) << "trial " << trial;
    partial_before += before > 0 && before < 3;
    completed += before > 0 && before < 3 && after == 3;
    scan_completed += before > 0 && before < 3 && scanned == 3;
  }
  EXPECT_GT(partial_before, 0);  // else the jitter is too small to test anything
  // A threshold of 1 body height finds every sketch the motion lacks; a sketch that is found
  // in it, but only out of order, is not completed (so not all of them).
  EXPECT_GE(2 * completed, partial_before);
  EXPECT_GT(completed, 0);
  // The full-joint scan's 8 best key postures (of 240) find the jittered sketch where the
  // descriptor's single nearest point does not, most of the time.
  EXPECT_GE(2 * scan_completed, partial_before);
}

TEST(ExactSequences, TheCapKeepsOnlyTheNearestFoundPoints) {
  // A wide radius over a small bundle holds most points; a cap of 40 per sketch must then
  // leave some motions unscored (the reference above checks which).
  const Bundle bundle = testing::MakeSyntheticBundle(24, 10, 61);
  Engine engine;
  ASSERT_TRUE(IsOk(engine.Init(&bundle)));
  QueryScratch scratch = engine.MakeScratch();
  std::mt19937 rng(61);
  int fewer = 0;
  for (int trial = 0; trial < 8; ++trial) {
    std::vector<SketchQuery> seq;
    DrawSequence(engine, 10, trial, rng, &seq);
    SequenceOptions o;
    o.top_k = kMaxTopK;
    o.candidates_per_sketch = 16;
    o.found_slack = 3.0;
    o.scan_found = 0;  // the cap's effect alone (the scan would add motions back)
    std::array<SequenceMatch, kMaxTopK> out;
    QueryStatus status;
    o.found_cap = 0;
    const int all = engine.QuerySequence(seq, {}, o, scratch, out, &status);
    o.found_cap = 40;
    const int capped = engine.QuerySequence(seq, {}, o, scratch, out, &status);
    EXPECT_LE(capped, all);
    fewer += capped < all;
  }
  EXPECT_GT(fewer, 0);
  SequenceOptions bad;
  bad.found_cap = -1;
  std::array<SketchQuery, 1> one;
  ASSERT_EQ(engine.PrepareQuery(ProjectPose(bundle.KeyposePose(3), 0.5), &one[0]),
            QueryStatus::kOk);
  std::array<SequenceMatch, 4> out;
  QueryStatus status;
  EXPECT_EQ(engine.QuerySequence(one, {}, bad, scratch, out, &status), 0);
  EXPECT_EQ(status, QueryStatus::kBadOptions);
}

TEST(ExactSequences, ScoreMotionsBeyondTheNearestPointsMotions) {
  // Slack admits points past the candidates_per_sketch-th; the paper's method only scores the
  // motions of those nearest points, the exact one every motion within the radius.
  const Bundle bundle = testing::MakeSyntheticBundle(30, 8, 41);
  Engine engine;
  ASSERT_TRUE(IsOk(engine.Init(&bundle)));
  QueryScratch scratch = engine.MakeScratch();
  std::vector<SketchQuery> seq(2);
  ASSERT_EQ(engine.PrepareQuery(ProjectPose(bundle.KeyposePose(17), 0.3), &seq[0]),
            QueryStatus::kOk);
  ASSERT_EQ(engine.PrepareQuery(ProjectPose(bundle.KeyposePose(21), 0.3), &seq[1]),
            QueryStatus::kOk);
  SequenceOptions o;
  o.top_k = kMaxTopK;
  o.candidates_per_sketch = 4;
  o.found_slack = 1.5;
  std::array<SequenceMatch, kMaxTopK> out;
  QueryStatus status;
  const int exact = engine.QuerySequence(seq, {}, o, scratch, out, &status);
  o.method = QueryOptions::RankMethod::kDescriptor;
  const int paper = engine.QuerySequence(seq, {}, o, scratch, out, &status);
  EXPECT_EQ(static_cast<std::size_t>(exact), ExhaustiveReference(engine, seq, o).size());
  EXPECT_GT(exact, paper);
  EXPECT_LE(paper, 8);  // at most the motions of 2 x 4 points
}

TEST(ExactSequences, AllocateNothing) {
  const Bundle bundle = testing::MakeSyntheticBundle(10, 8, 5);
  Engine engine;
  ASSERT_TRUE(IsOk(engine.Init(&bundle)));
  QueryScratch scratch = engine.MakeScratch();
  std::array<SketchQuery, 4> seq;
  for (int i = 0; i < 4; ++i)
    ASSERT_EQ(engine.PrepareQuery(ProjectPose(bundle.KeyposePose(16 + 2 * i), 1.0), &seq[i]),
              QueryStatus::kOk);
  std::array<SequenceMatch, 4> out;
  QueryStatus status;
  testing::AllocationScope scope;
  for (int r = 0; r < 5; ++r)
    ASSERT_GE(engine.QuerySequence(seq, {}, SequenceOptions{}, scratch, out, &status), 1);
  EXPECT_EQ(scope.Count(), 0u);
  EXPECT_EQ(out[0].motion, 2);
  EXPECT_EQ(out[0].matched, 4);
}

}  // namespace
}  // namespace sketchmo
