// SPDX-License-Identifier: MIT
// One const Engine shared by two threads, each with its own QueryScratch: every answer equals
// the single-threaded one. And the split search (IndexBuildOptions::search_threads 2: the
// caller and the index's helper thread, two sinks merged) against the brute force, on random
// points with ties and duplicates at several sizes, and through the Engine on a synthetic
// bundle and the default one. Built and run under ThreadSanitizer by `tools/check --tsan`,
// which reports any write the threads share (the index's search state once was one).
#include <gtest/gtest.h>

#include <array>
#include <random>
#include <thread>
#include <tuple>
#include <vector>

#include "core/projection/projection.h"
#include "core/retrieval/best_sink.h"
#include "core/retrieval/retrieval.h"
#include "tests/retrieval/synthetic_bundle.h"
#include "tests/support/result_assert.h"

namespace sketchmo {
namespace {

struct Answers {
  std::vector<std::array<Candidate, 4>> postures;
  std::vector<std::array<SequenceMatch, 4>> sequences;
  std::vector<int> sequence_counts;
};

// The queries of one thread: single postures and 3-sketch sequences of random key postures.
Answers RunQueries(const Engine& engine, QueryScratch& scratch, unsigned seed, int count) {
  const Bundle& b = engine.bundle();
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> motion(0, static_cast<int>(b.motions.size()) - 1);
  std::uniform_real_distribution<double> azimuth(0, 6.283);
  Answers a;
  for (int i = 0; i < count; ++i) {
    const BundleMotion& m = b.motions[static_cast<std::size_t>(motion(rng))];
    const double az = azimuth(rng);
    std::array<SketchQuery, 3> seq;
    for (int s = 0; s < 3; ++s) {
      const int kp = m.first_keypose + s * (m.keypose_count - 1) / 2;
      engine.PrepareQuery(ProjectPose(b.KeyposePose(kp), az), &seq[static_cast<std::size_t>(s)]);
    }
    std::array<Candidate, 4> c{};
    engine.QueryPosture(seq[0], QueryOptions{}, c);
    a.postures.push_back(c);
    std::array<SequenceMatch, 4> out{};
    QueryStatus status;
    a.sequence_counts.push_back(
        engine.QuerySequence(seq, {}, SequenceOptions{}, scratch, out, &status));
    a.sequences.push_back(out);
  }
  return a;
}

void ExpectSame(const Answers& a, const Answers& b) {
  ASSERT_EQ(a.postures.size(), b.postures.size());
  for (std::size_t i = 0; i < a.postures.size(); ++i) {
    for (int c = 0; c < 4; ++c) {
      EXPECT_EQ(a.postures[i][c].point, b.postures[i][c].point);
      EXPECT_EQ(a.postures[i][c].distance, b.postures[i][c].distance);
    }
    ASSERT_EQ(a.sequence_counts[i], b.sequence_counts[i]);
    for (int c = 0; c < a.sequence_counts[i]; ++c) {
      EXPECT_EQ(a.sequences[i][c].motion, b.sequences[i][c].motion);
      EXPECT_EQ(a.sequences[i][c].cost, b.sequences[i][c].cost);
      EXPECT_EQ(a.sequences[i][c].keypose, b.sequences[i][c].keypose);
    }
  }
}

// Two threads' queries on one engine at once, against the same queries one thread at a time.
void ExpectTwoThreadsAnswerAsOne(const Engine& shared, int queries) {
  QueryScratch s0 = shared.MakeScratch(), s1 = shared.MakeScratch();
  const Answers ref0 = RunQueries(shared, s0, 1, queries),
                ref1 = RunQueries(shared, s1, 2, queries);
  // The two streams differ, so a thread reading the other's state would show.
  ASSERT_NE(ref0.postures[0][0].point, ref1.postures[0][0].point);
  Answers got0, got1;
  std::thread t0([&] { got0 = RunQueries(shared, s0, 1, queries); });
  std::thread t1([&] { got1 = RunQueries(shared, s1, 2, queries); });
  t0.join();
  t1.join();
  ExpectSame(got0, ref0);
  ExpectSame(got1, ref1);
}

TEST(EngineThreads, TwoThreadsOnOneConstEngineAnswerAsOneThreadDoes) {
  const Bundle bundle = testing::MakeSyntheticBundle(20, 16);
  Engine engine;
  ASSERT_TRUE(IsOk(engine.Init(&bundle)));
  ExpectTwoThreadsAnswerAsOne(engine, 40);
}

// ---- The split search ----

using Sink = detail::BestSink<256>;
using detail::SinkKey;

// What a sink holds, in its order.
std::vector<std::tuple<float, std::uint32_t, int>> Held(const Sink& sink) {
  std::vector<std::tuple<float, std::uint32_t, int>> held;
  for (int i = 0; i < sink.count(); ++i)
    held.emplace_back(sink.entry(i).d2, sink.entry(i).point, sink.entry(i).labelling);
  return held;
}

// n points of `dims` values on a grid of 9 levels, so that distances tie often, and about a
// fifth of them copies of earlier ones.
std::vector<float> GridPoints(std::mt19937& rng, std::size_t n, int dims) {
  std::uniform_int_distribution<int> level(0, 8);
  std::vector<float> data(n * static_cast<std::size_t>(dims));
  for (std::size_t p = 0; p < n; ++p) {
    float* row = &data[p * static_cast<std::size_t>(dims)];
    if (p > 0 && level(rng) < 2) {
      const std::size_t from = std::uniform_int_distribution<std::size_t>(0, p - 1)(rng);
      std::copy_n(&data[from * static_cast<std::size_t>(dims)], dims, row);
    } else {
      for (int d = 0; d < dims; ++d) row[d] = static_cast<float>(level(rng)) * 0.25f;
    }
  }
  return data;
}

struct SplitCase {
  int k;
  SinkKey key;
  int cap;
};

// One search of four queries (points of the data, so distances of 0 tie across duplicates,
// or grid points near them) split and by brute force; returns the groups the helper scanned.
std::size_t ExpectSplitIsBruteForce(const PostureIndex& index, const std::vector<float>& data,
                                    const std::vector<std::int32_t>& motion, SplitCase c,
                                    std::mt19937& rng) {
  const int dims = index.dims();
  std::array<std::vector<float>, PostureIndex::kMaxQueries> q;
  std::array<const float*, PostureIndex::kMaxQueries> queries;
  for (std::size_t l = 0; l < q.size(); ++l) {
    const std::size_t p = std::uniform_int_distribution<std::size_t>(0, index.size() - 1)(rng);
    q[l].assign(&data[p * static_cast<std::size_t>(dims)],
                &data[(p + 1) * static_cast<std::size_t>(dims)]);
    if (l % 2) q[l][static_cast<std::size_t>(l) % q[l].size()] += 0.25f;
    queries[l] = q[l].data();
  }
  Sink split(c.k, c.key, motion.data(), c.cap);
  Sink second = split.Empty(), want = split.Empty();
  const std::size_t helped = index.SearchManySplit(queries, split, second);
  split.Merge(second);
  index.SearchMany(queries, want, IndexMethod::kBruteForce);
  EXPECT_EQ(Held(split), Held(want)) << index.size() << " points of " << dims << ", k " << c.k
                                     << ", key " << static_cast<int>(c.key) << ", cap " << c.cap;
  return helped;
}

TEST(SplitSearch, MergedSinksHoldWhatTheBruteForceFinds) {
  std::mt19937 rng(3);
  const SplitCase cases[] = {{1, SinkKey::kPoint, 0},     {4, SinkKey::kMotion, 0},
                             {64, SinkKey::kKeypose, 16}, {256, SinkKey::kPoint, 0},
                             {32, SinkKey::kPoint, 2},    {8, SinkKey::kKeypose, 0}};
  std::size_t helped = 0;
  for (const std::size_t n : {1, 16, 17, 700, 6000, 60000}) {
    for (const int dims : {3, 81}) {
      const std::vector<float> data = GridPoints(rng, n, dims);
      std::vector<std::int32_t> motion(n);  // motions own runs of key postures
      for (std::size_t p = 0; p < n; ++p)
        motion[p] = static_cast<std::int32_t>(p / kViewCount / 40);
      for (const auto kernel :
           {IndexBuildOptions::Kernel::kBest, IndexBuildOptions::Kernel::kPortable}) {
        PostureIndex index;
        ASSERT_TRUE(
            IsOk(index.Build(data.data(), n, dims, {.kernel = kernel, .search_threads = 2})));
        ASSERT_EQ(index.search_threads(), 2);
        for (const SplitCase& c : cases) {
          const std::size_t h = ExpectSplitIsBruteForce(index, data, motion, c, rng);
          if (n == 60000) helped += h;
        }
      }
    }
  }
  // The helper took part (else the merge of its sink went untested).
  EXPECT_GT(helped, 0u);
}

TEST(SplitSearch, TwoCallersShareOneHelper) {
  // One of them gets the helper at a time, the other searches alone: both exact.
  std::mt19937 rng(4);
  const std::size_t n = 20000;
  const int dims = 81;
  const std::vector<float> data = GridPoints(rng, n, dims);
  const std::vector<std::int32_t> motion(n, 0);
  PostureIndex index;
  ASSERT_TRUE(IsOk(index.Build(data.data(), n, dims, {.search_threads = 2})));
  auto run = [&](unsigned seed) {
    std::mt19937 r(seed);
    for (int i = 0; i < 30; ++i)
      ExpectSplitIsBruteForce(index, data, motion, {8, SinkKey::kPoint, 0}, r);
  };
  std::thread a(run, 1u), b(run, 2u);
  a.join();
  b.join();
}

// Single postures through two engines, one splitting its scans: descriptor-ranked answers
// equal the brute force's, re-ranked ones the one-thread engine's.
void ExpectSplitEngineExact(const Bundle& bundle, int queries) {
  Engine alone, split;
  ASSERT_TRUE(IsOk(alone.Init(&bundle)));
  ASSERT_TRUE(IsOk(split.Init(&bundle, {.search_threads = 2})));
  ASSERT_EQ(split.index().search_threads(), 2);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> keypose(0, static_cast<int>(bundle.keyposes.size()) - 1);
  std::uniform_real_distribution<double> azimuth(0, 6.283), jitter(-0.03, 0.03);
  for (int i = 0; i < queries; ++i) {
    Posture2D p = ProjectPose(bundle.KeyposePose(keypose(rng)), azimuth(rng));
    for (auto& j : p) j = {j.x + jitter(rng), j.y + jitter(rng)};
    SketchQuery q;
    ASSERT_EQ(alone.PrepareQuery(p, &q), QueryStatus::kOk);
    for (int variant = 0; variant < 3; ++variant) {
      QueryOptions o;
      o.top_k = 8;
      o.distinct_motions = variant != 1;
      if (variant < 2) o.method = QueryOptions::RankMethod::kDescriptor;
      QueryOptions reference = o;
      reference.brute_force = variant < 2;
      std::array<Candidate, 8> got{}, want{};
      const int n = split.QueryPosture(q, o, got);
      ASSERT_EQ(n, alone.QueryPosture(q, reference, want));
      for (int c = 0; c < n; ++c) {
        EXPECT_EQ(got[c].point, want[c].point) << "query " << i << " variant " << variant;
        EXPECT_EQ(got[c].distance, want[c].distance);
        EXPECT_EQ(got[c].labelling, want[c].labelling);
        EXPECT_EQ(got[c].fine, want[c].fine);
      }
    }
  }
}

TEST(SplitSearch, EngineAnswersExactlyOnASyntheticBundle) {
  ExpectSplitEngineExact(testing::MakeSyntheticBundle(30, 40), 40);
}

TEST(SplitSearch, EngineAnswersExactlyOnTheDefaultBundle) {
#ifndef SKETCHMO_DEFAULT_BUNDLE_PATH
  GTEST_SKIP() << "this build makes no default bundle";
#else
  Bundle bundle;
  ASSERT_TRUE(IsOk(LoadBundle(SKETCHMO_DEFAULT_BUNDLE_PATH, &bundle)));
  ExpectSplitEngineExact(bundle, 60);
#endif
}

TEST(SplitSearch, TwoThreadsOnOneSplitEngineAnswerAsOneThreadDoes) {
  // One of them gets the helper at a time, the other searches alone.
  const Bundle bundle = testing::MakeSyntheticBundle(20, 16);
  Engine engine;
  ASSERT_TRUE(IsOk(engine.Init(&bundle, {.search_threads = 2})));
  ExpectTwoThreadsAnswerAsOne(engine, 30);
}

}  // namespace
}  // namespace sketchmo
