// SPDX-License-Identifier: MIT
// Single-posture query latency on a bundle: PrepareQuery (4 labellings) + QueryPosture
// (distinct motions) ranked by descriptor (the paper) with each exact search of core/index
// (the quantised scan, the k-d tree, the float brute force), a plain quantised scan that is not
// exact (the memory-bound floor of any full scan), and re-ranked by the fine measure; the scan
// and the re-ranked query again split over two threads (IndexBuildOptions::search_threads); plus
// load, index build (start-up) and peak memory. Exits 1 if an exact search disagrees with the
// brute force (points or bitwise distances).
// Prints median and p99 over the queries of one run. Query postures are key postures of the
// bundle seen from a random azimuth with joint jitter, so they are near, not on, index points.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <cstring>
#include <random>
#include <span>
#include <vector>

#include "core/bundle/bundle.h"
#include "core/projection/projection.h"
#include "core/retrieval/partial.h"
#include "core/retrieval/retrieval.h"

namespace {

using Clock = std::chrono::steady_clock;

// This thread's CPU time: unlike the wall clock, it does not count time spent descheduled,
// which is most of a p99 on a loaded machine.
double CpuUs(clockid_t clock) {
  timespec t;
  clock_gettime(clock, &t);
  return t.tv_sec * 1e6 + t.tv_nsec / 1e3;
}
double ThreadCpuUs() { return CpuUs(CLOCK_THREAD_CPUTIME_ID); }
// Every thread's: a split query's helper included (the other threads sleep meanwhile).
double ProcessCpuUs() { return CpuUs(CLOCK_PROCESS_CPUTIME_ID); }

// Resident memory now and at its peak, MB (Linux /proc).
double ResidentMb(const char* field) {
  std::FILE* f = std::fopen("/proc/self/status", "r");
  if (!f) return -1;
  char line[256];
  double kb = -1;
  while (std::fgets(line, sizeof line, f))
    if (std::strncmp(line, field, std::strlen(field)) == 0) kb = std::atof(line + std::strlen(field));
  std::fclose(f);
  return kb / 1024;
}

// The baseline the issue measured: every point's every selected dimension as one byte (255
// levels over each dimension's range, so not exact), all four labellings in one pass, keeping
// the nearest point. What any full scan of the points costs, with no pruning.
class QuantisedBruteForce {
 public:
  void Build(const sketchmo::PostureIndex& index) {
    n_ = index.size();
    dims_ = index.dims();
    padded_ = (dims_ + 31) / 32 * 32;
    low_.assign(dims_, 0);
    scale_.assign(dims_, 1);
    for (int d = 0; d < dims_; ++d) {
      float lo = index.Point(0)[d], hi = lo;
      for (std::size_t p = 0; p < n_; ++p) {
        lo = std::min(lo, index.Point(static_cast<std::uint32_t>(p))[d]);
        hi = std::max(hi, index.Point(static_cast<std::uint32_t>(p))[d]);
      }
      low_[d] = lo;
      scale_[d] = hi > lo ? 255 / (hi - lo) : 1;
    }
    codes_.assign(n_ * padded_, 0);
    for (std::size_t p = 0; p < n_; ++p)
      Encode(index.Point(static_cast<std::uint32_t>(p)), &codes_[p * padded_]);
  }
  void Encode(const float* x, std::uint8_t* out) const {
    for (int d = 0; d < dims_; ++d)
      out[d] = static_cast<std::uint8_t>(std::clamp((x[d] - low_[d]) * scale_[d] + 0.5f, 0.0f, 255.0f));
  }
  // Nearest point to any of the four queries; the query codes live on the stack.
  std::uint32_t Nearest(const sketchmo::SketchQuery& q) const {
    alignas(32) std::uint8_t qc[4][sketchmo::kDimensionCount + 32] = {};
    for (int l = 0; l < 4; ++l) Encode(q.features[l].data(), qc[l]);
    std::uint32_t best = ~0u, best_point = 0;
    for (std::size_t p = 0; p < n_; ++p) {
      const std::uint8_t* c = &codes_[p * padded_];
      for (int l = 0; l < 4; ++l) {
        std::uint32_t sum = 0;
        for (int d = 0; d < padded_; ++d) {
          const int diff = c[d] - qc[l][d];
          sum += static_cast<std::uint32_t>(diff * diff);
        }
        if (sum < best) {
          best = sum;
          best_point = static_cast<std::uint32_t>(p);
        }
      }
    }
    return best_point;
  }

 private:
  std::size_t n_ = 0;
  int dims_ = 0, padded_ = 0;
  std::vector<float> low_, scale_;
  std::vector<std::uint8_t> codes_;
};

double Percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * (v.size() - 1) + 0.5))];
}

}  // namespace

int main(int argc, char** argv) {
  std::string path;
  int queries = 2000, top_k = 4, pool = sketchmo::QueryOptions{}.pool,
      scan_pool = sketchmo::QueryOptions{}.scan_pool,
      scan_per_motion = sketchmo::QueryOptions{}.scan_per_motion, sequences = 300;
  bool partial_bench = true;
  std::string only;
  CLI::App app{"bench_query: single-posture query latency"};
  app.add_option("bundle", path, "bundle file")->required();
  app.add_option("--queries", queries, "number of queries");
  app.add_option("--top", top_k, "candidates per query");
  app.add_option("--pool", pool, "re-ranking pool (QueryOptions::pool)");
  app.add_option("--scan-pool", scan_pool, "key postures the full-joint scan adds (scan_pool)");
  app.add_option("--scan-per-motion", scan_per_motion, "their per-motion cap (scan_per_motion)");
  app.add_option("--sequences", sequences, "4-sketch sequence queries");
  double slack = sketchmo::SequenceOptions{}.found_slack;
  app.add_option("--slack", slack, "the exact sequence search's found_slack (SequenceOptions)");
  int scan_found = sketchmo::SequenceOptions{}.scan_found;
  app.add_option("--scan-found", scan_found,
                 "the exact sequence search's scan_found (SequenceOptions)");
  float complete = sketchmo::SequenceOptions{}.complete_fine;
  app.add_option("--complete", complete, "the exact sequence search's complete_fine (SequenceOptions)");
  int cap = sketchmo::SequenceOptions{}.found_cap;
  app.add_option("--cap", cap, "the exact sequence search's found_cap (SequenceOptions)");
  app.add_option("--partial", partial_bench, "also time provisional (partial) queries (1/0)");
  bool partial_portable = false;
  app.add_flag("--partial-portable", partial_portable,
               "time the provisional queries' portable kernel (default: the best one)");
  app.add_option("--only", only,
                 "time only these single-posture searches, e.g. scan,tree "
                 "(of scan, tree, brute, uint8, reranked, scan2, reranked2)");
  CLI11_PARSE(app, argc, argv);

  enum Variant { kScan, kTree, kBrute, kQuantised, kReranked, kScan2, kReranked2, kVariants };
  const char* names[kVariants] = {"descriptor: scan (new)",  "descriptor: k-d tree",
                                  "descriptor: brute float", "brute uint8 (not exact)",
                                  "re-ranked (pool + fine)", "descriptor: scan, 2 threads",
                                  "re-ranked, 2 threads"};
  const char* keys[kVariants] = {"scan",     "tree",  "brute",    "uint8",
                                 "reranked", "scan2", "reranked2"};
  bool enabled[kVariants];
  for (int v = 0; v < kVariants; ++v)
    enabled[v] = only.empty() || ("," + only + ",").find(std::string(",") + keys[v] + ",") != std::string::npos;
  // Loaded as the kiosk loads it (LoadForSearch: no second copy of the features when the
  // stored index fits), unless the k-d tree, built from the features, is to be timed too.
  sketchmo::Bundle bundle;
  auto t0 = Clock::now();
  double cpu0 = ThreadCpuUs();
  const sketchmo::Status load =
      sketchmo::LoadBundle(path, &bundle, {.all_features = enabled[kTree]});
  if (!load.ok()) {
    std::fprintf(stderr, "%s\n", load.error.c_str());
    return 1;
  }
  const double load_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  const double load_cpu_ms = (ThreadCpuUs() - cpu0) / 1000;
  const double loaded_mb = ResidentMb("VmRSS:");
  // The kiosk's engine (the scan only), then one that also builds the k-d tree to compare,
  // and one whose scans take a helper thread.
  sketchmo::Engine engine, tree_engine, split_engine;
  t0 = Clock::now();
  cpu0 = ThreadCpuUs();
  if (const sketchmo::Status s = engine.Init(&bundle); !s.ok()) {
    std::fprintf(stderr, "%s\n", s.error.c_str());
    return 1;
  }
  const double init_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  const double init_cpu_ms = (ThreadCpuUs() - cpu0) / 1000;
  const double engine_mb = ResidentMb("VmRSS:") - loaded_mb;
  t0 = Clock::now();
  if (enabled[kTree]) {
    if (const sketchmo::Status s = tree_engine.Init(&bundle, {.tree = true}); !s.ok()) {
      std::fprintf(stderr, "%s\n", s.error.c_str());
      return 1;
    }
  }
  const double tree_init_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  if (enabled[kScan2] || enabled[kReranked2]) {
    if (const sketchmo::Status s = split_engine.Init(&bundle, {.search_threads = 2}); !s.ok()) {
      std::fprintf(stderr, "%s\n", s.error.c_str());
      return 1;
    }
  }
  t0 = Clock::now();
  QuantisedBruteForce quantised;
  if (enabled[kQuantised]) quantised.Build(engine.index());
  const double quantised_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();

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
  std::printf(
      "load %.1f ms wall, %.1f ms CPU (resident %.0f MB, %s); Engine::Init with the scan "
      "%.1f ms wall, %.1f ms CPU (+%.0f MB, index %s), with the k-d tree too %.1f ms; "
      "quantised brute force codes %.1f ms; scan kernel %s\n",
      load_ms, load_cpu_ms, loaded_mb,
      bundle.all_features ? "every point's features" : "spot-check features only", init_ms, init_cpu_ms, engine_mb,
      engine.index_origin().c_str(), tree_init_ms, quantised_ms, engine.index().scan_kernel());
  // The target (issue 13): open to first query ready, i.e. load + Init (the kiosk makes its
  // scratch later; the first query is timed below with the others).
  std::printf("open to first query ready: %.1f ms wall, %.1f ms CPU\n", load_ms + init_ms,
              load_cpu_ms + init_cpu_ms);
  // The pipelines take turns on each query, so that all see the same machine noise; each
  // timing includes PrepareQuery (the four labellings' descriptors), as a kiosk query does.
  // The descriptor rows are the paper's ranking (distinct motions) by each search; "re-ranked"
  // is the kiosk's default (pool + fine measure, with the scan).
  std::vector<std::vector<sketchmo::Candidate>> outs(
      kVariants, std::vector<sketchmo::Candidate>(static_cast<std::size_t>(top_k)));
  std::vector<double> prepare_us, us[kVariants], cpu_us[kVariants], all_cpu_us[kVariants];
  int disagree = 0;
  std::uint32_t sink_point = 0;  // keeps the quantised scan's answer alive
  sketchmo::SketchQuery q;
  for (int i = 0; i < queries; ++i) {
    for (int v = 0; v < kVariants; ++v) {
      if (!enabled[v]) continue;
      sketchmo::QueryOptions o;
      o.top_k = top_k;
      o.pool = pool;
      o.scan_pool = scan_pool;
      o.scan_per_motion = scan_per_motion;
      o.brute_force = v == kBrute;
      o.index = v == kTree ? sketchmo::IndexMethod::kTree : sketchmo::IndexMethod::kScan;
      o.method = v == kReranked || v == kReranked2
                     ? sketchmo::QueryOptions::RankMethod::kReranked
                     : sketchmo::QueryOptions::RankMethod::kDescriptor;
      const sketchmo::Engine& e = v == kTree                       ? tree_engine
                                  : v == kScan2 || v == kReranked2 ? split_engine
                                                                   : engine;
      const double all_cpu = ProcessCpuUs();
      const double cpu = ThreadCpuUs();
      const auto t = Clock::now();
      e.PrepareQuery(postures[i], &q);
      const auto t_prepared = Clock::now();
      if (v == kQuantised) {
        sink_point += quantised.Nearest(q);
      } else {
        e.QueryPosture(q, o, outs[v]);
      }
      const auto t_done = Clock::now();
      cpu_us[v].push_back(ThreadCpuUs() - cpu);
      all_cpu_us[v].push_back(ProcessCpuUs() - all_cpu);
      us[v].push_back(std::chrono::duration<double, std::micro>(t_done - t).count());
      if (prepare_us.size() == static_cast<std::size_t>(i))
        prepare_us.push_back(std::chrono::duration<double, std::micro>(t_prepared - t).count());
    }
    // Exact means the same points at bitwise equal distances.
    for (int c = 0; c < top_k && enabled[kBrute]; ++c) {
      for (int v : {kScan, kTree, kScan2})
        disagree += enabled[v] && (outs[v][c].point != outs[kBrute][c].point ||
                                   outs[v][c].distance != outs[kBrute][c].distance ||
                                   outs[v][c].labelling != outs[kBrute][c].labelling);
    }
    // The split re-ranked query against the one-thread one (itself exact: rerank_test).
    for (int c = 0; c < top_k && enabled[kReranked] && enabled[kReranked2]; ++c)
      disagree += outs[kReranked2][c].point != outs[kReranked][c].point ||
                  outs[kReranked2][c].fine != outs[kReranked][c].fine ||
                  outs[kReranked2][c].labelling != outs[kReranked][c].labelling;
  }
  if (sink_point == 0xffffffffu) std::printf(" ");
  std::printf("PrepareQuery median %8.1f us (included below)\n", Percentile(prepare_us, 0.5));
  for (int v = 0; v < kVariants; ++v) {
    if (!enabled[v]) continue;
    std::printf("%-28s median %8.1f us   p99 %8.1f us   (CPU time: median %8.1f, p99 %8.1f)",
                names[v], Percentile(us[v], 0.5), Percentile(us[v], 0.99),
                Percentile(cpu_us[v], 0.5), Percentile(cpu_us[v], 0.99));
    // The caller's thread above; both threads' here.
    if (v == kScan2 || v == kReranked2)
      std::printf(" (both threads: median %8.1f, p99 %8.1f)", Percentile(all_cpu_us[v], 0.5),
                  Percentile(all_cpu_us[v], 0.99));
    std::printf("\n");
  }
  if (only.empty())
    std::printf("medians over the scan's: k-d tree %.2fx, brute float %.2fx, brute uint8 %.2fx\n",
                Percentile(us[kTree], 0.5) / Percentile(us[kScan], 0.5),
                Percentile(us[kBrute], 0.5) / Percentile(us[kScan], 0.5),
                Percentile(us[kQuantised], 0.5) / Percentile(us[kScan], 0.5));
  std::printf(
      "candidates where the scan (one or two threads) or the tree differ from brute force "
      "(point, labelling or bitwise distance), or the split re-ranked query from the "
      "one-thread one: %d of %d\n",
      disagree, 4 * queries * top_k);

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
      if (v == 1) so.found_slack = slack;
      if (v == 1) so.found_cap = cap;
      if (v == 1) so.complete_fine = complete;
      if (v == 1) so.scan_found = scan_found;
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
  if (!partial_bench) {
    std::printf("peak resident memory %.0f MB\n", ResidentMb("VmHWM:"));
    return disagree == 0 ? 0 : 1;
  }
  sketchmo::PartialMatcher partial;
  t0 = Clock::now();
  using PartialKernel = sketchmo::PartialMatcher::Kernel;
  if (const sketchmo::Status s = partial.Init(
          &bundle, partial_portable ? PartialKernel::kPortable : PartialKernel::kBest);
      !s.ok()) {
    std::fprintf(stderr, "%s\n", s.error.c_str());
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
  std::vector<double> partial_us, partial_cpu_us, pool_scan_cpu_us;
  std::array<sketchmo::Candidate, 4> provisional{};
  // The re-ranking pool's second search alone (QueryOptions::scan_pool): every joint known.
  std::array<sketchmo::Candidate, sketchmo::kMaxPool> scanned{};
  const int scan_count = std::clamp(scan_pool, 1, sketchmo::kMaxPool);
  for (int i = 0; i < queries; ++i) {
    double cpu = ThreadCpuUs();
    const auto t = Clock::now();
    partial.Query(postures[i], masks[i % 2], provisional);
    partial_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t).count());
    partial_cpu_us.push_back(ThreadCpuUs() - cpu);
    cpu = ThreadCpuUs();
    partial.QueryKeyposes(postures[i], (1u << sketchmo::kJointCount) - 1, scan_per_motion,
                          std::span(scanned.data(), static_cast<std::size_t>(scan_count)));
    pool_scan_cpu_us.push_back(ThreadCpuUs() - cpu);
  }
  std::printf("provisional (partial figure) init %.1f ms, %s kernel\n", partial_init_ms,
              partial.kernel());
  std::printf("%-26s median %8.1f us   p99 %8.1f us   (CPU time: median %8.1f, p99 %8.1f)\n",
              "provisional (partial)", Percentile(partial_us, 0.5), Percentile(partial_us, 0.99),
              Percentile(partial_cpu_us, 0.5), Percentile(partial_cpu_us, 0.99));
  std::printf("pool scan, %d key postures    CPU time: median %8.1f, p99 %8.1f us\n", scan_count,
              Percentile(pool_scan_cpu_us, 0.5), Percentile(pool_scan_cpu_us, 0.99));
  std::printf("peak resident memory %.0f MB\n", ResidentMb("VmHWM:"));
  return disagree == 0 ? 0 : 1;
}
