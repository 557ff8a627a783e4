// SPDX-License-Identifier: MIT
// Single-posture query latency on a bundle: PrepareQuery (4 labellings) + QueryPosture (k-d
// tree, distinct motions), against brute force, plus the k-d tree build time at load.
// Prints median and p99 over the queries of one run. Query postures are key postures of the
// bundle seen from a random azimuth with joint jitter, so they are near, not on, index points.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <random>
#include <vector>

#include "core/bundle/bundle.h"
#include "core/projection/projection.h"
#include "core/retrieval/retrieval.h"

namespace {

using Clock = std::chrono::steady_clock;

// This thread's CPU time: unlike the wall clock, it does not count time spent descheduled,
// which is most of a p99 on a loaded machine.
double ThreadCpuUs() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e6 + t.tv_nsec / 1e3;
}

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
  const sketchmo::Status load = sketchmo::LoadBundle(path, &bundle);
  if (!load.ok()) {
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
  // Tree and brute force take turns on each query, so that both see the same machine noise;
  // each timing includes PrepareQuery (the four labellings' descriptors), as a kiosk query does.
  std::vector<sketchmo::Candidate> tree_out(static_cast<std::size_t>(top_k)),
      brute_out(static_cast<std::size_t>(top_k));
  std::vector<double> prepare_us, tree_us, brute_us, tree_cpu_us, brute_cpu_us;
  int disagree = 0;
  sketchmo::SketchQuery q;
  for (int i = 0; i < queries; ++i) {
    for (bool brute : {false, true}) {
      sketchmo::QueryOptions o;
      o.top_k = top_k;
      o.brute_force = brute;
      const double cpu = ThreadCpuUs();
      const auto t = Clock::now();
      engine.PrepareQuery(postures[i], &q);
      const auto t_prepared = Clock::now();
      engine.QueryPosture(q, o, brute ? brute_out : tree_out);
      const auto t_done = Clock::now();
      (brute ? brute_cpu_us : tree_cpu_us).push_back(ThreadCpuUs() - cpu);
      (brute ? brute_us : tree_us)
          .push_back(std::chrono::duration<double, std::micro>(t_done - t).count());
      if (!brute)
        prepare_us.push_back(std::chrono::duration<double, std::micro>(t_prepared - t).count());
    }
    for (int c = 0; c < top_k; ++c)
      disagree += std::abs(tree_out[c].distance - brute_out[c].distance) > 1e-4f;
  }
  const double tree_median = Percentile(tree_us, 0.5), brute_median = Percentile(brute_us, 0.5);
  std::printf("PrepareQuery median %8.1f us (included below)\n", Percentile(prepare_us, 0.5));
  std::printf("k-d tree     median %8.1f us   p99 %8.1f us   (CPU time: median %8.1f, p99 %8.1f)\n",
              tree_median, Percentile(tree_us, 0.99), Percentile(tree_cpu_us, 0.5),
              Percentile(tree_cpu_us, 0.99));
  std::printf("brute force  median %8.1f us   p99 %8.1f us   (CPU time: median %8.1f, p99 %8.1f)\n",
              brute_median, Percentile(brute_us, 0.99), Percentile(brute_cpu_us, 0.5),
              Percentile(brute_cpu_us, 0.99));
  std::printf("brute force / k-d tree, medians: %.2fx\n", brute_median / tree_median);
  std::printf("candidates where tree and brute force distances differ: %d of %d\n", disagree,
              queries * top_k);
  return disagree == 0 ? 0 : 1;
}
