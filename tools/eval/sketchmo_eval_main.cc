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
#include "core/descriptor/descriptor.h"
#include "core/projection/projection.h"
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
Status BuildAndLoad(const Context& cx, builder::BuildOptions o, const std::string& tag, Bundle* out,
                    double* seconds = nullptr) {
  o.inputs = {cx.corpus};
  o.out = (fs::path(cx.scratch) / (tag + ".sketchmo")).string();
  o.threads = cx.threads;
  o.progress = false;
  builder::BuildReport report;
  if (Status built = builder::BuildBundle(o, &report); !built.ok()) return built;
  if (seconds) *seconds = report.seconds_total;
  Status loaded = LoadBundle(o.out, out);
  fs::remove(o.out);
  return loaded;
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

// The refused sketches by LabelSketch's reason: ` 3 "message" (status 6)`, or "none".
std::string RefusalNote(const std::vector<SingleQuery>& singles) {
  std::map<int, int> refusals;
  for (const SingleQuery& q : singles)
    if (!q.labelled) ++refusals[q.sketch_status];
  std::ostringstream s;
  if (refusals.empty()) s << "none";
  for (const auto& [status, n] : refusals)
    s << (s.tellp() > 0 ? " " : "") << n << " \""
      << SketchStatusMessage(static_cast<SketchStatus>(status)) << "\" (status " << status << ")";
  return s.str();
}

// The command line, parsed.
struct Cli {
  std::string bundle_path, out_dir;
  std::string sweep_list = "10,20,30,40,60,81,120,200,300,500,783";
  std::string habit = "paper";
  bool baselines = true, tune = false, ablation = false, habits = true, elevation_v1 = false;
  int random_draws = 3, fisher_samples = 2000;
};

// A row of the default bundle: its name suffix, how it ranks (RowRanking) and whether it
// runs on the paper's bundle instead (81 2GPD dims, no joint coordinates: with --corpus, a
// build with those options; with --bundle, the given bundle's 2GPD dims). The first is the
// kiosk's method (re-ranked, consensus order); the second the re-ranking as first built (fit
// order, pool 32); the third the kiosk's method on the paper's bundle (the default before the
// joint coordinates); the last the paper's pipeline.
struct RowSetup {
  const char* suffix;
  RowRanking ranking;
  bool two_gpd_only;
};
constexpr RowSetup kDefaultRows[] = {{"", RowRanking::kReranked, false},
                                     {"-by-fit", RowRanking::kRerankedByFit, false},
                                     {"-no-joints", RowRanking::kReranked, true},
                                     {"-paper", RowRanking::kDescriptorDistance, true}};

// The bundle's selected 2GPD dims (without the joint coordinates).
std::vector<int> TwoGpdDims(const Bundle& bundle) {
  std::vector<int> out;
  for (int d : bundle.selected_dims)
    if (d < kDimensionCount) out.push_back(d);
  return out;
}

// Everything one run carries from stage to stage.
struct Run {
  Context cx;
  Cli cli;
  EvalOptions eo;
  Bundle bundle;
  ReportInput in;
  std::ostringstream notes;
  std::vector<float> full;                     // the 783-dim 2GPD of every index point
  std::vector<int> ranked_small, ranked_high;  // dims by Laplacian Score (needs the corpus)
  Bundle paper;                                // the paper's bundle (RowSetup), with --corpus
};

// Stage 0: the command line. Returns -1 to go on, else the exit code.
int ParseCommandLine(int argc, char** argv, Run* run) {
  Cli& c = run->cli;
  EvalOptions& eo = run->eo;
  CLI::App app{"sketchmo-eval: simulated-sketch evaluation of sketchmo (tools/eval/EVAL.md)"};
  app.add_option("--bundle", c.bundle_path, "evaluate this bundle (no build)");
  app.add_option("--corpus", run->cx.corpus, "build the default bundle from this motion folder");
  app.add_option("--out", c.out_dir, "folder for results.csv, *.svg and report.md")->required();
  app.add_option("--seed", eo.seed, "seed of the queries and the simulator");
  app.add_option("--queries", eo.queries, "single-posture queries")->check(CLI::Range(1, 1000000));
  app.add_option("--sequences", eo.sequences, "sequence queries")->check(CLI::Range(0, 1000000));
  app.add_option("--accept", eo.accept_error, "acceptable mean joint error, body heights");
  app.add_option("--strict-accept", eo.strict_accept_error,
                 "the strict threshold, body heights (default 0.08)");
  app.add_option("--rarity-draws", eo.rarity_draws,
                 "random key postures per query for the rare-posture bucket (0: off)")
      ->check(CLI::Range(0, 100000));
  app.add_option("--sweep", c.sweep_list, "comma-separated dims of the LS sweep (needs --corpus)");
  app.add_option("--random-draws", c.random_draws, "random 81-dim subsets")
      ->check(CLI::Range(0, 20));
  app.add_flag("!--no-baselines", c.baselines, "only the default method");
  app.add_flag("--tune", c.tune, "rebuild with each build option changed (needs --corpus)");
  app.add_flag("--brute-force", eo.brute_force, "scan every point instead of the k-d tree");
  app.add_option("-j,--threads", run->cx.threads, "builder threads")->check(CLI::Range(1, 64));
  app.add_option("--fisher-samples", c.fisher_samples,
                 "key postures sketched for the experimental sketch-fisher-81 (0: off)");
  app.add_flag("--ablation", c.ablation, "rerun the default method with each distortion off");
  app.add_option("--habit", c.habit,
                 "drawing habit of the main queries: paper, head-loop, head-dot, body-not-first, "
                 "arms-one-stroke, legs-one-stroke, arms-and-legs-one-stroke, natural");
  app.add_flag("!--no-habits", c.habits, "no per-habit rows");
  SimulatorParams& sp = eo.sim;
  app.add_option("--sim-elevation-min", sp.elevation_min_deg, "smallest elevation, degrees");
  app.add_option("--sim-elevation", sp.elevation_max_deg, "largest elevation, degrees");
  app.add_flag("--elevation-v1", c.elevation_v1,
               "elevation in [0, 15] degrees, the range of protocol version 1");
  app.add_option("--sim-bone-scale", sp.bone_scale, "bone length factor spread");
  app.add_option("--sim-rotation", sp.rotation_deg, "figure rotation s.d., degrees");
  app.add_option("--sim-jitter", sp.joint_jitter, "joint jitter s.d., body heights");
  app.add_option("--sim-lr-confusion", sp.lr_confusion, "chance of a mirrored limb pair");
  app.add_option("--sim-rounding", sp.corner_rounding, "corner rounding fraction");
  app.add_option("--sim-overshoot", sp.overshoot, "stroke end overshoot fraction");
  app.add_option("--sim-gap", sp.attach_gap, "limb root offset, body heights");
  app.add_option("--sim-tremor", sp.tremor_px, "hand tremor s.d., pixels");
  CLI11_PARSE(app, argc, argv);
  if (c.bundle_path.empty() == run->cx.corpus.empty()) {
    std::fprintf(stderr, "sketchmo-eval: give exactly one of --bundle and --corpus\n");
    return 2;
  }
  if (!run->cx.corpus.empty() && !fs::is_directory(run->cx.corpus)) {
    std::fprintf(stderr, "sketchmo-eval: %s: not a folder\n", run->cx.corpus.c_str());
    return 2;
  }
  HabitRow row;
  if (!HabitFromName(c.habit, &row)) {
    std::fprintf(stderr, "sketchmo-eval: --habit %s: not a habit (see --help)\n", c.habit.c_str());
    return 2;
  }
  sp.habits = HabitsOf(row);
  if (c.elevation_v1) sp.elevation_min_deg = 0, sp.elevation_max_deg = 15;
  if (sp.elevation_min_deg > sp.elevation_max_deg) {
    std::fprintf(stderr, "sketchmo-eval: --sim-elevation-min is above --sim-elevation\n");
    return 2;
  }
  std::ostringstream cmd;
  cmd << "build/release/tools/eval/sketchmo-eval";
  for (int i = 1; i < argc; ++i) cmd << ' ' << argv[i];
  run->in.command = cmd.str();
  run->in.habit = c.habit;
  return -1;
}

// Stage 1: the bundle, loaded or built with sketchmo-build's defaults, and what it is.
Status LoadOrBuildBundle(Run* run) {
  const bool given = !run->cli.bundle_path.empty();
  if (Status s = given ? LoadBundle(run->cli.bundle_path, &run->bundle)
                       : BuildAndLoad(run->cx, builder::BuildOptions{}, "default", &run->bundle);
      !s.ok()) {
    return s;
  }
  const std::string note =
      given ? run->cli.bundle_path : run->cx.corpus + " built with sketchmo-build's defaults";
  const Bundle& bundle = run->bundle;
  std::ostringstream s;
  const std::string* hash = bundle.Meta("content_hash");
  s << note << " (" << bundle.motions.size() << " motions, " << bundle.keyposes.size()
    << " key postures, " << bundle.point_count() << " index points, " << bundle.dims
    << " dims, selection " << bundle.selection << ", n_d/n_a/n_s " << bundle.params.distance_bins
    << '/' << bundle.params.angle_bins << '/' << bundle.params.direction_sectors
    << ", content hash " << (hash ? *hash : "?") << ")";
  run->in.bundle_note = s.str();
  run->in.options = run->eo;
  for (const BundleMotion& m : bundle.motions) run->in.categories.push_back(m.categories);
  return Status::Ok();
}

// Stage 2: the queries every method shares, and the ceiling.
void MakeQueries(Run* run) {
  ReportInput& in = run->in;
  in.singles = MakeSingleQueries(run->bundle, run->eo);
  in.sequences = MakeSequenceQueries(run->bundle, run->eo);
  in.oracle = OracleShare(run->bundle, in.singles, run->eo.accept_error);
  std::fprintf(stderr, "%zu queries, %zu sequences, acceptable key posture exists for %.1f%%\n",
               in.singles.size(), in.sequences.size(), 100 * in.oracle);
}

MethodResult RunLogged(Method* m, const Run& run) {
  MethodResult r = RunMethod(*m, run.in.singles, run.in.sequences, run.eo);
  Log(r, run.in.singles, run.in.sequences);
  return r;
}

// Stage 3: the recomputed 2GPD of the index points, checked against the stored features.
void RecomputeDescriptors(Run* run) {
  const Bundle& bundle = run->bundle;
  run->full = KeyposeDescriptors(bundle);
  // The recomputed descriptors must be the builder's (they come from float32 poses).
  std::size_t differ = 0;
  for (std::size_t p = 0; p < bundle.point_count(); ++p) {
    const Posture2D view =
        ProjectPose(bundle.KeyposePose(bundle.point_keypose[p]), ViewAzimuth(bundle.point_view[p]));
    for (int i = 0; i < bundle.dims; ++i) {
      const int d = bundle.selected_dims[static_cast<std::size_t>(i)];
      float v = 0;
      if (IsJointCoordinateDim(d)) {
        (void)JointCoordinate(view, d, &v);
      } else {
        v = run->full[p * kDimensionCount + static_cast<std::size_t>(d)];
      }
      differ += v != bundle.features[p * static_cast<std::size_t>(bundle.dims) + i];
    }
  }
  run->notes << "- recomputed descriptors differ from the bundle's stored features in " << differ
             << " of " << bundle.point_count() * static_cast<std::size_t>(bundle.dims)
             << " values\n";
}

// Stage 4: the default bundle's rows (methods[0] is the kiosk's).
Status RunDefaultRows(Run* run) {
  const std::vector<int> two_gpd = TwoGpdDims(run->bundle);
  const bool joints = static_cast<int>(two_gpd.size()) != run->bundle.dims;
  const bool paper_built = !run->cx.corpus.empty();
  if (paper_built) {
    builder::BuildOptions paper;
    paper.dims = 81;
    paper.joint_coordinates = false;
    if (Status s = BuildAndLoad(run->cx, paper, "paper", &run->paper); !s.ok()) return s;
  }
  for (const RowSetup& row : kDefaultRows) {
    // Without joints and a build of its own, the paper's re-ranked row is the first row.
    if (row.two_gpd_only && !joints && !paper_built && row.ranking == RowRanking::kReranked)
      continue;
    const bool on_paper = row.two_gpd_only && paper_built;
    const std::size_t shown = on_paper ? run->paper.selected_dims.size() : two_gpd.size();
    const std::string name = "default-" + std::to_string(shown) +
                             (joints && !row.two_gpd_only ? "+joints" : "") + "-" +
                             run->bundle.selection + row.suffix;
    const Result<std::unique_ptr<Method>> m =
        row.two_gpd_only && !paper_built
            ? Method::From2gpd(name, run->bundle, run->full, two_gpd, row.ranking)
            : Method::FromBundle(name, on_paper ? &run->paper : &run->bundle, row.ranking);
    if (!m.ok()) return Status::Fail(m.error);
    run->in.methods.push_back(RunLogged(m.value->get(), *run));
  }
  return Status::Ok();
}

// Stage 5: Laplacian Scores of every dimension: the same build with all dims kept.
Status RankByLaplacianScore(Run* run) {
  if (run->cx.corpus.empty()) return Status::Ok();
  builder::BuildOptions all;
  all.dims = kDimensionCount;
  all.joint_coordinates = false;  // the scores of the 2GPD's dims
  Bundle scored;
  if (Status s = BuildAndLoad(run->cx, all, "scores", &scored); !s.ok()) return s;
  std::vector<int>& small = run->ranked_small;
  for (int d = 0; d < kDimensionCount; ++d)
    if (std::isfinite(scored.selected_scores[static_cast<std::size_t>(d)])) small.push_back(d);
  std::stable_sort(small.begin(), small.end(), [&](int a, int b) {
    return scored.selected_scores[static_cast<std::size_t>(a)] <
           scored.selected_scores[static_cast<std::size_t>(b)];
  });
  run->ranked_high = small;
  std::stable_sort(run->ranked_high.begin(), run->ranked_high.end(), [&](int a, int b) {
    return scored.selected_scores[static_cast<std::size_t>(a)] >
           scored.selected_scores[static_cast<std::size_t>(b)];
  });
  const std::vector<int> two_gpd = TwoGpdDims(run->bundle);
  run->notes << "- non-constant dimensions: " << small.size() << " of 783; the " << two_gpd.size()
             << " smallest-LS dims "
             << (Prefix(small, static_cast<int>(two_gpd.size())) == two_gpd ? "equal"
                                                                             : "differ from")
             << " the bundle's 2GPD selection (the builder skips dims correlated with one already "
                "kept, --max-correlation; `ls-smallest-81-plain` is the plain ranking)\n";
  return Status::Ok();
}

// Stage 6: the baseline rows, on the same queries.
Status RunBaselines(Run* run) {
  const Bundle& bundle = run->bundle;
  const std::vector<float>& full = run->full;
  std::vector<Result<std::unique_ptr<Method>>> methods;
  std::vector<int> every(kDimensionCount);
  std::iota(every.begin(), every.end(), 0);
  methods.push_back(Method::From2gpd("2gpd-all-783", bundle, full, every));
  if (!run->ranked_small.empty())
    methods.push_back(
        Method::From2gpd("ls-smallest-81-plain", bundle, full, Prefix(run->ranked_small, 81)));
  if (!run->ranked_high.empty())
    methods.push_back(
        Method::From2gpd("ls-highest-81", bundle, full, Prefix(run->ranked_high, 81)));
  Rng rng(run->eo.seed * 2 + 3);
  std::vector<std::vector<int>> random_dims;
  for (int r = 0; r < run->cli.random_draws; ++r) {
    std::vector<int> dims = every;
    for (int i = 0; i < 81; ++i) std::swap(dims[i], dims[i + rng.Below(kDimensionCount - i)]);
    random_dims.push_back(Prefix(dims, 81));
    methods.push_back(
        Method::From2gpd("random-81-" + std::to_string(r + 1), bundle, full, random_dims.back()));
  }
  if (run->cli.fisher_samples > 0) {
    const std::vector<int> ranked = SketchFisherRanking(bundle, run->eo, run->cli.fisher_samples);
    methods.push_back(Method::From2gpd("sketch-fisher-81", bundle, full, Prefix(ranked, 81)));
  }
  methods.push_back(Method::FromFeatures("limb-directions", bundle, FeatureKind::kLimbDirections));
  methods.push_back(
      Method::FromFeatures("joint-coordinates", bundle, FeatureKind::kJointCoordinates));
  // The same pools re-ranked by the default's fine measure and consensus (issue 12 item 2:
  // does the selection earn its place once the descriptor only chooses the pool?).
  const RowRanking reranked = kDefaultRows[0].ranking;
  methods.push_back(Method::From2gpd("2gpd-all-783-reranked", bundle, full, every, reranked));
  for (int r = 0; r < run->cli.random_draws; ++r)
    methods.push_back(Method::From2gpd("random-81-" + std::to_string(r + 1) + "-reranked", bundle,
                                       full, random_dims[static_cast<std::size_t>(r)], reranked));
  methods.push_back(Method::FromFeatures("joint-coordinates-reranked", bundle,
                                         FeatureKind::kJointCoordinates, reranked));
  for (auto& m : methods) {
    if (!m.ok()) return Status::Fail(m.error);
    run->in.methods.push_back(RunLogged(m.value->get(), *run));
    m.value->reset();
  }
  return Status::Ok();
}

// Dims of the --sweep list (entries below 1 are skipped).
std::vector<int> SweepDims(const std::string& list) {
  std::vector<int> out;
  std::stringstream ss(list);
  for (std::string cell; std::getline(ss, cell, ',');)
    if (const int k = std::atoi(cell.c_str()); k >= 1) out.push_back(k);
  return out;
}
bool HasSweep(const std::string& list) { return !SweepDims(list).empty(); }

// Stage 7: the builder's own selection at k dims (its decorrelation needs its sample rows).
Status RunSweep(Run* run) {
  if (run->ranked_small.empty()) return Status::Ok();
  for (const int k : SweepDims(run->cli.sweep_list)) {
    builder::BuildOptions at_k;
    at_k.dims = k;
    at_k.joint_coordinates = false;  // the paper's curve: the 2GPD alone
    Bundle selected;
    if (Status s = BuildAndLoad(run->cx, at_k, "sweep", &selected); !s.ok()) return s;
    const Result<std::unique_ptr<Method>> m = Method::From2gpd(
        "ls-smallest-" + std::to_string(k), run->bundle, run->full, selected.selected_dims);
    if (!m.ok()) return Status::Fail(m.error);
    // Single postures only: the sweep is the paper's accuracy-vs-dimension curve, and
    // sequences at hundreds of dims cost minutes (the sequence search uses the tree).
    MethodResult r = RunMethod(**m.value, run->in.singles, {}, run->eo);
    r.seq_rank.clear();
    r.seq_equiv_rank.clear();
    Log(r, run->in.singles, {});
    run->in.sweep.push_back(std::move(r));
  }
  return Status::Ok();
}

// Stage 8 (--tune): the default rebuilt with one build option changed at a time.
Status RunTuning(Run* run) {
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
  add("pairs", "azimuth only", [](auto& o) { o.pair_proportion = 0, o.pair_consecutive = false; });
  add("pairs", "proportion only",
      [](auto& o) { o.pair_azimuth_deg = 0, o.pair_consecutive = false; });
  add("pairs", "consecutive only", [](auto& o) { o.pair_azimuth_deg = 0, o.pair_proportion = 0; });
  add("pairs", "proportion 0.3", [](auto& o) { o.pair_proportion = 0.3; });
  for (double e : {0.02, 0.03, 0.08})
    add("key-posture error m", std::to_string(e).substr(0, 4),
        [e](builder::BuildOptions& o) { o.keypose_error_m = e; });
  add("LS k", "10", [](auto& o) { o.ls_k = 10; });
  for (const Variant& v : variants) {
    Bundle b;
    double secs = 0;
    if (Status s = BuildAndLoad(run->cx, v.o, "tune", &b, &secs); !s.ok()) return s;
    const Result<std::unique_ptr<Method>> m =
        Method::FromBundle(v.option + " " + v.setting, &b, kDefaultRows[0].ranking);
    if (!m.ok()) return Status::Fail(m.error);
    const MethodResult r = RunLogged(m.value->get(), *run);
    TuneRow row{v.option, v.setting, {}, secs, {}};
    row.tally = TallyOf(run->in.singles, run->in.sequences, r);
    run->in.tune.push_back(row);
  }
  return Status::Ok();
}

// The default method on queries drawn with another simulator setting (same frames and views).
Status RunWithSimulator(Run* run, const SimulatorParams& p, const std::string& what, TuneRow* row) {
  const Result<std::unique_ptr<Method>> m =
      Method::FromBundle("default", &run->bundle, kDefaultRows[0].ranking);
  if (!m.ok()) return Status::Fail(m.error);
  EvalOptions o = run->eo;
  o.sim = p;
  const std::vector<SingleQuery> singles = MakeSingleQueries(run->bundle, o);
  const std::vector<SequenceQuery> seqs = MakeSequenceQueries(run->bundle, o);
  MethodResult r = RunMethod(**m.value, singles, seqs, o);
  r.name = what;
  Log(r, singles, seqs);
  row->tally = TallyOf(singles, seqs, r);
  row->note = RefusalNote(singles);
  return Status::Ok();
}

// Stage 9 (--ablation): the default method with one simulator distortion off at a time.
Status RunAblation(Run* run) {
  std::vector<std::pair<std::string, SimulatorParams>> sims;
  auto add = [&](const std::string& what, auto change) {
    SimulatorParams p = run->eo.sim;
    change(p);
    sims.push_back({what, p});
  };
  add("all distortions (the protocol)", [](SimulatorParams&) {});
  add("no elevation", [](SimulatorParams& p) { p.elevation_min_deg = p.elevation_max_deg = 0; });
  add("no bone scaling", [](SimulatorParams& p) { p.bone_scale = 0; });
  add("no rotation", [](SimulatorParams& p) { p.rotation_deg = 0; });
  add("no joint jitter", [](SimulatorParams& p) { p.joint_jitter = 0; });
  add("no left/right confusion", [](SimulatorParams& p) { p.lr_confusion = 0; });
  add("no corner rounding", [](SimulatorParams& p) { p.corner_rounding = 0; });
  add("no overshoot", [](SimulatorParams& p) { p.overshoot = 0; });
  add("no attachment gap", [](SimulatorParams& p) { p.attach_gap = 0; });
  add("no tremor", [](SimulatorParams& p) { p.tremor_px = 0; });
  add("none: exact strokes (random azimuth and elevation)", [](SimulatorParams& p) {
    const double lo = p.elevation_min_deg, hi = p.elevation_max_deg;
    const DrawingHabits habits = p.habits;
    p = SimulatorParams::Exact();
    p.elevation_min_deg = lo, p.elevation_max_deg = hi;
    p.habits = habits;
  });
  add("none, no elevation", [](SimulatorParams& p) {
    const DrawingHabits habits = p.habits;
    p = SimulatorParams::Exact();
    p.habits = habits;
  });
  for (const auto& [what, p] : sims) {
    TuneRow row{"simulator", what, {}, 0, {}};
    if (Status s = RunWithSimulator(run, p, what, &row); !s.ok()) return s;
    run->in.ablation.push_back(row);
  }
  return Status::Ok();
}

// Stage 10: the default method on each drawing habit (issue 11): the paper style, each habit
// alone, the natural mix.
Status RunHabits(Run* run) {
  for (const HabitRow h : kHabitRows) {
    SimulatorParams p = run->eo.sim;
    p.habits = HabitsOf(h);
    TuneRow row{run->in.methods.front().name, HabitName(h), {}, 0, {}};
    if (Status s = RunWithSimulator(run, p, std::string("habit ") + HabitName(h), &row); !s.ok())
      return s;
    run->in.habits.push_back(row);
  }
  return Status::Ok();
}

}  // namespace

int main(int argc, char** argv) {
  Run run;
  if (const int code = ParseCommandLine(argc, argv, &run); code >= 0) return code;
  run.cx.scratch =
      (fs::temp_directory_path() / ("sketchmo-eval-" + std::to_string(getpid()))).string();
  fs::create_directories(run.cx.scratch);
  auto fail = [&](const Status& s) {
    std::fprintf(stderr, "sketchmo-eval: %s\n", s.error.c_str());
    fs::remove_all(run.cx.scratch);
    return 1;
  };
  if (Status s = LoadOrBuildBundle(&run); !s.ok()) return fail(s);
  MakeQueries(&run);
  RecomputeDescriptors(&run);
  if (Status s = RunDefaultRows(&run); !s.ok()) return fail(s);
  if (run.cli.baselines || !run.cx.corpus.empty()) {
    // The Laplacian Scores cost a build of all 783 dims: only when a baseline or the sweep
    // needs them (the hash-check test runs without either, also under sanitizers).
    if (run.cli.baselines || HasSweep(run.cli.sweep_list)) {
      if (Status s = RankByLaplacianScore(&run); !s.ok()) return fail(s);
    }
    if (run.cli.baselines) {
      if (Status s = RunBaselines(&run); !s.ok()) return fail(s);
    }
    if (Status s = RunSweep(&run); !s.ok()) return fail(s);
  }
  if (run.cli.tune && !run.cx.corpus.empty()) {
    if (Status s = RunTuning(&run); !s.ok()) return fail(s);
  }
  if (run.cli.ablation) {
    if (Status s = RunAblation(&run); !s.ok()) return fail(s);
  }
  if (run.cli.habits) {
    if (Status s = RunHabits(&run); !s.ok()) return fail(s);
  }
  run.notes << "- sketches refused by LabelSketch: " << RefusalNote(run.in.singles) << "\n";
  run.in.notes = run.notes.str();
  fs::remove_all(run.cx.scratch);
  if (Status s = WriteReport(run.cli.out_dir, run.in); !s.ok()) return fail(s);
  std::fprintf(stderr, "wrote %s/report.md\n", run.cli.out_dir.c_str());
  return 0;
}
