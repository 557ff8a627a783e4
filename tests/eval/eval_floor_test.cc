// SPDX-License-Identifier: MIT
// The CI check of issue 6: a fixed-seed, reduced evaluation of the default bundle built from
// the shipped corpus, through the kiosk's path. Fails when single-posture top-4
// or top-1 success drops below a floor set from the measured figure (see kTop4Floor).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "core/bundle/bundle.h"
#include "tests/support/result_assert.h"
#include "tools/builder/build_bundle.h"
#include "tools/eval/evaluation.h"
#include "tools/eval/report.h"

namespace sketchmo::eval {
namespace {

#ifdef SKETCHMO_EVAL_SANITIZED
// Sanitizer builds run several times slower: fewer queries (a prefix of the full run's: same
// seed, same streams) and a smaller Laplacian Score sample (the n^2 graph dominates the build)
// keep the test under 2 minutes. The bundle differs, so the floor does too.
constexpr int kQueries = 100, kSequences = 20, kLsSamples = 600;
// Measured 0.740 (s.e. 4.4 points at 100 queries) before commit 1e63732 raised the release
// figure from 0.792 to 0.900; not re-measured under sanitizers since, so the floor stays.
constexpr double kTop4Floor = 0.60;
constexpr double kTop1Floor = 0.0;  // top-1 not measured under sanitizers: not checked there
constexpr double kSequenceTop4Floor = 0.0;  // nor sequences (20 of them): run end to end only
#else
constexpr int kQueries = 400, kSequences = 80, kLsSamples = 2400;  // 2400 = the builder default
// Measured 0.922 (s.e. 1.3 points at 400 queries) once the selection skipped near-copies
// (at --max-correlation 0.9 and at 0.75; 0.900 before); 0.88 is about 3 s.e. below, so noise
// from a legitimate change does not trip it but a lost labelling rule or selection step does.
// Raised with the consensus order (core/retrieval/consensus.h): measured top-1 0.873 and top-4
// 0.943 (s.e. 1.7 and 1.2 points). Raised again with the joint coordinates in the pool
// (core/descriptor/DESCRIPTOR.md): measured top-1 0.920, top-4 0.968 and sequence top-4 0.875
// (s.e. 1.4, 0.9 and 3.7 points); the floors are about 3 s.e. below. The sequence floor was
// raised with the scan's key postures and the bone term in the fine measure
// (core/retrieval/RETRIEVAL.md): measured 0.917, 0.968 and 0.887 (s.e. 3.5 points).
constexpr double kTop4Floor = 0.94;
constexpr double kTop1Floor = 0.88;
constexpr double kSequenceTop4Floor = 0.78;
#endif

TEST(EvalFloorTest, DefaultBundleSinglePostureTop4AboveFloor) {
  const std::string out = (std::filesystem::temp_directory_path() /
                           ("sketchmo-eval-floor-" + std::to_string(getpid()) + ".sketchmo"))
                              .string();
  builder::BuildOptions bo;
  bo.inputs = {std::string(SKETCHMO_SOURCE_DIR) + "/assets/cmu"};
  bo.out = out;
  bo.progress = false;
  bo.ls_samples = kLsSamples;
  builder::BuildReport report;
  ASSERT_TRUE(IsOk(builder::BuildBundle(bo, &report)));
  Bundle bundle;
  const Status load = LoadBundle(out, &bundle);
  std::filesystem::remove(out);
  ASSERT_TRUE(load.ok()) << load.error;

  EvalOptions eo;
  eo.seed = 1;
  eo.queries = kQueries;
  eo.sequences = kSequences;
  // The kiosk's own method on the protocol's default views (elevation -15 to 25 degrees) and
  // natural drawings (the habit mix of SIMULATOR.md), threshold 0.10.
  eo.sim.habits = HabitsOf(HabitRow::kNatural);
  eo.accept_error = 0.10;
  eo.rarity_draws = 0;  // not used here
  const std::vector<SingleQuery> singles = MakeSingleQueries(bundle, eo);
  const std::vector<SequenceQuery> sequences = MakeSequenceQueries(bundle, eo);
  ASSERT_EQ(singles.size(), static_cast<std::size_t>(kQueries));
  const Result<std::unique_ptr<Method>> method =
      Method::FromBundle("default", &bundle, RowRanking::kReranked);
  ASSERT_TRUE(method.ok()) << method.error;
  const MethodResult r = RunMethod(**method.value, singles, sequences, eo);
  const Tally t = TallyOf(singles, sequences, r);
  const double top4 = static_cast<double>(t.top4) / t.n;
  const double seq4 = static_cast<double>(t.seq4) / t.seq_n;
  std::printf("single top-1 %.3f top-4 %.3f refused %.3f, sequence top-4 %.3f\n",
              static_cast<double>(t.top1) / t.n, top4, static_cast<double>(t.refused) / t.n, seq4);
  // The floors (top of the file) are the figures measured on this protocol (seed 1) with the
  // defaults of this commit, minus about 3 standard errors of the reduced sample: the run is
  // deterministic, but a legitimate change elsewhere (the sketch labeller, the builder, the
  // descriptor bins) moves the figure by a few points, and must not fail CI; a real
  // regression (a broken labelling, a wrong dimension order) costs far more. Raise them when
  // the measured figure rises. Full-size figures: docs/eval/report.md.
  EXPECT_GE(top4, kTop4Floor);
  EXPECT_GE(static_cast<double>(t.top1) / t.n, kTop1Floor);
  EXPECT_GT(seq4, 0.0);  // sequences run end to end
  EXPECT_GE(seq4, kSequenceTop4Floor);
}

}  // namespace
}  // namespace sketchmo::eval
