// SPDX-License-Identifier: MIT
// sketchmo-session-gen: writes the kiosk's recorded test sessions (tests/data/sessions/) as
// evemu files, on the description of a real tablet, from key postures of a bundle built from
// the shipped corpus. Each session gets NAME.evemu and NAME.expect.json; the expectation's
// "intent" fields (what the script does by construction) are (re)written here, the observed
// fields (candidates, motions, thumbnail) are kept: tests/kiosk fills them on request.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "core/bundle/bundle.h"
#include "core/projection/projection.h"
#include "formats/pen_session/evemu.h"
#include "tools/session_gen/pen_script.h"

namespace sketchmo::session_gen {
namespace {

using json = nlohmann::ordered_json;
using Strokes = std::vector<std::vector<CanvasPoint>>;

// Version of the NAME.expect.json layout (tests/data/sessions/README.md); tests/kiosk checks it.
constexpr int kExpectVersion = 1;

constexpr int kWidth = 1920, kHeight = 1080;
constexpr double kFigureHeightPx = 560, kCentreX = 960, kCentreY = 520, kStepPx = 6;

struct Posture {
  std::string motion;
  int keypose = 0;
  int view = 1;
  Posture2D joints{};  // canvas pixels, y down
};

Posture PostureOf(const Bundle& b, const std::string& motion, double fraction, int view) {
  Posture p;
  p.motion = motion;
  p.view = view;
  for (const BundleMotion& m : b.motions) {
    if (m.name != motion) continue;
    p.keypose = m.first_keypose + static_cast<int>(fraction * (m.keypose_count - 1));
    const Posture2D q = ProjectPose(b.KeyposePose(p.keypose), ViewAzimuth(view));
    double y0 = 1e9, y1 = -1e9, x0 = 1e9, x1 = -1e9;
    for (const Point2& j : q) {
      y0 = std::min(y0, j.y), y1 = std::max(y1, j.y);
      x0 = std::min(x0, j.x), x1 = std::max(x1, j.x);
    }
    const double s = kFigureHeightPx / std::max(1e-6, y1 - y0);
    for (int i = 0; i < kJointCount; ++i) {
      p.joints[i] = {kCentreX + s * (q[i].x - (x0 + x1) / 2),
                     kCentreY - s * (q[i].y - (y0 + y1) / 2)};
    }
    return p;
  }
  std::fprintf(stderr, "sketchmo-session-gen: no motion %s in the bundle\n", motion.c_str());
  std::exit(1);
}

std::vector<CanvasPoint> Chain(const Posture& p, std::initializer_list<int> joints) {
  std::vector<CanvasPoint> line;
  const int n = static_cast<int>(joints.size());
  int i = 0;
  for (int j : joints) {
    // Pressure rises into the stroke and eases off at its end, as hands do.
    const double f = n > 1 ? double(i++) / (n - 1) : 0;
    line.push_back({p.joints[j].x, p.joints[j].y, 0.35 + 0.4 * std::sin(3.14159 * f) + 0.1 * f});
  }
  return Sample(line, kStepPx);
}

// Body, left arm, right arm, left leg, right leg; the usual way to draw one.
Strokes FigureStrokes(const Posture& p) {
  return {Chain(p, {kHead, kNeck, kSpine, kPelvis}), Chain(p, {kNeck, kLElbow, kLHand}),
          Chain(p, {kNeck, kRElbow, kRHand}), Chain(p, {kPelvis, kLKnee, kLFoot}),
          Chain(p, {kPelvis, kRKnee, kRFoot})};
}

void Wobble(Strokes* strokes, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> jitter(0.0, 1.2);
  std::uniform_real_distribution<double> phase(0, 6.28);
  for (auto& s : *strokes) {
    const double px = phase(rng), py = phase(rng);
    for (std::size_t i = 0; i < s.size(); ++i) {
      s[i].x += 5 * std::sin(0.13 * i + px) + jitter(rng);
      s[i].y += 5 * std::sin(0.11 * i + py) + jitter(rng);
    }
  }
}

void DrawAll(PenScript& pen, const Strokes& strokes) {
  for (const auto& s : strokes) {
    pen.Stroke(s);
    pen.HoverTo({pen.cursor().x + 30, pen.cursor().y - 40, 0}, 0.25);
  }
}

void TapNamed(PenScript& pen, const std::string& name);

// The strokes of a figure, then Search: the kiosk searches only when asked.
void DrawAndSearch(PenScript& pen, const Strokes& strokes) {
  DrawAll(pen, strokes);
  TapNamed(pen, "drawing.search");
}

// A head drawn as a nearly closed loop centred on the Head joint (radius `r` px, a gap of
// about 25 degrees where it ends), starting at its lowest point, as people draw a head.
std::vector<CanvasPoint> HeadLoop(const Posture& p, double r) {
  std::vector<CanvasPoint> line;
  const CanvasPoint c{p.joints[kHead].x, p.joints[kHead].y, 0.5};
  for (int i = 0; i <= 48; ++i) {
    const double a = 1.5707963 + (6.2831853 - 0.44) * i / 48;  // from the bottom, clockwise
    line.push_back({c.x + r * std::cos(a), c.y + r * std::sin(a), 0.5});
  }
  return Sample(line, kStepPx);
}

// A head drawn as a filled dot: a small tight spiral (radius `r` px, three turns, inwards)
// centred on the Head joint, as a pen pressed and wiggled in one place draws it.
std::vector<CanvasPoint> HeadDot(const Posture& p, double r) {
  std::vector<CanvasPoint> line;
  const CanvasPoint c{p.joints[kHead].x, p.joints[kHead].y, 0.6};
  for (int i = 0; i <= 72; ++i) {
    const double a = 6.2831853 * 3 * i / 72, radius = r * (1 - 0.9 * i / 72.0);
    line.push_back({c.x + radius * std::cos(a), c.y + radius * std::sin(a), 0.6});
  }
  return Sample(line, 1.0);
}

void TapNamed(PenScript& pen, const std::string& name) {
  for (const TapTarget& t : kTapTargets) {
    if (name == t.name) {
      pen.HoverTo({t.fx * (kWidth - 1), t.fy * (kHeight - 1), 0}, 0.4);
      pen.Tap(t.fx, t.fy);
      pen.Wait(0.3);
      return;
    }
  }
  std::fprintf(stderr, "sketchmo-session-gen: no tap target %s\n", name.c_str());
  std::exit(1);
}

void TapTile(PenScript& pen, int i) {
  pen.HoverTo({TileCentreX(i) * (kWidth - 1), kTileCentreY * (kHeight - 1), 0}, 0.4);
  pen.Tap(TileCentreX(i), kTileCentreY);
  pen.Wait(0.3);
}

std::vector<CanvasPoint> Scribble(std::mt19937& rng, double cx, double cy, double r, int turns) {
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<CanvasPoint> line;
  for (int i = 0; i < turns; ++i) line.push_back({cx + r * u(rng), cy + r * u(rng), 0.5});
  return Sample(line, kStepPx);
}

struct Scenario {
  std::string name;
  std::string intent;
  std::vector<std::string> args;
  std::string source_motion;  // the motion the first sketch was drawn from ("" = none)
  json expect;                // intent fields
  std::function<void(PenScript&)> script;
  int rotate = 0;
};

std::vector<Scenario> Scenarios(const Bundle& b) {
  const Posture balance = PostureOf(b, "49_18", 0.5, 1);
  const Posture karate = PostureOf(b, "135_06", 0.3, 2);
  const Posture sword = PostureOf(b, "02_08", 0.5, 1);
  const Posture cart1 = PostureOf(b, "49_07", 0.2, 1), cart2 = PostureOf(b, "49_07", 0.5, 1),
                cart3 = PostureOf(b, "49_07", 0.8, 1);
  std::vector<Scenario> out;
  auto add = [&](Scenario s) { out.push_back(std::move(s)); };

  add({"clean_to_playback",
       "a clean 5-stroke posture, Search, pick the first candidate, find motions, play the first one",
       {},
       "49_18",
       json{{"strokes", 9},
            {"final_screen", "playback"},
            {"device_lost", false},
            {"outcomes", {"answer"}}},
       [=](PenScript& pen) {
         pen.EnterProximity({900, 300, 0});
         DrawAndSearch(pen, FigureStrokes(balance));
         TapTile(pen, 0);
         TapNamed(pen, "strip.find_motions");
         TapTile(pen, 0);
         pen.HoverTo({1500, 400, 0}, 2.0);
       }});
  add({"order_and_direction",
       "legs first, every stroke drawn the other way round",
       {},
       "135_06",
       json{{"strokes", 6},
            {"final_screen", "candidates"},
            {"device_lost", false},
            {"outcomes", {"answer"}}},
       [=](PenScript& pen) {
         Strokes s = FigureStrokes(karate);
         for (auto& st : s) std::reverse(st.begin(), st.end());
         DrawAndSearch(pen, {s[0], s[4], s[3], s[1], s[2]});
       }});
  add({"wobbly_hand",
       "the same figure drawn by a shaky hand",
       {},
       "02_08",
       json{{"strokes", 6},
            {"final_screen", "candidates"},
            {"device_lost", false},
            {"outcomes", {"answer"}}},
       [=](PenScript& pen) {
         Strokes s = FigureStrokes(sword);
         Wobble(&s, 7);
         DrawAndSearch(pen, s);
       }});
  add({"eraser_undo",
       "a stray stroke in the middle, removed with the eraser end",
       {},
       "49_18",
       json{{"strokes", 7},
            {"undos", 1},
            {"final_screen", "candidates"},
            {"device_lost", false},
            {"outcomes", {"answer"}}},
       [=](PenScript& pen) {
         const Strokes s = FigureStrokes(balance);
         std::mt19937 rng(3);
         DrawAll(pen, {s[0], s[1]});
         pen.Stroke(Scribble(rng, 300, 300, 60, 6));
         pen.EraserTap({300, 300, 0});
         pen.EnterProximity({900, 300, 0});
         DrawAndSearch(pen, {s[2], s[3], s[4]});
       }});
  add({"side_button_undo",
       "a stray stroke removed with the pen's side button",
       {},
       "135_06",
       json{{"strokes", 7},
            {"undos", 1},
            {"final_screen", "candidates"},
            {"device_lost", false},
            {"outcomes", {"answer"}}},
       [=](PenScript& pen) {
         const Strokes s = FigureStrokes(karate);
         std::mt19937 rng(4);
         DrawAll(pen, {s[0], s[1], s[2]});
         pen.Stroke(Scribble(rng, 1600, 300, 80, 5));
         pen.HoverTo({1500, 350, 0}, 0.2);
         pen.SideButton();
         DrawAndSearch(pen, {s[3], s[4]});
       }});
  add({"refused_four_strokes",
       "the body and three limbs, then Search: refused (a leg is missing)",
       {},
       "",
       json{{"strokes", 5},
            {"final_screen", "drawing"},
            {"device_lost", false},
            {"outcomes", {"refused"}},
            {"refusal_contains", "A leg is missing"}},
       [=](PenScript& pen) {
         const Strokes s = FigureStrokes(balance);
         DrawAll(pen, {s[0], s[1], s[2], s[3]});
         TapNamed(pen, "drawing.search");
       }});
  add({"refused_scribble",
       "five scribbles, then Search: refused",
       {},
       "",
       json{{"strokes", 6},
            {"final_screen", "drawing"},
            {"device_lost", false},
            {"outcomes", {"refused"}}},
       [=](PenScript& pen) {
         std::mt19937 rng(11);
         for (int i = 0; i < 5; ++i) {
           pen.Stroke(Scribble(rng, 300 + 320 * i, 300 + 90 * (i % 3), 100, 8));
           pen.HoverTo({300.0 + 320 * i + 150, 600, 0}, 0.2);
         }
         TapNamed(pen, "drawing.search");
       }});
  add({"sequence_of_three",
       "three postures of one motion in order, then find motions",
       {},
       "49_07",
       json{{"strokes", 24},
            {"final_screen", "results"},
            {"device_lost", false},
            {"outcomes", {"answer", "answer", "answer"}}},
       [=](PenScript& pen) {
         const Posture* seq[] = {&cart1, &cart2, &cart3};
         for (int i = 0; i < 3; ++i) {
           DrawAndSearch(pen, FigureStrokes(*seq[i]));
           TapNamed(pen, "candidates.use_sketch");
           TapNamed(pen, i < 2 ? "strip.add_posture" : "strip.find_motions");
         }
       }});
  add({"strip_add_remove",
       "two postures into the strip (one as drawn, one picked), then remove the first",
       {},
       "49_07",
       json{{"strokes", 16},
            {"final_screen", "strip"},
            {"device_lost", false},
            {"outcomes", {"answer", "answer"}},
            {"sequence_size", 1}},
       [=](PenScript& pen) {
         DrawAndSearch(pen, FigureStrokes(cart2));
         TapNamed(pen, "candidates.use_sketch");
         TapNamed(pen, "strip.add_posture");
         DrawAndSearch(pen, FigureStrokes(cart3));
         TapTile(pen, 0);
         pen.HoverTo({RemoveCentreX(0) * (kWidth - 1), kRemoveCentreY * (kHeight - 1), 0}, 0.4);
         pen.Tap(RemoveCentreX(0), kRemoveCentreY);
         pen.HoverTo({1500, 300, 0}, 0.5);
       }});
  add({"drawing_in_progress",
       "the body and both arms drawn, the pen hovering",
       {},
       "",
       json{{"strokes", 3},
            {"final_screen", "drawing"},
            {"device_lost", false},
            {"outcomes", json::array()}},
       [=](PenScript& pen) {
         const Strokes s = FigureStrokes(karate);
         DrawAll(pen, {s[0], s[1], s[2]});
         pen.HoverTo({s[3][0].x + 20, s[3][0].y + 10, 0}, 0.3);
       }});
  add({"syn_dropped",
       "the kernel drops events in the middle of the third stroke",
       {},
       "49_18",
       json{{"strokes", 6},
            {"drops", 1},
            {"final_screen", "candidates"},
            {"device_lost", false},
            {"outcomes", {"answer"}}},
       [=](PenScript& pen) {
         const Strokes s = FigureStrokes(balance);
         DrawAll(pen, {s[0], s[1]});
         std::vector<CanvasPoint> a(s[2].begin(), s[2].begin() + s[2].size() / 2);
         std::vector<CanvasPoint> rest(s[2].begin() + s[2].size() / 2, s[2].end());
         // One contact: the first half, a drop, the second half.
         pen.Stroke(a, false);
         pen.DropNextFrame();
         pen.Stroke(rest, true, false);
         pen.HoverTo({1200, 300, 0}, 0.2);
         DrawAndSearch(pen, {s[3], s[4]});
       }});
  add({"device_vanishes",
       "the tablet is unplugged in the middle of the third stroke",
       {},
       "",
       json{{"strokes", 3},
            {"final_screen", "drawing"},
            {"device_lost", true},
            {"outcomes", json::array()}},
       [=](PenScript& pen) {
         const Strokes s = FigureStrokes(karate);
         DrawAll(pen, {s[0], s[1]});
         pen.Stroke(std::vector<CanvasPoint>(s[2].begin(), s[2].begin() + s[2].size() / 2), false);
       }});
  add({"idle_timeout",
       "a posture, then nobody for 95 s: back to attract",
       {},
       "02_08",
       json{{"strokes", 6},
            {"final_screen", "attract"},
            {"device_lost", false},
            {"outcomes", {"answer"}},
            {"timeouts", 1}},
       [=](PenScript& pen) {
         DrawAndSearch(pen, FigureStrokes(sword));
         pen.LeaveProximity();
         pen.Wait(95);
         pen.EmptyFrame();
       }});
  add({"pressure_noise",
       "a clean posture with noisy pressure (line width only)",
       {},
       "49_18",
       json{{"strokes", 6},
            {"final_screen", "candidates"},
            {"device_lost", false},
            {"outcomes", {"answer"}}},
       [=](PenScript& pen) {
         pen.pressure_noise = 0.25;
         DrawAndSearch(pen, FigureStrokes(balance));
       }});
  // Natural drawing habits (issue 11; core/sketch/SKETCH.md), each a figure the paper's rules
  // refused: its source motion must still come first.
  // A head shape first, then the body starting `gap_px` below the Head joint (where the pen
  // lands after the head), then the four limbs.
  const auto head_first = [=](const char* name, const char* intent, auto head, double gap_px) {
    add({name, intent, {}, "49_18",
         json{{"strokes", 7},
              {"final_screen", "candidates"},
              {"device_lost", false},
              {"outcomes", {"answer"}}},
         [=](PenScript& pen) {
           const Strokes s = FigureStrokes(balance);
           std::vector<CanvasPoint> body = s[0];
           const auto gap = static_cast<std::size_t>(gap_px / kStepPx);
           body.erase(body.begin(), body.begin() + std::min<std::size_t>(body.size() - 2, gap));
           DrawAndSearch(pen, {head(), body, s[1], s[2], s[3], s[4]});
         }});
  };
  const double loop_r = 0.09 * kFigureHeightPx;
  const double dot_r = 0.012 * kFigureHeightPx;  // under dot_fraction of the drawing
  head_first("habit_head_loop",
             "a round head first, the body from its edge, then the limbs; Search",
             [=] { return HeadLoop(balance, loop_r); }, loop_r);
  head_first("habit_head_dot",
             "a filled dot for the head first, then the body from just below it, then the limbs; "
             "Search",
             [=] { return HeadDot(balance, dot_r); }, 2 * dot_r);
  add({"habit_arms_one_stroke",
       "both arms as one stroke through the shoulders, hand to hand; Search",
       {},
       "135_06",
       json{{"strokes", 5},
            {"final_screen", "candidates"},
            {"device_lost", false},
            {"outcomes", {"answer"}}},
       [=](PenScript& pen) {
         const Strokes s = FigureStrokes(karate);
         DrawAndSearch(pen, {s[0], Chain(karate, {kLHand, kLElbow, kNeck, kRElbow, kRHand}), s[3],
                             s[4]});
       }});
  add({"habit_legs_inverted_v",
       "the limbs first, both legs as one inverted V, the body last; Search",
       {},
       "02_08",
       json{{"strokes", 5},
            {"final_screen", "candidates"},
            {"device_lost", false},
            {"outcomes", {"answer"}}},
       [=](PenScript& pen) {
         const Strokes s = FigureStrokes(sword);
         std::vector<CanvasPoint> body = s[0];
         std::reverse(body.begin(), body.end());  // drawn from the hips up
         DrawAndSearch(pen, {s[1], s[2], Chain(sword, {kRFoot, kRKnee, kPelvis, kLKnee, kLFoot}),
                             body});
       }});
  add({"habit_three_strokes",
       "a head loop, then arms and legs each as one stroke, the body between them; Search",
       {},
       "49_18",
       json{{"strokes", 5},
            {"final_screen", "candidates"},
            {"device_lost", false},
            {"outcomes", {"answer"}}},
       [=](PenScript& pen) {
         const Strokes s = FigureStrokes(balance);
         const double r = 0.09 * kFigureHeightPx;
         DrawAndSearch(pen, {HeadLoop(balance, r),
                             Chain(balance, {kRHand, kRElbow, kNeck, kLElbow, kLHand}), s[0],
                             Chain(balance, {kLFoot, kLKnee, kPelvis, kRKnee, kRFoot})});
       }});
  // The surprise tap: Search, and the visitor taps the same place again at once. The
  // candidates screen has "Use my sketch" there; within the tap grace time it is ignored.
  add({"language_switch",
       "on the attract screen: Deutsch, then Espanol; then a posture and Search, in Spanish",
       {},
       "49_18",
       json{{"strokes", 8},
            {"final_screen", "candidates"},
            {"device_lost", false},
            {"outcomes", {"answer"}},
            {"language", "es"}},
       [=](PenScript& pen) {
         pen.EnterProximity({1500, 300, 0});
         TapNamed(pen, "attract.language_1");
         pen.Wait(1.0);
         TapNamed(pen, "attract.language_3");
         pen.Wait(1.0);
         DrawAndSearch(pen, FigureStrokes(balance));
         pen.HoverTo({1500, 400, 0}, 1.0);
       }});
  add({"surprise_tap",
       "Search, then a second tap on the same spot 0.15 s later: ignored, candidates stay",
       {},
       "49_18",
       json{{"strokes", 7},
            {"final_screen", "candidates"},
            {"device_lost", false},
            {"outcomes", {"answer"}},
            {"ignored_taps", 1},
            {"sequence_size", 0}},
       [=](PenScript& pen) {
         DrawAll(pen, FigureStrokes(balance));
         pen.HoverTo({0.90 * (kWidth - 1), 0.93 * (kHeight - 1), 0}, 0.4);
         pen.Tap(0.90, 0.93);  // Search
         pen.Wait(0.15);
         pen.Tap(0.90, 0.93);  // where Search was: now "Use my sketch"
         pen.HoverTo({1500, 400, 0}, 1.0);
       }});
  Scenario rotated{"rotated_tablet",
                   "the tablet mounted turned by 90 degrees (--rotate 90)",
                   {"--rotate", "90"},
                   "135_06",
                   json{{"strokes", 6},
                        {"final_screen", "candidates"},
                        {"device_lost", false},
                        {"outcomes", {"answer"}}},
                   [=](PenScript& pen) { DrawAndSearch(pen, FigureStrokes(karate)); }};
  rotated.rotate = 90;
  add(rotated);
  return out;
}

}  // namespace
}  // namespace sketchmo::session_gen

int main(int argc, char** argv) {
  using namespace sketchmo;
  using namespace sketchmo::session_gen;
  std::string bundle_path, device_path, out_dir, only;
  CLI::App app{"sketchmo-session-gen: writes the kiosk's recorded test sessions"};
  app.add_option("--bundle", bundle_path, "bundle built from assets/cmu")->required();
  app.add_option("--device", device_path, "evemu description of a real tablet")->required();
  app.add_option("--out-dir", out_dir, "where NAME.evemu and NAME.expect.json go")->required();
  app.add_option("--only", only, "write only this session");
  CLI11_PARSE(app, argc, argv);

  Bundle bundle;
  const Status load = LoadBundle(bundle_path, &bundle);
  if (!load.ok()) {
    std::fprintf(stderr, "sketchmo-session-gen: %s\n", load.error.c_str());
    return 1;
  }
  const auto device = pen_session::ReadEvemuFile(device_path);
  if (!device.ok()) {
    std::fprintf(stderr, "sketchmo-session-gen: %s\n", device.error.c_str());
    return 1;
  }
  for (const Scenario& s : Scenarios(bundle)) {
    if (!only.empty() && s.name != only) continue;
    // The seed comes from the name, so adding a session leaves the others unchanged.
    std::uint32_t seed = 2166136261u;
    for (char c : s.name) seed = (seed ^ static_cast<unsigned char>(c)) * 16777619u;
    PenScript pen(device.value->device, kWidth, kHeight, s.rotate, seed);
    s.script(pen);
    const std::string base = (std::filesystem::path(out_dir) / s.name).string();
    // Test fixtures, shared like any source file (a visitor's recording would be private).
    if (const Status written =
            pen_session::WriteEvemuFile(pen.session(), base + ".evemu", file_io::kModeShared);
        !written.ok()) {
      std::fprintf(stderr, "sketchmo-session-gen: %s\n", written.error.c_str());
      return 1;
    }
    json e;
    if (std::ifstream in(base + ".expect.json"); in) {
      e = json::parse(in, nullptr, false);
      if (e.is_discarded()) e = json::object();
    }
    e["version"] = kExpectVersion;
    e["session"] = s.name + ".evemu";
    e["intent"] = s.intent;
    e["args"] = s.args;
    e["source_motion"] = s.source_motion.empty() ? json(nullptr) : json(s.source_motion);
    for (auto& [k, v] : s.expect.items()) e[k] = v;
    std::ofstream(base + ".expect.json") << e.dump(2) << '\n';
    std::printf("%s: %zu events\n", s.name.c_str(), pen.session().events.size());
  }
  return 0;
}
