// SPDX-License-Identifier: MIT
// Every text line of every screen stays inside its box, and every box inside its panel,
// measured with the font the kiosk ships (DejaVu Sans from fonts-dejavu-core, the default of
// firmware_app/app/options.h), with the longest title and subtitle of the shipped bundle on
// every motion, and with titles and subtitles at the bundle's length limits.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "firmware_app/app/headless.h"
#include "firmware_app/app/kiosk_core.h"
#include "firmware_app/render/screens.h"
#include "firmware_app/sdl/ttf_text.h"
#include "tests/support/result_assert.h"

namespace sketchmo::kiosk {
namespace {

const std::string kSessions = std::string(SKETCHMO_SOURCE_DIR) + "/tests/data/sessions/";

struct Case {
  const char* session;
  Screen screen;
  bool motion_text;  // the screen shows motion titles
};
constexpr Case kCases[] = {
    {"idle_timeout.evemu", Screen::kAttract, true},
    {"drawing_in_progress.evemu", Screen::kDrawing, false},
    {"refused_four_strokes.evemu", Screen::kDrawing, false},
    {"device_vanishes.evemu", Screen::kDrawing, false},
    {"eraser_undo.evemu", Screen::kCandidates, true},
    {"strip_add_remove.evemu", Screen::kStrip, true},
    {"sequence_of_three.evemu", Screen::kResults, true},
    {"clean_to_playback.evemu", Screen::kPlayback, true},
};

TtfText& Font() {
  static TtfText text;
  static const bool opened = [] {
    const Status font = text.Open(kDefaultFont);
    EXPECT_TRUE(font.ok()) << font.error;
    return font.ok();
  }();
  EXPECT_TRUE(opened);
  return text;
}

// A 1920x1080 frame to render a screen into (not copyable: the canvas points at the pixels).
struct FullHdFrame {
  FullHdFrame() = default;
  FullHdFrame(const FullHdFrame&) = delete;
  std::vector<std::uint8_t> pixels = std::vector<std::uint8_t>(1920u * 1080u * 4u);
  raster::Canvas canvas{pixels.data(), 1920, 1080, 1920 * 4};
};

KioskOptions Options(const std::string& session) {
  KioskOptions o;
  o.bundle = KIOSK_TEST_BUNDLE;
  o.headless = true;
  o.quiet = true;
  o.replay = kSessions + session;
  o.messages_dir = std::string(SKETCHMO_SOURCE_DIR) + "/assets/kiosk/messages";
  return o;
}

// The access modes, alone and together.
struct Mode {
  const char* name;
  bool large_text, high_contrast, left_handed;
};
constexpr Mode kModes[] = {{"standard", false, false, false},
                           {"large_text", true, false, false},
                           {"high_contrast", false, true, false},
                           {"left_handed", false, false, true},
                           {"all_three", true, true, true}};

// The flow shown in language `k` and `mode` (the language as the visitor's buttons set it).
ScreenLook Apply(KioskCore* core, int k, const Mode& mode) {
  core->flow->Press(static_cast<Button>(static_cast<int>(Button::kLanguage0) + k), 0);
  core->flow->SetLeftHanded(mode.left_handed);
  ScreenLook look = core->look;
  look.large_text = mode.large_text;
  look.high_contrast = mode.high_contrast;
  return look;
}

// The widest string of a field over the bundle's motions, by the real font at one size.
std::string Widest(const Bundle& b, std::string BundleMotion::*field) {
  std::string best;
  float best_w = -1;
  for (const BundleMotion& m : b.motions) {
    const float w = Font().Width((m.*field).c_str(), 30);
    if (w > best_w) {
      best_w = w;
      best = m.*field;
    }
  }
  return best;
}

bool Intersects(const raster::RectF& a, const raster::RectF& b) {
  return a.x < b.x + b.w && b.x < a.x + a.w && a.y < b.y + b.h && b.y < a.y + a.h;
}
bool Inside(const raster::RectF& in, const raster::RectF& out, float tol) {
  return in.x >= out.x - tol && in.y >= out.y - tol && in.x + in.w <= out.x + out.w + tol &&
         in.y + in.h <= out.y + out.h + tol;
}

// The panels of a screen text may sit in (canvas pixels): tiles, slots, buttons (as placed in
// this layout).
std::vector<raster::RectF> Panels(Screen screen, const ButtonSet& set, float w, float h) {
  std::vector<FracRect> f;
  if (screen == Screen::kCandidates || screen == Screen::kResults) {
    f.push_back(SketchTileRect());
    for (int i = 0; i < kTileCount; ++i) f.push_back(TileRect(i));
  }
  if (screen == Screen::kStrip)
    for (int i = 0; i < kStripSlots; ++i) {
      f.push_back(StripSlotRect(i));
      f.push_back(StripRemoveRect(i));
    }
  for (const ButtonPlace& b : kButtons)
    if (b.screen == screen && set.Has(b)) f.push_back(set.Place(b));
  std::vector<raster::RectF> px;
  for (const FracRect& r : f) px.push_back({r.x0 * w, r.y0 * h, (r.x1 - r.x0) * w, (r.y1 - r.y0) * h});
  return px;
}

// Every line inside its box by the font's own metrics, every box inside the canvas and inside
// each panel it touches. Returns the lines, for the caller's checks of what is shown.
std::vector<std::string> CheckScreen(const Flow& flow, int width, int height, const char* what,
                                     const ScreenLook* look = nullptr) {
  std::vector<std::uint8_t> pixels(static_cast<std::size_t>(width) * height * 4);
  const raster::Canvas canvas{pixels.data(), width, height, width * 4};
  TextList list;
  EXPECT_TRUE(RenderScreen(flow, canvas, &list, &Font(), look).ok());
  const std::vector<raster::RectF> panels = Panels(flow.screen(), flow.buttons(),
                                                   static_cast<float>(width), static_cast<float>(height));
  std::vector<std::string> lines;
  for (int i = 0; i < list.size(); ++i) {
    const TextItem& t = list[i];
    const std::string s = t.text.data();
    lines.push_back(s);
    SCOPED_TRACE(std::string(what) + " " + std::to_string(width) + "x" + std::to_string(height) +
                 ": '" + s + "'");
    EXPECT_TRUE(t.fitted);
    const int size = TtfText::DrawnSize(t.size_px);
    EXPECT_EQ(static_cast<float>(size), t.size_px) << "fitted at a whole size";
    const float tw = Font().Width(s.c_str(), size), th = Font().Height(size);
    EXPECT_GT(tw, 0);
    const float x0 = t.align == TextAlign::kLeft    ? t.x
                     : t.align == TextAlign::kRight ? t.x - tw
                                                    : t.x - tw / 2;
    // The painter rounds the anchor to whole pixels: half a pixel either way.
    const raster::RectF drawn{x0, t.y - th / 2, tw, th};
    EXPECT_TRUE(Inside(drawn, t.box, 1.0f))
        << "drawn " << drawn.x << "," << drawn.y << " " << drawn.w << "x" << drawn.h << " box "
        << t.box.x << "," << t.box.y << " " << t.box.w << "x" << t.box.h;
    EXPECT_TRUE(Inside(t.box, {0, 0, static_cast<float>(width), static_cast<float>(height)}, 0.5f));
    for (const raster::RectF& p : panels) {
      if (Intersects(t.box, p)) {
        EXPECT_TRUE(Inside(t.box, p, 0.5f)) << "box crosses the edge of panel " << p.x << ","
                                             << p.y << " " << p.w << "x" << p.h;
      }
    }
  }
  return lines;
}

bool Shows(const std::vector<std::string>& lines, const std::string& text) {
  const std::string first_word = text.substr(0, text.find(' '));
  return std::any_of(lines.begin(), lines.end(),
                     [&](const std::string& l) { return l.find(first_word) != std::string::npos; });
}

// Lines whose drawn extent (real font) leaves their box.
int Overflows(const TextList& list) {
  int n = 0;
  for (int i = 0; i < list.size(); ++i) {
    const TextItem& t = list[i];
    const int size = TtfText::DrawnSize(t.size_px);
    const float tw = Font().Width(t.text.data(), size), th = Font().Height(size);
    const float x0 = t.align == TextAlign::kLeft    ? t.x
                     : t.align == TextAlign::kRight ? t.x - tw
                                                    : t.x - tw / 2;
    n += Inside({x0, t.y - th / 2, tw, th}, t.box, 1.0f) ? 0 : 1;
  }
  return n;
}

// Loads the session's bundle into `core`, then replays the session.
void LoadAndReplay(const KioskOptions& o, KioskCore* core) {
  ASSERT_TRUE(IsOk(core->Load(o)));
  ASSERT_TRUE(IsOk(ReplaySession(o, core)));
}

// Loads the default bundle into `core` with every motion titled `title` / `subtitle`, then
// replays case k's session and checks it ends on the case's screen.
void LoadRetitledAndReplay(const Case& k, const std::string& title, const std::string& subtitle,
                           KioskCore* core) {
  const KioskOptions o = Options(k.session);
  ASSERT_TRUE(IsOk(core->Load(o)));
  for (BundleMotion& m : core->bundle.motions) {
    m.title = title;
    m.subtitle = subtitle;
  }
  ASSERT_TRUE(IsOk(ReplaySession(o, core)));
  ASSERT_EQ(core->flow->screen(), k.screen);
}

void RunCases(const std::string& title, const std::string& subtitle) {
  for (const Case& k : kCases) {
    SCOPED_TRACE(k.session);
    KioskCore core;
    LoadRetitledAndReplay(k, title, subtitle, &core);
    if (::testing::Test::HasFatalFailure()) return;
    for (const auto& [w, h] : {std::pair{1920, 1080}, std::pair{1280, 720}, std::pair{1024, 768}}) {
      const std::vector<std::string> lines = CheckScreen(*core.flow, w, h, ScreenName(k.screen));
      if (k.motion_text) {
        EXPECT_TRUE(Shows(lines, title)) << "the title is on the screen";
      }
    }
  }
}

TEST(KioskLayout, LongestShippedTitleAndSubtitleStayInTheirPanelsOnEveryScreen) {
  KioskCore core;
  ASSERT_TRUE(IsOk(core.Load(Options("idle_timeout.evemu"))));
  const std::string title = Widest(core.bundle, &BundleMotion::title);
  const std::string subtitle = Widest(core.bundle, &BundleMotion::subtitle);
  ASSERT_FALSE(title.empty());
  ASSERT_FALSE(subtitle.empty());
  RunCases(title, subtitle);
}

TEST(KioskLayout, TitlesAtTheBundleLimitsAreShrunkWrappedOrCutButStayInside) {
  std::string title = "Wide Wonderful Windmills, Whirling With Waves";
  std::string subtitle;
  while (subtitle.size() + 5 <= kMaxSubtitleBytes) subtitle += "WWWW ";
  title.resize(std::min(title.size(), kMaxTitleBytes));
  RunCases(title, subtitle);
}

// The check can fail: the same long titles laid out without the font's metrics (one line at
// the wanted size, as before the fitting) leave their boxes, and fitted they do not.
TEST(KioskLayout, WithoutFittingLongTitlesWouldLeaveTheirTiles) {
  KioskCore core;
  LoadRetitledAndReplay({"eraser_undo.evemu", Screen::kCandidates, true},
                        "Wide Wonderful Windmills, Whirling With Waves",
                        "spinning arms and legs, round and round, faster and faster", &core);
  ASSERT_FALSE(::testing::Test::HasFatalFailure());
  FullHdFrame frame;
  const raster::Canvas& canvas = frame.canvas;
  TextList list;
  ASSERT_TRUE(RenderScreen(*core.flow, canvas, &list, nullptr).ok());
  EXPECT_GE(Overflows(list), 8) << "titles and subtitles of 4 tiles";
  ASSERT_TRUE(RenderScreen(*core.flow, canvas, &list, &Font()).ok());
  EXPECT_EQ(Overflows(list), 0);
}

// The widest horizontal run of light grey pixels (the figure's body colour) in the figure
// area of a tile column: the head disc's diameter, which the tile's scale sets.
int HeadDiameter(const raster::Canvas& c, const FracRect& tile) {
  const int x0 = static_cast<int>(tile.x0 * c.width), x1 = static_cast<int>(tile.x1 * c.width);
  const int y0 = static_cast<int>((tile.y0 + 0.044f) * c.height);
  const int y1 = static_cast<int>((tile.y1 - 0.155f) * c.height);
  const auto grey = [&](int x, int y) {
    const std::uint8_t* p = c.pixels + y * c.stride_bytes + 4 * x;
    return p[0] > 200 && p[1] > 200 && p[2] > 200 && std::abs(p[0] - p[2]) < 12;
  };
  // The head's disc: the largest of each grey run's width and its height at its middle,
  // whichever is less. A grey body line laid across or along the disc lengthens only one of
  // them (a line alone is thin one way), and the run through the disc's centre gives both.
  int best = 0;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1;) {
      if (!grey(x, y)) {
        ++x;
        continue;
      }
      int end = x;
      while (end < x1 && grey(end, y)) ++end;
      const int width = end - x, mid = (x + end) / 2;
      int top = y, bottom = y;
      while (top > y0 && grey(mid, top - 1)) --top;
      while (bottom + 1 < y1 && grey(mid, bottom + 1)) ++bottom;
      best = std::max(best, std::min(width, bottom - top + 1));
      x = end;
    }
  }
  return best;
}

// Results of three drawn postures: a motion that holds only some of them in order is marked
// on its tile ("2 of 3 postures"), a full match is not.
TEST(KioskResults, PartialMatchesAreMarkedAndFullOnesAreNot) {
  KioskCore core;
  LoadAndReplay(Options("sequence_of_three.evemu"), &core);
  ASSERT_FALSE(::testing::Test::HasFatalFailure());
  ASSERT_EQ(core.flow->screen(), Screen::kResults);
  FullHdFrame frame;
  const raster::Canvas& canvas = frame.canvas;
  TextList list;
  ASSERT_TRUE(RenderScreen(*core.flow, canvas, &list, nullptr).ok());
  const auto results = core.flow->results();
  int partial = 0, marks = 0;
  for (const SequenceMatch& m : results) partial += m.matched < 3;
  for (int i = 0; i < list.size(); ++i) {
    const std::string text = list[i].text.data();
    if (text.find(" of 3 postures") == std::string::npos) continue;
    ++marks;
    // On the tile of a partial match: its count, drawn inside that tile.
    bool on_a_partial_tile = false;
    for (std::size_t t = 0; t < results.size(); ++t) {
      const FracRect r = TileRect(static_cast<int>(t));
      const bool inside = list[i].x >= r.x0 * 1920 && list[i].x <= r.x1 * 1920 &&
                          list[i].y >= r.y0 * 1080 && list[i].y <= r.y1 * 1080;
      if (inside && results[t].matched < 3 &&
          text == std::to_string(results[t].matched) + " of 3 postures")
        on_a_partial_tile = true;
    }
    EXPECT_TRUE(on_a_partial_tile) << text;
  }
  EXPECT_GE(partial, 1) << "the session's results hold a partial match";
  EXPECT_EQ(marks, partial);
}

// Candidates and results: the sketch and every figure at one scale (so one head size), the
// sketch at tile size beside them.
TEST(KioskTiles, TheSketchAndEveryFigureShareOneScale) {
  for (const char* session : {"eraser_undo.evemu", "sequence_of_three.evemu"}) {
    SCOPED_TRACE(session);
    KioskCore core;
    LoadAndReplay(Options(session), &core);
    ASSERT_FALSE(::testing::Test::HasFatalFailure());
    FullHdFrame frame;
    const raster::Canvas& canvas = frame.canvas;
    TextList list;
    ASSERT_TRUE(RenderScreen(*core.flow, canvas, &list, nullptr).ok());
    const int sketch = HeadDiameter(canvas, SketchTileRect());
    EXPECT_GT(sketch, 20) << "the sketch is drawn at tile size";
    for (int i = 0; i < kTileCount; ++i) {
      const int d = HeadDiameter(canvas, TileRect(i));
      EXPECT_NEAR(d, sketch, 2) << "tile " << i;
    }
  }
}

// Every screen x language x mode, with the shipped bundle's widest title and subtitle on every
// motion: no line leaves its box, no box its panel (by the real font), at three canvas sizes.
TEST(KioskLayout, EveryScreenInEveryLanguageAndModeStaysInside) {
  KioskCore probe;
  ASSERT_TRUE(IsOk(probe.Load(Options("idle_timeout.evemu"))));
  ASSERT_EQ(probe.languages.size(), 4u) << "the shipped catalogues";
  ASSERT_TRUE(probe.language_problems.empty()) << probe.language_problems.front();
  const std::string title = Widest(probe.bundle, &BundleMotion::title);
  const std::string subtitle = Widest(probe.bundle, &BundleMotion::subtitle);
  int screens = 0;
  for (const Case& k : kCases) {
    SCOPED_TRACE(k.session);
    KioskCore core;
    LoadRetitledAndReplay(k, title, subtitle, &core);
    if (HasFatalFailure()) return;
    for (int lang = 0; lang < 4; ++lang) {
      for (const Mode& mode : kModes) {
        const ScreenLook look = Apply(&core, lang, mode);
        ASSERT_EQ(core.flow->language(), lang);
        ASSERT_EQ(core.flow->buttons().left_handed, mode.left_handed);
        const std::string what = std::string(ScreenName(k.screen)) + " " +
                                 core.languages[static_cast<std::size_t>(lang)].code() + " " +
                                 mode.name;
        for (const auto& [w, h] :
             {std::pair{1920, 1080}, std::pair{1280, 720}, std::pair{1024, 768}}) {
          const std::vector<std::string> lines = CheckScreen(*core.flow, w, h, what.c_str(), &look);
          if (k.motion_text) {
            EXPECT_TRUE(Shows(lines, title)) << what;
          }
          // Shrunk or wrapped, never cut: every sentence is read whole.
          for (const std::string& l : lines) EXPECT_EQ(l.find("\u2026"), std::string::npos) << l;
          ++screens;
        }
      }
    }
  }
  EXPECT_EQ(screens, 8 * 4 * 5 * 3);
}

// The out-of-order screen in each language and mode, with a long staff reason.
TEST(KioskLayout, OutOfOrderScreenInEveryLanguageAndModeStaysInside) {
  KioskOptions o = Options("clean_to_playback.evemu");
  o.bundle = std::string(SKETCHMO_SOURCE_DIR) + "/no/such/bundle/anywhere/at/all/" +
             std::string(80, 'x') + ".sketchmo";
  for (const std::string language : {"en", "de", "fr", "es"}) {
    o.language = language;
    KioskCore core;
    ASSERT_TRUE(IsOk(core.LoadOrShowOutOfOrder(o)));
    ASSERT_EQ(core.flow->screen(), Screen::kOutOfOrder);
    EXPECT_EQ(core.LanguageCode(), language) << "the visitor's language: the configured one";
    for (const Mode& mode : kModes) {
      ScreenLook look = core.look;
      look.large_text = mode.large_text;
      look.high_contrast = mode.high_contrast;
      const std::vector<std::string> lines =
          CheckScreen(*core.flow, 1920, 1080, (language + " " + mode.name).c_str(), &look);
      const std::string staff = core.languages[core.flow->language()].Text(Msg::kForStaff);
      EXPECT_TRUE(std::any_of(lines.begin(), lines.end(), [&](const std::string& l) {
        return l.rfind(staff, 0) == 0;
      })) << "the staff line, with its prefix in the visitor's language";
    }
  }
}

// Touch targets: every button of every screen (language buttons, both hands) at least 15 mm
// on each side at the shipped configuration's DPI and canvas.
TEST(KioskLayout, ButtonsKeepFifteenMillimetreTouchTargetsAtTheConfiguredDpi) {
  std::ifstream conf(std::string(SKETCHMO_SOURCE_DIR) + "/assets/kiosk/kiosk.conf");
  ASSERT_TRUE(conf);
  double dpi = KioskOptions{}.display_dpi;
  std::string line;
  while (std::getline(conf, line))
    if (line.rfind("display-dpi = ", 0) == 0) dpi = std::stod(line.substr(14));
  EXPECT_EQ(dpi, KioskOptions{}.display_dpi) << "kiosk.conf and the default agree";
  const KioskOptions defaults;
  for (bool left : {false, true}) {
    const ButtonSet set{left, kLanguageButtons};
    const double mm = SmallestTouchTargetMm(defaults.width, defaults.height, dpi, set);
    EXPECT_GE(mm, kMinTouchTargetMm) << "smallest button side " << mm << " mm";
  }
  // The check can fail: the same buttons on a small canvas at a dense display are too small.
  EXPECT_LT(SmallestTouchTargetMm(1024, 768, 2 * dpi, ButtonSet{false, kLanguageButtons}),
            kMinTouchTargetMm);
}

// WCAG relative luminance and contrast ratio.
double Luminance(const std::uint8_t* rgb) {
  double l = 0;
  const double weight[3] = {0.2126, 0.7152, 0.0722};
  for (int i = 0; i < 3; ++i) {
    const double c = rgb[i] / 255.0;
    l += weight[i] * (c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4));
  }
  return l;
}
double Contrast(double a, double b) { return (std::max(a, b) + 0.05) / (std::min(a, b) + 0.05); }

// The lowest contrast of any text line against the pixels of its panel (the canvas at its box's
// top-left corner, drawn before the text), and the sizes of the lines.
struct TextStats {
  double lowest_contrast = 1e9;
  float largest_px = 0, smallest_px = 1e9;
  int lines = 0;
};
TextStats Stats(const Flow& flow, const ScreenLook& look) {
  FullHdFrame frame;
  const raster::Canvas& canvas = frame.canvas;
  TextList list;
  EXPECT_TRUE(RenderScreen(flow, canvas, &list, &Font(), &look).ok());
  TextStats st;
  for (int i = 0; i < list.size(); ++i) {
    const TextItem& t = list[i];
    const int x = std::clamp(static_cast<int>(t.box.x) + 1, 0, 1919);
    const int y = std::clamp(static_cast<int>(t.box.y) + 1, 0, 1079);
    const std::uint8_t colour[3] = {t.colour.r, t.colour.g, t.colour.b};
    st.lowest_contrast = std::min(
        st.lowest_contrast,
        Contrast(Luminance(colour), Luminance(canvas.pixels + y * canvas.stride_bytes + 4 * x)));
    st.largest_px = std::max(st.largest_px, t.size_px);
    st.smallest_px = std::min(st.smallest_px, t.size_px);
    ++st.lines;
  }
  return st;
}

// High contrast: every line at least 7:1 against its panel (WCAG's enhanced level) on every
// screen and language; the standard colours do not reach it, so the check can fail. Large
// text: every screen's largest line larger, and no line smaller than the standard mode's
// smallest.
TEST(KioskLayout, HighContrastReachesSevenToOneAndLargeTextIsLarger) {
  double standard_lowest = 1e9;
  for (const Case& k : kCases) {
    SCOPED_TRACE(k.session);
    KioskOptions o = Options(k.session);
    KioskCore core;
    ASSERT_TRUE(IsOk(core.Load(o)));
    ASSERT_TRUE(IsOk(ReplaySession(o, &core)));
    for (int lang = 0; lang < 4; ++lang) {
      const TextStats standard = Stats(*core.flow, Apply(&core, lang, kModes[0]));
      const TextStats large = Stats(*core.flow, Apply(&core, lang, kModes[1]));
      const TextStats contrast = Stats(*core.flow, Apply(&core, lang, kModes[2]));
      standard_lowest = std::min(standard_lowest, standard.lowest_contrast);
      EXPECT_GE(contrast.lowest_contrast, 7.0) << core.LanguageCode();
      EXPECT_GT(large.largest_px, standard.largest_px) << core.LanguageCode();
      EXPECT_GE(large.smallest_px, standard.smallest_px) << core.LanguageCode();
    }
  }
  EXPECT_LT(standard_lowest, 7.0) << "the standard colours are not already high-contrast";
}

TEST(KioskLayout, OutOfOrderScreenStaysInside) {
  KioskOptions o = Options("clean_to_playback.evemu");
  o.bundle = std::string(SKETCHMO_SOURCE_DIR) + "/no/such/bundle/anywhere/at/all/" +
             std::string(80, 'x') + ".sketchmo";
  KioskCore core;
  ASSERT_TRUE(IsOk(core.LoadOrShowOutOfOrder(o)));
  ASSERT_EQ(core.flow->screen(), Screen::kOutOfOrder);
  CheckScreen(*core.flow, 1920, 1080, "out_of_order");
}

}  // namespace
}  // namespace sketchmo::kiosk
