// SPDX-License-Identifier: MIT
#include "tools/eval/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace sketchmo::eval {
namespace {

constexpr int kOffsetBins = 5;  // 4.5-degree bins over [0, 22.5]
int OffsetBin(double deg) { return std::min(kOffsetBins - 1, static_cast<int>(deg / 4.5)); }
std::string OffsetLabel(int b) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f-%.1f", 4.5 * b, 4.5 * (b + 1));
  return buf;
}

double Share(int hits, int n) { return n ? static_cast<double>(hits) / n : 0; }

// Acceptance thresholds (body heights) of the sensitivity table.
constexpr double kThresholds[] = {0.05, 0.075, 0.08, 0.1, 0.15, 0.2};
int Below(const std::vector<double>& v, double thr) {
  return static_cast<int>(std::count_if(v.begin(), v.end(), [&](double e) { return e <= thr; }));
}

std::vector<std::string> Words(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string w; in >> w;) out.push_back(w);
  if (out.empty()) out.push_back("other");
  return out;
}

int EquivRank(const MethodResult& m, std::size_t i) {
  return i < m.seq_equiv_rank.size() ? m.seq_equiv_rank[i] : 0;
}

Tally Total(const ReportInput& in, const MethodResult& m) {
  return TallyOf(in.singles, in.sequences, m);
}

std::map<std::string, Tally> ByCategory(const ReportInput& in, const MethodResult& m) {
  std::map<std::string, Tally> out;
  for (std::size_t i = 0; i < in.singles.size(); ++i)
    for (const std::string& w :
         Words(in.categories[static_cast<std::size_t>(in.singles[i].motion)]))
      out[w].AddSingle(in.singles[i], m.single[i]);
  for (std::size_t i = 0; i < m.seq_rank.size(); ++i)
    for (const std::string& w :
         Words(in.categories[static_cast<std::size_t>(in.sequences[i].motion)]))
      out[w].AddSequence(in.sequences[i], m.seq_rank[i], EquivRank(m, i));
  return out;
}

// Sequences by their number of sketches.
std::map<int, Tally> ByLength(const ReportInput& in, const MethodResult& m) {
  std::map<int, Tally> out;
  for (std::size_t i = 0; i < m.seq_rank.size() && i < in.sequences.size(); ++i)
    out[static_cast<int>(in.sequences[i].frames.size())].AddSequence(in.sequences[i], m.seq_rank[i],
                                                                     EquivRank(m, i));
  return out;
}

std::vector<Tally> ByOffset(const ReportInput& in, const MethodResult& m) {
  std::vector<Tally> out(kOffsetBins);
  for (std::size_t i = 0; i < in.singles.size(); ++i)
    out[static_cast<std::size_t>(OffsetBin(in.singles[i].view_offset_deg))].AddSingle(in.singles[i],
                                                                                      m.single[i]);
  return out;
}

// Long-format CSV rows: section,method,dims,group,n,metric,value.
void CsvTally(std::ostream& o, const std::string& section, const std::string& method, int dims,
              const std::string& group, const Tally& t) {
  auto row = [&](const char* metric, int hits, int n) {
    o << section << ',' << method << ',' << dims << ',' << group << ',' << n << ',' << metric << ','
      << Share(hits, n) << '\n';
  };
  if (t.n) {
    row("single_top1", t.top1, t.n);
    row("single_top4", t.top4, t.n);
    row("single_top4_strict_labels", t.strict4, t.n);
    row("same_motion_top1", t.same1, t.n);
    row("same_motion_top4", t.same4, t.n);
    row("single_top4_several_per_motion", t.several4, t.n);
    row("refused", t.refused, t.n);
    row("view_top1", t.view1, t.n);
    row("view_top4", t.view4, t.n);
    row("single_top1_at_strict", t.tight1, t.n);
    row("single_top4_at_strict", t.tight4, t.n);
    if (t.rare_n) {
      row("rare_top1", t.rare1, t.rare_n);
      row("rare_top4", t.rare4, t.rare_n);
    }
    for (double thr : kThresholds) {
      char top1[40], top4[40];  // (snprintf: GCC 12 warns falsely on string +, -Wrestrict)
      std::snprintf(top1, sizeof top1, "single_top1@%g", thr);
      std::snprintf(top4, sizeof top4, "single_top4@%g", thr);
      row(top1, Below(t.first_error, thr), t.n);
      row(top4, Below(t.best_error, thr), t.n);
    }
  }
  if (t.seq_n) {
    row("sequence_refused", t.seq_refused, t.seq_n);
    row("sequence_top1", t.seq1, t.seq_n);
    row("sequence_top4", t.seq4, t.seq_n);
    row("sequence_equiv_top1", t.seq_equiv1, t.seq_n);
    row("sequence_equiv_top4", t.seq_equiv4, t.seq_n);
  }
}

std::string Svg(double w, double h) {
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%g\" height=\"%g\" "
                "font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%%\" "
                "height=\"100%%\" fill=\"white\"/>\n",
                w, h);
  return buf;
}

struct Series {
  std::string label, colour;
  std::vector<std::pair<double, double>> points;  // x, y in [0, 1]
  bool dashed = false;
};

// A line plot with axes, y in [y_lo, 100] percent; `x_of` maps data x to [0, 1].
template <typename XMap>
std::string LinePlot(const std::string& title, const std::string& x_label,
                     const std::vector<std::pair<double, std::string>>& x_ticks, XMap x_of,
                     double y_lo, const std::vector<Series>& series) {
  const double W = 720, H = 420, L = 60, R = 200, T = 36, B = 50;
  const double pw = W - L - R, ph = H - T - B;
  auto X = [&](double x) { return L + pw * x_of(x); };
  auto Y = [&](double y) { return T + ph * (1 - (100 * y - y_lo) / (100 - y_lo)); };
  std::ostringstream s;
  s << Svg(W, H);
  s << "<text x=\"" << L << "\" y=\"20\" font-size=\"14\">" << title << "</text>\n";
  for (double y = y_lo; y <= 100.01; y += 10) {
    s << "<line x1=\"" << L << "\" x2=\"" << L + pw << "\" y1=\"" << Y(y / 100) << "\" y2=\""
      << Y(y / 100) << "\" stroke=\"#ddd\"/>\n";
    s << "<text x=\"" << L - 6 << "\" y=\"" << Y(y / 100) + 4 << "\" text-anchor=\"end\">" << y
      << "%</text>\n";
  }
  for (const auto& [x, label] : x_ticks)
    s << "<text x=\"" << X(x) << "\" y=\"" << T + ph + 16 << "\" text-anchor=\"middle\">" << label
      << "</text>\n";
  s << "<text x=\"" << L + pw / 2 << "\" y=\"" << H - 12 << "\" text-anchor=\"middle\">" << x_label
    << "</text>\n";
  s << "<rect x=\"" << L << "\" y=\"" << T << "\" width=\"" << pw << "\" height=\"" << ph
    << "\" fill=\"none\" stroke=\"black\"/>\n";
  for (std::size_t i = 0; i < series.size(); ++i) {
    const Series& se = series[i];
    s << "<polyline fill=\"none\" stroke=\"" << se.colour << "\" stroke-width=\"2\""
      << (se.dashed ? " stroke-dasharray=\"6,4\"" : "") << " points=\"";
    for (const auto& [x, y] : se.points) s << X(x) << ',' << Y(std::max(y, y_lo / 100)) << ' ';
    s << "\"/>\n";
    if (!se.dashed)
      for (const auto& [x, y] : se.points)
        s << "<circle cx=\"" << X(x) << "\" cy=\"" << Y(std::max(y, y_lo / 100))
          << "\" r=\"3\" fill=\"" << se.colour << "\"/>\n";
    const double ly = T + 10 + 18 * static_cast<double>(i);
    s << "<line x1=\"" << L + pw + 10 << "\" x2=\"" << L + pw + 34 << "\" y1=\"" << ly << "\" y2=\""
      << ly << "\" stroke=\"" << se.colour << "\" stroke-width=\"2\""
      << (se.dashed ? " stroke-dasharray=\"6,4\"" : "") << "/>\n";
    s << "<text x=\"" << L + pw + 40 << "\" y=\"" << ly + 4 << "\">" << se.label << "</text>\n";
  }
  s << "</svg>\n";
  return s.str();
}

Status WriteFile(const std::filesystem::path& p, const std::string& text) {
  std::ofstream f(p);
  f << text;
  f.close();
  if (!f) return Status::Fail(p.string() + ": cannot write");
  return Status::Ok();
}

const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd",
                          "#ff7f0e", "#8c564b", "#e377c2", "#7f7f7f"};

}  // namespace

void Tally::AddSingle(const SingleQuery& q, const SingleOutcome& s) {
  ++n;
  refused += !q.labelled;
  top1 += s.top1;
  top4 += s.top4;
  strict4 += s.top4_strict;
  same1 += s.same1;
  same4 += s.same4;
  several4 += s.top4_several;
  view1 += s.view1;
  view4 += s.view4;
  tight1 += s.tight1;
  tight4 += s.tight4;
  if (q.rare) {
    ++rare_n;
    rare1 += s.top1;
    rare4 += s.top4;
  }
  if (q.strokes > 0) {
    strokes_min = n == 1 || !strokes_min ? q.strokes : std::min(strokes_min, q.strokes);
    strokes_max = std::max(strokes_max, q.strokes);
  }
  best_error.push_back(s.best_error);
  first_error.push_back(s.first_error);
}

void Tally::AddSequence(const SequenceQuery& q, int rank, int equiv_rank) {
  ++seq_n;
  seq_refused += !q.labelled;
  seq1 += rank == 1;
  seq4 += rank >= 1 && rank <= 4;
  seq_equiv1 += equiv_rank == 1;
  seq_equiv4 += equiv_rank >= 1 && equiv_rank <= 4;
}

Tally TallyOf(const std::vector<SingleQuery>& singles, const std::vector<SequenceQuery>& sequences,
              const MethodResult& m) {
  Tally t;
  for (std::size_t i = 0; i < singles.size() && i < m.single.size(); ++i)
    t.AddSingle(singles[i], m.single[i]);
  for (std::size_t i = 0; i < sequences.size() && i < m.seq_rank.size(); ++i)
    t.AddSequence(sequences[i], m.seq_rank[i], EquivRank(m, i));
  return t;
}

std::string Percent(int hits, int n, bool with_interval) {
  if (!n) return "-";
  const double p = Share(hits, n);
  char buf[48];
  if (with_interval) {
    std::snprintf(buf, sizeof buf, "%.1f ±%.1f", 100 * p, 196 * std::sqrt(p * (1 - p) / n));
  } else {
    std::snprintf(buf, sizeof buf, "%.1f", 100 * p);
  }
  return buf;
}

Result<ResultsFile> ReadResults(const std::string& path) {
  auto fail = [&](int line, const std::string& what) {
    return Result<ResultsFile>::Fail(path + ":" + std::to_string(line) + ": " + what);
  };
  std::ifstream f(path);
  if (!f) return fail(0, "cannot open");
  std::string line;
  const std::string magic = "# sketchmo-eval results ";
  if (!std::getline(f, line) || line.rfind(magic, 0) != 0)
    return fail(1, "not a sketchmo-eval results file");
  // Version 2 added sections and metrics, not columns: version 1 rows read the same.
  const std::string v = line.substr(magic.size());
  int found = 0;
  for (int k = kOldestResultsVersion; k <= kResultsVersion; ++k)
    if (v == std::to_string(k)) found = k;
  if (!found) {
    return fail(1, "results version " + v + ", this reader reads " +
                       std::to_string(kOldestResultsVersion) + " to " +
                       std::to_string(kResultsVersion));
  }
  ResultsFile file;
  file.version = found;
  std::getline(f, line);  // header
  for (int n = 3; std::getline(f, line); ++n) {
    std::vector<std::string> c;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) c.push_back(cell);
    ResultRow r;
    char* end = nullptr;
    if (c.size() != 7) return fail(n, "expected 7 fields");
    r.section = c[0], r.method = c[1], r.dims = std::atoi(c[2].c_str()), r.group = c[3];
    r.n = std::atoi(c[4].c_str()), r.metric = c[5], r.value = std::strtod(c[6].c_str(), &end);
    if (c[6].empty() || *end) return fail(n, "value is not a number");
    file.rows.push_back(r);
  }
  return Result<ResultsFile>::Ok(std::move(file));
}

Status WriteReport(const std::string& dir, const ReportInput& in) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return Status::Fail(dir + ": " + ec.message());
  const MethodResult& main = in.methods.front();

  // CSV of every figure.
  std::ostringstream csv;
  csv << "# sketchmo-eval results " << kResultsVersion << "\n";
  csv << "section,method,dims,group,n,metric,value\n";
  for (const MethodResult& m : in.methods)
    CsvTally(csv, "summary", m.name, m.dims, "all", Total(in, m));
  for (const MethodResult& m : in.sweep)
    CsvTally(csv, "sweep", m.name, m.dims, "all", Total(in, m));
  for (const MethodResult& m : in.methods)
    for (const auto& [cat, t] : ByCategory(in, m))
      CsvTally(csv, "category", m.name, m.dims, cat, t);
  for (const MethodResult& m : in.methods) {
    const std::vector<Tally> off = ByOffset(in, m);
    for (int b = 0; b < kOffsetBins; ++b)
      CsvTally(csv, "view_offset", m.name, m.dims, OffsetLabel(b),
               off[static_cast<std::size_t>(b)]);
  }
  for (const TuneRow& t : in.tune) CsvTally(csv, "tune", t.variant, 0, t.setting, t.tally);
  for (const TuneRow& t : in.ablation) CsvTally(csv, "ablation", t.variant, 0, t.setting, t.tally);
  for (const TuneRow& t : in.habits)
    CsvTally(csv, "habit", t.variant, main.dims, t.setting, t.tally);
  for (const MethodResult& m : in.methods)
    for (const auto& [len, t] : ByLength(in, m))
      CsvTally(csv, "sequence_length", m.name, m.dims, std::to_string(len), t);
  csv << "protocol,oracle,0,all," << in.singles.size() << ",acceptable_keypose_exists," << in.oracle
      << '\n';
  {
    const int rare = static_cast<int>(std::count_if(in.singles.begin(), in.singles.end(),
                                                    [](const SingleQuery& q) { return q.rare; }));
    csv << "protocol,rarity,0,all," << in.singles.size() << ",rare_queries,"
        << Share(rare, static_cast<int>(in.singles.size())) << '\n';
  }
  if (Status s = WriteFile(fs::path(dir) / "results.csv", csv.str()); !s.ok()) return s;

  // Dimension sweep plot: LS smallest at each size, baselines as dashed levels.
  if (!in.sweep.empty()) {
    auto x_of = [](double d) { return std::log(d / 10) / std::log(783.0 / 10); };
    std::vector<Series> series(2);
    series[0] = {"LS smallest, top-4", kColours[0], {}, false};
    series[1] = {"LS smallest, top-1", kColours[1], {}, false};
    for (const MethodResult& m : in.sweep) {
      const Tally t = Total(in, m);
      series[0].points.push_back({m.dims, Share(t.top4, t.n)});
      series[1].points.push_back({m.dims, Share(t.top1, t.n)});
    }
    for (std::size_t i = 1; i < in.methods.size() && series.size() < 8; ++i) {
      const Tally t = Total(in, in.methods[i]);
      series.push_back({in.methods[i].name + " top-4",
                        kColours[series.size()],
                        {{10, Share(t.top4, t.n)}, {783, Share(t.top4, t.n)}},
                        true});
    }
    std::vector<std::pair<double, std::string>> ticks;
    for (int d : {10, 20, 40, 81, 160, 320, 783}) ticks.push_back({d, std::to_string(d)});
    if (Status s = WriteFile(fs::path(dir) / "sweep.svg",
                             LinePlot("Single-posture success vs selected dimensions",
                                      "selected dimensions (log scale)", ticks, x_of, 0, series));
        !s.ok())
      return s;
  }
  {
    std::vector<Series> series;
    for (std::size_t i = 0; i < in.methods.size() && i < 8; ++i) {
      Series s{in.methods[i].name + " top-4", kColours[i], {}, false};
      const std::vector<Tally> off = ByOffset(in, in.methods[i]);
      for (int b = 0; b < kOffsetBins; ++b) {
        const Tally& t = off[static_cast<std::size_t>(b)];
        s.points.push_back({4.5 * b + 2.25, Share(t.top4, t.n)});
      }
      series.push_back(s);
    }
    std::vector<std::pair<double, std::string>> ticks;
    for (int b = 0; b < kOffsetBins; ++b) ticks.push_back({4.5 * b + 2.25, OffsetLabel(b)});
    if (Status s = WriteFile(fs::path(dir) / "view_offset.svg",
                             LinePlot(
                                 "Single-posture top-4 success by query azimuth offset",
                                 "degrees from the nearest of the 8 database views", ticks,
                                 [](double x) { return x / 22.5; }, 0, series));
        !s.ok())
      return s;
  }

  // Markdown report.
  std::ostringstream md;
  md << "# sketchmo evaluation\n\nRegenerate (from the repository root, Release build):\n\n    "
     << in.command << "\n\n";
  md << "Protocol: `tools/eval/EVAL.md`; sketch simulator: `tools/eval/SIMULATOR.md`; every "
        "figure below is in `results.csv` (format `tools/eval/RESULTS.md`).\n\n";
  md << "- bundle: " << in.bundle_note << "\n";
  md << "- seed " << in.options.seed << ", " << in.singles.size() << " single-posture queries, "
     << in.sequences.size() << " sequence queries (2-4 postures at least "
     << in.options.sequence_gap_s << " s apart)\n";
  md << "- acceptable: mean joint error <= " << in.options.accept_error
     << " body heights after root and yaw alignment (any left/right labelling); same motion: "
        "within ±"
     << in.options.same_motion_s << " s\n";
  {
    const SimulatorParams& sp = in.options.sim;
    const int rare = static_cast<int>(std::count_if(in.singles.begin(), in.singles.end(),
                                                    [](const SingleQuery& q) { return q.rare; }));
    md << "- views: azimuth uniform on the circle, elevation uniform in [" << sp.elevation_min_deg
       << "°, " << sp.elevation_max_deg << "°]; drawing habit of the main queries: " << in.habit
       << "\n";
    md << "- strict threshold: " << in.options.strict_accept_error
       << " body heights; rare postures: fewer than " << 100 * in.options.rare_share << "% of "
       << in.options.rarity_draws << " random key postures acceptable (" << rare << " of "
       << in.singles.size() << " queries)\n";
  }
  md << "- ceiling: for "
     << Percent(static_cast<int>(std::lround(in.oracle * in.singles.size())),
                static_cast<int>(in.singles.size()))
     << "% of queries some key posture of the bundle is acceptable\n";
  md << in.notes << "\n";
  md << "## Summary\n\nSingle: an acceptable posture (3D) among the first 1 / 4 candidates "
        "(one per motion); refused sketches count as failures. 2D view: the candidate seen from "
        "its database view within the threshold of the target seen from the query's view.\n\n"
        "| method | dims | single top-1 % | single top-4 % (95% CI) | top-4, labels "
        "as drawn % | 2D view top-4 % | same motion ±0.5 s top-4 % | top-4 several per motion % "
        "| sequence top-1 % | sequence top-4 % (95% CI) | refused % (single / sequence) | "
        "seconds |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const MethodResult& m : in.methods) {
    const Tally t = Total(in, m);
    char secs[16];
    std::snprintf(secs, sizeof secs, "%.1f", m.seconds);
    md << "| " << m.name << " | " << m.dims << " | " << Percent(t.top1, t.n) << " | "
       << Percent(t.top4, t.n, true) << " | " << Percent(t.strict4, t.n) << " | "
       << Percent(t.view4, t.n) << " | " << Percent(t.same4, t.n) << " | "
       << Percent(t.several4, t.n) << " | " << Percent(t.seq1, t.seq_n) << " | "
       << Percent(t.seq4, t.seq_n, true) << " | " << Percent(t.refused, t.n) << " / "
       << Percent(t.seq_refused, t.seq_n) << " | " << secs << " |\n";
  }
  md << "\n### Stricter measures (top-1 / top-4 %)\n\nStrict: the threshold "
     << in.options.strict_accept_error
     << ". Rare: only the rare postures. Sequences: the source motion, or a posture-equivalent "
        "motion (one that holds every drawn posture in order, 3D test per posture; the source "
        "motion counts).\n\n| method | ranking | single | single @strict | rare (n) | sequence, "
        "source motion | sequence, posture-equivalent |\n|---|---|---|---|---|---|---|\n";
  for (const MethodResult& m : in.methods) {
    const Tally t = Total(in, m);
    md << "| " << m.name << " | " << RankingName(m.ranking) << " | " << Percent(t.top1, t.n)
       << " / " << Percent(t.top4, t.n) << " | " << Percent(t.tight1, t.n) << " / "
       << Percent(t.tight4, t.n) << " | " << Percent(t.rare1, t.rare_n) << " / "
       << Percent(t.rare4, t.rare_n) << " (" << t.rare_n << ") | " << Percent(t.seq1, t.seq_n)
       << " / " << Percent(t.seq4, t.seq_n) << " | " << Percent(t.seq_equiv1, t.seq_n) << " / "
       << Percent(t.seq_equiv4, t.seq_n) << " |\n";
  }
  md << "\n### Acceptance threshold sensitivity (single top-1 / top-4 %)\n\n| method |";
  for (double thr : kThresholds) md << " <= " << thr << " |";
  md << "\n|---|";
  for (std::size_t i = 0; i < std::size(kThresholds); ++i) md << "---|";
  md << "\n";
  for (const MethodResult& m : in.methods) {
    const Tally t = Total(in, m);
    md << "| " << m.name << " |";
    for (double thr : kThresholds)
      md << ' ' << Percent(Below(t.first_error, thr), t.n) << " / "
         << Percent(Below(t.best_error, thr), t.n) << " |";
    md << "\n";
  }
  md << "\n![single-posture success vs dimensions](sweep.svg)\n\n";
  if (!in.sweep.empty()) {
    md << "## Dimension sweep (LS smallest, single postures)\n\n| dims | single top-1 % | "
          "single top-4 % | 2D view top-4 % |\n|---|---|---|---|\n";
    for (const MethodResult& m : in.sweep) {
      const Tally t = Total(in, m);
      md << "| " << m.dims << " | " << Percent(t.top1, t.n) << " | " << Percent(t.top4, t.n)
         << " | " << Percent(t.view4, t.n) << " |\n";
    }
    md << "\n";
  }
  md << "## By view offset (single top-1 / top-4 %)\n\n![accuracy by view "
        "offset](view_offset.svg)\n\n"
        "| method |";
  for (int b = 0; b < kOffsetBins; ++b) md << ' ' << OffsetLabel(b) << "° |";
  md << "\n|---|";
  for (int b = 0; b < kOffsetBins; ++b) md << "---|";
  md << "\n";
  for (const MethodResult& m : in.methods) {
    md << "| " << m.name << " |";
    for (const Tally& t : ByOffset(in, m))
      md << ' ' << Percent(t.top1, t.n) << " / " << Percent(t.top4, t.n) << " (" << t.n << ") |";
    md << "\n";
  }
  md << "\n## By category (" << main.name
     << ")\n\nA motion counts in every category its description matches.\n\n| category | "
        "queries | single top-1 % | single top-4 % | sequences | sequence top-1 / top-4 % |\n"
        "|---|---|---|---|---|---|\n";
  for (const auto& [cat, t] : ByCategory(in, main))
    md << "| " << cat << " | " << t.n << " | " << Percent(t.top1, t.n) << " | "
       << Percent(t.top4, t.n) << " | " << t.seq_n << " | " << Percent(t.seq1, t.seq_n) << " / "
       << Percent(t.seq4, t.seq_n) << " |\n";
  {
    const std::map<int, Tally> lengths = ByLength(in, main);
    if (!lengths.empty()) {
      md << "\n## Sequences by length (" << main.name
         << ")\n\n| sketches | sequences | source motion top-1 % | source motion top-4 % | "
            "posture-equivalent top-1 % | posture-equivalent top-4 % | refused % |\n"
            "|---|---|---|---|---|---|---|\n";
      for (const auto& [len, t] : lengths)
        md << "| " << len << " | " << t.seq_n << " | " << Percent(t.seq1, t.seq_n) << " | "
           << Percent(t.seq4, t.seq_n) << " | " << Percent(t.seq_equiv1, t.seq_n) << " | "
           << Percent(t.seq_equiv4, t.seq_n) << " | " << Percent(t.seq_refused, t.seq_n) << " |\n";
    }
  }
  if (!in.habits.empty()) {
    md << "\n## Drawing habits (" << main.name
       << "; same frames and views, each habit alone, then the natural mix)\n\nEach row draws "
          "every query in one habit (SIMULATOR.md §Habits); the paper row is the paper's five "
          "strokes, body first. Refused sketches count as failures.\n\n| habit | strokes | "
          "single top-1 % | single top-4 % | @strict top-1 / top-4 % | rare top-1 / top-4 % | "
          "refused % | "
          "sequence top-1 / top-4 % (source) | sequence top-1 / top-4 % (posture-equivalent) | "
          "sequences refused % |\n"
          "|---|---|---|---|---|---|---|---|---|---|\n";
    for (const TuneRow& r : in.habits) {
      const Tally& t = r.tally;
      char strokes[32];  // (snprintf: GCC 12 warns falsely on string +, -Wrestrict)
      std::snprintf(strokes, sizeof strokes, t.strokes_max != t.strokes_min ? "%d-%d" : "%d",
                    t.strokes_min, t.strokes_max);
      md << "| " << r.setting << " | " << strokes << " | " << Percent(t.top1, t.n) << " | "
         << Percent(t.top4, t.n) << " | " << Percent(t.tight1, t.n) << " / "
         << Percent(t.tight4, t.n) << " | " << Percent(t.rare1, t.rare_n) << " / "
         << Percent(t.rare4, t.rare_n) << " | " << Percent(t.refused, t.n) << " | "
         << Percent(t.seq1, t.seq_n) << " / " << Percent(t.seq4, t.seq_n) << " | "
         << Percent(t.seq_equiv1, t.seq_n) << " / " << Percent(t.seq_equiv4, t.seq_n) << " | "
         << Percent(t.seq_refused, t.seq_n) << " |\n";
    }
    // Issue 11's bar: every habit within 1 point of the paper row, refusals <= 1 % overall.
    const Tally& paper = in.habits.front().tally;
    double gap = 0;
    std::string worst = "-";
    int refused = 0, n = 0;
    for (const TuneRow& r : in.habits) {
      const double d = 100 * (Share(paper.top4, paper.n) - Share(r.tally.top4, r.tally.n));
      if (d > gap) gap = d, worst = r.setting;
      refused += r.tally.refused, n += r.tally.n;
    }
    char line[160];
    std::snprintf(line, sizeof line,
                  "\nLargest drop from the %s row in single top-4: %.1f points (%s); refused over "
                  "all habit rows: %.1f %%.\n",
                  in.habits.front().setting.c_str(), gap, worst.c_str(), 100 * Share(refused, n));
    md << line;
    md << "\nRefusals by reason (single queries):\n\n";
    for (const TuneRow& r : in.habits) md << "- " << r.setting << ": " << r.note << "\n";
  }
  if (!in.tune.empty()) {
    md << "\n## Build options (the default method rebuilt with one option changed)\n\n| option "
          "| setting | single top-1 % | single top-4 % | same motion top-4 % | top-4 several "
          "per motion % | sequence top-1 / top-4 % | build s "
          "|\n|---|---|---|---|---|---|---|---|\n";
    for (const TuneRow& r : in.tune) {
      char secs[16];
      std::snprintf(secs, sizeof secs, "%.1f", r.build_seconds);
      const Tally& t = r.tally;
      md << "| " << r.variant << " | " << r.setting << " | " << Percent(t.top1, t.n) << " | "
         << Percent(t.top4, t.n) << " | " << Percent(t.same4, t.n) << " | "
         << Percent(t.several4, t.n) << " | " << Percent(t.seq1, t.seq_n) << " / "
         << Percent(t.seq4, t.seq_n) << " | " << secs << " |\n";
    }
  }
  if (!in.ablation.empty()) {
    md << "\n## Simulator ablation (the default method; one distortion off, same frames, "
          "views and other draws)\n\n| simulator | single top-1 % | single top-4 % | refused % "
          "| sequence top-1 / top-4 % |\n|---|---|---|---|---|\n";
    for (const TuneRow& r : in.ablation) {
      const Tally& t = r.tally;
      md << "| " << r.setting << " | " << Percent(t.top1, t.n) << " | " << Percent(t.top4, t.n)
         << " | " << Percent(t.refused, t.n) << " | " << Percent(t.seq1, t.seq_n) << " / "
         << Percent(t.seq4, t.seq_n) << " |\n";
    }
  }
  return WriteFile(fs::path(dir) / "report.md", md.str());
}

}  // namespace sketchmo::eval
