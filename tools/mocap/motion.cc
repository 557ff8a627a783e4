// SPDX-License-Identifier: MIT
#include "tools/mocap/motion.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <string_view>

#include "core/skeleton/skeleton.h"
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

}  // namespace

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
  std::string subject_text;
  if (!ParseStem(parts.stem, &m.subject, &m.trial, &subject_text)) {
    *e = {path, 0, "file name is not SUBJECT_TRIAL (like 02_01.amc)"};
    return false;
  }
  m.id = Pad2(m.subject) + "_" + Pad2(m.trial);
  m.source_file = path;
  if (parts.ext != ".amc" && parts.ext != ".bvh") {
    *e = {path, 0, "unknown extension '" + parts.ext + "' (want .amc, .bvh, optionally .gz)"};
    return false;
  }
  std::string text;
  if (!detail::ReadWholeFile(path, options.limits, &text, e)) return false;
  if (!detail::CheckText(path, text, options.limits, e)) return false;
  if (parts.ext == ".amc") {
    const std::string candidates[] = {parts.dir + "/" + subject_text + ".asf",
                                      parts.dir + "/" + subject_text + ".asf.gz",
                                      parts.dir + "/../asf/" + subject_text + ".asf",
                                      parts.dir + "/../asf/" + subject_text + ".asf.gz"};
    const std::string* asf_path = nullptr;
    for (const std::string& c : candidates) {
      if (detail::FileExists(c)) {
        asf_path = &c;
        break;
      }
    }
    if (!asf_path) {
      *e = {path, 0,
            "no skeleton for subject " + subject_text + ": looked for " + candidates[0] + " and " +
                candidates[2] + " (also .gz)"};
      return false;
    }
    std::string asf_text;
    if (!detail::ReadWholeFile(*asf_path, options.limits, &asf_text, e)) return false;
    if (!detail::CheckText(*asf_path, asf_text, options.limits, e)) return false;
    if (!detail::ImportAmc(path, text, *asf_path, asf_text, options, &m, e)) return false;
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

const IndexEntry* MotionIndex::Find(int subject, int trial) const {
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

}  // namespace

bool LoadMotionIndex(const std::string& csv_path, MotionIndex* out, ImportError* error) {
  std::string text;
  if (!detail::ReadWholeFile(csv_path, ImportLimits{}, &text, error)) return false;
  if (!detail::CheckText(csv_path, text, ImportLimits{}, error)) return false;
  out->entries.clear();
  detail::LineCursor lines(text);
  std::string_view line;
  std::vector<std::string> fields;
  bool header = true;
  while (lines.Next(&line)) {
    if (detail::Trim(line).empty()) continue;
    if (!SplitCsv(line, &fields)) {
      *error = {csv_path, lines.line_number(), "unterminated quote"};
      return false;
    }
    if (header) {
      header = false;
      if (fields.size() < 4 || fields[0] != "Subject") {
        *error = {csv_path, lines.line_number(), "expected the header Subject,Trial #,..."};
        return false;
      }
      continue;
    }
    if (fields.size() < 4) {
      *error = {csv_path, lines.line_number(), "expected at least 4 fields"};
      return false;
    }
    IndexEntry e{};
    if (!ParseInt(detail::Trim(fields[0]), &e.subject) ||
        !ParseInt(detail::Trim(fields[1]), &e.trial)) {
      *error = {csv_path, lines.line_number(), "bad subject or trial number"};
      return false;
    }
    const std::string_view fps = detail::Trim(fields[3]);
    if (fps.empty()) {
      e.fps = 0;  // unknown: importers fall back to the file's own rate
    } else if (!ParseDouble(fps, &e.fps) || !(e.fps >= kMinFps && e.fps <= kMaxFps)) {
      *error = {csv_path, lines.line_number(),
                "bad frame rate '" + detail::Shown(fps) + "' (1 to 10000, or empty)"};
      return false;
    }
    e.description = fields[2];
    out->entries.push_back(std::move(e));
  }
  if (header) {
    *error = {csv_path, 0, "empty index"};
    return false;
  }
  return true;
}

}  // namespace sketchmo::mocap
