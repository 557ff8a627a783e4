// SPDX-License-Identifier: MIT
// Single-posture query latency on a bundle: PrepareQuery (4 labellings) + QueryPosture (k-d
// tree, distinct motions) ranked by descriptor (the paper) and re-ranked by the fine measure,
// against brute force, plus the k-d tree build time at load.
// Prints median and p99 over the queries of one run. Query postures are key postures of the
// bundle seen from a random azimuth with joint jitter, so they are near, not on, index points.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <random>
#include <vector>

#include "core/bundle/bundle.h"
#include "core/projection/projection.h"
#include "core/retrieval/partial.h"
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
  int queries = 2000, top_k = 4, pool = sketchmo::QueryOptions{}.pool,
      sequences = 300;
  CLI::App app{"bench_query: single-posture query latency"};
  app.add_option("bundle", path, "bundle file")->required();
  app.add_option("--queries", queries, "number of queries");
  app.add_option("--top", top_k, "candidates per query");
  app.add_option("--pool", pool, "re-ranking pool (QueryOptions::pool)");
  app.add_option("--sequences", sequences, "4-sketch sequence queries");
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
  // The three pipelines take turns on each query, so that all see the same machine noise;
  // each timing includes PrepareQuery (the four labellings' descriptors), as a kiosk query
  // does. "descriptor" is the paper's ranking (the old default), "re-ranked" the pool + fine
  // measure (the new default), "brute force" the paper's ranking by scanning every point.
  enum Variant { kTree, kReranked, kBrute, kVariants };
  const char* names[kVariants] = {"descriptor (k-d tree)", "re-ranked (pool + fine)",
                                  "brute force (descriptor)"};
  std::vector<std::vector<sketchmo::Candidate>> outs(
      kVariants, std::vector<sketchmo::Candidate>(static_cast<std::size_t>(top_k)));
  std::vector<double> prepare_us, us[kVariants], cpu_us[kVariants];
  int disagree = 0;
  sketchmo::SketchQuery q;
  for (int i = 0; i < queries; ++i) {
    for (int v = 0; v < kVariants; ++v) {
      sketchmo::QueryOptions o;
      o.top_k = top_k;
      o.pool = pool;
      o.brute_force = v == kBrute;
      o.method = v == kReranked ? sketchmo::QueryOptions::RankMethod::kReranked
                                : sketchmo::QueryOptions::RankMethod::kDescriptor;
      const double cpu = ThreadCpuUs();
      const auto t = Clock::now();
      engine.PrepareQuery(postures[i], &q);
      const auto t_prepared = Clock::now();
      engine.QueryPosture(q, o, outs[v]);
      const auto t_done = Clock::now();
      cpu_us[v].push_back(ThreadCpuUs() - cpu);
      us[v].push_back(std::chrono::duration<double, std::micro>(t_done - t).count());
      if (v == kTree)
        prepare_us.push_back(std::chrono::duration<double, std::micro>(t_prepared - t).count());
    }
    for (int c = 0; c < top_k; ++c)
      disagree += std::abs(outs[kTree][c].distance - outs[kBrute][c].distance) > 1e-4f;
  }
  std::printf("PrepareQuery median %8.1f us (included below)\n", Percentile(prepare_us, 0.5));
  for (int v = 0; v < kVariants; ++v)
    std::printf("%-26s median %8.1f us   p99 %8.1f us   (CPU time: median %8.1f, p99 %8.1f)\n",
                names[v], Percentile(us[v], 0.5), Percentile(us[v], 0.99),
                Percentile(cpu_us[v], 0.5), Percentile(cpu_us[v], 0.99));
  std::printf("brute force / k-d tree, medians: %.2fx; re-ranked / descriptor: %.2fx (pool %d)\n",
              Percentile(us[kBrute], 0.5) / Percentile(us[kTree], 0.5),
              Percentile(us[kReranked], 0.5) / Percentile(us[kTree], 0.5), pool);
  std::printf("candidates where tree and brute force distances differ: %d of %d\n", disagree,
              queries * top_k);

  // Sequences of 4 sketches: 4 key postures of one motion in time order (at least a key
  // posture apart), one random azimuth with joint jitter; PrepareQuery x 4 + QuerySequence,
  // the paper's method (kDescriptor) and the exact, re-ranked one taking turns.
  std::vector<std::array<sketchmo::Posture2D, 4>> seqs;
  std::uniform_int_distribution<int> motion(0, static_cast<int>(bundle.motions.size()) - 1);
  while (static_cast<int>(seqs.size()) < sequences) {
    const sketchmo::BundleMotion& m = bundle.motions[static_cast<std::size_t>(motion(rng))];
    if (m.keypose_count < 8) continue;
    std::uniform_int_distribution<int> at(0, m.keypose_count - 1);
    std::array<int, 4> k;
    for (int& x : k) x = at(rng);
    std::sort(k.begin(), k.end());
    if (k[1] == k[0] || k[2] == k[1] || k[3] == k[2]) continue;
    const double az = azimuth(rng);
    std::array<sketchmo::Posture2D, 4> s4;
    for (int i = 0; i < 4; ++i) {
      s4[i] = sketchmo::ProjectPose(bundle.KeyposePose(m.first_keypose + k[i]), az);
      for (auto& q : s4[i]) q = {q.x + jitter(rng), q.y + jitter(rng)};
    }
    seqs.push_back(s4);
  }
  sketchmo::QueryScratch scratch = engine.MakeScratch();
  std::vector<double> seq_us[2], seq_cpu_us[2];
  std::array<sketchmo::SketchQuery, 4> sq;
  std::array<sketchmo::SequenceMatch, 4> matches;
  for (const auto& s4 : seqs) {
    for (int v = 0; v < 2; ++v) {
      sketchmo::SequenceOptions so;
      so.method = v == 0 ? sketchmo::QueryOptions::RankMethod::kDescriptor
                         : sketchmo::QueryOptions::RankMethod::kReranked;
      sketchmo::QueryStatus status;
      const double cpu = ThreadCpuUs();
      const auto t = Clock::now();
      for (int i = 0; i < 4; ++i) engine.PrepareQuery(s4[i], &sq[i]);
      engine.QuerySequence(sq, {}, so, scratch, matches, &status);
      seq_cpu_us[v].push_back(ThreadCpuUs() - cpu);
      seq_us[v].push_back(
          std::chrono::duration<double, std::micro>(Clock::now() - t).count());
    }
  }
  const char* seq_names[2] = {"sequence x4 descriptor", "sequence x4 exact+fine"};
  for (int v = 0; v < 2 && sequences > 0; ++v)
    std::printf("%-26s median %8.1f us   p99 %8.1f us   (CPU time: median %8.1f, p99 %8.1f)\n",
                seq_names[v], Percentile(seq_us[v], 0.5), Percentile(seq_us[v], 0.99),
                Percentile(seq_cpu_us[v], 0.5), Percentile(seq_cpu_us[v], 0.99));

  // Provisional candidates while drawing (PartialMatcher, issue 11): the body and two limbs,
  // then the body and three, as the kiosk queries after each stroke. Target p99 <= 5 ms.
  sketchmo::PartialMatcher partial;
  t0 = Clock::now();
  if (!partial.Init(&bundle, &error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 1;
  }
  const double partial_init_ms =
      std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  using sketchmo::kHead, sketchmo::kNeck, sketchmo::kSpine, sketchmo::kPelvis;
  const std::uint16_t body = 1u << kPelvis | 1u << kSpine | 1u << kNeck | 1u << kHead;
  const std::uint16_t masks[2] = {
      static_cast<std::uint16_t>(body | 1u << sketchmo::kLElbow | 1u << sketchmo::kLHand |
                                 1u << sketchmo::kRElbow | 1u << sketchmo::kRHand),
      static_cast<std::uint16_t>(body | 1u << sketchmo::kLElbow | 1u << sketchmo::kLHand |
                                 1u << sketchmo::kRElbow | 1u << sketchmo::kRHand |
                                 1u << sketchmo::kLKnee | 1u << sketchmo::kLFoot)};
  std::vector<double> partial_us, partial_cpu_us;
  std::array<sketchmo::Candidate, 4> provisional{};
  for (int i = 0; i < queries; ++i) {
    const double cpu = ThreadCpuUs();
    const auto t = Clock::now();
    partial.Query(postures[i], masks[i % 2], provisional);
    partial_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t).count());
    partial_cpu_us.push_back(ThreadCpuUs() - cpu);
  }
  std::printf("provisional (partial figure) init %.1f ms\n", partial_init_ms);
  std::printf("%-26s median %8.1f us   p99 %8.1f us   (CPU time: median %8.1f, p99 %8.1f)\n",
              "provisional (partial)", Percentile(partial_us, 0.5), Percentile(partial_us, 0.99),
              Percentile(partial_cpu_us, 0.5), Percentile(partial_cpu_us, 0.99));
  return disagree == 0 ? 0 : 1;
}
