// SPDX-License-Identifier: MIT
#include "formats/pen_session/yaml_subset.h"

#include <climits>

namespace sketchmo::pen_session {
namespace {

struct Line {
  int number = 0;
  int indent = 0;
  std::string_view content;  // without indentation, comment and trailing blanks
};

bool IsDash(std::string_view s) {
  return !s.empty() && s[0] == '-' && (s.size() == 1 || s[1] == ' ');
}

// Position of the ':' that ends a mapping key at the start of `s`, or npos.
std::size_t KeyEnd(std::string_view s) {
  if (s.empty() || s[0] == '[' || s[0] == '{') return std::string_view::npos;
  std::size_t i = 0;
  if (s[0] == '"' || s[0] == '\'') {
    const char q = s[0];
    for (i = 1; i < s.size() && s[i] != q; ++i) {
      if (q == '"' && s[i] == '\\') ++i;
    }
    ++i;
    return i < s.size() && s[i] == ':' && (i + 1 == s.size() || s[i + 1] == ' ')
               ? i
               : std::string_view::npos;
  }
  for (; i < s.size(); ++i) {
    if (s[i] == ':' && (i + 1 == s.size() || s[i + 1] == ' ')) return i;
  }
  return std::string_view::npos;
}

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

class Parser {
 public:
  Parser(std::string_view text, std::string_view file, const ReadLimits& limits)
      : file_(file), limits_(limits) {
    Split(text);
  }

  Result<YamlNode> Run() {
    YamlNode root;
    root.kind = YamlNode::Kind::kMap;
    root.line = 1;
    if (error_.empty() && !lines_.empty()) {
      root = Block(0);
      if (error_.empty() && i_ < lines_.size()) Fail(lines_[i_].number, "unexpected line");
    }
    if (!error_.empty()) return Result<YamlNode>::Fail(error_);
    return Result<YamlNode>{std::move(root), {}};
  }

 private:
  void Fail(int line, const std::string& what) {
    if (error_.empty()) error_ = std::string(file_) + ":" + std::to_string(line) + ": " + what;
  }

  void Split(std::string_view text) {
    int number = 0;
    std::size_t pos = 0;
    while (pos < text.size()) {
      std::size_t nl = text.find('\n', pos);
      if (nl == std::string_view::npos) nl = text.size();
      std::string_view raw = text.substr(pos, nl - pos);
      pos = nl + 1;
      if (number == INT_MAX) return Fail(number, "more lines than this reader counts");
      ++number;
      if (const std::string bad = CheckLine(raw, limits_); !bad.empty()) return Fail(number, bad);
      Line l;
      l.number = number;
      while (static_cast<std::size_t>(l.indent) < raw.size() && raw[l.indent] == ' ') ++l.indent;
      if (static_cast<std::size_t>(l.indent) < raw.size() && raw[l.indent] == '\t') {
        return Fail(number, "tab in indentation");
      }
      l.content = Trim(StripComment(raw.substr(l.indent)));
      if (l.content.empty()) continue;
      if (l.content == "---" && lines_.empty()) continue;
      if (l.content == "...") break;
      lines_.push_back(l);
    }
  }

  static std::string_view StripComment(std::string_view s) {
    char quote = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      const char c = s[i];
      if (quote) {
        if (quote == '"' && c == '\\') {
          ++i;
        } else if (c == quote) {
          quote = 0;
        }
      } else if (c == '"' || c == '\'') {
        if (i == 0 || s[i - 1] == ' ' || s[i - 1] == '[' || s[i - 1] == '{' || s[i - 1] == ',' ||
            s[i - 1] == ':' || s[i - 1] == '-') {
          quote = c;
        }
      } else if (c == '#' && (i == 0 || s[i - 1] == ' ' || s[i - 1] == '\t')) {
        return s.substr(0, i);
      }
    }
    return s;
  }

  // Every block and flow collection is one level of nesting; the parser recurses per level, so
  // the limit is what keeps a hostile file from overflowing the stack.
  bool Enter(int line) {
    if (++depth_ <= limits_.max_depth) return true;
    Fail(line,
         "nested deeper than " + std::to_string(limits_.max_depth) + " levels, over the limit");
    --depth_;
    return false;
  }

  YamlNode Block(int min_indent) {
    const Line& l = lines_[i_];
    if (l.indent < min_indent) {
      Fail(l.number, "expected an indented block");
      return {};
    }
    if (!Enter(l.number)) return {};
    YamlNode n = IsDash(l.content) ? Seq(l.indent) : Map(l.indent);
    --depth_;
    return n;
  }

  YamlNode Seq(int indent) {
    YamlNode node;
    node.kind = YamlNode::Kind::kSeq;
    node.line = lines_[i_].number;
    while (error_.empty() && i_ < lines_.size() && lines_[i_].indent == indent &&
           IsDash(lines_[i_].content)) {
      Line& l = lines_[i_];
      const std::string_view rest = Trim(l.content.substr(1));
      if (rest.empty()) {
        ++i_;
        if (i_ < lines_.size() && lines_[i_].indent > indent) {
          node.seq.push_back(Block(indent + 1));
        } else {
          node.seq.push_back(Empty(l.number));
        }
      } else if (IsDash(rest) || KeyEnd(rest) != std::string_view::npos) {
        // "- key: value": a block that starts on the dash's line, indented to the key.
        l.indent += static_cast<int>(l.content.size() - rest.size());
        l.content = rest;
        node.seq.push_back(Block(l.indent));
      } else {
        node.seq.push_back(Inline(rest, l.number));
        ++i_;
      }
    }
    if (error_.empty() && i_ < lines_.size() && lines_[i_].indent > indent) {
      Fail(lines_[i_].number, "unexpected indentation");
    }
    return node;
  }

  YamlNode Map(int indent) {
    YamlNode node;
    node.kind = YamlNode::Kind::kMap;
    node.line = lines_[i_].number;
    while (error_.empty() && i_ < lines_.size()) {
      const Line& l = lines_[i_];
      if (l.indent < indent) break;
      if (l.indent > indent) {
        Fail(l.number, "unexpected indentation");
        break;
      }
      if (IsDash(l.content)) {
        Fail(l.number, "a sequence item where a 'key: value' was expected");
        break;
      }
      const std::size_t colon = KeyEnd(l.content);
      if (colon == std::string_view::npos) {
        Fail(l.number, "expected 'key: value'");
        break;
      }
      YamlNode key = Inline(Trim(l.content.substr(0, colon)), l.number);
      const std::string_view rest = Trim(l.content.substr(colon + 1));
      ++i_;
      YamlNode value;
      if (!rest.empty()) {
        value = Inline(rest, l.number);
      } else if (i_ < lines_.size() && lines_[i_].indent > indent) {
        value = Block(indent + 1);
      } else if (i_ < lines_.size() && lines_[i_].indent == indent && IsDash(lines_[i_].content)) {
        value = Seq(indent);  // a sequence may sit at its key's indentation
      } else {
        value = Empty(l.number);
      }
      node.map.push_back(YamlEntry{std::move(key.scalar), std::move(value)});
    }
    return node;
  }

  static YamlNode Empty(int line) {
    YamlNode n;
    n.line = line;
    return n;
  }

  // A value written on one line: a scalar or a flow collection.
  YamlNode Inline(std::string_view s, int line) {
    if (!s.empty() && (s[0] == '|' || s[0] == '>')) {
      Fail(line, "block scalars (| or >) are not supported");
      return {};
    }
    if (!s.empty() && (s[0] == '&' || s[0] == '*' || s[0] == '!')) {
      Fail(line, "anchors, aliases and tags are not supported");
      return {};
    }
    std::size_t pos = 0;
    YamlNode n = Flow(s, &pos, line, false);
    while (pos < s.size() && s[pos] == ' ') ++pos;
    if (error_.empty() && pos != s.size()) Fail(line, "unexpected text after a value");
    return n;
  }

  YamlNode Flow(std::string_view s, std::size_t* pos, int line, bool in_flow) {
    YamlNode n;
    n.line = line;
    while (*pos < s.size() && s[*pos] == ' ') ++*pos;
    if (*pos < s.size() && (s[*pos] == '[' || s[*pos] == '{')) {
      if (!Enter(line)) return n;
      n = FlowCollection(s, pos, line);
      --depth_;
      return n;
    }
    return Scalar(s, pos, line, in_flow, false);
  }

  YamlNode FlowCollection(std::string_view s, std::size_t* pos, int line) {
    YamlNode n;
    n.line = line;
    const bool is_map = s[*pos] == '{';
    const char close = is_map ? '}' : ']';
    n.kind = is_map ? YamlNode::Kind::kMap : YamlNode::Kind::kSeq;
    ++*pos;
    while (error_.empty()) {
      while (*pos < s.size() && s[*pos] == ' ') ++*pos;
      if (*pos < s.size() && s[*pos] == close) {
        ++*pos;
        return n;
      }
      if (is_map) {
        YamlNode key = Scalar(s, pos, line, true, true);
        if (*pos >= s.size() || s[*pos] != ':') {
          Fail(line, "expected ':' in a flow mapping");
          return n;
        }
        ++*pos;
        n.map.push_back(YamlEntry{std::move(key.scalar), Flow(s, pos, line, true)});
      } else {
        n.seq.push_back(Flow(s, pos, line, true));
      }
      while (*pos < s.size() && s[*pos] == ' ') ++*pos;
      if (*pos < s.size() && s[*pos] == ',') {
        ++*pos;
      } else if (*pos >= s.size() || s[*pos] != close) {
        Fail(line, std::string("unterminated flow collection (missing '") + close + "')");
        return n;
      }
    }
    return n;
  }

  YamlNode Scalar(std::string_view s, std::size_t* pos, int line, bool in_flow, bool is_key) {
    YamlNode n;
    n.line = line;
    while (*pos < s.size() && s[*pos] == ' ') ++*pos;
    if (*pos < s.size() && (s[*pos] == '"' || s[*pos] == '\'')) {
      const char q = s[(*pos)++];
      n.quoted = true;
      while (true) {
        if (*pos >= s.size()) {
          Fail(line, "unterminated quoted string");
          return n;
        }
        const char c = s[(*pos)++];
        if (c == q) {
          if (q == '\'' && *pos < s.size() && s[*pos] == '\'') {
            n.scalar += '\'';
            ++*pos;
            continue;
          }
          return n;
        }
        if (q == '"' && c == '\\' && *pos < s.size()) {
          const char e = s[(*pos)++];
          n.scalar += e == 'n' ? '\n' : e == 't' ? '\t' : e;
        } else {
          n.scalar += c;
        }
      }
    }
    const std::size_t start = *pos;
    while (*pos < s.size()) {
      const char c = s[*pos];
      if (in_flow && (c == ',' || c == ']' || c == '}')) break;
      if (is_key && c == ':') break;
      ++*pos;
    }
    n.scalar = std::string(Trim(s.substr(start, *pos - start)));
    return n;
  }

  std::string_view file_;
  ReadLimits limits_;
  int depth_ = 0;
  std::vector<Line> lines_;
  std::size_t i_ = 0;
  std::string error_;
};

}  // namespace

const YamlNode* YamlNode::Find(std::string_view key) const {
  for (const auto& [k, v] : map) {
    if (k == key) return &v;
  }
  return nullptr;
}

Result<YamlNode> ParseYamlSubset(std::string_view text, std::string_view file_name,
                                 const ReadLimits& limits) {
  return Parser(text, file_name, limits).Run();
}

}  // namespace sketchmo::pen_session
