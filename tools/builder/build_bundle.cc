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
#include <map>
#include <numbers>
#include <random>
#include <sstream>

#include "core/bundle/bundle.h"
#include "core/bundle/schema.h"
#include "core/retrieval/retrieval.h"
#include "core/projection/projection.h"
#include "formats/file_io/file_io.h"
#include "tools/builder/bundle_writer.h"
#include "tools/builder/categories.h"
#include "tools/builder/keyposes.h"
#include "tools/builder/titles.h"
#include "tools/mocap/motion.h"
#include "tools/parallel/parallel_for.h"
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

std::array<float, kPoseFloats> Flatten(const Pose3D& p) {
  std::array<float, kPoseFloats> out;
  for (int j = 0; j < kJointCount; ++j) {
    out[3 * j] = static_cast<float>(p[j].x);
    out[3 * j + 1] = static_cast<float>(p[j].y);
    out[3 * j + 2] = static_cast<float>(p[j].z);
  }
  return out;
}

// The pose as the bundle stores it (Flatten's float32 coordinates, read back as Bundle does).
Pose3D AsStored(const Pose3D& p) {
  const std::array<float, kPoseFloats> f = Flatten(p);
  Pose3D out;
  for (int j = 0; j < kJointCount; ++j) out[j] = {f[3 * j], f[3 * j + 1], f[3 * j + 2]};
  return out;
}

Pose3D Lerp(const Pose3D& a, const Pose3D& b, double t) {
  Pose3D out;
  for (int j = 0; j < kJointCount; ++j)
    out[j] = {a[j].x + t * (b[j].x - a[j].x), a[j].y + t * (b[j].y - a[j].y),
              a[j].z + t * (b[j].z - a[j].z)};
  return out;
}

std::string Num(double v);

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

// Why a motion that imported cannot go into a bundle, or "" when it can: a joint that is not
// finite or absurdly far out (the importers refuse these already; checked again here because
// the bundle must never hold one), or more playback frames than the limit.
std::string MotionProblem(const mocap::RawMotion& m, const BuildOptions& o) {
  const std::string where = m.source_file + ":0: ";
  for (std::size_t f = 0; f < m.frames.size(); ++f)
    for (int j = 0; j < kJointCount; ++j) {
      const Point3& p = m.frames[f][j];
      for (double v : {p.x, p.y, p.z})
        if (!std::isfinite(v) || std::fabs(v) > mocap::kMaxJointMetres)
          return where + "frame " + std::to_string(f) + ": joint " + std::string(kJointNames[j]) +
                 " is not finite or beyond 10000 m";
    }
  if (!(m.fps >= mocap::kMinFps && m.fps <= mocap::kMaxFps))
    return where + "frame rate " + Num(m.fps) + " is outside 1 to 10000";
  const double playback =
      std::floor((static_cast<double>(m.frames.size()) - 1) / m.fps * o.playback_fps + 1e-9) + 1;
  if (playback > o.limits.max_frames)
    return where + Num(playback) + " playback frames at " + Num(o.playback_fps) +
           " fps, over the limit of " + std::to_string(o.limits.max_frames) + " (--max-frames)";
  return "";
}

// True when every joint about to be written is finite: the last guard before the file.
bool AllFinite(const std::vector<float>& values) {
  return std::all_of(values.begin(), values.end(), [](float v) { return std::isfinite(v); });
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
Result<std::vector<CuratorPair>> ReadLabels(const std::string& path) {
  using Pairs = Result<std::vector<CuratorPair>>;
  // A regular file of bounded size: a FIFO would block, /dev/zero would fill the memory.
  constexpr std::uint64_t kMaxLabelsBytes = 64u << 20;
  Result<std::string> bytes = file_io::ReadRegularFile(path, kMaxLabelsBytes);
  if (!bytes.ok()) return Pairs::Fail(path + ":0: cannot read labels file: " + bytes.error);
  std::vector<CuratorPair> out;
  std::istringstream in(*bytes.value);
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
      return Pairs::Fail(path + ":" + std::to_string(n) +
                         ": expected 4 fields motion_a,time_a,motion_b,time_b");
    }
    const double ta = std::strtod(f[1].c_str(), &end_a), tb = std::strtod(f[3].c_str(), &end_b);
    if (f[1].empty() || *end_a || f[3].empty() || *end_b || !std::isfinite(ta) ||
        !std::isfinite(tb) || ta < 0 || tb < 0) {
      return Pairs::Fail(path + ":" + std::to_string(n) + ": times must be seconds >= 0");
    }
    out.push_back({f[0], ta, f[2], tb, n});
  }
  return Pairs::Ok(std::move(out));
}

// Where the index and the titles table are looked for, in order: the folders given as inputs,
// then each motion file's folder and the one above it.
std::vector<fs::path> SearchFolders(const BuildOptions& o, const std::vector<InputFile>& files) {
  std::vector<fs::path> dirs;
  for (const std::string& in : o.inputs)
    if (fs::is_directory(in)) dirs.push_back(in);
  for (const InputFile& f : files) {
    dirs.push_back(fs::path(f.path).parent_path());
    dirs.push_back(fs::path(f.path).parent_path().parent_path());
  }
  return dirs;
}

std::string FindIndex(const BuildOptions& o, const std::vector<InputFile>& files) {
  if (!o.index_csv.empty()) return o.index_csv;
  for (const fs::path& d : SearchFolders(o, files))
    for (const char* name : {"index.csv", "index.csv.gz"})
      if (fs::exists(d / name)) return (d / name).string();
  return "";
}

// The curated titles table: the one named, else titles.tsv where the index is, else where
// FindIndex looks.
std::string FindTitles(const BuildOptions& o, const std::string& index_path,
                       const std::vector<InputFile>& files) {
  if (!o.curated_titles) return "";
  if (!o.titles_tsv.empty()) return o.titles_tsv;
  std::vector<fs::path> dirs = SearchFolders(o, files);
  if (!index_path.empty()) dirs.insert(dirs.begin(), fs::path(index_path).parent_path());
  for (const fs::path& d : dirs)
    if (fs::exists(d / "titles.tsv")) return (d / "titles.tsv").string();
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

Result<std::vector<InputFile>> ExpandInputs(const std::vector<std::string>& inputs) {
  using Files = Result<std::vector<InputFile>>;
  std::vector<InputFile> found;
  for (const std::string& in : inputs) {
    if (in.find_first_of("*?[") != std::string::npos) {
      glob_t g{};
      const int rc = ::glob(in.c_str(), 0, nullptr, &g);
      if (rc != 0) {
        globfree(&g);
        return Files::Fail(in + ": pattern matches no file");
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
    } else if (std::error_code ec; fs::exists(in, ec)) {
      return Files::Fail(file_io::CheckRegularFile(in).error);  // "PATH: is a FIFO, not a ..."
    } else {
      return Files::Fail(in + ": no such file or folder");
    }
  }
  std::sort(found.begin(), found.end(), [](const InputFile& a, const InputFile& b) {
    return a.name != b.name ? a.name < b.name : a.path < b.path;
  });
  found.erase(std::unique(found.begin(), found.end(),
                          [](const InputFile& a, const InputFile& b) { return a.path == b.path; }),
              found.end());
  return Files::Ok(std::move(found));
}

namespace {

// One build, split at its stages (BuildBundle runs them in order). Each stage that can fail
// returns a Status; the members are what one stage hands the next.
class Build {
 public:
  Build(const BuildOptions& o, BuildReport* report) : o_(o), report_(report) {}

  Status CheckInputs();
  Status ReadIndexAndHashCorpus();
  Status Parse();
  void PlaybackAndKeyposes();
  Status ChooseSelectionRows();
  Status SelectDimensions();
  void IndexPoints();
  Status Write();

 private:
  struct SampleRow {
    Pose3D pose;
    double azimuth;
  };
  static Status Fail(std::string why) { return Status::Fail(std::move(why)); }
  // The key posture of `motion` nearest `time` (a labels file's line `line`).
  Result<const Keypose*> NearestKeypose(const std::string& motion, double time, int line);

  const BuildOptions& o_;
  BuildReport* report_;
  DescriptorQuantiser quantiser_;
  std::vector<InputFile> files_;
  std::vector<CuratorPair> curator_;
  mocap::MotionIndex index_;
  std::map<std::string, CuratedTitle> titles_;  // by motion id
  Fnv1a64 corpus_;
  std::vector<Result<mocap::RawMotion>> parsed_;
  std::vector<int> order_;  // parsed motions kept, in file order, unique ids
  Bundle bundle_;           // what is written; filled stage by stage
  std::vector<Keypose> keyposes_;
  std::vector<SampleRow> rows_;  // the selection's rows: a sample of (key posture, view), pairs
  std::vector<selection::LabelledPair> pairs_;
  std::vector<int> selected_;
  std::vector<double> scores_ = std::vector<double>(kDimensionCount, std::nan(""));
  double ls_t_ = 0;
  bool keep_all_ = false;
};

Status Build::CheckInputs() {
  if (o_.out.empty()) return Fail("no output path (--out)");
  if (PrepareQuantiser(o_.params, &quantiser_) != DescriptorStatus::kOk)
    return Fail(DescriptorStatusMessage(DescriptorStatus::kBadParams));
  Result<std::vector<InputFile>> files = ExpandInputs(o_.inputs);
  if (!files.ok()) return Fail(std::move(files.error));
  files_ = std::move(*files.value);
  if (files_.empty()) return Fail("no motion files (.amc, .bvh, optionally .gz) in the inputs");
  if (o_.labels_csv.empty()) return Status::Ok();
  Result<std::vector<CuratorPair>> labels = ReadLabels(o_.labels_csv);
  if (!labels.ok()) return Fail(std::move(labels.error));
  curator_ = std::move(*labels.value);
  return Status::Ok();
}

Status Build::ReadIndexAndHashCorpus() {
  const std::string index_path = FindIndex(o_, files_);
  if (!index_path.empty()) {
    Result<mocap::MotionIndex> index = mocap::LoadMotionIndex(index_path);
    if (!index.ok()) return Fail(std::move(index.error));
    index_ = std::move(*index.value);
  }
  report_->titles_table = FindTitles(o_, index_path, files_);
  if (!report_->titles_table.empty()) {
    Result<std::vector<CuratedTitle>> rows = ReadTitlesTable(report_->titles_table);
    if (!rows.ok()) return Fail(std::move(rows.error));
    for (CuratedTitle& t : *rows.value) titles_.emplace(t.motion, std::move(t));
  }
  for (const InputFile& f : files_) {
    // Bounded and regular files only (a FIFO named x.bvh must not hang the build); a file that
    // cannot be read adds only its name here, and the import reports it and skips it.
    Result<std::string> bytes = file_io::ReadRegularFile(f.path, o_.limits.max_file_bytes);
    corpus_.AddString(f.name);
    corpus_.AddString(bytes.ok() ? *bytes.value : std::string());
  }
  return Status::Ok();
}

// In parallel. The frame rate comes from the index (--index) when it lists the motion.
Status Build::Parse() {
  const auto t = Clock::now();
  parsed_.resize(files_.size());
  {
    Progress progress(o_.progress, "parsing", static_cast<int>(files_.size()));
    ParallelFor(static_cast<int>(files_.size()), o_.threads, [&](int i) {
      const mocap::MotionName name = mocap::MotionNameOf(files_[i].path);
      if (const std::string bad = MotionNameProblem(name.id); !bad.empty()) {
        // Shown escaped: the id is the file name, and this one is not safe to print.
        std::string shown;
        for (const char c : name.id) {
          char hex[8];
          std::snprintf(hex, sizeof hex, "\\x%02x", static_cast<unsigned char>(c));
          shown += c >= 0x20 && c < 0x7f ? std::string(1, c) : std::string(hex);
        }
        parsed_[i] = Result<mocap::RawMotion>::Fail(
            files_[i].path + ":0: the file name gives the motion id '" + shown +
            "', which " + bad + " (core/bundle/FORMAT.md, \"Motion names\"): rename the file");
        progress.Tick();
        return;
      }
      mocap::ImportOptions import;
      if (const mocap::IndexEntry* e = index_.Find(name.id)) import.fps_hint = e->fps;
      import.limits = o_.limits;
      parsed_[i] = mocap::ImportMotionFile(files_[i].path, import);
      if (parsed_[i].ok()) {
        const std::string problem = MotionProblem(*parsed_[i].value, o_);
        if (!problem.empty()) parsed_[i] = Result<mocap::RawMotion>::Fail(problem);
      }
      progress.Tick();
    });
  }
  // Ids are unique: of two files giving one id, the first in input order (ExpandInputs) keeps
  // it and the other is skipped, naming both.
  std::map<std::string, std::size_t> taken;  // id -> file
  for (std::size_t i = 0; i < parsed_.size(); ++i) {
    if (!parsed_[i].ok()) {
      report_->skipped.push_back(parsed_[i].error);
    } else if (parsed_[i].value->frames.empty()) {
      report_->skipped.push_back(files_[i].path + ":0: no frames");
    } else if (const auto [it, fresh] = taken.emplace(parsed_[i].value->id, i); !fresh) {
      report_->skipped.push_back(files_[i].path + ":0: motion id " + parsed_[i].value->id +
                                 " is already taken by " + files_[it->second].path +
                                 " (ids come from file names: rename one of them)");
    } else {
      order_.push_back(static_cast<int>(i));
      continue;
    }
    report_->skipped_files.push_back(files_[i].path);
  }
  report_->seconds_parse = Since(t);
  if (o_.strict && !report_->skipped.empty())
    return Fail(report_->skipped.front() + " (--strict); " +
                std::to_string(report_->skipped.size()) +
                " files skipped in all, no bundle written");
  if (order_.empty())
    return Fail("no motion could be imported (" + std::to_string(report_->skipped.size()) +
                " files skipped)");
  return Status::Ok();
}

// Per motion, in parallel: playback frames at the bundle's rate, and the key postures.
void Build::PlaybackAndKeyposes() {
  const auto t = Clock::now();
  std::vector<std::vector<Keypose>> per_motion(order_.size());
  std::vector<std::vector<float>> playback(order_.size());
  bundle_.motions.resize(order_.size());
  report_->motions.resize(order_.size());
  ParallelFor(static_cast<int>(order_.size()), o_.threads, [&](int mi) {
    const mocap::RawMotion& m = *parsed_[order_[mi]].value;
    const std::vector<Pose3D> repaired = RepairedFrames(m);
    const std::vector<Pose3D> frames = Resample(repaired, m.fps, o_.playback_fps);
    BundleMotion& w = bundle_.motions[mi];
    w.name = m.id;
    w.subject = m.subject;
    w.trial = m.trial;
    if (const mocap::IndexEntry* e = index_.Find(m.id)) w.description = e->description;
    w.categories = CategoriesOf(w.description);
    if (auto it = titles_.find(m.id); it != titles_.end()) {
      w.title = it->second.title;
      w.subtitle = it->second.subtitle;
      w.curated_title = true;
    }
    w.source_file = files_[order_[mi]].name;
    w.source_format = m.format;
    w.source_fps = m.fps;
    w.source_frame_offset = m.source_frame_offset;
    w.source_frames = static_cast<int>(m.frames.size());
    w.playback_fps = o_.playback_fps;
    w.playback_frames = static_cast<int>(frames.size());
    for (const Pose3D& p : frames) {
      const auto flat = Flatten(p);
      playback[mi].insert(playback[mi].end(), flat.begin(), flat.end());
    }
    std::vector<Keypose>& kps = per_motion[mi];
    MotionReport& r = report_->motions[mi];
    r.id = m.id;
    r.frames_in = static_cast<int>(m.frames.size());
    if (o_.every_frame) {
      // The source frame nearest each playback frame, so that time_s and source_frame keep
      // FORMAT.md's relation exactly.
      for (int k = 0; k < static_cast<int>(frames.size()); ++k) {
        const int frame = std::min(static_cast<int>(std::lround(k / o_.playback_fps * m.fps)),
                                   static_cast<int>(m.frames.size()) - 1);
        kps.push_back({mi, frame + m.source_frame_offset, frame / m.fps, repaired[frame]});
      }
    } else {
      const KeyposeResult kr = ExtractKeyposes(m.frames, m.bad_frame, o_.keypose_error_m);
      r.max_error_m = kr.max_error_m;
      for (int f : kr.frames) kps.push_back({mi, f + m.source_frame_offset, f / m.fps, m.frames[f]});
    }
    r.keyposes = static_cast<int>(kps.size());
  });
  for (std::size_t mi = 0; mi < order_.size(); ++mi) {
    bundle_.motions[mi].first_playback_frame = bundle_.playback.size() / kPoseFloats;
    bundle_.playback.insert(bundle_.playback.end(), playback[mi].begin(), playback[mi].end());
    keyposes_.insert(keyposes_.end(), per_motion[mi].begin(), per_motion[mi].end());
    report_->frames += report_->motions[mi].frames_in;
    report_->max_error_m = std::max(report_->max_error_m, report_->motions[mi].max_error_m);
  }
  parsed_.clear();
  report_->keyposes = static_cast<long long>(keyposes_.size());
  for (const BundleMotion& m : bundle_.motions) report_->curated_titles += m.curated_title ? 1 : 0;
  report_->seconds_keyposes = Since(t);
}

Result<const Keypose*> Build::NearestKeypose(const std::string& motion, double time, int line) {
  int id = -1;
  for (std::size_t mi = 0; mi < bundle_.motions.size(); ++mi)
    if (bundle_.motions[mi].name == motion) id = static_cast<int>(mi);
  const Keypose* best = nullptr;
  for (const Keypose& k : keyposes_)
    if (k.motion == id && (!best || std::abs(k.time_s - time) < std::abs(best->time_s - time)))
      best = &k;
  if (best) return Result<const Keypose*>::Ok(best);
  // (A motion that is kept always has key postures.)
  return Result<const Keypose*>::Fail(o_.labels_csv + ":" + std::to_string(line) + ": motion " +
                                      motion + " is not in the inputs");
}

// The selection's rows: a deterministic sample of (key posture, view) rows, plus rows made for
// the labelled similar pairs (docs/METHOD.md §3).
Status Build::ChooseSelectionRows() {
  const long long all_rows = static_cast<long long>(keyposes_.size()) * kViewCount;
  std::vector<long long> sample;  // row = keypose * kViewCount + (view - 1)
  {
    std::mt19937_64 rng(o_.seed);
    std::vector<long long> rows(static_cast<std::size_t>(all_rows));
    for (long long i = 0; i < all_rows; ++i) rows[static_cast<std::size_t>(i)] = i;
    if (all_rows > o_.ls_samples) {
      // Partial Fisher-Yates: the first ls_samples rows of a seeded shuffle.
      for (int i = 0; i < o_.ls_samples; ++i) {
        std::uniform_int_distribution<long long> pick(i, all_rows - 1);
        std::swap(rows[static_cast<std::size_t>(i)], rows[static_cast<std::size_t>(pick(rng))]);
      }
      rows.resize(static_cast<std::size_t>(o_.ls_samples));
    }
    std::sort(rows.begin(), rows.end());
    sample = std::move(rows);
  }
  for (long long r : sample)
    rows_.push_back({keyposes_[static_cast<std::size_t>(r / kViewCount)].pose,
                     ViewAzimuth(static_cast<int>(r % kViewCount) + 1)});
  std::mt19937_64 rng(o_.seed + 1);
  const int base = static_cast<int>(rows_.size());
  auto pair_with_last = [&](int i) {
    pairs_.push_back({i, static_cast<int>(rows_.size()) - 1});
  };
  for (int i = 0; i < base; ++i) {
    // One in four base rows gets each automatic partner: enough pairs to steer the graph
    // without letting made-up rows outnumber real ones.
    if (i % 4 != 0) continue;
    const SampleRow row = rows_[i];
    if (o_.pair_azimuth_deg > 0) {
      const double sign = (i / 4) % 2 ? 1.0 : -1.0;
      rows_.push_back({row.pose, row.azimuth + sign * o_.pair_azimuth_deg * std::numbers::pi / 180});
      pair_with_last(i);
    }
    if (o_.pair_proportion > 0) {
      rows_.push_back({PerturbProportions(row.pose, o_.pair_proportion, rng), row.azimuth});
      pair_with_last(i);
    }
  }
  if (o_.pair_consecutive && !o_.every_frame) {
    for (int i = 0; i < base; ++i) {
      const std::size_t k = static_cast<std::size_t>(sample[i] / kViewCount);
      if (k + 1 >= keyposes_.size() || keyposes_[k + 1].motion != keyposes_[k].motion) continue;
      if (RootRelativeDistance(keyposes_[k].pose, keyposes_[k + 1].pose) >= 2 * o_.keypose_error_m)
        continue;
      rows_.push_back({keyposes_[k + 1].pose, rows_[i].azimuth});
      pair_with_last(i);
    }
  }
  // Curator pairs: the key postures nearest the given times, in all views.
  for (const CuratorPair& c : curator_) {
    const Result<const Keypose*> a = NearestKeypose(c.motion_a, c.time_a, c.line);
    if (!a.ok()) return Fail(a.error);
    const Result<const Keypose*> b = NearestKeypose(c.motion_b, c.time_b, c.line);
    if (!b.ok()) return Fail(b.error);
    for (int v = 1; v <= kViewCount; ++v) {
      rows_.push_back({(*a.value)->pose, ViewAzimuth(v)});
      rows_.push_back({(*b.value)->pose, ViewAzimuth(v)});
      pairs_.push_back({static_cast<int>(rows_.size()) - 2, static_cast<int>(rows_.size()) - 1});
    }
  }
  report_->labelled_pairs = static_cast<int>(pairs_.size());
  return Status::Ok();
}

// Semi-supervised Laplacian Score over the rows, then the ranking with decorrelation.
Status Build::SelectDimensions() {
  const auto t = Clock::now();
  const int n = static_cast<int>(rows_.size());
  std::vector<float> X(rows_.size() * kDimensionCount);
  ParallelFor(n, o_.threads, [&](int i) {
    Descriptor d{};
    FullDescriptor(rows_[i].pose, rows_[i].azimuth, quantiser_, &d);
    std::copy(d.begin(), d.end(), X.begin() + static_cast<std::ptrdiff_t>(i) * kDimensionCount);
  });
  keep_all_ = o_.dims >= kDimensionCount;
  selection::LaplacianScore ls;
  if (n >= 2) {
    selection::LaplacianScoreParams lp;
    lp.k = o_.ls_k;
    lp.max_samples = n;
    lp.seed = o_.seed;
    lp.threads = o_.threads;
    Result<selection::LaplacianScore> scored =
        selection::ComputeLaplacianScore(X.data(), n, kDimensionCount, pairs_, lp);
    if (!scored.ok()) return Fail("feature selection: " + scored.error);
    ls = std::move(*scored.value);
    scores_ = ls.score;
    ls_t_ = ls.t_used;
  }
  if (keep_all_ || n < 2) {
    for (int d = 0; d < kDimensionCount; ++d) selected_.push_back(d);
  } else {
    selected_ = selection::SelectUncorrelated(selection::RankDimensions(ls, o_.select_highest),
                                              X.data(), n, kDimensionCount, o_.dims,
                                              o_.max_correlation);
  }
  if (selected_.empty())
    return Fail("feature selection kept no dimension (every feature is constant on this corpus)");
  if (o_.joint_coordinates)
    for (int d = kJointCoordinateOffset; d < kFeatureDimensionCount; ++d) selected_.push_back(d);
  report_->dims = static_cast<int>(selected_.size());
  report_->seconds_selection = Since(t);
  return Status::Ok();
}

// Every (key posture, view), selected dimensions only, in FORMAT.md's point order.
void Build::IndexPoints() {
  const auto t = Clock::now();
  const std::size_t dims = selected_.size();
  const std::size_t n_points = keyposes_.size() * kViewCount;
  bundle_.point_keypose.resize(n_points);
  bundle_.point_view.resize(n_points);
  bundle_.features.resize(n_points * dims);
  // The values PrepareQuery computes for a sketch, by the same plan (bitwise the full 2GPD's),
  // of the key posture as the bundle stores it (float32), so that a stored posture queried by
  // example is at distance 0 also in the continuous joint coordinates.
  SelectedDescriptorPlan plan;
  (void)PrepareSelectedPlan(selected_, &plan);  // selected_ holds valid dims only
  ParallelFor(static_cast<int>(keyposes_.size()), o_.threads, [&](int k) {
    const Pose3D stored = AsStored(keyposes_[k].pose);
    for (int v = 1; v <= kViewCount; ++v) {
      const std::size_t p = static_cast<std::size_t>(k) * kViewCount + (v - 1);
      bundle_.point_keypose[p] = k;
      bundle_.point_view[p] = static_cast<std::uint8_t>(v);
      (void)ComputeSelected(ProjectPose(stored, ViewAzimuth(v)), quantiser_, plan,
                            &bundle_.features[p * dims]);
    }
  });
  report_->points = static_cast<long long>(n_points);
  report_->seconds_descriptors = Since(t);
}

Status Build::Write() {
  const auto t = Clock::now();
  for (const Keypose& k : keyposes_)
    bundle_.keyposes.push_back({k.motion, k.source_frame, k.time_s, Flatten(k.pose)});
  for (int d : selected_) {
    bundle_.selected_dims.push_back(d);
    bundle_.selected_names.push_back(DimensionName(d));
    bundle_.selected_scores.push_back(d < kDimensionCount ? scores_[static_cast<std::size_t>(d)]
                                                          : std::nan(""));  // not scored
  }
  const bool ls_run = rows_.size() >= 2;
  namespace key = schema::key;
  bundle_.meta = {
      {key::kFormat, schema::kFormatName},
      {key::kDescriptorVersion, std::to_string(kDescriptorVersion)},
      {key::kDistanceBins, std::to_string(o_.params.distance_bins)},
      {key::kAngleBins, std::to_string(o_.params.angle_bins)},
      {key::kDirectionSectors, std::to_string(o_.params.direction_sectors)},
      {key::kDims, std::to_string(selected_.size())},
      {key::kSelection, keep_all_ ? "all" : (o_.select_highest ? "highest" : "smallest")},
      {key::kMaxCorrelation, Short(keep_all_ ? 1.0 : o_.max_correlation)},
      {key::kLsK, std::to_string(o_.ls_k)},
      {key::kLsT, Num(ls_run ? ls_t_ : 0)},
      {key::kLsSamples, std::to_string(rows_.size())},
      {key::kLabelledPairs, std::to_string(pairs_.size())},
      {key::kKeyposeErrorM, Num(o_.every_frame ? 0 : o_.keypose_error_m)},
      {key::kEveryFrame, o_.every_frame ? "1" : "0"},
      {key::kPlaybackFps, Num(o_.playback_fps)},
      {key::kBuilderVersion, kBuilderVersion},
      {key::kImporterVersion, std::to_string(mocap::kImporterVersion)},
      {key::kCorpusHash, corpus_.Hex()},
      {key::kBuildTime, IsoTimeNow()},
  };
  std::sort(bundle_.meta.begin(), bundle_.meta.end());
  if (!AllFinite(bundle_.playback) || !AllFinite(bundle_.features) ||
      !std::all_of(bundle_.keyposes.begin(), bundle_.keyposes.end(), [](const auto& k) {
        return std::all_of(k.pose.begin(), k.pose.end(), [](float v) { return std::isfinite(v); });
      }))
    return Fail("internal error: a joint or feature is not finite; no bundle written");
  if (o_.search_index) {
    // The search state the kiosk would build at every start, made once here (the same code:
    // Engine::Init on the bundle as it will be read).
    const auto t_index = Clock::now();
    bundle_.dims = static_cast<int>(selected_.size());  // what the reader takes from meta
    bundle_.params = o_.params;
    Engine engine;
    if (const Status s = engine.Init(&bundle_); !s.ok()) return Fail("search index: " + s.error);
    bundle_.search = engine.ExportSearch();
    report_->seconds_index = Since(t_index);
  }
  Result<std::string> written = WriteBundle(o_.out, bundle_);
  if (!written.ok()) return Fail(std::move(written.error));
  report_->content_hash = std::move(*written.value);
  report_->seconds_write = Since(t) - report_->seconds_index;
  return Status::Ok();
}

}  // namespace

Status BuildBundle(const BuildOptions& o, BuildReport* report) {
  const auto t_start = Clock::now();
  *report = BuildReport{};
  Build build(o, report);
  Status s = build.CheckInputs();
  if (s.ok()) s = build.ReadIndexAndHashCorpus();
  if (s.ok()) s = build.Parse();
  if (!s.ok()) return s;
  build.PlaybackAndKeyposes();
  s = build.ChooseSelectionRows();
  if (s.ok()) s = build.SelectDimensions();
  if (!s.ok()) return s;
  build.IndexPoints();
  if (s = build.Write(); !s.ok()) return s;
  report->seconds_total = Since(t_start);
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  report->peak_rss_kib = ru.ru_maxrss;
  return Status::Ok();
}

}  // namespace sketchmo::builder
