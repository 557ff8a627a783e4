// SPDX-License-Identifier: MIT
#include "tools/builder/build_bundle.h"

#include <glob.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include "core/bundle/bundle.h"
#include "core/projection/projection.h"
#include "tools/builder/bundle_writer.h"
#include "tools/builder/categories.h"
#include "tools/builder/keyposes.h"
#include "tools/mocap/motion.h"
#include "tools/selection/laplacian_score.h"

namespace fs = std::filesystem;

namespace sketchmo::builder {
namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

bool IsMotionFile(const std::string& name) {
  for (const char* ext : {".amc", ".bvh", ".amc.gz", ".bvh.gz"}) {
    const std::string e = ext;
    if (name.size() > e.size() && name.compare(name.size() - e.size(), e.size(), e) == 0)
      return true;
  }
  return false;
}

// Runs fn(i) for i in [0, n) on `threads` workers.
template <typename Fn>
void ParallelFor(int n, int threads, Fn fn) {
  std::atomic<int> next{0};
  auto work = [&] {
    for (int i = next++; i < n; i = next++) fn(i);
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::max(1, threads); ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
}

// Progress on stderr: a bar on a terminal, a line every tenth otherwise.
class Progress {
 public:
  Progress(bool enabled, const char* what, int total)
      : enabled_(enabled), tty_(isatty(2)), what_(what), total_(total) {}
  void Tick() {
    const int done = ++done_;
    if (!enabled_ || total_ <= 0) return;
    if (tty_) {
      const int width = 30, filled = done * width / total_;
      std::fprintf(stderr, "\r%-12s [%.*s%*s] %d/%d", what_, filled,
                   "##############################", width - filled, "", done, total_);
      if (done == total_) std::fputc('\n', stderr);
    } else if (done == total_ || done * 10 / total_ != (done - 1) * 10 / total_) {
      std::fprintf(stderr, "%s: %d/%d\n", what_, done, total_);
    }
  }

 private:
  bool enabled_, tty_;
  const char* what_;
  int total_;
  std::atomic<int> done_{0};
};

std::array<float, kJointCount * 3> Flatten(const Pose3D& p) {
  std::array<float, kJointCount * 3> out;
  for (int j = 0; j < kJointCount; ++j) {
    out[3 * j] = static_cast<float>(p[j].x);
    out[3 * j + 1] = static_cast<float>(p[j].y);
    out[3 * j + 2] = static_cast<float>(p[j].z);
  }
  return out;
}

Pose3D Lerp(const Pose3D& a, const Pose3D& b, double t) {
  Pose3D out;
  for (int j = 0; j < kJointCount; ++j)
    out[j] = {a[j].x + t * (b[j].x - a[j].x), a[j].y + t * (b[j].y - a[j].y),
              a[j].z + t * (b[j].z - a[j].z)};
  return out;
}

// Frames with bad ones replaced by the nearest good frame before them (after them at the start).
std::vector<Pose3D> RepairedFrames(const mocap::RawMotion& m) {
  std::vector<Pose3D> f = m.frames;
  int last_good = -1;
  for (int i = 0; i < static_cast<int>(f.size()); ++i) {
    if (!m.bad_frame[i]) {
      if (last_good < 0)
        for (int k = 0; k < i; ++k) f[k] = f[i];
      last_good = i;
    } else if (last_good >= 0) {
      f[i] = f[last_good];
    }
  }
  return f;
}

// Linear resampling at `fps` from the start of the motion to its last frame.
std::vector<Pose3D> Resample(const std::vector<Pose3D>& frames, double source_fps, double fps) {
  std::vector<Pose3D> out;
  if (frames.empty()) return out;
  const double duration = (frames.size() - 1) / source_fps;
  const int n = static_cast<int>(std::floor(duration * fps + 1e-9)) + 1;
  for (int k = 0; k < n; ++k) {
    const double s = k / fps * source_fps;
    const int i = std::min(static_cast<int>(s), static_cast<int>(frames.size()) - 1);
    const int i1 = std::min(i + 1, static_cast<int>(frames.size()) - 1);
    out.push_back(Lerp(frames[i], frames[i1], s - i));
  }
  return out;
}

// Mean joint distance between two poses after moving both pelvises to the origin.
double RootRelativeDistance(const Pose3D& a, const Pose3D& b) {
  double sum = 0;
  for (int j = 0; j < kJointCount; ++j) {
    const double dx = (a[j].x - a[kPelvis].x) - (b[j].x - b[kPelvis].x);
    const double dy = (a[j].y - a[kPelvis].y) - (b[j].y - b[kPelvis].y);
    const double dz = (a[j].z - a[kPelvis].z) - (b[j].z - b[kPelvis].z);
    sum += std::sqrt(dx * dx + dy * dy + dz * dz);
  }
  return sum / kJointCount;
}

// The same pose with every bone scaled by its own factor in [1 - s, 1 + s]: how people draw
// limbs too long or too short. Parents precede children in joint order.
Pose3D PerturbProportions(const Pose3D& p, double s, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(1 - s, 1 + s);
  Pose3D out = p;
  for (int j = 1; j < kJointCount; ++j) {
    const int parent = kParent[j];
    const double f = u(rng);
    out[j] = {out[parent].x + f * (p[j].x - p[parent].x), out[parent].y + f * (p[j].y - p[parent].y),
              out[parent].z + f * (p[j].z - p[parent].z)};
  }
  return out;
}

struct Keypose {
  int motion;
  int source_frame;
  double time_s;
  Pose3D pose;
};

bool FullDescriptor(const Pose3D& pose, double azimuth, const DescriptorQuantiser& q,
                    Descriptor* out) {
  return ComputeDescriptor(ProjectPose(pose, azimuth), q, out) == DescriptorStatus::kOk;
}

std::string Trim(std::string s) {
  while (!s.empty() && (s.back() == '\r' || s.back() == ' ')) s.pop_back();
  while (!s.empty() && s.front() == ' ') s.erase(s.begin());
  return s;
}

// Curator CSV: "motion_a,time_a,motion_b,time_b" per line, '#' comments, optional header.
struct CuratorPair {
  std::string motion_a;
  double time_a;
  std::string motion_b;
  double time_b;
  int line;
};
bool ReadLabels(const std::string& path, std::vector<CuratorPair>* out, std::string* error) {
  std::ifstream in(path);
  if (!in) {
    *error = path + ":0: cannot open labels file";
    return false;
  }
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    line = Trim(line);
    if (line.empty() || line[0] == '#' || line.rfind("motion_a", 0) == 0) continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(Trim(cell));
    char* end_a = nullptr;
    char* end_b = nullptr;
    if (f.size() != 4) {
      *error = path + ":" + std::to_string(n) + ": expected 4 fields motion_a,time_a,motion_b,time_b";
      return false;
    }
    const double ta = std::strtod(f[1].c_str(), &end_a), tb = std::strtod(f[3].c_str(), &end_b);
    if (f[1].empty() || *end_a || f[3].empty() || *end_b || !std::isfinite(ta) ||
        !std::isfinite(tb) || ta < 0 || tb < 0) {
      *error = path + ":" + std::to_string(n) + ": times must be seconds >= 0";
      return false;
    }
    out->push_back({f[0], ta, f[2], tb, n});
  }
  return true;
}

std::string FindIndex(const BuildOptions& o, const std::vector<InputFile>& files) {
  if (!o.index_csv.empty()) return o.index_csv;
  std::vector<fs::path> dirs;
  for (const std::string& in : o.inputs)
    if (fs::is_directory(in)) dirs.push_back(in);
  for (const InputFile& f : files) {
    dirs.push_back(fs::path(f.path).parent_path());
    dirs.push_back(fs::path(f.path).parent_path().parent_path());
  }
  for (const fs::path& d : dirs)
    for (const char* name : {"index.csv", "index.csv.gz"})
      if (fs::exists(d / name)) return (d / name).string();
  return "";
}

std::string IsoTimeNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// A setting as typed (0.9, not 0.90000000000000002).
std::string Short(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string Num(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

}  // namespace

bool ExpandInputs(const std::vector<std::string>& inputs, std::vector<InputFile>* files,
                  std::string* error) {
  std::vector<InputFile> found;
  for (const std::string& in : inputs) {
    if (in.find_first_of("*?[") != std::string::npos) {
      glob_t g{};
      const int rc = ::glob(in.c_str(), 0, nullptr, &g);
      if (rc != 0) {
        globfree(&g);
        *error = in + ": pattern matches no file";
        return false;
      }
      for (std::size_t i = 0; i < g.gl_pathc; ++i) {
        const std::string p = g.gl_pathv[i];
        if (IsMotionFile(p)) found.push_back({p, fs::path(p).filename().string()});
      }
      globfree(&g);
    } else if (fs::is_directory(in)) {
      for (const auto& e : fs::recursive_directory_iterator(in)) {
        if (!e.is_regular_file() || !IsMotionFile(e.path().filename().string())) continue;
        found.push_back({e.path().string(), fs::relative(e.path(), in).string()});
      }
    } else if (fs::is_regular_file(in)) {
      found.push_back({in, fs::path(in).filename().string()});
    } else {
      *error = in + ": no such file or folder";
      return false;
    }
  }
  std::sort(found.begin(), found.end(), [](const InputFile& a, const InputFile& b) {
    return a.name != b.name ? a.name < b.name : a.path < b.path;
  });
  found.erase(std::unique(found.begin(), found.end(),
                          [](const InputFile& a, const InputFile& b) { return a.path == b.path; }),
              found.end());
  *files = std::move(found);
  return true;
}

bool BuildBundle(const BuildOptions& o, BuildReport* report, std::string* error) {
  const auto t_start = Clock::now();
  *report = BuildReport{};
  if (o.out.empty()) {
    *error = "no output path (--out)";
    return false;
  }
  DescriptorQuantiser quantiser;
  if (PrepareQuantiser(o.params, &quantiser) != DescriptorStatus::kOk) {
    *error = DescriptorStatusMessage(DescriptorStatus::kBadParams);
    return false;
  }
  std::vector<InputFile> files;
  if (!ExpandInputs(o.inputs, &files, error)) return false;
  if (files.empty()) {
    *error = "no motion files (.amc, .bvh, optionally .gz) in the inputs";
    return false;
  }
  std::vector<CuratorPair> curator;
  if (!o.labels_csv.empty() && !ReadLabels(o.labels_csv, &curator, error)) return false;

  // 1. Index and corpus hash.
  mocap::MotionIndex index;
  const std::string index_path = FindIndex(o, files);
  if (!index_path.empty()) {
    mocap::ImportError ie;
    if (!mocap::LoadMotionIndex(index_path, &index, &ie)) {
      *error = ie.ToString();
      return false;
    }
  }
  Fnv1a64 corpus;
  for (const InputFile& f : files) {
    std::ifstream in(f.path, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    corpus.AddString(f.name);
    corpus.AddString(bytes);
  }

  // 2. Parse, in parallel. The frame rate comes from CMU's index when it knows the trial.
  auto t = Clock::now();
  std::vector<mocap::ImportResult> parsed(files.size());
  {
    Progress progress(o.progress, "parsing", static_cast<int>(files.size()));
    ParallelFor(static_cast<int>(files.size()), o.threads, [&](int i) {
      int subject = 0, trial = 0;
      double fps_hint = 0;
      const std::string stem = fs::path(files[i].path).filename().string();
      if (std::sscanf(stem.c_str(), "%d_%d", &subject, &trial) == 2)
        if (const mocap::IndexEntry* e = index.Find(subject, trial)) fps_hint = e->fps;
      parsed[i] = mocap::ImportMotionFile(files[i].path, fps_hint);
      progress.Tick();
    });
  }
  std::vector<int> order;  // parsed motions kept, in file order, unique ids
  std::set<std::string> ids;
  for (std::size_t i = 0; i < parsed.size(); ++i) {
    if (!parsed[i].ok) {
      report->skipped.push_back(parsed[i].error.ToString());
    } else if (parsed[i].motion.frames.empty()) {
      report->skipped.push_back(files[i].path + ":0: no frames");
    } else if (!ids.insert(parsed[i].motion.id).second) {
      report->skipped.push_back(files[i].path + ":0: motion " + parsed[i].motion.id +
                                " already read from another file");
    } else {
      order.push_back(static_cast<int>(i));
      continue;
    }
    if (o.strict) {
      *error = report->skipped.back() + " (--strict)";
      return false;
    }
  }
  report->seconds_parse = Since(t);
  if (order.empty()) {
    *error = "no motion could be imported (" + std::to_string(report->skipped.size()) +
             " files skipped)";
    return false;
  }

  // 3. Playback frames and key postures, per motion.
  t = Clock::now();
  BundleContents contents;
  std::vector<std::vector<Keypose>> per_motion(order.size());
  contents.motions.resize(order.size());
  report->motions.resize(order.size());
  ParallelFor(static_cast<int>(order.size()), o.threads, [&](int mi) {
    const mocap::RawMotion& m = parsed[order[mi]].motion;
    const std::vector<Pose3D> repaired = RepairedFrames(m);
    const std::vector<Pose3D> playback = Resample(repaired, m.fps, o.playback_fps);
    WriterMotion& w = contents.motions[mi];
    w.name = m.id;
    w.subject = m.subject;
    w.trial = m.trial;
    if (const mocap::IndexEntry* e = index.Find(m.subject, m.trial)) w.description = e->description;
    w.categories = CategoriesOf(w.description);
    w.source_file = files[order[mi]].name;
    w.source_format = m.format;
    w.source_fps = m.fps;
    w.source_frame_offset = m.source_frame_offset;
    w.source_frames = static_cast<int>(m.frames.size());
    w.playback_fps = o.playback_fps;
    for (const Pose3D& p : playback) {
      const auto flat = Flatten(p);
      w.playback.insert(w.playback.end(), flat.begin(), flat.end());
    }
    std::vector<Keypose>& kps = per_motion[mi];
    MotionReport& r = report->motions[mi];
    r.id = m.id;
    r.frames_in = static_cast<int>(m.frames.size());
    if (o.every_frame) {
      // The source frame nearest each playback frame, so that time_s and source_frame keep
      // FORMAT.md's relation exactly.
      for (int k = 0; k < static_cast<int>(playback.size()); ++k) {
        const int frame = std::min(static_cast<int>(std::lround(k / o.playback_fps * m.fps)),
                                   static_cast<int>(m.frames.size()) - 1);
        kps.push_back({mi, frame + m.source_frame_offset, frame / m.fps, repaired[frame]});
      }
    } else {
      const KeyposeResult kr = ExtractKeyposes(m.frames, m.bad_frame, o.keypose_error_m);
      r.max_error_m = kr.max_error_m;
      for (int f : kr.frames) kps.push_back({mi, f + m.source_frame_offset, f / m.fps, m.frames[f]});
    }
    r.keyposes = static_cast<int>(kps.size());
  });
  std::vector<Keypose> keyposes;
  for (std::size_t mi = 0; mi < order.size(); ++mi) {
    keyposes.insert(keyposes.end(), per_motion[mi].begin(), per_motion[mi].end());
    report->frames += report->motions[mi].frames_in;
    report->max_error_m = std::max(report->max_error_m, report->motions[mi].max_error_m);
  }
  per_motion.clear();
  report->keyposes = static_cast<long long>(keyposes.size());
  report->seconds_keyposes = Since(t);

  // 4. Selection: full descriptors of a deterministic sample of (key posture, view) rows, plus
  // rows made for the labelled similar pairs.
  t = Clock::now();
  const long long all_rows = static_cast<long long>(keyposes.size()) * kViewCount;
  std::vector<long long> sample;  // row = keypose * 8 + (view - 1)
  {
    std::mt19937_64 rng(o.seed);
    std::vector<long long> rows(static_cast<std::size_t>(all_rows));
    for (long long i = 0; i < all_rows; ++i) rows[static_cast<std::size_t>(i)] = i;
    if (all_rows > o.ls_samples) {
      // Partial Fisher-Yates: the first ls_samples rows of a seeded shuffle.
      for (int i = 0; i < o.ls_samples; ++i) {
        std::uniform_int_distribution<long long> pick(i, all_rows - 1);
        std::swap(rows[static_cast<std::size_t>(i)], rows[static_cast<std::size_t>(pick(rng))]);
      }
      rows.resize(static_cast<std::size_t>(o.ls_samples));
    }
    std::sort(rows.begin(), rows.end());
    sample = std::move(rows);
  }
  struct SampleRow {
    Pose3D pose;
    double azimuth;
  };
  std::vector<SampleRow> rows;
  std::vector<selection::LabelledPair> pairs;
  for (long long r : sample)
    rows.push_back({keyposes[static_cast<std::size_t>(r / 8)].pose, ViewAzimuth(int(r % 8) + 1)});
  {
    std::mt19937_64 rng(o.seed + 1);
    const int base = static_cast<int>(rows.size());
    for (int i = 0; i < base; ++i) {
      // One in four base rows gets each automatic partner: enough pairs to steer the graph
      // without letting made-up rows outnumber real ones.
      if (i % 4 != 0) continue;
      const SampleRow row = rows[i];
      if (o.pair_azimuth_deg > 0) {
        const double sign = (i / 4) % 2 ? 1.0 : -1.0;
        rows.push_back({row.pose, row.azimuth + sign * o.pair_azimuth_deg * std::numbers::pi / 180});
        pairs.push_back({i, static_cast<int>(rows.size()) - 1});
      }
      if (o.pair_proportion > 0) {
        rows.push_back({PerturbProportions(row.pose, o.pair_proportion, rng), row.azimuth});
        pairs.push_back({i, static_cast<int>(rows.size()) - 1});
      }
    }
    if (o.pair_consecutive && !o.every_frame) {
      for (int i = 0; i < base; ++i) {
        const long long r = sample[i];
        const std::size_t k = static_cast<std::size_t>(r / 8);
        if (k + 1 >= keyposes.size() || keyposes[k + 1].motion != keyposes[k].motion) continue;
        if (RootRelativeDistance(keyposes[k].pose, keyposes[k + 1].pose) >= 2 * o.keypose_error_m)
          continue;
        rows.push_back({keyposes[k + 1].pose, rows[i].azimuth});
        pairs.push_back({i, static_cast<int>(rows.size()) - 1});
      }
    }
    // Curator pairs: the key postures nearest the given times, in all 8 views.
    std::map<std::string, int> motion_by_name;
    for (std::size_t mi = 0; mi < contents.motions.size(); ++mi)
      motion_by_name[contents.motions[mi].name] = static_cast<int>(mi);
    auto nearest = [&](const std::string& name, double time, int line) -> const Keypose* {
      auto it = motion_by_name.find(name);
      if (it == motion_by_name.end()) {
        *error = o.labels_csv + ":" + std::to_string(line) + ": motion " + name +
                 " is not in the inputs";
        return nullptr;
      }
      const Keypose* best = nullptr;
      for (const Keypose& k : keyposes)
        if (k.motion == it->second && (!best || std::abs(k.time_s - time) < std::abs(best->time_s - time)))
          best = &k;
      return best;
    };
    for (const CuratorPair& c : curator) {
      const Keypose* a = nearest(c.motion_a, c.time_a, c.line);
      const Keypose* b = a ? nearest(c.motion_b, c.time_b, c.line) : nullptr;
      if (!a || !b) return false;
      for (int v = 1; v <= kViewCount; ++v) {
        rows.push_back({a->pose, ViewAzimuth(v)});
        rows.push_back({b->pose, ViewAzimuth(v)});
        pairs.push_back({static_cast<int>(rows.size()) - 2, static_cast<int>(rows.size()) - 1});
      }
    }
  }
  report->labelled_pairs = static_cast<int>(pairs.size());
  std::vector<float> X(rows.size() * kDimensionCount);
  ParallelFor(static_cast<int>(rows.size()), o.threads, [&](int i) {
    Descriptor d{};
    FullDescriptor(rows[i].pose, rows[i].azimuth, quantiser, &d);
    std::copy(d.begin(), d.end(), X.begin() + static_cast<std::ptrdiff_t>(i) * kDimensionCount);
  });
  std::vector<int> selected;
  std::vector<double> scores(kDimensionCount, std::nan(""));
  selection::LaplacianScoreResult ls;
  const bool keep_all = o.dims >= kDimensionCount;
  if (rows.size() >= 2) {
    selection::LaplacianScoreParams lp;
    lp.k = o.ls_k;
    lp.max_samples = static_cast<int>(rows.size());
    lp.seed = o.seed;
    lp.threads = o.threads;
    ls = selection::ComputeLaplacianScore(X.data(), static_cast<int>(rows.size()), kDimensionCount,
                                          pairs, lp);
    if (!ls.ok()) {
      *error = "feature selection: " + ls.error;
      return false;
    }
    scores = ls.score;
  }
  if (keep_all || rows.size() < 2) {
    for (int d = 0; d < kDimensionCount; ++d) selected.push_back(d);
  } else {
    selected = selection::SelectUncorrelated(selection::RankDimensions(ls, o.select_highest),
                                             X.data(), static_cast<int>(rows.size()),
                                             kDimensionCount, o.dims, o.max_correlation);
  }
  if (selected.empty()) {
    *error = "feature selection kept no dimension (every feature is constant on this corpus)";
    return false;
  }
  report->dims = static_cast<int>(selected.size());
  X.clear();
  X.shrink_to_fit();
  report->seconds_selection = Since(t);

  // 5. Index points: every (key posture, view), selected dimensions only.
  t = Clock::now();
  const std::size_t dims = selected.size();
  const std::size_t n_points = keyposes.size() * kViewCount;
  contents.point_keypose.resize(n_points);
  contents.point_view.resize(n_points);
  contents.features.resize(n_points * dims);
  ParallelFor(static_cast<int>(keyposes.size()), o.threads, [&](int k) {
    for (int v = 1; v <= kViewCount; ++v) {
      Descriptor d{};
      FullDescriptor(keyposes[k].pose, ViewAzimuth(v), quantiser, &d);
      const std::size_t p = static_cast<std::size_t>(k) * kViewCount + (v - 1);
      contents.point_keypose[p] = k;
      contents.point_view[p] = static_cast<std::uint8_t>(v);
      for (std::size_t i = 0; i < dims; ++i)
        contents.features[p * dims + i] = d[static_cast<std::size_t>(selected[i])];
    }
  });
  report->points = static_cast<long long>(n_points);
  report->seconds_descriptors = Since(t);

  // 6. Write.
  t = Clock::now();
  for (const Keypose& k : keyposes)
    contents.keyposes.push_back({k.motion, k.source_frame, k.time_s, Flatten(k.pose)});
  for (int d : selected) contents.dims.push_back({d, DimensionName(d), scores[d]});
  const bool ls_run = rows.size() >= 2;
  contents.meta = {
      {"format", "sketchmo-bundle"},
      {"descriptor_version", std::to_string(kDescriptorVersion)},
      {"distance_bins", std::to_string(o.params.distance_bins)},
      {"angle_bins", std::to_string(o.params.angle_bins)},
      {"direction_sectors", std::to_string(o.params.direction_sectors)},
      {"dims", std::to_string(dims)},
      {"selection", keep_all ? "all" : (o.select_highest ? "highest" : "smallest")},
      {"max_correlation", Short(keep_all ? 1.0 : o.max_correlation)},
      {"ls_k", std::to_string(o.ls_k)},
      {"ls_t", Num(ls_run ? ls.t_used : 0)},
      {"ls_samples", std::to_string(rows.size())},
      {"labelled_pairs", std::to_string(pairs.size())},
      {"keypose_error_m", Num(o.every_frame ? 0 : o.keypose_error_m)},
      {"every_frame", o.every_frame ? "1" : "0"},
      {"playback_fps", Num(o.playback_fps)},
      {"builder_version", kBuilderVersion},
      {"importer_version", std::to_string(mocap::kImporterVersion)},
      {"corpus_hash", corpus.Hex()},
      {"build_time", IsoTimeNow()},
  };
  std::sort(contents.meta.begin(), contents.meta.end());
  if (!WriteBundle(o.out, contents, &report->content_hash, error)) return false;
  report->seconds_write = Since(t);
  report->seconds_total = Since(t_start);
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  report->peak_rss_kib = ru.ru_maxrss;
  return true;
}

}  // namespace sketchmo::builder
