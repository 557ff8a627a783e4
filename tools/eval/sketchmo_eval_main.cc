// SPDX-License-Identifier: MIT
// sketchmo-eval: the evaluation of EVAL.md beside this file. Builds (or takes) a bundle,
// simulates sketches of its frames, runs them through the kiosk's path and the baselines, and
// writes results.csv, two SVG plots and report.md.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <numeric>
#include <sstream>

#include "core/bundle/bundle.h"
#include "core/sketch/sketch.h"
#include "tools/builder/build_bundle.h"
#include "tools/eval/evaluation.h"
#include "tools/eval/report.h"

namespace fs = std::filesystem;
using namespace sketchmo;
using namespace sketchmo::eval;

namespace {

struct Context {
  std::string corpus, scratch;
  int threads = 2;
};

// Builds a bundle from the corpus with `o` (inputs and output filled here) and loads it.
bool BuildAndLoad(const Context& cx, builder::BuildOptions o, const std::string& tag, Bundle* out,
                  double* seconds, std::string* error) {
  o.inputs = {cx.corpus};
  o.out = (fs::path(cx.scratch) / (tag + ".sketchmo")).string();
  o.threads = cx.threads;
  o.progress = false;
  builder::BuildReport report;
  if (!builder::BuildBundle(o, &report, error)) return false;
  if (seconds) *seconds = report.seconds_total;
  const Status r = LoadBundle(o.out, out);
  fs::remove(o.out);
  if (!r.ok()) *error = r.error;
  return r.ok();
}

std::vector<int> Prefix(const std::vector<int>& ranked, int k) {
  std::vector<int> d(ranked.begin(), ranked.begin() + std::min<std::size_t>(ranked.size(), k));
  std::sort(d.begin(), d.end());
  return d;
}

void Log(const MethodResult& r, const std::vector<SingleQuery>& singles,
         const std::vector<SequenceQuery>& seqs) {
  const Tally t = TallyOf(singles, seqs, r);
  std::fprintf(stderr, "%-24s dims %3d  top-1 %5s  top-4 %5s  seq top-4 %5s  (%.1f s)\n",
               r.name.c_str(), r.dims, Percent(t.top1, t.n).c_str(), Percent(t.top4, t.n).c_str(),
               Percent(t.seq4, t.seq_n).c_str(), r.seconds);
}

}  // namespace

int main(int argc, char** argv) {
  Context cx;
  std::string bundle_path, out_dir;
  EvalOptions eo;
  std::string sweep_list = "10,20,30,40,60,81,120,200,300,500,783";
  bool baselines = true, tune = false;
  int random_draws = 3;
  CLI::App app{"sketchmo-eval: simulated-sketch evaluation of sketchmo (tools/eval/EVAL.md)"};
  app.add_option("--bundle", bundle_path, "evaluate this bundle (no build)");
  app.add_option("--corpus", cx.corpus, "build the default bundle from this motion folder");
  app.add_option("--out", out_dir, "folder for results.csv, *.svg and report.md")->required();
  app.add_option("--seed", eo.seed, "seed of the queries and the simulator");
  app.add_option("--queries", eo.queries, "single-posture queries")->check(CLI::Range(1, 1000000));
  app.add_option("--sequences", eo.sequences, "sequence queries")->check(CLI::Range(0, 1000000));
  app.add_option("--accept", eo.accept_error, "acceptable mean joint error, body heights");
  app.add_option("--sweep", sweep_list, "comma-separated dims of the LS sweep (needs --corpus)");
  app.add_option("--random-draws", random_draws, "random 81-dim subsets")->check(CLI::Range(0, 20));
  app.add_flag("!--no-baselines", baselines, "only the default method");
  app.add_flag("--tune", tune, "rebuild with each build option changed (needs --corpus)");
  app.add_flag("--brute-force", eo.brute_force, "scan every point instead of the k-d tree");
  app.add_option("-j,--threads", cx.threads, "builder threads")->check(CLI::Range(1, 64));
  bool ablation = false;
  int fisher_samples = 2000;
  app.add_option("--fisher-samples", fisher_samples,
                 "key postures sketched for the experimental sketch-fisher-81 (0: off)");
  app.add_flag("--ablation", ablation, "rerun the default method with each distortion off");
  SimulatorParams& sp = eo.sim;
  app.add_option("--sim-elevation", sp.elevation_max_deg, "largest elevation, degrees");
  app.add_option("--sim-bone-scale", sp.bone_scale, "bone length factor spread");
  app.add_option("--sim-rotation", sp.rotation_deg, "figure rotation s.d., degrees");
  app.add_option("--sim-jitter", sp.joint_jitter, "joint jitter s.d., body heights");
  app.add_option("--sim-lr-confusion", sp.lr_confusion, "chance of a mirrored limb pair");
  app.add_option("--sim-rounding", sp.corner_rounding, "corner rounding fraction");
  app.add_option("--sim-overshoot", sp.overshoot, "stroke end overshoot fraction");
  app.add_option("--sim-gap", sp.attach_gap, "limb root offset, body heights");
  app.add_option("--sim-tremor", sp.tremor_px, "hand tremor s.d., pixels");
  CLI11_PARSE(app, argc, argv);
  if (bundle_path.empty() == cx.corpus.empty()) {
    std::fprintf(stderr, "sketchmo-eval: give exactly one of --bundle and --corpus\n");
    return 2;
  }
  if (!cx.corpus.empty() && !fs::is_directory(cx.corpus)) {
    std::fprintf(stderr, "sketchmo-eval: %s: not a folder\n", cx.corpus.c_str());
    return 2;
  }
  cx.scratch = (fs::temp_directory_path() / ("sketchmo-eval-" + std::to_string(getpid()))).string();
  fs::create_directories(cx.scratch);
  std::string error;
  auto fail = [&](const std::string& what) {
    std::fprintf(stderr, "sketchmo-eval: %s\n", what.c_str());
    fs::remove_all(cx.scratch);
    return 1;
  };

  Bundle bundle;
  std::string note;
  if (!bundle_path.empty()) {
    const Status r = LoadBundle(bundle_path, &bundle);
    if (!r.ok()) return fail(r.error);
    note = bundle_path;
  } else if (!BuildAndLoad(cx, builder::BuildOptions{}, "default", &bundle, nullptr, &error)) {
    return fail(error);
  } else {
    note = cx.corpus + " built with sketchmo-build's defaults";
  }
  {
    std::ostringstream s;
    const std::string* hash = bundle.Meta("content_hash");
    s << note << " (" << bundle.motions.size() << " motions, " << bundle.keyposes.size()
      << " key postures, " << bundle.point_count() << " index points, " << bundle.dims
      << " dims, selection " << bundle.selection << ", n_d/n_a/n_s " << bundle.params.distance_bins
      << '/' << bundle.params.angle_bins << '/' << bundle.params.direction_sectors
      << ", content hash " << (hash ? *hash : "?") << ")";
    note = s.str();
  }

  ReportInput in;
  in.options = eo;
  in.bundle_note = note;
  for (const BundleMotion& m : bundle.motions) in.categories.push_back(m.categories);
  {
    std::ostringstream cmd;
    cmd << "build/release/tools/eval/sketchmo-eval";
    for (int i = 1; i < argc; ++i) cmd << ' ' << argv[i];
    in.command = cmd.str();
  }
  in.singles = MakeSingleQueries(bundle, eo);
  in.sequences = MakeSequenceQueries(bundle, eo);
  in.oracle = OracleShare(bundle, in.singles, eo.accept_error);
  std::fprintf(stderr, "%zu queries, %zu sequences, acceptable key posture exists for %.1f%%\n",
               in.singles.size(), in.sequences.size(), 100 * in.oracle);

  auto run = [&](Method* m) {
    MethodResult r = RunMethod(*m, in.singles, in.sequences, eo);
    Log(r, in.singles, in.sequences);
    return r;
  };
  std::unique_ptr<Method> main_method = Method::FromBundle(
      "default-" + std::to_string(bundle.dims) + "-" + bundle.selection, &bundle, &error);
  if (!main_method) return fail(error);
  in.methods.push_back(run(main_method.get()));
  main_method.reset();

  std::ostringstream notes;
  if (baselines || !cx.corpus.empty()) {
    const std::vector<float> full = KeyposeDescriptors(bundle);
    // The recomputed descriptors must be the builder's (they come from float32 poses).
    std::size_t differ = 0;
    for (std::size_t p = 0; p < bundle.point_count(); ++p)
      for (int i = 0; i < bundle.dims; ++i)
        differ += full[p * kDimensionCount + static_cast<std::size_t>(bundle.selected_dims[i])] !=
                  bundle.features[p * static_cast<std::size_t>(bundle.dims) + i];
    notes << "- recomputed descriptors differ from the bundle's stored features in " << differ
          << " of " << bundle.point_count() * static_cast<std::size_t>(bundle.dims) << " values\n";
    // Laplacian Scores of every dimension: the same build with all dims kept.
    std::vector<int> ranked_small, ranked_high;
    if (!cx.corpus.empty()) {
      builder::BuildOptions all;
      all.dims = kDimensionCount;
      Bundle scored;
      if (!BuildAndLoad(cx, all, "scores", &scored, nullptr, &error)) return fail(error);
      for (int d = 0; d < kDimensionCount; ++d)
        if (std::isfinite(scored.selected_scores[static_cast<std::size_t>(d)]))
          ranked_small.push_back(d);
      std::stable_sort(ranked_small.begin(), ranked_small.end(), [&](int a, int b) {
        return scored.selected_scores[static_cast<std::size_t>(a)] <
               scored.selected_scores[static_cast<std::size_t>(b)];
      });
      ranked_high = ranked_small;
      std::stable_sort(ranked_high.begin(), ranked_high.end(), [&](int a, int b) {
        return scored.selected_scores[static_cast<std::size_t>(a)] >
               scored.selected_scores[static_cast<std::size_t>(b)];
      });
      notes << "- non-constant dimensions: " << ranked_small.size() << " of 783; the "
            << bundle.dims << " smallest-LS dims "
            << (Prefix(ranked_small, bundle.dims) == bundle.selected_dims ? "equal" : "differ from")
            << " the bundle's selection (the builder skips dims correlated with one already "
               "kept, --max-correlation; `ls-smallest-81-plain` is the plain ranking)\n";
    }
    std::vector<std::unique_ptr<Method>> methods;
    if (baselines) {
      std::vector<int> every(kDimensionCount);
      std::iota(every.begin(), every.end(), 0);
      methods.push_back(Method::From2gpd("2gpd-all-783", bundle, full, every, &error));
      if (!ranked_small.empty())
        methods.push_back(Method::From2gpd("ls-smallest-81-plain", bundle, full,
                                           Prefix(ranked_small, 81), &error));
      if (!ranked_high.empty())
        methods.push_back(
            Method::From2gpd("ls-highest-81", bundle, full, Prefix(ranked_high, 81), &error));
      Rng rng(eo.seed * 2 + 3);
      for (int r = 0; r < random_draws; ++r) {
        std::vector<int> dims = every;
        for (int i = 0; i < 81; ++i) std::swap(dims[i], dims[i + rng.Below(kDimensionCount - i)]);
        methods.push_back(Method::From2gpd("random-81-" + std::to_string(r + 1), bundle, full,
                                           Prefix(dims, 81), &error));
      }
      if (fisher_samples > 0) {
        const std::vector<int> ranked = SketchFisherRanking(bundle, eo, fisher_samples);
        methods.push_back(
            Method::From2gpd("sketch-fisher-81", bundle, full, Prefix(ranked, 81), &error));
      }
      methods.push_back(
          Method::FromFeatures("limb-directions", bundle, FeatureKind::kLimbDirections, &error));
      methods.push_back(Method::FromFeatures("joint-coordinates", bundle,
                                             FeatureKind::kJointCoordinates, &error));
    }
    for (auto& m : methods) {
      if (!m) return fail(error);
      in.methods.push_back(run(m.get()));
      m.reset();
    }
    if (!ranked_small.empty()) {
      std::stringstream ss(sweep_list);
      for (std::string cell; std::getline(ss, cell, ',');) {
        const int k = std::atoi(cell.c_str());
        if (k < 1) continue;
        // The builder's own selection at k dims (its decorrelation needs its sample rows).
        builder::BuildOptions at_k;
        at_k.dims = k;
        Bundle selected;
        if (!BuildAndLoad(cx, at_k, "sweep", &selected, nullptr, &error)) return fail(error);
        auto m = Method::From2gpd("ls-smallest-" + std::to_string(k), bundle, full,
                                  selected.selected_dims, &error);
        if (!m) return fail(error);
        // Single postures only: the sweep is the paper's accuracy-vs-dimension curve, and
        // sequences at hundreds of dims cost minutes (the sequence search uses the tree).
        MethodResult r = RunMethod(*m, in.singles, {}, eo);
        r.seq_rank.clear();
        Log(r, in.singles, {});
        in.sweep.push_back(std::move(r));
      }
    }
  }

  if (tune && !cx.corpus.empty()) {
    struct Variant {
      std::string option, setting;
      builder::BuildOptions o;
    };
    std::vector<Variant> variants;
    auto add = [&](std::string option, std::string setting, auto change) {
      builder::BuildOptions o;
      change(o);
      variants.push_back({std::move(option), std::move(setting), o});
    };
    for (int b : {8, 12, 24, 32})
      add("bins n_d=n_a=n_s", std::to_string(b), [b](builder::BuildOptions& o) {
        o.params.distance_bins = o.params.angle_bins = o.params.direction_sectors = b;
      });
    add("bins n_d/n_a/n_s", "16/16/8", [](auto& o) { o.params.direction_sectors = 8; });
    add("bins n_d/n_a/n_s", "16/16/32", [](auto& o) { o.params.direction_sectors = 32; });
    add("bins n_d/n_a/n_s", "8/16/16", [](auto& o) { o.params.distance_bins = 8; });
    add("bins n_d/n_a/n_s", "32/16/16", [](auto& o) { o.params.distance_bins = 32; });
    add("bins n_d/n_a/n_s", "16/8/16", [](auto& o) { o.params.angle_bins = 8; });
    add("bins n_d/n_a/n_s", "16/32/16", [](auto& o) { o.params.angle_bins = 32; });
    add("LS direction", "highest", [](auto& o) { o.select_highest = true; });
    add("max correlation", "1 (off)", [](auto& o) { o.max_correlation = 1; });
    add("max correlation", "0.6", [](auto& o) { o.max_correlation = 0.6; });
    add("max correlation", "0.75", [](auto& o) { o.max_correlation = 0.75; });
    add("pairs", "none",
        [](auto& o) { o.pair_azimuth_deg = 0, o.pair_proportion = 0, o.pair_consecutive = false; });
    add("pairs", "azimuth only",
        [](auto& o) { o.pair_proportion = 0, o.pair_consecutive = false; });
    add("pairs", "proportion only",
        [](auto& o) { o.pair_azimuth_deg = 0, o.pair_consecutive = false; });
    add("pairs", "consecutive only",
        [](auto& o) { o.pair_azimuth_deg = 0, o.pair_proportion = 0; });
    add("pairs", "proportion 0.3", [](auto& o) { o.pair_proportion = 0.3; });
    for (double e : {0.02, 0.03, 0.08})
      add("key-posture error m", std::to_string(e).substr(0, 4),
          [e](builder::BuildOptions& o) { o.keypose_error_m = e; });
    add("LS k", "10", [](auto& o) { o.ls_k = 10; });
    for (const Variant& v : variants) {
      Bundle b;
      double secs = 0;
      if (!BuildAndLoad(cx, v.o, "tune", &b, &secs, &error)) return fail(error);
      auto m = Method::FromBundle(v.option + " " + v.setting, &b, &error);
      if (!m) return fail(error);
      const MethodResult r = run(m.get());
      TuneRow row{v.option, v.setting, {}, secs};
      row.tally = TallyOf(in.singles, in.sequences, r);
      in.tune.push_back(row);
    }
  }
  if (ablation) {
    std::vector<std::pair<std::string, SimulatorParams>> sims;
    auto add = [&](const std::string& what, auto change) {
      SimulatorParams p = eo.sim;
      change(p);
      sims.push_back({what, p});
    };
    add("all distortions (the protocol)", [](SimulatorParams&) {});
    add("no elevation", [](SimulatorParams& p) { p.elevation_max_deg = 0; });
    add("no bone scaling", [](SimulatorParams& p) { p.bone_scale = 0; });
    add("no rotation", [](SimulatorParams& p) { p.rotation_deg = 0; });
    add("no joint jitter", [](SimulatorParams& p) { p.joint_jitter = 0; });
    add("no left/right confusion", [](SimulatorParams& p) { p.lr_confusion = 0; });
    add("no corner rounding", [](SimulatorParams& p) { p.corner_rounding = 0; });
    add("no overshoot", [](SimulatorParams& p) { p.overshoot = 0; });
    add("no attachment gap", [](SimulatorParams& p) { p.attach_gap = 0; });
    add("no tremor", [](SimulatorParams& p) { p.tremor_px = 0; });
    add("none: exact strokes (random azimuth and elevation)", [](SimulatorParams& p) {
      const double e = p.elevation_max_deg;
      p = SimulatorParams::Exact();
      p.elevation_max_deg = e;
    });
    add("none, no elevation", [](SimulatorParams& p) { p = SimulatorParams::Exact(); });
    auto m = Method::FromBundle("default", &bundle, &error);
    if (!m) return fail(error);
    for (const auto& [what, p] : sims) {
      EvalOptions o = eo;
      o.sim = p;
      const std::vector<SingleQuery> singles = MakeSingleQueries(bundle, o);
      const std::vector<SequenceQuery> seqs = MakeSequenceQueries(bundle, o);
      MethodResult r = RunMethod(*m, singles, seqs, o);
      r.name = what;
      Log(r, singles, seqs);
      TuneRow row{"simulator", what, {}, 0};
      row.tally = TallyOf(singles, seqs, r);
      in.ablation.push_back(row);
    }
  }
  {
    std::map<int, int> refusals;
    for (const SingleQuery& q : in.singles)
      if (!q.labelled) ++refusals[q.sketch_status];
    notes << "- sketches refused by LabelSketch:";
    if (refusals.empty()) notes << " none";
    for (const auto& [status, n] : refusals)
      notes << ' ' << n << " \"" << SketchStatusMessage(static_cast<SketchStatus>(status))
            << "\" (status " << status << ")";
    notes << "\n";
  }
  in.notes = notes.str();
  fs::remove_all(cx.scratch);
  if (!WriteReport(out_dir, in, &error)) return fail(error);
  std::fprintf(stderr, "wrote %s/report.md\n", out_dir.c_str());
  return 0;
}
