// SPDX-License-Identifier: MIT
// One Laplacian Score run at the sampling cap: n = 3000 random rows of the 783-dimension 2GPD,
// k = 5, a few labelled pairs. The argument is the thread count. Target: a few seconds at most
// on 2 threads.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "tools/selection/laplacian_score.h"

namespace {

constexpr int kRows = 3000;
constexpr int kDims = 783;

void BM_LaplacianScore(benchmark::State& state) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> x(static_cast<size_t>(kRows) * kDims);
  for (float& v : x) v = u(rng);
  const std::vector<sketchmo::selection::LabelledPair> pairs = {{0, 1}, {10, 2000}, {5, 2999}};
  sketchmo::selection::LaplacianScoreParams params;
  params.threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
    const auto result =
        sketchmo::selection::ComputeLaplacianScore(x.data(), kRows, kDims, pairs, params);
    if (!result.ok()) state.SkipWithError(result.error.c_str());
    if (result.ok()) benchmark::DoNotOptimize(result.value->score.data());
  }
}
BENCHMARK(BM_LaplacianScore)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
