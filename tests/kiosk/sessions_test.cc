// SPDX-License-Identifier: MIT
// Headless replays against expectations: the generated sessions in tests/data/sessions (motion
// ids, end state, a tolerance-compared thumbnail of the final frame), and every real recording
// in tests/data/pen, whose stroke count must be the contacts its own events imply.
// SKETCHMO_UPDATE_EXPECTATIONS=1 rewrites the observed fields of the .expect.json files.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "firmware_app/app/headless.h"
#include "firmware_app/app/image.h"
#include "firmware_app/app/kiosk_core.h"
#include "firmware_app/sdl/ttf_text.h"
#include "formats/pen_session/evemu.h"
#include "formats/pen_session/libinput_record.h"
#include "tests/support/result_assert.h"

namespace sketchmo::kiosk {
namespace {

using json = nlohmann::ordered_json;
namespace fs = std::filesystem;

const std::string kRoot = SKETCHMO_SOURCE_DIR;
const std::string kSessions = kRoot + "/tests/data/sessions/";
const std::string kPen = kRoot + "/tests/data/pen/";

constexpr double kDefaultTolerance = 3.0;

// The kiosk's own text painter, so frames (and their thumbnails) are those the kiosk shows.
TextPainter* Text() {
  static TtfText text;
  static const bool opened = [] { return text.Open(kDefaultFont).ok(); }();
  return opened ? &text : nullptr;
}

KioskOptions BaseOptions() {
  KioskOptions o;
  o.bundle = KIOSK_TEST_BUNDLE;
  o.headless = true;
  o.quiet = true;
  o.messages_dir = kRoot + "/assets/kiosk/messages";  // the shipped catalogues
  return o;
}

std::vector<std::string> SessionNames() {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(kSessions)) {
    const std::string f = e.path().filename().string();
    const std::string suffix = ".expect.json";
    if (f.size() > suffix.size() && f.ends_with(suffix))
      names.push_back(f.substr(0, f.size() - suffix.size()));
  }
  std::sort(names.begin(), names.end());
  return names;
}

TEST(KioskSessionList, AtLeastTenWithExpectations) { EXPECT_GE(SessionNames().size(), 10u); }

class KioskSession : public ::testing::TestWithParam<std::string> {};

TEST_P(KioskSession, MatchesItsExpectations) {
  const std::string base = kSessions + GetParam();
  std::ifstream in(base + ".expect.json");
  ASSERT_TRUE(in) << base;
  json e = json::parse(in);
  ASSERT_EQ(e.value("version", 0), 1)
      << "expectation layout version (tests/data/sessions/README.md)";
  KioskOptions o = BaseOptions();
  o.replay = kSessions + e["session"].get<std::string>();
  const auto& args = e["args"];
  for (std::size_t i = 0; i + 1 < args.size(); i += 2) {
    ASSERT_EQ(args[i], "--rotate") << "only --rotate is supported in args";
    o.rotate = std::stoi(args[i + 1].get<std::string>());
  }
  const Result<HeadlessRun> r = RunHeadless(o, Text());
  ASSERT_TRUE(r.ok()) << r.error;
  const json& rep = r.value->report;

  // Facts true by construction.
  EXPECT_EQ(rep["strokes"], e["strokes"]);
  EXPECT_EQ(rep["final_screen"], e["final_screen"]);
  EXPECT_EQ(rep["device_lost"], e["device_lost"]);
  if (e.contains("undos")) {
    EXPECT_EQ(rep["undos"], e["undos"]);
  }
  if (e.contains("drops")) {
    EXPECT_EQ(rep["drops"], e["drops"]);
  }
  if (e.contains("timeouts")) {
    EXPECT_EQ(rep["timeouts"], e["timeouts"]);
  }
  if (e.contains("ignored_taps")) {
    EXPECT_EQ(rep["ignored_taps"], e["ignored_taps"]);
  }
  if (e.contains("language")) {
    EXPECT_EQ(rep["language"], e["language"]);
  }
  if (e.contains("sequence_size")) {
    EXPECT_EQ(rep["sequence"].size(), e["sequence_size"].get<std::size_t>());
  }
  std::vector<std::string> outcomes;
  for (const json& s : rep["sketches"]) outcomes.push_back(s["outcome"]);
  EXPECT_EQ(json(outcomes), e["outcomes"]);
  if (e.contains("refusal_contains")) {
    ASSERT_FALSE(rep["sketches"].empty());
    EXPECT_NE(rep["sketches"][0]["reason"].get<std::string>().find(
                  e["refusal_contains"].get<std::string>()),
              std::string::npos);
  }
  // The drawn posture's own motion is the best candidate.
  if (!e["source_motion"].is_null()) {
    ASSERT_FALSE(rep["sketches"].empty());
    ASSERT_FALSE(rep["sketches"][0]["candidates"].empty());
    EXPECT_EQ(rep["sketches"][0]["candidates"][0]["motion"], e["source_motion"]);
  }

  // Observed: candidates, motions, the final frame.
  json cands = json::array();
  for (const json& s : rep["sketches"]) {
    json names = json::array();
    for (const json& c : s["candidates"]) names.push_back(c["motion"]);
    cands.push_back(names);
  }
  json motions = json::array();
  for (const json& m : rep["motions"]) motions.push_back(m["motion"]);
  const std::string thumb = rep["frame"]["thumbnail"];
  if (std::getenv("SKETCHMO_UPDATE_EXPECTATIONS")) {
    e["candidates"] = cands;
    e["motions"] = motions;
    e["thumbnail"] = thumb;
    if (!e.contains("thumbnail_tolerance")) e["thumbnail_tolerance"] = kDefaultTolerance;
    std::ofstream(base + ".expect.json") << e.dump(2) << '\n';
    GTEST_SKIP() << "expectations rewritten";
  }
  ASSERT_TRUE(e.contains("candidates"))
      << "no observed fields yet: run with SKETCHMO_UPDATE_EXPECTATIONS=1";
  EXPECT_EQ(cands, e["candidates"]);
  EXPECT_EQ(motions, e["motions"]);
  const double d = ThumbnailDistance(thumb, e["thumbnail"]);
  EXPECT_GE(d, 0);
  EXPECT_LE(d, e["thumbnail_tolerance"].get<double>()) << "final frame differs";
}

INSTANTIATE_TEST_SUITE_P(All, KioskSession, ::testing::ValuesIn(SessionNames()),
                         [](const auto& info) { return info.param; });

std::vector<std::string> ScreenLines(const Flow& flow, const ScreenLook* look) {
  std::vector<std::uint8_t> pixels(1920u * 1080u * 4u);
  const raster::Canvas canvas{pixels.data(), 1920, 1080, 1920 * 4};
  TextList list;
  EXPECT_TRUE(RenderScreen(flow, canvas, &list, Text(), look).ok());
  std::vector<std::string> lines;
  for (int i = 0; i < list.size(); ++i) lines.emplace_back(list[i].text.data());
  return lines;
}

bool HasLine(const std::vector<std::string>& lines, const std::string& start) {
  return std::any_of(lines.begin(), lines.end(),
                     [&](const std::string& l) { return l.rfind(start, 0) == 0; });
}

// The generated session taps Deutsch, then Español on the attract screen, then draws and
// searches: the candidates screen is in Spanish, its buttons too; the same flow drawn with
// English only is in English.
TEST(KioskHeadless, LanguageButtonsSwitchTheScreenText) {
  KioskOptions o = BaseOptions();
  o.replay = kSessions + "language_switch.evemu";
  KioskCore core;
  ASSERT_TRUE(IsOk(core.Load(o)));
  ASSERT_EQ(core.languages.size(), 4u);
  EXPECT_EQ(core.flow->language(), 0);
  ASSERT_TRUE(IsOk(ReplaySession(o, &core)));
  ASSERT_EQ(core.flow->screen(), Screen::kCandidates);
  EXPECT_EQ(core.LanguageCode(), "es");
  const std::vector<std::string> spanish = ScreenLines(*core.flow, &core.look);
  EXPECT_TRUE(HasLine(spanish, "¿Es una de estas?"));
  EXPECT_TRUE(HasLine(spanish, "Seguir dibujando"));
  EXPECT_TRUE(HasLine(spanish, "Movimiento CMU "));
  EXPECT_FALSE(HasLine(spanish, "Is it one of these?"));
  ScreenLook english_only = core.look;
  english_only.languages = english_only.languages.first(1);
  const std::vector<std::string> english = ScreenLines(*core.flow, &english_only);
  EXPECT_TRUE(HasLine(english, "Is it one of these?"));
  EXPECT_TRUE(HasLine(english, "Keep drawing"));
  EXPECT_FALSE(HasLine(english, "¿Es una de estas?"));
  // Without the language taps (the same session with English alone offered) the first tap
  // starts a drawing instead: the buttons were what switched.
  o.languages = {"en"};
  const Result<HeadlessRun> r = RunHeadless(o, Text());
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.value->report["language"], "en");
}

// Broken catalogues never stop the kiosk: a German file of the wrong version is left out (the
// visitor starts in English), a French one with a bad line keeps its other texts, and every
// problem names its file and line.
TEST(KioskHeadless, BrokenCataloguesFallBackToEnglish) {
  const fs::path dir = fs::path(testing::TempDir()) / "kiosk_bad_messages";
  fs::create_directories(dir);
  fs::copy_file(kRoot + "/assets/kiosk/messages/en.txt", dir / "en.txt",
                fs::copy_options::overwrite_existing);
  std::ofstream(dir / "de.txt") << "sketchmo-messages 9\nlanguage.name = Deutsch\n";
  std::ofstream(dir / "fr.txt") << "# partial\nsketchmo-messages 1\nlanguage.name = Français\n"
                                   "candidates.title = Est-ce l'une d'elles ?\nbutton.search Chercher\n";
  KioskOptions o = BaseOptions();
  o.replay = kSessions + "eraser_undo.evemu";
  o.messages_dir = dir.string();
  o.language = "de";
  KioskCore core;
  ASSERT_TRUE(IsOk(core.Load(o)));
  const std::string all = [&] {
    std::string j;
    for (const std::string& p : core.language_problems) j += p + "\n";
    return j;
  }();
  EXPECT_NE(all.find("de.txt:1: the first line must be \"sketchmo-messages 1\""), std::string::npos)
      << all;
  EXPECT_NE(all.find("fr.txt:5: not \"key = text\""), std::string::npos) << all;
  EXPECT_NE(all.find("fr.txt: "), std::string::npos) << "the missing keys: " << all;
  EXPECT_NE(all.find("language de: not available"), std::string::npos) << all;
  ASSERT_EQ(core.languages.size(), 2u) << "en and fr (de unusable, es missing: left out)";
  EXPECT_EQ(core.LanguageCode(), "en");
  ASSERT_TRUE(IsOk(ReplaySession(o, &core)));
  ASSERT_EQ(core.flow->screen(), Screen::kCandidates);
  EXPECT_TRUE(HasLine(ScreenLines(*core.flow, &core.look), "Is it one of these?"));
  core.flow->Press(Button::kLanguage1, core.flow->now_us());  // French: given texts, else English
  const std::vector<std::string> french = ScreenLines(*core.flow, &core.look);
  EXPECT_TRUE(HasLine(french, "Est-ce l'une d'elles ?"));
  EXPECT_TRUE(HasLine(french, "Keep drawing"));
  // And the whole replay runs and reports as usual.
  const Result<HeadlessRun> r = RunHeadless(o, Text());
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.value->report["final_screen"], "candidates");
  EXPECT_EQ(r.value->report["language"], "en");
}

// A refusal put together by the flow ("... (you drew 8)") is shown in the visitor's language
// whole; the report keeps it in English.
TEST(KioskHeadless, AStrokeCountRefusalIsTranslatedWithItsCount) {
  KioskOptions o = BaseOptions();
  o.replay = kSessions + "idle_timeout.evemu";
  o.language = "es";
  KioskCore core;
  ASSERT_TRUE(IsOk(core.Load(o)));
  Flow& flow = *core.flow;
  std::int64_t t = 1'000'000;
  flow.Tick(t);
  for (int i = 0; i < 8; ++i) {  // eight parallel lines: more than a figure has
    const float x = 400.0f + 120.0f * static_cast<float>(i);
    flow.PointerDown({x, 300, 0.6f, t});
    for (int k = 1; k <= 20; ++k) flow.PointerMove({x, 300.0f + 10.0f * k, 0.6f, t += 10'000});
    flow.PointerUp({x, 500, 0.6f, t += 10'000});
    flow.Tick(t += 300'000);
  }
  ASSERT_EQ(flow.stroke_count(), 8);
  flow.Press(Button::kSearch, t += 300'000);
  const std::string english = flow.message();
  ASSERT_NE(english.find("(you drew 8)"), std::string::npos) << english;
  const std::vector<std::string> lines = ScreenLines(flow, &core.look);
  std::string all;
  for (const std::string& l : lines) all += l + " ";
  EXPECT_NE(all.find("Dibuja la figura con 3 a 7 trazos"), std::string::npos) << all;
  EXPECT_NE(all.find("(has dibujado 8)"), std::string::npos) << all;
  EXPECT_EQ(all.find("you drew"), std::string::npos) << all;
  // Whole in every language: the count's words are on the screen, nothing cut.
  for (int k = 0; k < static_cast<int>(core.languages.size()); ++k) {
    flow.Press(static_cast<Button>(static_cast<int>(Button::kLanguage0) + k), t);
    char tail[64];
    FormatMessage(core.languages[static_cast<std::size_t>(k)].Text(Msg::kYouDrew),
                  std::array{MsgArg{"count", "8"}}, tail, sizeof tail);
    std::string shown;
    for (const std::string& l : ScreenLines(flow, &core.look)) shown += l + " ";
    EXPECT_NE(shown.find(tail), std::string::npos) << core.languages[static_cast<std::size_t>(k)].code() << ": " << shown;
    EXPECT_EQ(shown.find("\u2026"), std::string::npos) << shown;
  }
  EXPECT_EQ(english, flow.message()) << "the flow keeps English";
}

// Deterministic: two runs give the same report, pixels included.
TEST(KioskHeadless, Deterministic) {
  KioskOptions o = BaseOptions();
  o.replay = kSessions + "clean_to_playback.evemu";
  const Result<HeadlessRun> a = RunHeadless(o, Text()), b = RunHeadless(o, Text());
  ASSERT_TRUE(a.ok()) << a.error;
  EXPECT_EQ(a.value->report.dump(), b.value->report.dump());
}

// --record-dir writes the session in evemu; replaying that file gives the same result.
TEST(KioskHeadless, RecordedSessionReplaysTheSame) {
  const fs::path dir = fs::path(testing::TempDir()) / "kiosk_record";
  fs::create_directories(dir);
  KioskOptions o = BaseOptions();
  o.replay = kSessions + "eraser_undo.evemu";
  o.record_dir = dir.string();
  const Result<HeadlessRun> a = RunHeadless(o, Text());
  ASSERT_TRUE(a.ok()) << a.error;
  ASSERT_TRUE(fs::exists(a.value->recorded_path));
  KioskOptions o2 = BaseOptions();
  o2.replay = a.value->recorded_path;
  const Result<HeadlessRun> b = RunHeadless(o2, Text());
  ASSERT_TRUE(b.ok()) << b.error;
  json ra = a.value->report, rb = b.value->report;
  ra.erase("session");
  rb.erase("session");
  EXPECT_EQ(ra.dump(), rb.dump());
}

TEST(KioskHeadless, WritesScreenshotAndReport) {
  const fs::path dir = fs::path(testing::TempDir()) / "kiosk_out";
  fs::create_directories(dir);
  KioskOptions o = BaseOptions();
  o.replay = kSessions + "refused_four_strokes.evemu";
  o.screenshot = (dir / "final.png").string();
  o.report = (dir / "report.json").string();
  o.width = 640;
  o.height = 360;
  const Result<HeadlessRun> r = RunHeadless(o, Text());
  ASSERT_TRUE(r.ok()) << r.error;
  std::ifstream png(o.screenshot, std::ios::binary);
  char sig[8] = {};
  png.read(sig, 8);
  EXPECT_EQ(std::string(sig + 1, 3), "PNG");
  std::ifstream rep(o.report);
  const json j = json::parse(rep);
  EXPECT_EQ(j["format"], "sketchmo-kiosk-report");
  EXPECT_EQ(j["version"], 1);
  EXPECT_EQ(j["frame"]["width"], 640);
  EXPECT_EQ(j["sketches"][0]["outcome"], "refused");
  EXPECT_NE(r.value->summary.find("refused"), std::string::npos);
}

TEST(KioskHeadless, UnprocessableInputFails) {
  KioskOptions o = BaseOptions();
  o.replay = kSessions + "no_such_session.evemu";
  Result<HeadlessRun> r = RunHeadless(o, Text());
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.error.find("no_such_session"), std::string::npos) << r.error;
  o.replay = kSessions + "clean_to_playback.evemu";
  o.bundle = kSessions + "README.md";  // not a bundle: replayed on the out-of-order screen
  r = RunHeadless(o, Text());
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.value->out_of_order, o.bundle + ": not a bundle: file is not a database");
  // A keyboard has no position axes: the pen machine refuses it.
  const fs::path kb = fs::path(testing::TempDir()) / "keyboard.evemu";
  std::ofstream(kb) << "# EVEMU 1.3\nN: keyboard\nI: 0003 0001 0001 0001\nB: 00 03 00 00 00\n"
                       "B: 01 fe ff ff ff\n";
  o = BaseOptions();
  o.replay = kb.string();
  r = RunHeadless(o, Text());
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.error.find("keyboard"), std::string::npos) << r.error;
}

// Real recordings: drawing-tool contacts counted from the raw events, independently of the
// state machine: BTN_TOUCH 1 -> 0 while no eraser or puck is the tool; without BTN_TOUCH,
// pressure above 2% of its range and back to 1% or below.
int ScanDrawingContacts(const pen_session::Session& s) {
  using namespace evcode;
  const DeviceDescription d = s.device.Description();
  const bool by_touch_key = d.HasKey(kBtnTouch);
  const AbsInfo p = d.absinfo[kAbsPressure];
  const double range = static_cast<double>(p.maximum) - p.minimum;
  int non_drawing_tool = 0;  // the key code of an eraser or puck in proximity, else 0
  bool down = false;
  int contacts = 0;
  for (const InputEvent& e : s.events) {
    bool next = down;
    if (e.type == kEvKey) {
      if (e.code == kBtnToolRubber || e.code == kBtnToolLens || e.code == kBtnToolMouse) {
        non_drawing_tool = e.value ? e.code : (non_drawing_tool == e.code ? 0 : non_drawing_tool);
      }
      if (by_touch_key && e.code == kBtnTouch) next = e.value != 0;
    }
    if (!by_touch_key && e.type == kEvAbs && e.code == kAbsPressure) {
      const double level = (e.value - p.minimum) / range;
      next = level > 0.02 ? true : level <= 0.01 ? false : down;
    }
    contacts += down && !next && non_drawing_tool == 0;
    down = next;
  }
  return contacts;
}

struct Recording {
  std::string file;  // under tests/data/pen
  int x_axis = 0, y_axis = 1;
};

std::vector<Recording> Recordings() {
  std::vector<Recording> out;
  for (const char* sub : {"", "touch-fallback/", "libinput-yaml/"}) {
    for (const auto& e : fs::directory_iterator(kPen + sub)) {
      const std::string ext = e.path().extension().string();
      if (ext != ".evemu" && ext != ".yml") continue;
      Recording r{std::string(sub) + e.path().filename().string()};
      // This controller advertises ABS_X/ABS_Y but reports on ABS_Z/ABS_RX (--x-axis 2 --y-axis 3).
      if (r.file.find("egalax") != std::string::npos) r.x_axis = 2, r.y_axis = 3;
      out.push_back(r);
    }
  }
  std::sort(out.begin(), out.end(),
            [](const Recording& a, const Recording& b) { return a.file < b.file; });
  return out;
}

class KioskRealRecording : public ::testing::TestWithParam<Recording> {};

TEST_P(KioskRealRecording, ReplaysWithTheStrokeCountItsEventsImply) {
  const Recording& rec = GetParam();
  const std::string path = kPen + rec.file;
  pen_session::Session s;
  if (rec.file.ends_with(".yml")) {
    auto r = pen_session::ReadLibinputRecordFile(path);
    ASSERT_TRUE(r.ok()) << r.error;
    s = r.value->front();
  } else {
    auto r = pen_session::ReadEvemuFile(path);
    ASSERT_TRUE(r.ok()) << r.error;
    s = *r.value;
  }
  KioskOptions o = BaseOptions();
  o.replay = path;
  o.x_axis = rec.x_axis;
  o.y_axis = rec.y_axis;
  o.width = 960;
  o.height = 540;
  const Result<HeadlessRun> r = RunHeadless(o, Text());
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.value->report["strokes"].get<int>(), ScanDrawingContacts(s)) << rec.file;
  EXPECT_EQ(r.value->report["events"].get<std::size_t>(), s.events.size());
}

INSTANTIATE_TEST_SUITE_P(All, KioskRealRecording, ::testing::ValuesIn(Recordings()),
                         [](const auto& info) {
                           std::string n = fs::path(info.param.file).string();
                           for (char& c : n) {
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return n;
                         });

}  // namespace
}  // namespace sketchmo::kiosk
