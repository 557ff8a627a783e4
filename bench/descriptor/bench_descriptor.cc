// SPDX-License-Identifier: MIT
// One 2GPD computation (raw + discretisation), the cost paid per (posture, view) by the builder
// and four times per sketch by the kiosk. Target: <= 2 us per posture, median.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "core/descriptor/descriptor.h"

namespace {

std::vector<sketchmo::Posture2D> Postures() {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<sketchmo::Posture2D> out(256);
  for (auto& p : out)
    for (auto& q : p) q = {u(rng), u(rng)};
  return out;
}

void BM_Descriptor(benchmark::State& state) {
  const auto postures = Postures();
  sketchmo::Descriptor d;
  sketchmo::DescriptorQuantiser quantiser;
  sketchmo::PrepareQuantiser(sketchmo::DescriptorParams{}, &quantiser);
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        sketchmo::ComputeDescriptor(postures[i++ % postures.size()], quantiser, &d));
    benchmark::DoNotOptimize(d.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Descriptor);

void BM_RawOnly(benchmark::State& state) {
  const auto postures = Postures();
  sketchmo::RawDescriptor r;
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sketchmo::ComputeRawDescriptor(postures[i++ % postures.size()], &r));
    benchmark::DoNotOptimize(&r);
  }
}
BENCHMARK(BM_RawOnly);

// The discretisation alone, over varied raw descriptors (the same one every time would let the
// branch predictor learn it).
void BM_DiscretiseOnly(benchmark::State& state) {
  const auto postures = Postures();
  std::vector<sketchmo::RawDescriptor> raws(postures.size());
  for (size_t k = 0; k < postures.size(); ++k)
    sketchmo::ComputeRawDescriptor(postures[k], &raws[k]);
  sketchmo::DescriptorQuantiser quantiser;
  sketchmo::PrepareQuantiser(sketchmo::DescriptorParams{}, &quantiser);
  sketchmo::Descriptor d;
  size_t i = 0;
  for (auto _ : state) {
    sketchmo::DiscretiseDescriptor(raws[i++ % raws.size()], quantiser, &d);
    benchmark::DoNotOptimize(d.data());
  }
}
BENCHMARK(BM_DiscretiseOnly);

}  // namespace

BENCHMARK_MAIN();
