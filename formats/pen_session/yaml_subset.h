// SPDX-License-Identifier: MIT
// A reader for the small part of YAML that `libinput record` writes: block mappings and
// sequences by indentation (a sequence may sit at its key's indentation), "- key: value" items,
// plain, "double" and 'single' quoted scalars, one-line flow collections ([...], {...}, nested),
// and # comments. Anchors, tags, block scalars (| >) and multi-line scalars are refused with a
// "file:line: what" error. See LIBINPUT_RECORD.md.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "formats/pen_session/session.h"

namespace sketchmo::pen_session {

struct YamlEntry;

struct YamlNode {
  enum class Kind { kScalar, kMap, kSeq };
  Kind kind = Kind::kScalar;
  int line = 0;        // 1-based line where the node starts
  std::string scalar;  // kScalar ("" for an empty value)
  bool quoted = false;
  // kMap, in file order. A struct of its own, not std::pair: a pair of a type still being
  // defined is ill-formed, and clang with libstdc++ (the fuzz build) rejects it.
  std::vector<YamlEntry> map;
  std::vector<YamlNode> seq;                          // kSeq

  bool is_map() const { return kind == Kind::kMap; }
  bool is_seq() const { return kind == Kind::kSeq; }
  bool is_scalar() const { return kind == Kind::kScalar; }
  // The value of `key` in a mapping, or nullptr.
  const YamlNode* Find(std::string_view key) const;
};

struct YamlEntry {
  std::string key;
  YamlNode value;
};

// Lines over limits.max_line_bytes, NUL bytes and nesting deeper than limits.max_depth (block
// and flow levels added up) are refused with "file:line: what".
Result<YamlNode> ParseYamlSubset(std::string_view text, std::string_view file_name,
                                 const ReadLimits& limits = {});

}  // namespace sketchmo::pen_session
