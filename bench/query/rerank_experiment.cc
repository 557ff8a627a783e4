// SPDX-License-Identifier: MIT
// The measurements behind core/retrieval/RETRIEVAL.md: simulated sketches (tools/eval's
// simulator, azimuth uniform on the circle, elevation uniform in [-15, 25] deg as the
// independent evaluation draws them) of random playback frames, ranked by each variant of the
// query, scored with sketchmo-eval's PoseError (body heights). Prints top-1 / top-4 at 0.10 and
// 0.08, and the mean CPU time per query.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <ctime>
#include <string>
#include <vector>

#include "core/bundle/bundle.h"
#include "core/retrieval/retrieval.h"
#include "core/sketch/sketch.h"
#include "tools/eval/evaluation.h"
#include "tools/eval/simulator.h"

namespace {

using namespace sketchmo;

double CpuUs() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e6 + t.tv_nsec / 1e3;
}

struct Variant {
  std::string name;
  QueryOptions options;
};

}  // namespace

int main(int argc, char** argv) {
  std::string path;
  int queries = 1000;
  double el_min = -15, el_max = 25;
  CLI::App app{"rerank_experiment: accuracy of the re-ranking variants"};
  app.add_option("bundle", path, "bundle file")->required();
  app.add_option("--queries", queries, "simulated single-posture queries");
  app.add_option("--el-min", el_min, "least elevation, degrees");
  app.add_option("--el-max", el_max, "largest elevation, degrees");
  CLI11_PARSE(app, argc, argv);
  Bundle bundle;
  const Status load = LoadBundle(path, &bundle);
  if (!load.ok()) {
    std::fprintf(stderr, "%s\n", load.error.c_str());
    return 1;
  }
  Engine engine;
  std::string error;
  if (!engine.Init(&bundle, &error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 1;
  }
  std::vector<Variant> variants;
  {
    QueryOptions o;
    o.method = QueryOptions::RankMethod::kDescriptor;
    variants.push_back({"descriptor (paper)", o});
    for (int pool : {16, 32, 64, 128, 256}) {
      o = QueryOptions{};
      o.pool = pool;
      variants.push_back({"reranked pool " + std::to_string(pool) + "/keypose", o});
    }
    o = QueryOptions{};
    o.pool_per_keypose = false;
    variants.push_back({"reranked pool 64/point", o});
  }
  const double pi = 3.14159265358979323846;
  eval::Rng rng(7);
  const eval::SimulatorParams sim;
  std::vector<int> top1(variants.size()), top4(variants.size()), top1s(variants.size()),
      top4s(variants.size());
  std::vector<double> cpu(variants.size());
  int labelled = 0;
  std::vector<Candidate> c(4);
  for (int i = 0; i < queries; ++i) {
    const BundleMotion& m =
        bundle
            .motions[static_cast<std::size_t>(rng.Below(static_cast<int>(bundle.motions.size())))];
    const Pose3D pose = bundle.PlaybackFrame(m, rng.Below(m.playback_frames));
    const double az = rng.Uniform(0, 2 * pi), el = rng.Uniform(el_min, el_max) * pi / 180;
    const eval::SimulatedSketch s = eval::SimulateSketch(pose, az, el, sim, rng);
    std::vector<StrokeView> views;
    for (const auto& st : s.strokes) views.push_back({st.data(), static_cast<int>(st.size())});
    LabelledSketch ls;
    if (LabelSketch(views, SketchParams{}, &ls) != SketchStatus::kOk) continue;
    ++labelled;
    SketchQuery q;
    if (engine.PrepareQuery(ls.joints, &q) != QueryStatus::kOk) continue;
    for (std::size_t v = 0; v < variants.size(); ++v) {
      const double t = CpuUs();
      const int found = engine.QueryPosture(q, variants[v].options, c);
      cpu[v] += CpuUs() - t;
      bool ok1 = false, ok4 = false, ok1s = false, ok4s = false;
      for (int k = 0; k < found; ++k) {
        const double e = eval::PoseError(pose, bundle.KeyposePose(c[k].keypose), true);
        ok4 |= e <= 0.10;
        ok4s |= e <= 0.08;
        if (k == 0) ok1 = e <= 0.10, ok1s = e <= 0.08;
      }
      top1[v] += ok1;
      top4[v] += ok4;
      top1s[v] += ok1s;
      top4s[v] += ok4s;
    }
  }
  std::printf("%d queries (%d labelled), elevation [%g, %g] deg; rates over all queries\n", queries,
              labelled, el_min, el_max);
  std::printf("%-28s %7s %7s %7s %7s %9s\n", "variant", "top1", "top4", "top1@.08", "top4@.08",
              "cpu us");
  for (std::size_t v = 0; v < variants.size(); ++v)
    std::printf("%-28s %6.1f%% %6.1f%% %6.1f%% %6.1f%% %9.1f\n", variants[v].name.c_str(),
                100.0 * top1[v] / queries, 100.0 * top4[v] / queries, 100.0 * top1s[v] / queries,
                100.0 * top4s[v] / queries, cpu[v] / queries);
  return 0;
}
