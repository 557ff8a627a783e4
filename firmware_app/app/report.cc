// SPDX-License-Identifier: MIT
#include "firmware_app/app/report.h"

#include <cstdio>

namespace sketchmo::kiosk {
namespace {

using json = nlohmann::ordered_json;

std::string MotionName(const Flow& flow, int motion) {
  const Bundle* b = flow.bundle();
  if (!b || motion < 0 || motion >= static_cast<int>(b->motions.size())) return "?";
  return ValidUtf8(b->motions[static_cast<std::size_t>(motion)].name);
}

// Length of the well-formed UTF-8 sequence at the start of `s`, or 0 (RFC 3629 table).
std::size_t Utf8SequenceLength(std::string_view s) {
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(s[i]); };
  const unsigned char b0 = byte(0);
  if (b0 < 0x80) return 1;
  std::size_t n = 0;
  unsigned char lo = 0x80, hi = 0xbf;  // the allowed range of the second byte
  if (b0 >= 0xc2 && b0 <= 0xdf) {
    n = 2;
  } else if (b0 >= 0xe0 && b0 <= 0xef) {
    n = 3;
    if (b0 == 0xe0) lo = 0xa0;  // overlong
    if (b0 == 0xed) hi = 0x9f;  // UTF-16 surrogates
  } else if (b0 >= 0xf0 && b0 <= 0xf4) {
    n = 4;
    if (b0 == 0xf0) lo = 0x90;  // overlong
    if (b0 == 0xf4) hi = 0x8f;  // over U+10FFFF
  } else {
    return 0;  // a continuation byte, C0/C1 (overlong) or F5..FF
  }
  if (s.size() < n || byte(1) < lo || byte(1) > hi) return 0;
  for (std::size_t i = 2; i < n; ++i) {
    if (byte(i) < 0x80 || byte(i) > 0xbf) return 0;
  }
  return n;
}

json CandidateJson(const Flow& flow, const Candidate& c) {
  return json{{"motion", MotionName(flow, c.motion)},
              {"motion_id", c.motion},
              {"keypose", c.keypose},
              {"view", c.view},
              {"distance", c.distance},
              {"labelling", c.labelling}};
}

}  // namespace

std::string ValidUtf8(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  while (!text.empty()) {
    const std::size_t n = Utf8SequenceLength(text);
    if (n == 0) {
      out += "\xef\xbf\xbd";  // U+FFFD REPLACEMENT CHARACTER
      text.remove_prefix(1);
    } else {
      out.append(text.substr(0, n));
      text.remove_prefix(n);
    }
  }
  return out;
}

std::string ReportText(const json& report) {
  return report.dump(2, ' ', false, json::error_handler_t::replace) + "\n";
}

json BuildReport(const Flow& flow, const ReportInputs& in) {
  json r;
  r["format"] = "sketchmo-kiosk-report";
  r["version"] = kReportVersion;
  r["session"] = ValidUtf8(in.session);
  r["device"] = ValidUtf8(in.device_name);
  r["events"] = in.events;
  r["duration_s"] = in.duration_s;
  r["strokes"] = in.pen.strokes;
  r["undos"] = in.pen.undos;
  r["drops"] = in.pen.drops;
  r["device_lost"] = in.device_lost;
  json sketches = json::array();
  for (const SketchOutcome& o : flow.outcomes()) {
    json s{{"time_s", o.time_us * 1e-6},
           {"strokes", o.strokes},
           {"outcome", o.answered ? "answer" : "refused"}};
    if (!o.answered) s["reason"] = ValidUtf8(o.refusal);
    json cands = json::array();
    for (const Candidate& c : o.candidates) cands.push_back(CandidateJson(flow, c));
    s["candidates"] = cands;
    s["picked"] = o.picked >= 0 ? json(o.picked) : json(nullptr);
    s["added"] = o.added;
    sketches.push_back(s);
  }
  r["sketches"] = sketches;
  json seq = json::array();
  for (int i = 0; i < flow.sequence_size(); ++i) {
    const SequenceEntry& e = flow.sequence(i);
    seq.push_back(e.has_pick ? CandidateJson(flow, e.pick) : json(nullptr));
  }
  r["sequence"] = seq;
  json motions = json::array();
  for (const SequenceMatch& m : flow.results()) {
    json kps = json::array();
    for (int i = 0; i < flow.sequence_size(); ++i)
      kps.push_back(m.keypose[static_cast<std::size_t>(i)]);
    motions.push_back(json{{"motion", MotionName(flow, m.motion)},
                           {"motion_id", m.motion},
                           {"matched", m.matched},
                           {"cost", m.cost},
                           {"keyposes", kps}});
  }
  r["motions"] = motions;
  const PlaybackState& p = flow.playback();
  r["playback"] = flow.screen() == Screen::kPlayback ? json{{"motion", MotionName(flow, p.motion)},
                                                            {"time_s", p.time_s},
                                                            {"playing", p.playing},
                                                            {"speed", p.speed},
                                                            {"loop", p.loop}}
                                                     : json(nullptr);
  r["final_screen"] = ScreenName(flow.screen());
  r["language"] = ValidUtf8(in.language);
  r["message"] = ValidUtf8(flow.message());
  r["timeouts"] = flow.timeouts();
  r["ignored_taps"] = flow.ignored_taps();
  r["frame"] =
      json{{"width", in.frame_width},
           {"height", in.frame_height},
           {"pixel_hash", in.pixel_hash},
           {"thumbnail", in.thumbnail},
           {"screenshot", in.screenshot.empty() ? json(nullptr) : json(ValidUtf8(in.screenshot))}};
  return r;
}

std::string SummaryText(const json& r) {
  std::string out;
  char buf[256];
  std::snprintf(buf, sizeof buf, "strokes: %d (undos %d, drops %d)%s\n", r["strokes"].get<int>(),
                r["undos"].get<int>(), r["drops"].get<int>(),
                r["device_lost"].get<bool>() ? ", device lost" : "");
  out += buf;
  int i = 0;
  for (const json& s : r["sketches"]) {
    std::snprintf(buf, sizeof buf, "sketch %d (%d strokes): ", ++i, s["strokes"].get<int>());
    out += buf;
    if (s["outcome"] == "refused") {
      out += "refused: " + s["reason"].get<std::string>() + "\n";
      continue;
    }
    out += "candidates";
    for (const json& c : s["candidates"]) {
      std::snprintf(buf, sizeof buf, " %s (view %d, %.3f)", c["motion"].get<std::string>().c_str(),
                    c["view"].get<int>(), c["distance"].get<double>());
      out += buf;
    }
    out += "\n";
  }
  if (!r["motions"].empty()) {
    out += "motions:";
    for (const json& m : r["motions"]) {
      std::snprintf(buf, sizeof buf, " %s (%d matched, cost %.3f)",
                    m["motion"].get<std::string>().c_str(), m["matched"].get<int>(),
                    m["cost"].get<double>());
      out += buf;
    }
    out += "\n";
  }
  out += "final screen: " + r["final_screen"].get<std::string>() + "\n";
  return out;
}

}  // namespace sketchmo::kiosk
