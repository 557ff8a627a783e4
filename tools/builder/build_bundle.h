// SPDX-License-Identifier: MIT
// The offline bundle builder: motion files in, a posture bundle (core/bundle/FORMAT.md) out.
// Used by the sketchmo-build command and by the tests and the evaluation.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/descriptor/descriptor.h"
#include "core/result/result.h"
#include "tools/mocap/motion.h"

namespace sketchmo::builder {

inline constexpr const char* kBuilderVersion = "sketchmo-build 1";

struct BuildOptions {
  std::vector<std::string> inputs;  // files, folders (searched recursively) or glob patterns
  std::string out;                  // bundle path
  // Descriptions and frame rates (tools/mocap/MOTION_INDEX.md: CMU's index.csv or a sketchmo
  // index keyed by motion id); "" = the first index.csv(.gz) in or beside an input folder.
  std::string index_csv;
  // Curated titles (TITLES.md); "" = a titles.tsv beside the index or in an input folder.
  std::string titles_tsv;
  bool curated_titles = true;       // false: no titles table is read (titles from descriptions)
  bool search_index = true;         // store the engine's search index (FORMAT.md "Search index")
  int threads = 2;
  // Selected 2GPD dimensions; 783 or more keeps all. 30, with the joint coordinates beside
  // them: as accurate as 50 or 81 on evaluation seeds 7 and 11 and the fastest of the three
  // (docs/eval/FINDINGS.md, "The pool's features"); the paper's 81 without them.
  int dims = 30;
  // Append the 22 joint coordinates to the selected 2GPD dims (core/descriptor/DESCRIPTOR.md
  // "Joint coordinates"): the pool then follows the joints that the re-ranking fits.
  // false: the paper's 2GPD-only bundle.
  bool joint_coordinates = true;
  bool select_highest = false;      // keep the largest Laplacian Scores (the paper's wording)
  // Skip a dimension whose |correlation| with one already selected reaches this; 1 = off.
  // 0.9 chosen on evaluation seeds 2 and 3 and the query benchmark (docs/eval/FINDINGS.md):
  // 0.75 is about 1 point more accurate but takes the default bundle's query p99 past 1 ms.
  double max_correlation = 0.9;
  double keypose_error_m = 0.05;    // key-posture error bound
  bool every_frame = false;         // index every playback frame instead of key postures
  double playback_fps = 30;
  DescriptorParams params;
  // Laplacian Score graph and sample.
  int ls_k = 5;
  int ls_samples = 2400;            // (key posture, view) rows sampled for the graph
  std::uint64_t seed = 1;
  // Automatic labelled similar pairs (docs/METHOD.md §3); each source switchable.
  double pair_azimuth_deg = 5;      // same posture at an azimuth this far off; 0 = off
  double pair_proportion = 0.15;    // same posture with bone lengths scaled by up to this; 0 = off
  bool pair_consecutive = true;     // consecutive key postures closer than 2x the error bound
  std::string labels_csv;           // curator pairs: motion_a,time_a,motion_b,time_b
  bool strict = false;              // any skipped input file fails the build: no bundle written
  // Per input file (tools/mocap/FORMATS.md "Limits"); max_frames also bounds a motion's
  // playback frames. A file past a limit is skipped like any bad file.
  mocap::ImportLimits limits;
  bool progress = true;             // progress on stderr
};

struct MotionReport {
  std::string id;
  int frames_in = 0;
  int keyposes = 0;
  double max_error_m = 0;
};

struct BuildReport {
  std::vector<MotionReport> motions;
  std::vector<std::string> skipped;        // "file:line: what" of each skipped input file
  std::vector<std::string> skipped_files;  // the same files' paths, in the same order
  long long frames = 0, keyposes = 0, points = 0;
  int dims = 0;
  int labelled_pairs = 0;
  int curated_titles = 0;                 // motions built with a title from the table
  std::string titles_table;               // the table read, "" for none
  double max_error_m = 0;
  double seconds_parse = 0, seconds_keyposes = 0, seconds_descriptors = 0, seconds_selection = 0,
         seconds_index = 0, seconds_write = 0, seconds_total = 0;
  long peak_rss_kib = 0;
  std::string content_hash;
};

// Builds the bundle at options.out (written to a temporary file and renamed into place only
// when complete). Fails on a fatal problem: no input, no motion imported, a bad labels file, a
// skipped input file with strict, or a write failure. Files skipped without strict are in
// report->skipped and report->skipped_files, which are filled whether the build fails or not.
Status BuildBundle(const BuildOptions& options, BuildReport* report);

struct InputFile {
  std::string path;  // as found
  std::string name;  // relative to the folder argument it was found under (or the file name)
};

// Files that `inputs` name, sorted by name then path: every .amc/.bvh (optionally .gz) found.
// Fails when an input does not exist or a pattern matches nothing.
Result<std::vector<InputFile>> ExpandInputs(const std::vector<std::string>& inputs);

}  // namespace sketchmo::builder
