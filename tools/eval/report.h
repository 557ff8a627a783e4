// SPDX-License-Identifier: MIT
// sketchmo-eval's outputs: counts per method and breakdown, the results CSV (RESULTS.md beside
// this file), hand-written SVG plots and the markdown report.
#pragma once

#include <string>
#include <vector>

#include "core/result/result.h"
#include "tools/eval/evaluation.h"

namespace sketchmo::eval {

// Version 2: the strict threshold, rare-posture, posture-equivalent sequence, habit and
// sequence-length rows (RESULTS.md). ReadResults reads versions 1 and 2.
inline constexpr int kResultsVersion = 2;
inline constexpr int kOldestResultsVersion = 1;

// Counts over a subset of the queries.
struct Tally {
  int n = 0, refused = 0, top1 = 0, top4 = 0, strict4 = 0, same1 = 0, same4 = 0, several4 = 0;
  int view1 = 0, view4 = 0;
  int tight1 = 0, tight4 = 0;            // at the strict threshold (strict4: labels as drawn)
  int rare_n = 0, rare1 = 0, rare4 = 0;  // rare postures only
  int strokes_min = 0, strokes_max = 0;  // strokes drawn per sketch (0 when unknown)
  int seq_n = 0, seq_refused = 0, seq1 = 0, seq4 = 0;
  int seq_equiv1 = 0, seq_equiv4 = 0;           // a posture-equivalent motion among the first 1 / 4
  std::vector<double> best_error, first_error;  // per single query, for other thresholds
  void AddSingle(const SingleQuery& q, const SingleOutcome& s);
  void AddSequence(const SequenceQuery& q, int rank, int equiv_rank);
};

// The tally of a method's result over all its queries (sequences only when it ran them).
Tally TallyOf(const std::vector<SingleQuery>& singles, const std::vector<SequenceQuery>& sequences,
              const MethodResult& result);

// A percentage and its 95% normal-approximation half width, e.g. "95.3 ±1.3".
std::string Percent(int hits, int n, bool with_interval = false);

// One row of the tuning table: a build option changed, the default method's figures.
struct TuneRow {
  std::string variant, setting;
  Tally tally;
  double build_seconds = 0;
  std::string note;  // e.g. the refusals by reason (habit rows)
};

struct ReportInput {
  std::string command;      // the exact regeneration command
  std::string bundle_note;  // what the bundle is
  EvalOptions options;
  std::vector<SingleQuery> singles;
  std::vector<SequenceQuery> sequences;
  std::vector<std::string> categories;  // per motion, space-separated ("" = none)
  std::vector<MethodResult> methods;    // methods[0] is the default (kiosk) method
  std::vector<MethodResult> sweep;      // LS smallest at growing dims
  std::vector<TuneRow> tune;
  std::vector<TuneRow> ablation;  // the default method with one distortion off
  std::vector<TuneRow> habits;    // the default method on each drawing habit (HabitRow)
  std::string habit = "paper";    // the habit of the main queries
  double oracle = 0;
  std::string notes;  // extra lines for the report (checks, mismatches)
};

// One row of results.csv (RESULTS.md).
struct ResultRow {
  std::string section, method;
  int dims = 0;
  std::string group;
  int n = 0;
  std::string metric;
  double value = 0;
};

struct ResultsFile {
  int version = 0;  // kOldestResultsVersion..kResultsVersion
  std::vector<ResultRow> rows;
};

// Reads a results.csv of version kOldestResultsVersion..kResultsVersion; fails with
// "PATH:LINE: what" on another version or a bad row.
Result<ResultsFile> ReadResults(const std::string& path);

// Writes results.csv, sweep.svg, view_offset.svg and report.md into `dir` (created). Fails
// when a file cannot be written.
Status WriteReport(const std::string& dir, const ReportInput& in);

}  // namespace sketchmo::eval
