// SPDX-License-Identifier: MIT
#include "tools/query/query_json.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <vector>

#include "core/projection/projection.h"

namespace sketchmo::query {
namespace {

using json = nlohmann::ordered_json;

bool ReadPoint(const json& v, Point2* p) {
  if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number()) return false;
  p->x = v[0].get<double>();
  p->y = v[1].get<double>();
  return true;
}

// Rounds to 4 decimals so answers are short and stable across platforms.
double Round4(double v) { return std::round(v * 1e4) / 1e4; }

json CandidateJson(const Engine& engine, const Candidate& c) {
  const Bundle& b = engine.bundle();
  const BundleKeypose& k = b.keyposes[static_cast<std::size_t>(c.keypose)];
  return {{"motion", b.motions[static_cast<std::size_t>(c.motion)].name},
          {"time_s", Round4(k.time_s)},
          {"frame", k.source_frame},
          {"view", c.view},
          {"distance", Round4(c.distance)}};
}

// Every answer is written this way: bytes that are not UTF-8 (in a parser's message quoting
// the input) become U+FFFD instead of throwing.
std::string Dump(const json& answer) {
  return answer.dump(-1, ' ', false, json::error_handler_t::replace);
}

json Refuse(const json& id, const std::string& why) {
  return {{"id", id}, {"ok", false}, {"error", why}};
}

std::string LinePrefix(std::uint64_t line_number) {
  return "line " + std::to_string(line_number) + ": ";
}

// An integer field of an object, in [lo, hi]. Only an integer literal counts: 3.0 or 1e12 is a
// float to JSON and is refused, as is a value out of range (never truncated or wrapped).
Result<int> ReadIntField(const json& object, const char* field, std::int64_t lo, std::int64_t hi,
                         const std::string& where) {
  const auto it = object.find(field);
  if (it == object.end()) {
    return Result<int>::Fail(where + ": \"" + field + "\" is missing");
  }
  bool in_range = false;
  std::int64_t value = 0;
  if (it->is_number_unsigned()) {
    const std::uint64_t u = it->get<std::uint64_t>();
    in_range = u <= static_cast<std::uint64_t>(hi);
    if (in_range) value = static_cast<std::int64_t>(u);
  } else if (it->is_number_integer()) {
    value = it->get<std::int64_t>();
    in_range = true;
  }
  if (!in_range || value < lo || value > hi) {
    return Result<int>::Fail(where + ": \"" + field + "\" must be an integer in " +
                             std::to_string(lo) + ".." + std::to_string(hi));
  }
  return Result<int>::Ok(static_cast<int>(value));
}

}  // namespace

std::size_t NestingDepth(std::string_view text) {
  std::size_t depth = 0, deepest = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') {
        ++i;  // the escaped character cannot end the string
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return deepest;
}

Result<Posture2D> SketchToPosture(const nlohmann::ordered_json& sketch, const Limits& limits) {
  using R = Result<Posture2D>;
  if (!sketch.is_object()) {
    return R::Fail("a sketch must be an object with \"strokes\" or \"joints\"");
  }
  if (sketch.contains("joints")) {
    const json& joints = sketch["joints"];
    if (!joints.is_object()) {
      return R::Fail("\"joints\" must be an object of joint name -> [x, y]");
    }
    Posture2D out{};
    for (int j = 0; j < kJointCount; ++j) {
      const std::string name(kJointNames[j]);
      if (!joints.contains(name)) {
        return R::Fail("joint " + name + " is missing");
      }
      Point2 p;
      // The labeller's bound on stroke coordinates holds for joints too: 1e308 is finite, but
      // no screen is that large and the engine would answer it as some normal posture.
      if (!ReadPoint(joints[name], &p) || !(std::abs(p.x) <= kMaxCoordinatePx) ||
          !(std::abs(p.y) <= kMaxCoordinatePx)) {
        return R::Fail("joint " + name +
                       " must be [x, y] with finite numbers within +-1000000 pixels");
      }
      out[j] = {p.x, -p.y};  // screen y down -> y up
    }
    for (const auto& [name, v] : joints.items()) {
      bool known = false;
      for (std::string_view n : kJointNames) known |= n == name;
      if (!known) {
        return R::Fail("unknown joint \"" + name + "\"");
      }
    }
    return R::Ok(out);
  }
  if (!sketch.contains("strokes")) {
    return R::Fail("a sketch needs \"strokes\" or \"joints\"");
  }
  if (sketch.contains("canvas")) {
    const json& c = sketch["canvas"];
    if (!c.is_array() || c.size() != 2 || !c[0].is_number() || !c[1].is_number() ||
        !(c[0].get<double>() > 0) || !(c[1].get<double>() > 0)) {
      return R::Fail("\"canvas\" must be [width, height] in pixels");
    }
  }
  const json& strokes = sketch["strokes"];
  if (!strokes.is_array()) {
    return R::Fail("\"strokes\" must be an array of polylines");
  }
  // Counted before anything is copied; the labeller then applies its own, tighter rules.
  if (strokes.size() > static_cast<std::size_t>(limits.max_strokes)) {
    return R::Fail("\"strokes\" has " + std::to_string(strokes.size()) +
                   " strokes, over the limit of " + std::to_string(limits.max_strokes) +
                   " (--max-strokes)");
  }
  std::vector<std::vector<Point2>> points;
  for (std::size_t s = 0; s < strokes.size(); ++s) {
    if (!strokes[s].is_array()) {
      return R::Fail("stroke " + std::to_string(s + 1) + " must be an array of [x, y] points");
    }
    if (strokes[s].size() > static_cast<std::size_t>(limits.max_points)) {
      return R::Fail("stroke " + std::to_string(s + 1) + " has " +
                     std::to_string(strokes[s].size()) + " points, over the limit of " +
                     std::to_string(limits.max_points) + " (--max-points)");
    }
    points.emplace_back();
    for (const json& v : strokes[s]) {
      Point2 p;
      if (!ReadPoint(v, &p)) {
        return R::Fail("stroke " + std::to_string(s + 1) + " has a point that is not [x, y]");
      }
      points.back().push_back(p);
    }
  }
  std::vector<StrokeView> views;
  for (const auto& p : points) views.push_back({p.data(), static_cast<int>(p.size())});
  LabelledSketch labelled;
  const SketchStatus status = LabelSketch(views, SketchParams{}, &labelled);
  if (status != SketchStatus::kOk) {
    return R::Fail(SketchStatusMessage(status));
  }
  return R::Ok(labelled.joints);
}

namespace {

json AnswerQuery(Engine& engine, const json& given, const json& id, const Options& options) {
  if (!given.is_object()) return Refuse(id, "a query must be a JSON object");
  // A query by example may give its one posture as "pose" in place of "sketches".
  json by_example;
  if (!given.contains("sketches") && given.contains("pose")) {
    by_example = given;
    by_example["sketches"] = json::array({json{{"pose", given["pose"]}}});
  }
  const json& query = by_example.is_null() ? given : by_example;
  if (!query.contains("sketches") || !query["sketches"].is_array() || query["sketches"].empty())
    return Refuse(id, "\"sketches\" must be a non-empty array");
  const json& sketches = query["sketches"];
  if (sketches.size() > static_cast<std::size_t>(kMaxSequence))
    return Refuse(id, "at most 8 sketches per query");
  const Bundle& bundle = engine.bundle();

  std::vector<SketchQuery> prepared(sketches.size());
  for (std::size_t i = 0; i < sketches.size(); ++i) {
    const bool from_file = sketches[i].is_object() && sketches[i].contains("pose");
    if (from_file && !options.read_pose)
      return Refuse(id, "sketch " + std::to_string(i + 1) + ": \"pose\" is not available here");
    const Result<Posture2D> posture = from_file ? options.read_pose(sketches[i]["pose"])
                                                : SketchToPosture(sketches[i], options.limits);
    if (!posture.ok()) return Refuse(id, "sketch " + std::to_string(i + 1) + ": " + posture.error);
    if (engine.PrepareQuery(*posture.value, &prepared[i]) != QueryStatus::kOk)
      return Refuse(id, "sketch " + std::to_string(i + 1) + ": " +
                            QueryStatusMessage(QueryStatus::kNonFinite));
  }
  std::vector<Pick> picks;
  if (query.contains("picks")) {
    const json& ps = query["picks"];
    if (!ps.is_array()) return Refuse(id, "\"picks\" must be an array");
    // The engine takes at most kMaxSequence picks (kTooManyPicks). Refused here before any is
    // looked up, and also for a single sketch, where picks are otherwise not used.
    if (ps.size() > static_cast<std::size_t>(kMaxSequence))
      return Refuse(id, "\"picks\" has " + std::to_string(ps.size()) + ": " +
                            QueryStatusMessage(QueryStatus::kTooManyPicks));
    for (std::size_t n = 0; n < ps.size(); ++n) {
      const json& p = ps[n];
      if (!p.is_object() || !p.contains("motion") || !p["motion"].is_string())
        return Refuse(id, "a pick is {\"sketch\": i, \"motion\": id, \"frame\": f, \"view\": v}");
      const std::string where = "pick " + std::to_string(n + 1);
      const Result<int> s =
          ReadIntField(p, "sketch", 0, static_cast<std::int64_t>(sketches.size()) - 1, where);
      if (!s.ok()) return Refuse(id, s.error);
      const Result<int> frame = ReadIntField(p, "frame", 0, std::numeric_limits<int>::max(), where);
      if (!frame.ok()) return Refuse(id, frame.error);
      const Result<int> view = ReadIntField(p, "view", 1, kViewCount, where);
      if (!view.ok()) return Refuse(id, view.error);
      const std::string motion = p["motion"].get<std::string>();
      int keypose = -1;
      for (const BundleMotion& m : bundle.motions) {
        if (m.name != motion) continue;
        for (int k = m.first_keypose; k < m.first_keypose + m.keypose_count; ++k)
          if (bundle.keyposes[static_cast<std::size_t>(k)].source_frame == *frame.value)
            keypose = k;
      }
      if (keypose < 0)
        return Refuse(id, "pick: motion " + motion + " has no key posture at frame " +
                              std::to_string(*frame.value));
      picks.push_back(
          {*s.value, static_cast<std::uint32_t>(keypose * kViewCount + *view.value - 1)});
    }
  }

  json answer = {{"id", id}, {"ok", true}};
  json all_candidates = json::array();
  QueryOptions qo;
  qo.top_k = options.top_k;
  qo.distinct_motions = !options.several_per_motion;
  qo.brute_force = options.brute_force;
  std::vector<Candidate> cands(static_cast<std::size_t>(kMaxTopK));
  for (const SketchQuery& q : prepared) {
    const int found = engine.QueryPosture(q, qo, cands);
    json list = json::array();
    for (int c = 0; c < found; ++c) list.push_back(CandidateJson(engine, cands[c]));
    all_candidates.push_back(list);
  }
  answer["candidates"] = all_candidates;
  if (prepared.size() >= 2) {
    SequenceOptions so;
    so.top_k = options.top_k;
    so.found_slack = options.found_slack;
    so.complete_fine = options.complete_fine;
    so.scan_found = options.scan_found;
    std::vector<SequenceMatch> matches(static_cast<std::size_t>(kMaxTopK));
    QueryStatus status;
    QueryScratch scratch = engine.MakeScratch();
    const int found = engine.QuerySequence(prepared, picks, so, scratch, matches, &status);
    if (status != QueryStatus::kOk) return Refuse(id, QueryStatusMessage(status));
    json motions = json::array();
    for (int i = 0; i < found; ++i) {
      const SequenceMatch& m = matches[i];
      json times = json::array();
      for (std::size_t s = 0; s < prepared.size(); ++s) {
        if (m.keypose[s] < 0) {
          times.push_back(nullptr);
        } else {
          times.push_back(Round4(bundle.keyposes[static_cast<std::size_t>(m.keypose[s])].time_s));
        }
      }
      motions.push_back({{"motion", bundle.motions[static_cast<std::size_t>(m.motion)].name},
                         {"cost", Round4(m.cost)},
                         {"times_s", times},
                         {"matched", m.matched},
                         {"partial", m.matched < static_cast<int>(prepared.size())},
                         {"complete", m.matched == static_cast<int>(prepared.size())}});
    }
    answer["motions"] = motions;
  }
  return answer;
}

}  // namespace

std::string AnswerOverlongLine(std::uint64_t line_number, const Options& options) {
  return Dump(Refuse(nullptr, LinePrefix(line_number) + "longer than " +
                                  std::to_string(options.limits.max_line_bytes) +
                                  " bytes (--max-line-bytes); skipped"));
}

std::string AnswerLine(Engine& engine, const std::string& line, std::uint64_t line_number,
                       const Options& options) {
  json id = nullptr;
  try {
    if (line.size() > options.limits.max_line_bytes)
      return AnswerOverlongLine(line_number, options);
    // Checked before parsing: a deep value would recurse when copied, echoed or dumped.
    if (NestingDepth(line) > static_cast<std::size_t>(options.limits.max_depth)) {
      return Dump(Refuse(nullptr, LinePrefix(line_number) + "nesting deeper than " +
                                      std::to_string(options.limits.max_depth) +
                                      " levels (--max-depth)"));
    }
    json query;
    try {
      query = json::parse(line);
    } catch (const json::exception& e) {
      // parse_error, and out_of_range for a number beyond double such as 1e400.
      return Dump(Refuse(nullptr, LinePrefix(line_number) + "invalid JSON: " + e.what()));
    }
    if (query.is_object() && query.contains("id")) id = query["id"];
    return Dump(AnswerQuery(engine, query, id, options));
  } catch (const std::exception& e) {
    try {
      return Dump(Refuse(id, LinePrefix(line_number) + "cannot answer: " + e.what()));
    } catch (...) {
    }
  } catch (...) {
  }
  // Even the refusal could not be built (out of memory): a fixed answer.
  return "{\"id\":null,\"ok\":false,\"error\":\"line " + std::to_string(line_number) +
         ": cannot answer\"}";
}

}  // namespace sketchmo::query
