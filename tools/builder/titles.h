// SPDX-License-Identifier: MIT
// The curated titles table (TITLES.md beside this file): a visitor-facing title and subtitle
// per motion id, read by the builder and stored in the bundle's titles table.
#pragma once

#include <string>
#include <vector>

#include "core/result/result.h"

namespace sketchmo::builder {

// The first line of every titles table: its format and version.
inline constexpr const char* kTitlesTableHeader = "# sketchmo-titles 1";

struct CuratedTitle {
  std::string motion;  // "49_18", as the bundle names motions
  std::string title, subtitle;
  int line = 0;  // in the table, for messages
};

// Parses a table's text; fails with "PATH:LINE: what" (naming the field) on the first
// problem: a wrong or missing version line or column header, a row without exactly three
// tab-separated fields, a bad motion id, a duplicate id, an empty, too long or non-UTF-8 title
// or subtitle.
Result<std::vector<CuratedTitle>> ParseTitlesTable(const std::string& text,
                                                   const std::string& path);
// Reads PATH (a bounded regular file) and parses it.
Result<std::vector<CuratedTitle>> ReadTitlesTable(const std::string& path);

}  // namespace sketchmo::builder
