// SPDX-License-Identifier: MIT
// The measurements behind core/retrieval/RETRIEVAL.md: simulated sketches (tools/eval's
// simulator, azimuth uniform on the circle, elevation uniform in [-15, 25] deg as the
// independent evaluation draws them) of random playback frames, ranked by each variant of the
// query, scored with sketchmo-eval's PoseError (body heights). Prints top-1 / top-4 at 0.10 and
// 0.08, and the mean CPU time per query.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "bench/query/thread_cpu.h"
#include "core/bundle/bundle.h"
#include "core/projection/projection.h"
#include "core/retrieval/retrieval.h"
#include "core/sketch/sketch.h"
#include "tools/eval/evaluation.h"
#include "tools/eval/simulator.h"

namespace {

using namespace sketchmo;
using bench::ThreadCpuUs;

struct Variant {
  std::string name;
  QueryOptions options;
};

// Fine-measure variants, computed here on the 32 nearest points by descriptor (any motion):
// 2D similarity Procrustes of the projection onto the sketch at a given view, best labelling.
struct Fit {
  double rms = 1e9, mean = 1e9;
};

Fit ProcrustesAt(const std::array<Posture2D, 4>& sketch, const Pose3D& pose, double az, double el) {
  const Posture2D q = ProjectPose(pose, az, el);
  Fit best;
  for (const Posture2D& s : sketch) {
    double sx = 0, sy = 0, qx = 0, qy = 0;
    for (int j = 0; j < kJointCount; ++j) {
      sx += s[j].x, sy += s[j].y, qx += q[j].x, qy += q[j].y;
    }
    sx /= kJointCount, sy /= kJointCount, qx /= kJointCount, qy /= kJointCount;
    double re = 0, im = 0, qq = 0;
    for (int j = 0; j < kJointCount; ++j) {
      const double ax = s[j].x - sx, ay = s[j].y - sy, bx = q[j].x - qx, by = q[j].y - qy;
      re += ax * bx + ay * by;
      im += ax * by - ay * bx;
      qq += bx * bx + by * by;
    }
    // Similarity of q onto s: scale * rotation = conj(C) / |q|^2 as a complex number.
    const double cr = re / qq, ci = -im / qq;
    double sum2 = 0, sum = 0, height = 0;
    auto len = [&](int a, int b) { return std::hypot(s[a].x - s[b].x, s[a].y - s[b].y); };
    height = len(kHead, kNeck) + len(kNeck, kSpine) + len(kSpine, kPelvis) +
             0.5 * (len(kPelvis, kLKnee) + len(kLKnee, kLFoot) + len(kPelvis, kRKnee) +
                    len(kRKnee, kRFoot));
    for (int j = 0; j < kJointCount; ++j) {
      const double bx = q[j].x - qx, by = q[j].y - qy;
      const double px = cr * bx - ci * by, py = cr * by + ci * bx;
      const double dx = px - (s[j].x - sx), dy = py - (s[j].y - sy);
      sum2 += dx * dx + dy * dy;
      sum += std::sqrt(dx * dx + dy * dy);
    }
    const double rms = std::sqrt(sum2 / kJointCount) / height, mean = sum / kJointCount / height;
    if (rms < best.rms) best.rms = rms;
    if (mean < best.mean) best.mean = mean;
  }
  return best;
}

// Best over a grid of views around the database view: az_steps x el_steps points.
Fit GridFit(const std::array<Posture2D, 4>& sketch, const Pose3D& pose, double centre, int az_steps,
            double el_lo, double el_hi, int el_steps) {
  Fit best;
  for (int a = 0; a < az_steps; ++a) {
    const double az = az_steps == 1 ? centre
                                    : centre - kFitAzimuthHalfRange +
                                          2 * kFitAzimuthHalfRange * a / (az_steps - 1);
    for (int e = 0; e < el_steps; ++e) {
      const double el = el_steps == 1 ? el_lo : el_lo + (el_hi - el_lo) * e / (el_steps - 1);
      const Fit f = ProcrustesAt(sketch, pose, az, el);
      best.rms = std::min(best.rms, f.rms);
      best.mean = std::min(best.mean, f.mean);
    }
  }
  return best;
}

}  // namespace

// The sketch labeller's error per joint, in drawn body heights: each labelled joint against the
// simulator's distorted joint (SimulatedSketch::drawn, before the strokes are drawn), best of
// the four left/right labellings, for the paper style and for arms and legs each in one stroke.
// Each sketch's posture, view and distortions come from generators seeded by its index, so the
// two habits draw the same figures.
int PrintJointErrors(const Bundle& bundle, int sketches, std::uint64_t seed) {
  const eval::HabitRow rows[2] = {eval::HabitRow::kPaper, eval::HabitRow::kArmsAndLegsOneStroke};
  std::array<std::array<double, kJointCount>, 2> sum{};
  std::array<int, 2> count{};
  for (int r = 0; r < 2; ++r) {
    eval::SimulatorParams sim;
    sim.habits = eval::HabitsOf(rows[r]);
    for (int q = 0; q < sketches; ++q) {
      eval::Rng pick(seed * 1'000'003 + static_cast<std::uint64_t>(q));
      const BundleMotion& m =
          bundle.motions[static_cast<std::size_t>(pick.Below(static_cast<int>(bundle.motions.size())))];
      const Pose3D pose = bundle.PlaybackFrame(m, pick.Below(m.playback_frames));
      const double az = pick.Uniform(0, 2 * 3.14159265358979323846);
      const double el = pick.Uniform(-15, 25) * 3.14159265358979323846 / 180;
      eval::Rng distort(seed * 1'000'003 + static_cast<std::uint64_t>(q) + 500'000'000);
      const eval::SimulatedSketch s = eval::SimulateSketch(pose, az, el, sim, distort);
      std::vector<StrokeView> views;
      for (const auto& st : s.strokes) views.push_back({st.data(), static_cast<int>(st.size())});
      LabelledSketch ls;
      if (LabelSketch(views, SketchParams{}, &ls) != SketchStatus::kOk) continue;
      const auto labellings = LeftRightLabellings(ls.joints);
      std::size_t best = 0;
      double least = 1e300;
      for (std::size_t l = 0; l < labellings.size(); ++l) {
        double e = 0;
        for (int j = 0; j < kJointCount; ++j)
          e += std::hypot(labellings[l][j].x - s.drawn[j].x, labellings[l][j].y - s.drawn[j].y);
        if (e < least) least = e, best = l;
      }
      for (int j = 0; j < kJointCount; ++j)
        sum[static_cast<std::size_t>(r)][static_cast<std::size_t>(j)] +=
            std::hypot(labellings[best][j].x - s.drawn[j].x, labellings[best][j].y - s.drawn[j].y) /
            s.height_px;
      ++count[static_cast<std::size_t>(r)];
    }
  }
  std::printf("labelled joint error, drawn body heights (%d / %d sketches labelled):\n", count[0],
              count[1]);
  std::printf("%-8s %8s %12s\n", "joint", "paper", "arms+legs");
  for (int j = 0; j < kJointCount; ++j)
    std::printf("%-8s %8.4f %12.4f\n", std::string(kJointNames[static_cast<std::size_t>(j)]).c_str(),
                sum[0][static_cast<std::size_t>(j)] / std::max(1, count[0]),
                sum[1][static_cast<std::size_t>(j)] / std::max(1, count[1]));
  return 0;
}

int main(int argc, char** argv) {
  std::string path;
  int queries = 1000;
  double el_min = -15, el_max = 25;
  CLI::App app{"rerank_experiment: accuracy of the re-ranking variants"};
  app.add_option("bundle", path, "bundle file")->required();
  app.add_option("--queries", queries, "simulated single-posture queries");
  app.add_option("--el-min", el_min, "least elevation, degrees");
  app.add_option("--el-max", el_max, "largest elevation, degrees");
  bool measures = false;
  int sequences = 0;
  app.add_option("--sequences", sequences, "simulated sequence queries");
  app.add_flag("--measures", measures, "also compare fine-measure variants (slow)");
  std::string view_rule = "neighbours";
  app.add_option("--views", view_rule, "view rule of the last sequence variant")
      ->check(CLI::IsMember({"same", "neighbours", "one-camera"}));
  int joint_errors = 0;
  app.add_option("--joint-errors", joint_errors,
                 "only: the labeller's mean error per joint for N sketches, paper style against "
                 "arms and legs each in one stroke (the same postures and views)");
  bool diagnose = false;
  app.add_flag("--diagnose", diagnose,
               "say why the last sequence variant misses the source motion's top 4");
  int seed = 7;
  app.add_option("--seed", seed, "simulator seed");
  double slack = 1.5;
  app.add_option("--slack", slack, "found_slack of the last sequence variant");
  int cap = SequenceOptions{}.found_cap;
  app.add_option("--cap", cap, "found_cap of the last sequence variant");
  float complete = SequenceOptions{}.complete_fine;
  app.add_option("--complete", complete, "complete_fine of the last sequence variant");
  int scan_found = SequenceOptions{}.scan_found;
  app.add_option("--scan-found", scan_found, "scan_found of the last sequence variant");
  CLI11_PARSE(app, argc, argv);
  Bundle bundle;
  const Status load = LoadBundle(path, &bundle);
  if (!load.ok()) {
    std::fprintf(stderr, "%s\n", load.error.c_str());
    return 1;
  }
  Engine engine;
  if (const Status s = engine.Init(&bundle); !s.ok()) {
    std::fprintf(stderr, "%s\n", s.error.c_str());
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
    for (int pool : {32, 64}) {
      o = QueryOptions{};
      o.pool = pool;
      o.consensus.sigma = 0;
      variants.push_back({"reranked pool " + std::to_string(pool) + ", fit order", o});
      o.consensus = ConsensusParams{};
      o.consensus.one_vote_per_motion = false;
      variants.push_back({"pool " + std::to_string(pool) + ", every item votes", o});
      // The consensus's noise, then its cap per best fit, each varied alone.
      const ConsensusParams d;
      for (const auto& [sigma, per_fit] : std::vector<std::pair<double, double>>{
               {0.0125, d.sigma_per_fit}, {0.015, d.sigma_per_fit}, {0.025, d.sigma_per_fit},
               {d.sigma, 0.25}, {d.sigma, 0.35}, {d.sigma, 0.75}}) {
        o.consensus = d;
        o.consensus.sigma = sigma;
        o.consensus.sigma_per_fit = per_fit;
        char name[64];
        if (per_fit == d.sigma_per_fit)
          std::snprintf(name, sizeof name, "pool %d, sigma %g", pool, sigma);
        else
          std::snprintf(name, sizeof name, "pool %d, sigma per fit %g", pool, per_fit);
        variants.push_back({name, o});
      }
    }
    o = QueryOptions{};
    o.pool_per_keypose = false;
    variants.push_back({"reranked pool 64/point", o});
  }
  const double pi = 3.14159265358979323846;
  if (joint_errors > 0) return PrintJointErrors(bundle, joint_errors, seed);
  eval::Rng rng(static_cast<std::uint64_t>(seed));
  const eval::SimulatorParams sim;
  std::vector<int> top1(variants.size()), top4(variants.size()), top1s(variants.size()),
      top4s(variants.size());
  std::vector<double> cpu(variants.size());
  int labelled = 0;
  std::vector<Candidate> c(4);
  // Measure variants over the same 32-point pool, distinct motions, top-1 / top-4 at 0.10.
  const char* measure_names[] = {"database view, RMS", "azimuth only (65 steps), RMS",
                                 "az + el dense 65x65 grid, RMS", "az + el dense 65x65, mean",
                                 "FitView (coarse-to-fine), RMS"};
  constexpr int kMeasures = 5;
  std::array<int, kMeasures> m_top1{}, m_top4{};
  std::vector<Candidate> pool(32);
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
      const double t = ThreadCpuUs();
      const int found = engine.QueryPosture(q, variants[v].options, c);
      cpu[v] += ThreadCpuUs() - t;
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
    if (!measures) continue;
    QueryOptions po;
    po.method = QueryOptions::RankMethod::kDescriptor;
    po.distinct_motions = false;
    po.top_k = 32;
    const int pooled = engine.QueryPosture(q, po, pool);
    const auto labellings = LeftRightLabellings(ls.joints);
    std::array<std::vector<std::pair<double, int>>, kMeasures> scored;
    for (int k = 0; k < pooled; ++k) {
      const Pose3D cand = bundle.KeyposePose(pool[k].keypose);
      const double centre = ViewAzimuth(pool[k].view);
      const double lo = kFitElevationMin, hi = kFitElevationMax;
      const Fit f0 = ProcrustesAt(labellings, cand, centre, 0);
      const Fit f1 = GridFit(labellings, cand, centre, 65, 0, 0, 1);
      const Fit f2 = GridFit(labellings, cand, centre, 65, lo, hi, 65);
      scored[0].push_back({f0.rms, k});
      scored[1].push_back({f1.rms, k});
      scored[2].push_back({f2.rms, k});
      scored[3].push_back({f2.mean, k});
      scored[4].push_back({engine.FineFit(q, pool[k].point).error, k});
    }
    for (int mv = 0; mv < kMeasures; ++mv) {
      std::sort(scored[mv].begin(), scored[mv].end());
      std::vector<int> motions_seen;
      bool ok1 = false, ok4 = false;
      for (const auto& [score, k] : scored[mv]) {
        if (std::find(motions_seen.begin(), motions_seen.end(), pool[k].motion) !=
            motions_seen.end())
          continue;
        const bool ok = eval::PoseError(pose, bundle.KeyposePose(pool[k].keypose), true) <= 0.10;
        ok1 |= motions_seen.empty() && ok;
        ok4 |= ok;
        motions_seen.push_back(pool[k].motion);
        if (motions_seen.size() == 4) break;
      }
      m_top1[mv] += ok1;
      m_top4[mv] += ok4;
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
  // Sequences: 2..4 frames of one motion, >= 0.5 s apart, one view; the source motion among
  // the first 1 / 4 motions, for the paper's search and the exact, re-ranked one.
  const SequenceOptions::ViewRule views =
      view_rule == "same"         ? SequenceOptions::ViewRule::kSame
      : view_rule == "one-camera" ? SequenceOptions::ViewRule::kOneCamera
                                  : SequenceOptions::ViewRule::kNeighbours;
  QueryScratch scratch = engine.MakeScratch();
  std::array<int, 4> s_top1{}, s_top4{};
  std::array<int, 3> misses{};
  for (int i = 0; i < sequences; ++i) {
    const int n = 2 + rng.Below(3);
    const int mi = rng.Below(static_cast<int>(bundle.motions.size()));
    const BundleMotion& m = bundle.motions[static_cast<std::size_t>(mi)];
    const int gap = static_cast<int>(std::lround(0.5 * m.playback_fps));
    if (m.playback_frames <= (n - 1) * gap) continue;
    std::vector<int> frames;
    for (int k = 0; k < n; ++k) frames.push_back(rng.Below(m.playback_frames - (n - 1) * gap));
    std::sort(frames.begin(), frames.end());
    const double az = rng.Uniform(0, 2 * pi), el = rng.Uniform(el_min, el_max) * pi / 180;
    std::vector<SketchQuery> sq(static_cast<std::size_t>(n));
    bool ok = true;
    for (int k = 0; k < n && ok; ++k) {
      const eval::SimulatedSketch s =
          eval::SimulateSketch(bundle.PlaybackFrame(m, frames[k] + k * gap), az, el, sim, rng);
      std::vector<StrokeView> views;
      for (const auto& st : s.strokes) views.push_back({st.data(), static_cast<int>(st.size())});
      LabelledSketch ls;
      ok = LabelSketch(views, SketchParams{}, &ls) == SketchStatus::kOk &&
           engine.PrepareQuery(ls.joints, &sq[static_cast<std::size_t>(k)]) == QueryStatus::kOk;
    }
    if (!ok) continue;
    for (int v = 0; v < 4; ++v) {
      SequenceOptions so;
      so.method =
          v == 0 ? QueryOptions::RankMethod::kDescriptor : QueryOptions::RankMethod::kReranked;
      if (v == 2) so.views = SequenceOptions::ViewRule::kSame;
      if (v == 3) so.views = views;
      if (v == 3) so.found_slack = slack;
      if (v == 3) so.found_cap = cap;
      if (v == 3) so.complete_fine = complete;
      if (v == 3) so.scan_found = scan_found;
      std::array<SequenceMatch, 4> out;
      QueryStatus status;
      const int found = engine.QuerySequence(sq, {}, so, scratch, out, &status);
      bool hit = false;
      for (int r = 0; r < found; ++r) {
        if (out[r].motion != mi) continue;
        s_top1[v] += r == 0;
        s_top4[v] += 1;
        hit = true;
        break;
      }
      if (v == 3 && diagnose && !hit) {
        // Where the source motion is in a list of 64, and how it and the first answer matched.
        std::array<SequenceMatch, kMaxTopK> all;
        so.top_k = kMaxTopK;
        const int all_found = engine.QuerySequence(sq, {}, so, scratch, all, &status);
        int rank = -1;
        for (int r = 0; r < all_found; ++r)
          if (all[r].motion == mi) rank = r;
        ++misses[rank < 0 ? 0 : all[rank].matched < n ? 1 : 2];
        std::printf("miss n=%d: source %s rank %d matched %d/%d cost %.3f; first %d/%d cost %.3f"
                    " views",
                    n, bundle.motions[static_cast<std::size_t>(mi)].name.c_str(), rank,
                    rank < 0 ? 0 : all[rank].matched, n, rank < 0 ? 0.0 : all[rank].cost,
                    all[0].matched, n, all[0].cost);
        for (int k = 0; k < n; ++k) std::printf(" %d", all[0].view[k]);
        if (rank >= 0) {
          std::printf(" / source views");
          for (int k = 0; k < n; ++k) std::printf(" %d", all[rank].view[k]);
        }
        std::printf(" (true %.0f deg)", az * 180 / pi);
        // Each sketch's fine error at its own frame, the view fitted about the true one, and
        // the first answer's per-sketch costs.
        std::printf("\n   own frames");
        for (int k = 0; k < n; ++k) {
          PoseShape shape;
          PreparePoseShape(bundle.PlaybackFrame(m, frames[k] + k * gap), &shape);
          ViewFit fit;
          FitPosture(sq[static_cast<std::size_t>(k)].joints, shape, az, 1e9f, &fit);
          std::printf(" %.3f", fit.error);
        }
        std::printf(" | first");
        for (int k = 0; k < n; ++k) std::printf(" %.3f", all[0].distance[k]);
        if (rank >= 0) {
          std::printf(" | source");
          for (int k = 0; k < n; ++k) std::printf(" %.3f", all[rank].distance[k]);
        }
        std::printf("\n");
      }
    }
  }
  if (diagnose)
    std::printf("misses: source absent %d, partial %d, full but ranked past 4 %d\n", misses[0],
                misses[1], misses[2]);
  if (sequences > 0) {
    std::printf("\n%d sequences (2..4 sketches), source motion in the top 1 / top 4:\n", sequences);
    std::printf("%-32s top1 %6.1f%%  top4 %6.1f%%\n", "descriptor (paper)",
                100.0 * s_top1[0] / sequences, 100.0 * s_top4[0] / sequences);
    std::printf("%-32s top1 %6.1f%%  top4 %6.1f%%\n", "exact + fine (new default)",
                100.0 * s_top1[1] / sequences, 100.0 * s_top4[1] / sequences);
    std::printf("%-32s top1 %6.1f%%  top4 %6.1f%%\n", "exact + fine, same view only",
                100.0 * s_top1[2] / sequences, 100.0 * s_top4[2] / sequences);
    std::printf("%-32s top1 %6.1f%%  top4 %6.1f%%\n", "exact + fine, the --slack given",
                100.0 * s_top1[3] / sequences, 100.0 * s_top4[3] / sequences);
  }
  if (measures) {
    std::printf("\nfine-measure variants on the same 32 nearest points (distinct motions):\n");
    for (int mv = 0; mv < kMeasures; ++mv)
      std::printf("%-32s top1 %6.1f%%  top4 %6.1f%%\n", measure_names[mv],
                  100.0 * m_top1[mv] / queries, 100.0 * m_top4[mv] / queries);
  }
  return 0;
}
