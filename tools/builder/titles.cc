// SPDX-License-Identifier: MIT
#include "tools/builder/titles.h"

#include <set>
#include <sstream>

#include "core/bundle/bundle.h"
#include "formats/file_io/file_io.h"

namespace sketchmo::builder {
namespace {

constexpr const char* kColumns = "motion\ttitle\tsubtitle";
constexpr std::uint64_t kMaxTableBytes = 1 << 20;  // a thousand motions take about 100 kB

// "SS_TT": digits, one underscore, digits (CMU's subject and trial).
bool IsMotionId(const std::string& s) {
  const std::size_t u = s.find('_');
  if (u == std::string::npos || u == 0 || u + 1 >= s.size()) return false;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (i != u && !(s[i] >= '0' && s[i] <= '9')) return false;
  return true;
}

}  // namespace

Result<std::vector<CuratedTitle>> ParseTitlesTable(const std::string& text,
                                                   const std::string& path) {
  using Titles = Result<std::vector<CuratedTitle>>;
  std::istringstream in(text);
  std::string line;
  int n = 0;
  auto fail = [&](const std::string& what) {
    return Titles::Fail(path + ":" + std::to_string(n) + ": " + what);
  };
  std::vector<CuratedTitle> rows;
  std::set<std::string> seen;
  bool header = false;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (n == 1) {
      if (line != kTitlesTableHeader)
        return fail(std::string("first line must be '") + kTitlesTableHeader +
                    "' (format and version), not '" + line.substr(0, 40) + "'");
      continue;
    }
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      if (line != kColumns) return fail("column header must be 'motion<TAB>title<TAB>subtitle'");
      header = true;
      continue;
    }
    std::vector<std::string> f;
    std::size_t start = 0;
    for (std::size_t tab; (tab = line.find('\t', start)) != std::string::npos; start = tab + 1)
      f.push_back(line.substr(start, tab - start));
    f.push_back(line.substr(start));
    if (f.size() != 3)
      return fail("expected 3 tab-separated fields motion, title, subtitle; found " +
                  std::to_string(f.size()));
    CuratedTitle t{f[0], f[1], f[2], n};
    if (!IsMotionId(t.motion)) return fail("motion '" + t.motion + "' is not an id like 49_18");
    if (!seen.insert(t.motion).second) return fail("motion " + t.motion + " is listed twice");
    if (t.title.empty()) return fail("title of " + t.motion + " is empty");
    std::string why = CheckTitleText(t.title, kMaxTitleBytes);
    if (!why.empty()) return fail("title of " + t.motion + ": " + why);
    why = CheckTitleText(t.subtitle, kMaxSubtitleBytes);
    if (!why.empty()) return fail("subtitle of " + t.motion + ": " + why);
    rows.push_back(std::move(t));
  }
  if (n == 0) return fail(std::string("empty file; the first line must be '") +
                          kTitlesTableHeader + "'");
  if (!header) return fail("no column header 'motion<TAB>title<TAB>subtitle'");
  return Titles::Ok(std::move(rows));
}

Result<std::vector<CuratedTitle>> ReadTitlesTable(const std::string& path) {
  const Result<std::string> bytes = file_io::ReadRegularFile(path, kMaxTableBytes);
  if (!bytes.ok()) return Result<std::vector<CuratedTitle>>::Fail(bytes.error);
  return ParseTitlesTable(*bytes.value, path);
}

}  // namespace sketchmo::builder
