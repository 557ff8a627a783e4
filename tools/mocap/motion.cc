// SPDX-License-Identifier: MIT
#include "tools/mocap/motion.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>
#include <unordered_map>

#include "core/bundle/bundle.h"
#include "core/skeleton/skeleton.h"
#include "tools/mocap/asf.h"
#include "tools/mocap/importers.h"
#include "tools/mocap/text.h"

namespace sketchmo::mocap {
namespace {

using detail::ParseDouble;
using detail::ParseInt;

constexpr double kDefaultFps = 120.0;  // CMU's capture rate for nearly every trial

bool EndsWith(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

std::string Pad2(int v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%02d", v);
  return buf;
}

// "dir/02_01.amc.gz" -> dir "dir", stem "02_01", extension ".amc".
struct PathParts {
  std::string dir, stem, ext;
};
PathParts SplitPath(const std::string& path) {
  PathParts p;
  const size_t slash = path.find_last_of('/');
  p.dir = slash == std::string::npos ? "." : path.substr(0, slash);
  std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  if (EndsWith(name, ".gz")) name.resize(name.size() - 3);
  const size_t dot = name.find_last_of('.');
  if (dot != std::string::npos) {
    p.ext = name.substr(dot);
    name.resize(dot);
  }
  for (char& c : p.ext) c = static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
  p.stem = name;
  return p;
}

// "02_01" -> subject 2, trial 1; the subject's text ("02") names its ASF.
bool ParseStem(const std::string& stem, int* subject, int* trial, std::string* subject_text) {
  const size_t us = stem.find('_');
  if (us == std::string::npos || us == 0) return false;
  *subject_text = stem.substr(0, us);
  return ParseInt(*subject_text, subject) &&
         ParseInt(std::string_view(stem).substr(us + 1), trial) && *subject >= 0 && *trial >= 0;
}

// True for a regular file (or a link to one): a folder or a FIFO named x.asf is no skeleton.
bool IsRegularFile(const std::string& path) {
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec);
}

bool IsAsfName(std::string name) {
  for (char& c : name) c = static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
  return (EndsWith(name, ".asf") && name.size() > 4) ||
         (EndsWith(name, ".asf.gz") && name.size() > 7);
}

}  // namespace

MotionName MotionNameOf(const std::string& path) {
  const PathParts parts = SplitPath(path);
  MotionName n;
  std::string subject_text;
  if (ParseStem(parts.stem, &n.subject, &n.trial, &subject_text)) {
    n.id = Pad2(n.subject) + "_" + Pad2(n.trial);
  } else {
    n.subject = n.trial = -1;
    n.id = parts.stem;
  }
  return n;
}

namespace {

bool FindAsf(const std::string& amc_path, std::string* asf_path, ImportError* error) {
  const PathParts parts = SplitPath(amc_path);
  int subject = 0, trial = 0;
  std::string subject_text;
  if (ParseStem(parts.stem, &subject, &trial, &subject_text)) {
    // CMU: the subject's skeleton, beside the AMC or in the asf folder of CMU's layout.
    const std::string candidates[] = {parts.dir + "/" + subject_text + ".asf",
                                      parts.dir + "/" + subject_text + ".asf.gz",
                                      parts.dir + "/../asf/" + subject_text + ".asf",
                                      parts.dir + "/../asf/" + subject_text + ".asf.gz"};
    for (const std::string& c : candidates) {
      if (detail::FileExists(c)) {
        *asf_path = c;
        return true;
      }
    }
    *error = {amc_path, 0,
              "no skeleton for subject " + subject_text + ": looked for " + candidates[0] +
                  " and " + candidates[2] + " (also .gz)"};
    return false;
  }
  // Any other name: the ASF of the same stem, else the only ASF in the folder.
  for (const char* ext : {".asf", ".asf.gz"}) {
    const std::string same = parts.dir + "/" + parts.stem + ext;
    if (IsRegularFile(same)) {
      *asf_path = same;
      return true;
    }
  }
  std::vector<std::string> found;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(parts.dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (IsAsfName(name) && IsRegularFile(entry.path().string())) found.push_back(name);
  }
  if (found.size() == 1) {
    *asf_path = parts.dir + "/" + found.front();
    return true;
  }
  std::sort(found.begin(), found.end());
  std::string listed;
  for (std::size_t i = 0; i < found.size() && i < 3; ++i)
    listed += (i ? ", '" : "'") + detail::Shown(found[i]) + "'";
  if (found.size() > 3) listed += ", ...";
  *error = {amc_path, 0,
            "no skeleton: looked for " + parts.dir + "/" + parts.stem +
                ".asf (also .gz), and the folder holds " +
                (found.empty() ? std::string("no .asf file")
                               : std::to_string(found.size()) + " .asf files (" + listed +
                                     "), so none is taken for it")};
  return false;
}

}  // namespace

Result<std::string> FindAsfForAmc(const std::string& amc_path) {
  std::string asf_path;
  ImportError error;
  if (!FindAsf(amc_path, &asf_path, &error)) return Result<std::string>::Fail(error.ToString());
  return Result<std::string>::Ok(std::move(asf_path));
}

namespace detail {

bool CheckPose(const std::string& path, int line, int frame, const Pose3D& pose,
               ImportError* error) {
  for (int j = 0; j < kJointCount; ++j) {
    const double c[3] = {pose[j].x, pose[j].y, pose[j].z};
    for (double v : c) {
      if (std::isfinite(v) && std::fabs(v) <= kMaxJointMetres) continue;
      char where[64];
      std::snprintf(where, sizeof where, "%g", v);
      *error = {path, line,
                "frame " + std::to_string(frame) + ": joint " + std::string(kJointNames[j]) +
                    (std::isfinite(v) ? " lies " + std::string(where) +
                                            " m from the origin on an axis, over 10000 m"
                                      : std::string(" is not finite"))};
      return false;
    }
  }
  return true;
}

}  // namespace detail

std::string ImportError::ToString() const {
  return file + ":" + std::to_string(line) + ": " + what;
}

int RawMotion::BadFrameCount() const {
  return static_cast<int>(std::count(bad_frame.begin(), bad_frame.end(), true));
}

namespace {

// ImportMotionFile's work: fills *m, or *e and returns false.
bool Import(const std::string& path, const ImportOptions& options, RawMotion* out, ImportError* e) {
  RawMotion& m = *out;
  const PathParts parts = SplitPath(path);
  const MotionName name = MotionNameOf(path);
  m.id = name.id;
  m.subject = name.subject;
  m.trial = name.trial;
  m.source_file = path;
  if (parts.ext != ".amc" && parts.ext != ".bvh") {
    *e = {path, 0, "unknown extension '" + parts.ext + "' (want .amc, .bvh, optionally .gz)"};
    return false;
  }
  std::string text;
  if (!detail::ReadWholeFile(path, options.limits, &text, e)) return false;
  if (!detail::CheckText(path, text, options.limits, e)) return false;
  if (parts.ext == ".amc") {
    std::string asf_path;
    if (!FindAsf(path, &asf_path, e)) return false;
    std::string asf_text;
    if (!detail::ReadWholeFile(asf_path, options.limits, &asf_text, e)) return false;
    if (!detail::CheckText(asf_path, asf_text, options.limits, e)) return false;
    if (!detail::ImportAmc(path, text, asf_path, asf_text, options, &m, e)) return false;
  } else {
    if (!detail::ImportBvh(path, text, options, &m, e)) return false;
  }
  // The index wins: headers are wrong for some conversions (16_01 says 30 fps, is 120).
  m.fps = options.fps_hint > 0 ? options.fps_hint : (m.file_fps > 0 ? m.file_fps : kDefaultFps);
  return true;
}

}  // namespace

Result<RawMotion> ImportMotionFile(const std::string& path, double fps_hint) {
  ImportOptions options;
  options.fps_hint = fps_hint;
  return ImportMotionFile(path, options);
}

Result<RawMotion> ImportMotionFile(const std::string& path, const ImportOptions& options) {
  RawMotion m;
  ImportError e;
  if (!Import(path, options, &m, &e)) return Result<RawMotion>::Fail(e.ToString());
  return Result<RawMotion>::Ok(std::move(m));
}

const IndexEntry* MotionIndex::Find(const std::string& motion_id) const {
  for (const IndexEntry& e : entries)
    if (e.motion == motion_id) return &e;
  return nullptr;
}

const IndexEntry* MotionIndex::Find(int subject, int trial) const {
  if (subject < 0 || trial < 0) return nullptr;  // -1: not a CMU trial, nor a CMU row
  for (const IndexEntry& e : entries)
    if (e.subject == subject && e.trial == trial) return &e;
  return nullptr;
}

namespace {

// Splits one CSV record (RFC 4180 quoting, "" inside quotes) into fields.
bool SplitCsv(std::string_view line, std::vector<std::string>* fields) {
  fields->clear();
  std::string field;
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < line.size() && line[i + 1] == '"') {
          field += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields->push_back(field);
      field.clear();
    } else {
      field += c;
    }
  }
  fields->push_back(field);
  return !quoted;
}

// An index frame rate: empty (0, unknown) or 1 to 10000.
bool ParseIndexFps(std::string_view text, double* fps) {
  text = detail::Trim(text);
  *fps = 0;
  return text.empty() || (ParseDouble(text, fps) && *fps >= kMinFps && *fps <= kMaxFps);
}

// CMU's index.csv: the header row, then subject, trial, "description", framerate, ...
bool LoadCmuIndex(const std::string& path, detail::LineCursor* lines, MotionIndex* out,
                  ImportError* error) {
  std::string_view line;
  std::vector<std::string> fields;
  bool header = true;
  while (lines->Next(&line)) {
    if (detail::Trim(line).empty()) continue;
    if (!SplitCsv(line, &fields)) {
      *error = {path, lines->line_number(), "unterminated quote"};
      return false;
    }
    if (header) {
      header = false;
      if (fields.size() < 4 || fields[0] != "Subject") {
        *error = {path, lines->line_number(),
                  "expected the header Subject,Trial #,... (CMU) or the line '" +
                      std::string(kSketchmoIndexMagic) + " 1' (MOTION_INDEX.md)"};
        return false;
      }
      continue;
    }
    if (fields.size() < 4) {
      *error = {path, lines->line_number(), "expected at least 4 fields"};
      return false;
    }
    IndexEntry e;
    if (!ParseInt(detail::Trim(fields[0]), &e.subject) ||
        !ParseInt(detail::Trim(fields[1]), &e.trial)) {
      *error = {path, lines->line_number(), "bad subject or trial number"};
      return false;
    }
    if (!ParseIndexFps(fields[3], &e.fps)) {
      *error = {path, lines->line_number(),
                "bad frame rate '" + detail::Shown(detail::Trim(fields[3])) +
                    "' (1 to 10000, or empty)"};
      return false;
    }
    e.motion = Pad2(e.subject) + "_" + Pad2(e.trial);
    e.description = fields[2];
    out->entries.push_back(std::move(e));
  }
  if (header) {
    *error = {path, 0, "empty index"};
    return false;
  }
  return true;
}

// A sketchmo index (MOTION_INDEX.md), after its first line: '#' comments, the header
// motion,description,fps, then one row per motion.
bool LoadSketchmoIndex(const std::string& path, detail::LineCursor* lines, MotionIndex* out,
                       ImportError* error) {
  std::string_view line;
  std::vector<std::string> fields;
  bool header = true;
  std::unordered_map<std::string, int> first_line;
  auto fail = [&](const std::string& what) {
    *error = {path, lines->line_number(), what};
    return false;
  };
  while (lines->Next(&line)) {
    const std::string_view trimmed = detail::Trim(line);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    if (!SplitCsv(line, &fields)) return fail("unterminated quote");
    if (fields.size() != 3) return fail("expected 3 fields motion,description,fps");
    if (header) {
      header = false;
      if (detail::Trim(fields[0]) != "motion" || detail::Trim(fields[1]) != "description" ||
          detail::Trim(fields[2]) != "fps")
        return fail("expected the header motion,description,fps");
      continue;
    }
    IndexEntry e;
    e.motion = std::string(detail::Trim(fields[0]));
    if (const std::string bad = MotionNameProblem(e.motion); !bad.empty())
      return fail("motion id " + bad + " (core/bundle/FORMAT.md, \"Motion names\")");
    if (const auto [it, fresh] = first_line.emplace(e.motion, lines->line_number()); !fresh)
      return fail("motion " + e.motion + " is listed twice (first on line " +
                  std::to_string(it->second) + ")");
    e.description = fields[1];
    if (e.description.size() > kMaxIndexDescriptionBytes)
      return fail("description is " + std::to_string(e.description.size()) +
                  " bytes, over the limit of " + std::to_string(kMaxIndexDescriptionBytes));
    for (const char c : e.description)
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
        return fail("description holds a control character");
    if (!ParseIndexFps(fields[2], &e.fps))
      return fail("bad frame rate '" + detail::Shown(detail::Trim(fields[2])) +
                  "' (1 to 10000, or empty)");
    out->entries.push_back(std::move(e));
  }
  if (header) {
    *error = {path, 0, "no header motion,description,fps"};
    return false;
  }
  return true;
}

bool ReadMotionIndex(const std::string& path, MotionIndex* out, ImportError* error) {
  std::string text;
  if (!detail::ReadWholeFile(path, ImportLimits{}, &text, error)) return false;
  if (!detail::CheckText(path, text, ImportLimits{}, error)) return false;
  out->entries.clear();
  detail::LineCursor lines(text);
  std::string_view line;
  while (lines.Next(&line) && detail::Trim(line).empty()) {
  }
  const std::string_view first = detail::Trim(line);
  if (first.substr(0, kSketchmoIndexMagic.size()) != kSketchmoIndexMagic) {
    lines.Unread();
    return LoadCmuIndex(path, &lines, out, error);
  }
  int version = 0;
  if (!ParseInt(detail::Trim(first.substr(kSketchmoIndexMagic.size())), &version)) {
    *error = {path, lines.line_number(),
              "expected '" + std::string(kSketchmoIndexMagic) + " VERSION'"};
    return false;
  }
  if (version != kSketchmoIndexVersion) {
    *error = {path, lines.line_number(),
              "sketchmo index version " + std::to_string(version) +
                  ", this sketchmo reads version " + std::to_string(kSketchmoIndexVersion)};
    return false;
  }
  return LoadSketchmoIndex(path, &lines, out, error);
}

}  // namespace

Result<MotionIndex> LoadMotionIndex(const std::string& path) {
  MotionIndex index;
  ImportError error;
  if (!ReadMotionIndex(path, &index, &error)) return Result<MotionIndex>::Fail(error.ToString());
  return Result<MotionIndex>::Ok(std::move(index));
}

}  // namespace sketchmo::mocap
