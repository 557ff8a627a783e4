// SPDX-License-Identifier: MIT
// sketchmo-build: motion-capture files in, a posture bundle out (core/bundle/FORMAT.md).
#include <CLI/CLI.hpp>

#include <csignal>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>
#include <unistd.h>

#include "tools/builder/build_bundle.h"
#include "tools/builder/bundle_writer.h"

namespace {

// An interrupted build must not leave its temporary file behind (the bundle at --out is never
// touched before the final rename, so it needs no care). The path is computed before the
// handlers are installed; unlink() of a file not yet written fails harmlessly.
char g_temp_path[4096] = "";

void OnSignal(int sig) {
  if (g_temp_path[0]) ::unlink(g_temp_path);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

}  // namespace

// Exit statuses (also in --help and README "For animators").
constexpr int kExitBuilt = 0;          // the bundle is written, every input file went in
constexpr int kExitFailed = 1;         // no bundle written; a bundle already at --out is untouched
constexpr int kExitUsage = 2;          // bad command line
constexpr int kExitBuiltSkipping = 3;  // the bundle is written without the files skipped

constexpr const char* kExitHelp =
    "Exit status:\n"
    "  0  bundle written, no input file skipped\n"
    "  1  failed: no bundle written, a bundle already at --out is left as it was (with\n"
    "     --strict: any skipped file)\n"
    "  2  bad command line\n"
    "  3  bundle written, but some input files were skipped (each named on stderr as\n"
    "     'skipped: FILE:LINE: why', then 'built N motions; skipped M files: ...')\n"
    "Motion ids: SS_TT for a CMU trial name (02_01.amc), else the file name without its\n"
    "extensions (walk.bvh.gz -> walk); see tools/mocap/FORMATS.md.\n";

// "built 38 motions; skipped 2 files: a.bvh, b.bvh", the files listed up to a bound.
std::string Summary(std::size_t motions, const std::vector<std::string>& skipped) {
  std::string s = "built " + std::to_string(motions) + " motions; skipped " +
                  std::to_string(skipped.size()) + " files";
  constexpr std::size_t kListed = 20;
  for (std::size_t i = 0; i < skipped.size() && i < kListed; ++i)
    s += (i ? ", " : ": ") + skipped[i];
  if (skipped.size() > kListed) s += ", and " + std::to_string(skipped.size() - kListed) + " more";
  return s;
}

int main(int argc, char** argv) {
  sketchmo::builder::BuildOptions o;
  bool quiet = false;
  CLI::App app{"sketchmo-build: builds a posture bundle from motion capture (ASF/AMC, BVH; CMU's "
               "trials or any other file names)"};
  app.footer(kExitHelp);
  // Every option shows its default in --help; flags and options without one say it in words.
  app.option_defaults()->always_capture_default();
  app.add_option("inputs", o.inputs, "motion files, folders (searched recursively) or globs")
      ->required();
  app.add_option("--out,-o", o.out, "bundle to write")->required();
  app.add_option("--index", o.index_csv,
                 "descriptions and frame rates: CMU's index.csv or a sketchmo index keyed by "
                 "motion id (tools/mocap/MOTION_INDEX.md); default: the first index.csv(.gz) in "
                 "or beside an input folder, else none");
  app.add_option("--titles", o.titles_tsv,
                 "curated titles table (tools/builder/TITLES.md); default: a titles.tsv beside the "
                 "index or in an input folder, else none");
  app.add_flag("--no-titles{false}", o.curated_titles,
               "read no titles table: every title comes from the motion's description; "
               "default: off");
  app.add_flag("--no-search-index{false}", o.search_index,
               "store no search index: every start of the kiosk builds it from the points "
               "(core/bundle/FORMAT.md, \"Search index\"); default: off");
  app.add_option("--threads,-j", o.threads, "worker threads")->check(CLI::Range(1, 256));
  app.add_option("--dims", o.dims, "2GPD dimensions to select (783 keeps all)")
      ->check(CLI::Range(1, 783));
  app.add_flag("!--no-joint-coordinates", o.joint_coordinates,
               "select 2GPD dimensions only, as the paper does (default: the 22 joint "
               "coordinates follow them, core/descriptor/DESCRIPTOR.md)");
  app.add_flag("--select-highest", o.select_highest,
               "keep the largest Laplacian Scores (the paper's literal wording); default: off");
  app.add_option("--max-correlation", o.max_correlation,
                 "skip a dimension this correlated with one already selected (1 = off, the "
                 "plain Laplacian Score ranking)")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--keypose-error", o.keypose_error_m, "key-posture error bound, metres")
      ->check(CLI::PositiveNumber);
  app.add_flag("--every-frame", o.every_frame,
               "index every playback frame instead of key postures (scale tests); default: off");
  app.add_option("--playback-fps", o.playback_fps, "frame rate of stored playback")
      ->check(CLI::Range(1.0, 240.0));
  app.add_option("--distance-bins", o.params.distance_bins, "n_d");
  app.add_option("--angle-bins", o.params.angle_bins, "n_a");
  app.add_option("--direction-sectors", o.params.direction_sectors, "n_s (even)");
  app.add_option("--ls-k", o.ls_k, "neighbours in the Laplacian Score graph")
      ->check(CLI::Range(1, 100));
  app.add_option("--ls-samples", o.ls_samples, "(key posture, view) rows in the graph")
      ->check(CLI::Range(2, 20000));
  app.add_option("--seed", o.seed, "seed of the sample and perturbations");
  app.add_option("--pair-azimuth", o.pair_azimuth_deg, "degrees; 0 disables azimuth pairs");
  app.add_option("--pair-proportion", o.pair_proportion, "0 disables proportion pairs");
  bool no_consecutive = false;
  app.add_flag("--no-consecutive-pairs", no_consecutive,
               "no consecutive-key-posture pairs; default: off (they are made)");
  app.add_option("--labels", o.labels_csv,
                 "curator CSV of similar pairs (motion_a,time_a,motion_b,time_b); default: none");
  app.add_flag("--strict", o.strict,
               "any skipped input file (bad, unreadable, a clashing motion id) fails the build "
               "with exit status 1 and no bundle written; default: off (skipped files give exit "
               "status 3)");
  // Per-file limits (tools/mocap/FORMATS.md): a file past one is skipped with PATH:LINE: why.
  std::uint64_t max_file_mb = o.limits.max_file_bytes >> 20;
  std::uint64_t max_inflated_mb = o.limits.max_inflated_bytes >> 20;
  app.add_option("--max-file-mb", max_file_mb, "largest motion or skeleton file read, MiB")
      ->check(CLI::Range(1, 2047))
      ->capture_default_str();
  app.add_option("--max-inflated-mb", max_inflated_mb,
                 "largest text a .gz file may inflate to, MiB (a gzip bomb stops here)")
      ->check(CLI::Range(1, 2047))
      ->capture_default_str();
  app.add_option("--max-line-bytes", o.limits.max_line_bytes, "longest line in a file")
      ->check(CLI::Range(std::uint64_t{1024}, std::uint64_t{1} << 30))
      ->capture_default_str();
  app.add_option("--max-joints", o.limits.max_joints, "most ASF bones or BVH joints in a file")
      ->check(CLI::Range(12, 1000000))
      ->capture_default_str();
  app.add_option("--max-depth", o.limits.max_depth, "deepest joint chain from the root")
      ->check(CLI::Range(2, 1000000))
      ->capture_default_str();
  app.add_option("--max-channels", o.limits.max_channels,
                 "most values per frame (BVH channels, ASF dofs)")
      ->check(CLI::Range(1, 6000000))
      ->capture_default_str();
  app.add_option("--max-frames", o.limits.max_frames,
                 "most frames in one file, and playback frames of one motion")
      ->check(CLI::Range(1, 100000000))
      ->capture_default_str();
  app.add_flag("--quiet,-q", quiet, "no progress output; default: off");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11's own codes vary by kind; --help is not an error.
    return app.exit(e) == 0 ? kExitBuilt : kExitUsage;
  }
  o.limits.max_file_bytes = max_file_mb << 20;
  o.limits.max_inflated_bytes = max_inflated_mb << 20;
  o.pair_consecutive = !no_consecutive;
  o.progress = !quiet;

  std::snprintf(g_temp_path, sizeof g_temp_path, "%s",
                sketchmo::builder::BundleTempPath(o.out).c_str());
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  sketchmo::builder::BuildReport r;
  const sketchmo::Status built = sketchmo::builder::BuildBundle(o, &r);
  for (const std::string& s : r.skipped) std::fprintf(stderr, "skipped: %s\n", s.c_str());
  if (!built.ok()) {
    std::fprintf(stderr, "sketchmo-build: %s\n", built.error.c_str());
    return kExitFailed;
  }
  for (const auto& m : r.motions)
    std::printf("%-8s frames %6d  key postures %5d  max error %.4f m\n", m.id.c_str(),
                m.frames_in, m.keyposes, m.max_error_m);
  std::printf(
      "bundle %s\n  motions %zu (files skipped %zu), frames %lld, key postures %lld, index "
      "points %lld\n  selected dims %d, labelled pairs %d, largest key-posture error %.4f m\n"
      "  time %.2f s (parse %.2f, key postures %.2f, selection %.2f, descriptors %.2f, search "
      "index %.2f, write %.2f), peak memory %.1f MiB\n  content hash %s\n",
      o.out.c_str(), r.motions.size(), r.skipped.size(), r.frames, r.keyposes, r.points, r.dims,
      r.labelled_pairs, r.max_error_m, r.seconds_total, r.seconds_parse, r.seconds_keyposes,
      r.seconds_selection, r.seconds_descriptors, r.seconds_index, r.seconds_write,
      r.peak_rss_kib / 1024.0,
      r.content_hash.c_str());
  std::printf("  curated titles %d of %zu motions (%s)\n", r.curated_titles, r.motions.size(),
              r.titles_table.empty() ? "no titles table" : r.titles_table.c_str());
  std::fprintf(stderr, "sketchmo-build: %s\n", Summary(r.motions.size(), r.skipped_files).c_str());
  return r.skipped_files.empty() ? kExitBuilt : kExitBuiltSkipping;
}
