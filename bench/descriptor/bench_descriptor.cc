// SPDX-License-Identifier: MIT
// One 2GPD computation (raw + discretisation), the cost paid per (posture, view) by the builder;
// the bundle's selected dims only (ComputeSelected), paid four times per sketch by the kiosk
// (target: <= 1 us per posture, median); and Engine::PrepareQuery, which adds the labellings,
// the rotation into the index's basis and the joints for the fine measure.
// Usage: bench_descriptor [--bundle PATH] [Google Benchmark flags]; PATH defaults to the
// build's default bundle.
#include <benchmark/benchmark.h>

#include <array>
#include <cstdio>
#include <cstring>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "core/bundle/bundle.h"
#include "core/descriptor/descriptor.h"
#include "core/retrieval/retrieval.h"
#include "core/retrieval/view_fit.h"
#include "core/sketch/sketch.h"

namespace {

std::string g_bundle_path = SKETCHMO_DEFAULT_BUNDLE_PATH;

std::vector<sketchmo::Posture2D> Postures() {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<sketchmo::Posture2D> out(256);
  for (auto& p : out)
    for (auto& q : p) q = {u(rng), u(rng)};
  return out;
}

// Joints on a 5 x 5 grid: many lines parallel, perpendicular or at 45 degrees, i.e. angles
// exactly on bin edges, where ComputeSelected falls back to std::atan2 (its slowest case).
std::vector<sketchmo::Posture2D> GridPostures() {
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> u(-2, 2);
  std::vector<sketchmo::Posture2D> out(256);
  for (auto& p : out)
    for (auto& q : p) q = {double(u(rng)), double(u(rng))};
  return out;
}

void RunDescriptor(benchmark::State& state, const std::vector<sketchmo::Posture2D>& postures) {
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
void BM_Descriptor(benchmark::State& state) { RunDescriptor(state, Postures()); }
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

// The bundle and its engine, loaded on first use; null (with the reason printed) if it fails.
const sketchmo::Engine* BundleEngine() {
  static const sketchmo::Engine* engine = []() -> const sketchmo::Engine* {
    auto* bundle = new sketchmo::Bundle;
    const sketchmo::Status r = sketchmo::LoadBundle(g_bundle_path, bundle);
    if (!r.ok()) {
      std::fprintf(stderr, "bench_descriptor: %s\n", r.error.c_str());
      return nullptr;
    }
    auto* e = new sketchmo::Engine;
    const sketchmo::Status init = e->Init(bundle);
    if (!init.ok()) {
      std::fprintf(stderr, "bench_descriptor: %s\n", init.error.c_str());
      return nullptr;
    }
    return e;
  }();
  return engine;
}

void RunSelected(benchmark::State& state, const std::vector<int>& dims,
                 const sketchmo::DescriptorParams& params, bool grid = false) {
  const auto postures = grid ? GridPostures() : Postures();
  sketchmo::SelectedDescriptorPlan plan;
  sketchmo::PrepareSelectedPlan(dims, &plan);
  sketchmo::DescriptorQuantiser quantiser;
  sketchmo::PrepareQuantiser(params, &quantiser);
  std::vector<float> out(dims.size());
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sketchmo::ComputeSelected(postures[i++ % postures.size()], quantiser,
                                                       plan, out.data()));
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["dims"] = static_cast<double>(dims.size());
}

// The bundle's selected dims (81 on the default bundle), what PrepareQuery computes per labelling.
void BM_SelectedBundleDims(benchmark::State& state) {
  const sketchmo::Engine* e = BundleEngine();
  if (!e) return state.SkipWithError("no bundle");
  RunSelected(state, e->bundle().selected_dims, e->bundle().params);
}
BENCHMARK(BM_SelectedBundleDims);

void BM_SelectedBundleDimsGrid(benchmark::State& state) {
  const sketchmo::Engine* e = BundleEngine();
  if (!e) return state.SkipWithError("no bundle");
  RunSelected(state, e->bundle().selected_dims, e->bundle().params, true);
}
BENCHMARK(BM_SelectedBundleDimsGrid);

// The full descriptor on the same grid postures, for comparison.
void BM_DescriptorGrid(benchmark::State& state) { RunDescriptor(state, GridPostures()); }
BENCHMARK(BM_DescriptorGrid);

// The bundle's selected dims of one family (0 distances, 1 directions, 2 joint-line distances,
// 3 angles), and 4: one distance alone, the cost every posture pays (finite check, pair
// lengths, H). Where ComputeSelected's time goes.
void BM_SelectedBundleFamily(benchmark::State& state) {
  const sketchmo::Engine* e = BundleEngine();
  if (!e) return state.SkipWithError("no bundle");
  const int family = static_cast<int>(state.range(0));
  const int begin[] = {sketchmo::kDistanceOffset, sketchmo::kDirectionOffset,
                       sketchmo::kJointLineOffset, sketchmo::kAngleOffset,
                       sketchmo::kDimensionCount};
  std::vector<int> dims;
  for (int d : e->bundle().selected_dims)
    if (family < 4 && d >= begin[family] && d < begin[family + 1]) dims.push_back(d);
  if (family == 4) dims = {0};
  state.SetLabel(std::array{"distance", "direction", "joint-line", "angle", "shared"}[family]);
  RunSelected(state, dims, e->bundle().params);
}
BENCHMARK(BM_SelectedBundleFamily)->DenseRange(0, 4);

// All 783 through the plan: its overhead over BM_Descriptor.
void BM_SelectedAllDims(benchmark::State& state) {
  std::vector<int> all(sketchmo::kDimensionCount);
  std::iota(all.begin(), all.end(), 0);
  RunSelected(state, all, sketchmo::DescriptorParams{});
}
BENCHMARK(BM_SelectedAllDims);

// Engine::PrepareQuery on the bundle: four labellings' selected dims, each rotated, and the
// sketch's joints for the fine measure.
void BM_PrepareQuery(benchmark::State& state) {
  const sketchmo::Engine* e = BundleEngine();
  if (!e) return state.SkipWithError("no bundle");
  const auto postures = Postures();
  sketchmo::SketchQuery q;
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(e->PrepareQuery(postures[i++ % postures.size()], &q));
    benchmark::DoNotOptimize(&q);
  }
}
BENCHMARK(BM_PrepareQuery);

// The same steps with the full descriptor, as PrepareQuery did before ComputeSelected.
void BM_PrepareQueryFullDescriptor(benchmark::State& state) {
  const sketchmo::Engine* e = BundleEngine();
  if (!e) return state.SkipWithError("no bundle");
  const sketchmo::Bundle& b = e->bundle();
  const auto postures = Postures();
  sketchmo::DescriptorQuantiser quantiser;
  sketchmo::PrepareQuantiser(b.params, &quantiser);
  std::vector<float> selected(static_cast<size_t>(b.dims));
  sketchmo::SketchQuery q;
  size_t i = 0;
  for (auto _ : state) {
    const auto labellings = sketchmo::LeftRightLabellings(postures[i++ % postures.size()]);
    for (int l = 0; l < sketchmo::kLabellingCount; ++l) {
      sketchmo::Descriptor d;
      benchmark::DoNotOptimize(sketchmo::ComputeDescriptor(labellings[l], quantiser, &d));
      for (int k = 0; k < b.dims; ++k) selected[k] = d[b.selected_dims[k]];
      e->SetQueryFeatures(l, selected.data(), &q);
    }
    benchmark::DoNotOptimize(sketchmo::PrepareSketchJoints(labellings, &q.joints));
    benchmark::DoNotOptimize(&q);
  }
}
BENCHMARK(BM_PrepareQueryFullDescriptor);

// The rotation alone, four times (SetQueryFeatures): PrepareQuery's share beside the descriptor.
void BM_RotateFourLabellings(benchmark::State& state) {
  const sketchmo::Engine* e = BundleEngine();
  if (!e) return state.SkipWithError("no bundle");
  std::vector<float> features(static_cast<size_t>(e->bundle().dims), 0.5f);
  sketchmo::SketchQuery q;
  for (auto _ : state) {
    for (int l = 0; l < sketchmo::kLabellingCount; ++l)
      e->SetQueryFeatures(l, features.data(), &q);
    benchmark::DoNotOptimize(&q);
  }
}
BENCHMARK(BM_RotateFourLabellings);

}  // namespace

int main(int argc, char** argv) {
  // Takes --bundle PATH (or --bundle=PATH) out of the arguments before Google Benchmark's own.
  int kept = 1;
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--bundle") == 0 && a + 1 < argc) {
      g_bundle_path = argv[++a];
    } else if (std::strncmp(argv[a], "--bundle=", 9) == 0) {
      g_bundle_path = argv[a] + 9;
    } else {
      argv[kept++] = argv[a];
    }
  }
  argc = kept;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
