// SPDX-License-Identifier: MIT
// The measurements behind RETRIEVAL.md's "The pool's second search": sketchmo-eval's single
// queries (the same seed gives the same queries as its default row), ranked by each pool
// variant given, scored as sketchmo-eval scores them (PoseError, any labelling; top-4 with
// distinct motions). A variant is "pool/scan/cap": QueryOptions::pool, scan_pool and
// scan_per_motion. Prints top-1, top-4, top-4 at the strict threshold and the CPU time per
// query (median and p99, every variant in turn on each query).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "bench/query/thread_cpu.h"
#include "core/bundle/bundle.h"
#include "core/retrieval/retrieval.h"
#include "tools/eval/evaluation.h"
#include "tools/eval/simulator.h"

namespace {

using namespace sketchmo;
using bench::ThreadCpuUs;

// One pool variant and its counts over the queries.
struct PoolVariant {
  std::string spec;
  QueryOptions options;
  int top1 = 0, top4 = 0, tight4 = 0, tight1 = 0;
  std::vector<double> cpu;
};

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

}  // namespace

int main(int argc, char** argv) {
  std::string path;
  eval::EvalOptions eo;
  eo.seed = 7;
  eo.sequences = 0;
  eo.rarity_draws = 0;
  std::vector<std::string> specs{"64/0/0"};
  CLI::App app{"pool_experiment: single-posture accuracy of pool variants"};
  app.add_option("bundle", path, "bundle file")->required();
  app.add_option("--seed", eo.seed, "sketchmo-eval's seed (never 1, the reported one)");
  app.add_option("--queries", eo.queries, "single-posture queries");
  app.add_option("--variant", specs, "pool/scan_pool/scan_per_motion, repeatable");
  CLI11_PARSE(app, argc, argv);
  eo.sim.habits = eval::HabitsOf(eval::HabitRow::kPaper);
  Bundle bundle;
  if (const Status s = LoadBundle(path, &bundle); !s.ok()) {
    std::fprintf(stderr, "%s\n", s.error.c_str());
    return 1;
  }
  Engine engine;
  if (const Status s = engine.Init(&bundle); !s.ok()) {
    std::fprintf(stderr, "%s\n", s.error.c_str());
    return 1;
  }
  std::vector<PoolVariant> variants;
  for (const std::string& spec : specs) {
    PoolVariant v;
    v.spec = spec;
    if (std::sscanf(spec.c_str(), "%d/%d/%d", &v.options.pool, &v.options.scan_pool,
                    &v.options.scan_per_motion) != 3) {
      std::fprintf(stderr, "variant %s: not pool/scan/cap\n", spec.c_str());
      return 2;
    }
    variants.push_back(v);
  }
  const std::vector<eval::SingleQuery> queries = eval::MakeSingleQueries(bundle, eo);
  std::vector<Candidate> c(4);
  for (const eval::SingleQuery& q : queries) {
    SketchQuery sq;
    if (!q.labelled || engine.PrepareQuery(q.joints, &sq) != QueryStatus::kOk) continue;
    for (PoolVariant& v : variants) {
      const double t = ThreadCpuUs();
      const int found = engine.QueryPosture(sq, v.options, c);
      v.cpu.push_back(ThreadCpuUs() - t);
      bool ok1 = false, ok4 = false, t1 = false, t4 = false;
      for (int k = 0; k < found; ++k) {
        const double e = eval::PoseError(q.pose, bundle.KeyposePose(c[k].keypose), true);
        ok4 |= e <= eo.accept_error;
        t4 |= e <= eo.strict_accept_error;
        if (k == 0) ok1 = e <= eo.accept_error, t1 = e <= eo.strict_accept_error;
      }
      v.top1 += ok1, v.top4 += ok4, v.tight1 += t1, v.tight4 += t4;
    }
  }
  const double n = static_cast<double>(queries.size());
  std::printf("seed %llu, %zu queries; rates over all queries\n",
              static_cast<unsigned long long>(eo.seed), queries.size());
  std::printf("%-14s %6s %6s %8s %8s %9s %9s\n", "pool/scan/cap", "top1", "top4", "top1@.08",
              "top4@.08", "cpu med", "cpu p99");
  for (const PoolVariant& v : variants)
    std::printf("%-14s %6.1f %6.1f %8.1f %8.1f %9.0f %9.0f\n", v.spec.c_str(), 100 * v.top1 / n,
                100 * v.top4 / n, 100 * v.tight1 / n, 100 * v.tight4 / n, Quantile(v.cpu, 0.5),
                Quantile(v.cpu, 0.99));
  return 0;
}
