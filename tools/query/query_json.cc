// SPDX-License-Identifier: MIT
#include "tools/query/query_json.h"

#include <cmath>
#include <vector>

#include "core/projection/projection.h"
#include "core/sketch/sketch.h"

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

json Refuse(const json& id, const std::string& why) {
  return {{"id", id}, {"ok", false}, {"error", why}};
}

}  // namespace

bool SketchToPosture(const nlohmann::ordered_json& sketch, Posture2D* out, std::string* error) {
  if (!sketch.is_object()) {
    *error = "a sketch must be an object with \"strokes\" or \"joints\"";
    return false;
  }
  if (sketch.contains("joints")) {
    const json& joints = sketch["joints"];
    if (!joints.is_object()) {
      *error = "\"joints\" must be an object of joint name -> [x, y]";
      return false;
    }
    for (int j = 0; j < kJointCount; ++j) {
      const std::string name(kJointNames[j]);
      if (!joints.contains(name)) {
        *error = "joint " + name + " is missing";
        return false;
      }
      Point2 p;
      if (!ReadPoint(joints[name], &p) || !std::isfinite(p.x) || !std::isfinite(p.y)) {
        *error = "joint " + name + " must be [x, y] with finite numbers";
        return false;
      }
      (*out)[j] = {p.x, -p.y};  // screen y down -> y up
    }
    for (const auto& [name, v] : joints.items()) {
      bool known = false;
      for (std::string_view n : kJointNames) known |= n == name;
      if (!known) {
        *error = "unknown joint \"" + name + "\"";
        return false;
      }
    }
    return true;
  }
  if (!sketch.contains("strokes")) {
    *error = "a sketch needs \"strokes\" or \"joints\"";
    return false;
  }
  if (sketch.contains("canvas")) {
    const json& c = sketch["canvas"];
    if (!c.is_array() || c.size() != 2 || !c[0].is_number() || !c[1].is_number() ||
        !(c[0].get<double>() > 0) || !(c[1].get<double>() > 0)) {
      *error = "\"canvas\" must be [width, height] in pixels";
      return false;
    }
  }
  const json& strokes = sketch["strokes"];
  if (!strokes.is_array()) {
    *error = "\"strokes\" must be an array of polylines";
    return false;
  }
  std::vector<std::vector<Point2>> points;
  for (std::size_t s = 0; s < strokes.size(); ++s) {
    if (!strokes[s].is_array()) {
      *error = "stroke " + std::to_string(s + 1) + " must be an array of [x, y] points";
      return false;
    }
    points.emplace_back();
    for (const json& v : strokes[s]) {
      Point2 p;
      if (!ReadPoint(v, &p)) {
        *error = "stroke " + std::to_string(s + 1) + " has a point that is not [x, y]";
        return false;
      }
      points.back().push_back(p);
    }
  }
  std::vector<StrokeView> views;
  for (const auto& p : points) views.push_back({p.data(), static_cast<int>(p.size())});
  LabelledSketch labelled;
  const SketchStatus status = LabelSketch(views, SketchParams{}, &labelled);
  if (status != SketchStatus::kOk) {
    *error = SketchStatusMessage(status);
    return false;
  }
  *out = labelled.joints;
  return true;
}

std::string AnswerLine(Engine& engine, const std::string& line, int line_number,
                       const Options& options) {
  json query;
  try {
    query = json::parse(line);
  } catch (const json::parse_error& e) {
    return Refuse(nullptr, "line " + std::to_string(line_number) + ": invalid JSON: " + e.what())
        .dump();
  }
  const json id = query.is_object() && query.contains("id") ? query["id"] : json(nullptr);
  if (!query.is_object()) return Refuse(id, "a query must be a JSON object").dump();
  // A query by example may give its one posture as "pose" in place of "sketches".
  if (!query.contains("sketches") && query.contains("pose"))
    query["sketches"] = json::array({json{{"pose", query["pose"]}}});
  if (!query.contains("sketches") || !query["sketches"].is_array() || query["sketches"].empty())
    return Refuse(id, "\"sketches\" must be a non-empty array").dump();
  const json& sketches = query["sketches"];
  if (sketches.size() > static_cast<std::size_t>(kMaxSequence))
    return Refuse(id, "at most 8 sketches per query").dump();
  const Bundle& bundle = engine.bundle();

  std::vector<SketchQuery> prepared(sketches.size());
  for (std::size_t i = 0; i < sketches.size(); ++i) {
    Posture2D posture;
    std::string why;
    const bool by_example = sketches[i].is_object() && sketches[i].contains("pose");
    if (by_example && !options.read_pose)
      return Refuse(id, "sketch " + std::to_string(i + 1) + ": \"pose\" is not available here")
          .dump();
    if (by_example ? !options.read_pose(sketches[i]["pose"], &posture, &why)
                   : !SketchToPosture(sketches[i], &posture, &why))
      return Refuse(id, "sketch " + std::to_string(i + 1) + ": " + why).dump();
    if (engine.PrepareQuery(posture, &prepared[i]) != QueryStatus::kOk)
      return Refuse(id, "sketch " + std::to_string(i + 1) + ": " +
                            QueryStatusMessage(QueryStatus::kNonFinite))
          .dump();
  }
  std::vector<Pick> picks;
  if (query.contains("picks")) {
    const json& ps = query["picks"];
    if (!ps.is_array()) return Refuse(id, "\"picks\" must be an array").dump();
    for (const json& p : ps) {
      if (!p.is_object() || !p.contains("sketch") || !p["sketch"].is_number_integer() ||
          !p.contains("motion") || !p["motion"].is_string() || !p.contains("frame") ||
          !p["frame"].is_number_integer() || !p.contains("view") ||
          !p["view"].is_number_integer())
        return Refuse(id, "a pick is {\"sketch\": i, \"motion\": id, \"frame\": f, \"view\": v}")
            .dump();
      const int s = p["sketch"].get<int>(), frame = p["frame"].get<int>(),
                view = p["view"].get<int>();
      const std::string motion = p["motion"].get<std::string>();
      if (s < 0 || s >= static_cast<int>(sketches.size()) || view < 1 || view > kViewCount)
        return Refuse(id, "pick: sketch or view out of range").dump();
      int keypose = -1;
      for (const BundleMotion& m : bundle.motions) {
        if (m.name != motion) continue;
        for (int k = m.first_keypose; k < m.first_keypose + m.keypose_count; ++k)
          if (bundle.keyposes[static_cast<std::size_t>(k)].source_frame == frame) keypose = k;
      }
      if (keypose < 0)
        return Refuse(id, "pick: motion " + motion + " has no key posture at frame " +
                              std::to_string(frame))
            .dump();
      picks.push_back({s, static_cast<std::uint32_t>(keypose * kViewCount + view - 1)});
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
    std::vector<SequenceMatch> matches(static_cast<std::size_t>(kMaxTopK));
    QueryStatus status;
    QueryScratch scratch = engine.MakeScratch();
    const int found = engine.QuerySequence(prepared, picks, so, scratch, matches, &status);
    if (status != QueryStatus::kOk) return Refuse(id, QueryStatusMessage(status)).dump();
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
  return answer.dump();
}

}  // namespace sketchmo::query
