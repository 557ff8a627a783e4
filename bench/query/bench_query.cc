// SPDX-License-Identifier: MIT
// Single-posture query latency on a bundle: PrepareQuery (4 labellings) + QueryPosture (k-d
// tree, distinct motions), against brute force, plus the k-d tree build time at load.
// Prints median and p99 over the queries of one run. Query postures are key postures of the
// bundle seen from a random azimuth with joint jitter, so they are near, not on, index points.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <vector>

#include "core/bundle/bundle.h"
#include "core/projection/projection.h"
#include "core/retrieval/retrieval.h"

namespace {

using Clock = std::chrono::steady_clock;

double Percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * (v.size() - 1) + 0.5))];
}

}  // namespace

int main(int argc, char** argv) {
  std::string path;
  int queries = 2000, top_k = 4;
  CLI::App app{"bench_query: single-posture query latency"};
  app.add_option("bundle", path, "bundle file")->required();
  app.add_option("--queries", queries, "number of queries");
  app.add_option("--top", top_k, "candidates per query");
  CLI11_PARSE(app, argc, argv);

  sketchmo::Bundle bundle;
  auto t0 = Clock::now();
  const sketchmo::BundleLoadResult load = sketchmo::LoadBundle(path, &bundle);
  if (!load.ok) {
    std::fprintf(stderr, "%s\n", load.error.c_str());
    return 1;
  }
  const double load_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  sketchmo::Engine engine;
  std::string error;
  t0 = Clock::now();
  if (!engine.Init(&bundle, &error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 1;
  }
  const double init_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();

  std::mt19937 rng(1);
  std::uniform_int_distribution<int> pick(0, static_cast<int>(bundle.keyposes.size()) - 1);
  std::uniform_real_distribution<double> azimuth(0, 2 * 3.14159265358979), jitter(-0.03, 0.03);
  std::vector<sketchmo::Posture2D> postures;
  for (int i = 0; i < queries; ++i) {
    sketchmo::Posture2D p = sketchmo::ProjectPose(bundle.KeyposePose(pick(rng)), azimuth(rng));
    for (auto& q : p) q = {q.x + jitter(rng), q.y + jitter(rng)};
    postures.push_back(p);
  }
  std::printf("bundle %s: %zu motions, %zu key postures, %zu points, %d dims\n", path.c_str(),
              bundle.motions.size(), bundle.keyposes.size(), bundle.point_count(), bundle.dims);
  std::printf("load %.1f ms, k-d tree build (Engine::Init) %.1f ms\n", load_ms, init_ms);
  std::vector<sketchmo::Candidate> out(static_cast<std::size_t>(top_k));
  double ratio_base = 0;
  for (bool brute : {false, true}) {
    sketchmo::QueryOptions o;
    o.top_k = top_k;
    o.brute_force = brute;
    std::vector<double> us;
    sketchmo::SketchQuery q;
    for (int i = 0; i < queries; ++i) {
      const auto t = Clock::now();
      engine.PrepareQuery(postures[i], &q);
      engine.QueryPosture(q, o, out);
      us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t).count());
    }
    const double median = Percentile(us, 0.5), p99 = Percentile(us, 0.99);
    if (!brute) ratio_base = median;
    std::printf("%-12s median %8.1f us   p99 %8.1f us%s\n", brute ? "brute force" : "k-d tree",
                median, p99,
                brute ? ("   (" + std::to_string(median / ratio_base) + "x the k-d tree median)")
                            .c_str()
                      : "");
  }
  return 0;
}
