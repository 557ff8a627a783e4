// SPDX-License-Identifier: MIT
// One const Engine shared by two threads, each with its own QueryScratch: every answer equals
// the single-threaded one. Built and run under ThreadSanitizer by `tools/check --tsan`, which
// reports any write the threads share (the index's search state once was one).
#include <gtest/gtest.h>

#include <array>
#include <thread>
#include <vector>

#include "core/projection/projection.h"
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

TEST(EngineThreads, TwoThreadsOnOneConstEngineAnswerAsOneThreadDoes) {
  const Bundle bundle = testing::MakeSyntheticBundle(20, 16);
  Engine engine;
  ASSERT_TRUE(IsOk(engine.Init(&bundle)));
  const Engine& shared = engine;
  constexpr int kQueries = 40;
  QueryScratch s0 = shared.MakeScratch(), s1 = shared.MakeScratch();
  const Answers ref0 = RunQueries(shared, s0, 1, kQueries),
                ref1 = RunQueries(shared, s1, 2, kQueries);
  // The two streams differ, so a thread reading the other's state would show.
  ASSERT_NE(ref0.postures[0][0].point, ref1.postures[0][0].point);
  Answers got0, got1;
  std::thread t0([&] { got0 = RunQueries(shared, s0, 1, kQueries); });
  std::thread t1([&] { got1 = RunQueries(shared, s1, 2, kQueries); });
  t0.join();
  t1.join();
  ExpectSame(got0, ref0);
  ExpectSame(got1, ref1);
}

}  // namespace
}  // namespace sketchmo
