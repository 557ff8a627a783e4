// SPDX-License-Identifier: MIT
#include "firmware_app/render/screens.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <initializer_list>
#include <span>
#include <string_view>

#include "core/projection/projection.h"
#include "core/raster/scene.h"
#include "core/raster/stick_figure.h"
#include "firmware_app/messages/messages.h"
#include "firmware_app/flow/lessons.h"

namespace sketchmo::kiosk {
namespace {

using raster::Canvas;
using raster::RasterResult;
using raster::RectF;
using raster::RectI;
using raster::Rgba;
using raster::Vec2;

// The colours of a screen: the standard ones, and a high-contrast set (black ground, white
// text, no grey text, saturated accents) for visitors who see less well: every text colour at
// least 7:1 against its panel (WCAG's enhanced contrast; tests/kiosk/layout_test.cc).
struct Palette {
  Rgba background, panel, sketch_panel, button, button_pressed, text, dim, ink, overlay,
      warning, accent;
};
constexpr Palette kStandard{
    {22, 26, 34, 255},    // background
    {36, 42, 54, 255},    // panel
    {30, 50, 46, 255},    // the visitor's own tile: not an answer
    {58, 68, 88, 255},    // button
    {96, 120, 160, 255},  // button pressed (and the language in use)
    {236, 238, 242, 255}, // text
    {150, 158, 172, 255}, // dim text
    {250, 250, 250, 255}, // ink
    {120, 230, 140, 200}, // overlay
    {150, 60, 40, 235},   // warning
    {255, 200, 60, 255},  // accent
};
constexpr Palette kHighContrast{
    {0, 0, 0, 255},       {16, 16, 16, 255},    {0, 40, 28, 255},  {0, 40, 110, 255},
    {0, 70, 190, 255},   {255, 255, 255, 255}, {235, 235, 235, 255}, {255, 255, 255, 255},
    {0, 255, 120, 230},   {170, 0, 0, 245},     {255, 235, 0, 255},
};

// Large-text mode: every string wanted this much larger, with one more line where its box
// holds it; it may still shrink to the standard mode's minimum to fit.
constexpr float kLargeText = 1.3f;

// Text sizes are fractions of the canvas height; a string may shrink to this share of its
// size (and never below kSmallestTextPx) before it wraps or is cut.
constexpr float kShrink = 0.7f;
constexpr float kSmallestTextPx = 10.0f;

struct Ctx {
  const Flow& flow;
  const Canvas& canvas;
  TextList* text;
  TextMeasure* measure;
  float w, h;
  const Palette& pal;
  const Catalogue& cat;
  std::span<const Catalogue> languages;  // the languages offered, for their buttons
  bool large_text;
  ButtonSet buttons;
  RasterResult first_error{};
  const char* T(Msg m) const { return cat.Text(m); }
  // Message `m` with its placeholders filled, in `out`.
  const char* F(Msg m, std::initializer_list<MsgArg> args, char* out, std::size_t size) const {
    FormatMessage(cat.Text(m), {args.begin(), args.size()}, out, size);
    return out;
  }
  // `r`, mirrored in the left-handed layout (what sits among the buttons moves with them).
  FracRect Side(const FracRect& r) const { return buttons.left_handed ? Mirrored(r) : r; }
  // A number as this language writes it ("1.5" or "1,5").
  const char* Number(const char* format, double v, char* out, std::size_t size) const {
    std::snprintf(out, size, format, v);
    if (const char* dp = cat.Text(Msg::kDecimalPoint); std::strcmp(dp, ".") != 0)
      if (char* dot = std::strchr(out, '.'); dot && std::strlen(dp) == 1) *dot = *dp;
    return out;
  }
  // A sentence of the flow or the core, kept in English there, in this language; in `out`
  // when it has to be put together ("... (you drew 8)").
  const char* Localised(const std::string& english, char* out, std::size_t size) const {
    if (const char* t = cat.FromEnglish(english)) return t;
    const std::size_t open = english.rfind(" (");
    if (open == std::string::npos) return english.c_str();
    // The count: the digits before the closing parenthesis.
    std::size_t end = english.size();
    if (end > 0 && english[end - 1] == ')') --end;
    std::size_t first = end;
    while (first > open && end - first < 15 && english[first - 1] >= '0' && english[first - 1] <= '9')
      --first;
    char digits[16] = {};
    english.copy(digits, end - first, first);
    char english_tail[64], tail_here[64];
    FormatMessage(EnglishText(Msg::kYouDrew), std::array{MsgArg{"count", digits}}, english_tail,
                  sizeof english_tail);
    const char* base = cat.FromEnglish(std::string_view(english).substr(0, open));
    if (!base || std::strcmp(english_tail, english.c_str() + open + 1) != 0)
      return english.c_str();
    std::snprintf(out, size, "%s %s", base, F(Msg::kYouDrew, {{"count", digits}}, tail_here,
                                              sizeof tail_here));
    return out;
  }
  void Note(RasterResult r) {
    if (!r.ok() && first_error.ok()) first_error = r;
  }
  RectF Px(const FracRect& f) const {
    return {f.x0 * w, f.y0 * h, (f.x1 - f.x0) * w, (f.y1 - f.y0) * h};
  }
  RectI PxI(const FracRect& f) const {
    const int x0 = static_cast<int>(std::lround(f.x0 * w)),
              y0 = static_cast<int>(std::lround(f.y0 * h));
    return {x0, y0, static_cast<int>(std::lround(f.x1 * w)) - x0,
            static_cast<int>(std::lround(f.y1 * h)) - y0};
  }
  // Opaque panels are set, not blended: Clear on a cropped view is several times cheaper
  // than a blended FillRect over a third of the screen.
  void Panel(const FracRect& f, Rgba colour) {
    const Canvas view = raster::Crop(canvas, PxI(f));
    if (view.width > 0 && view.height > 0) Note(raster::Clear(view, colour));
  }
  // `s` fitted into `box` (text_fit.h): `size` and `min_size` in fractions of the height
  // (min_size 0: kShrink of size), wrapped up to `lines` lines.
  void Text(const char* s, const FracRect& box, float size, Rgba c,
            TextAlign a = TextAlign::kLeft, int lines = 1, float min_size = 0) {
    TextBoxStyle style;
    style.size_px = size * h;
    style.min_size_px = std::min(style.size_px,
                                 std::max(kSmallestTextPx, (min_size > 0 ? min_size : kShrink * size) * h));
    style.max_lines = lines;
    if (large_text) {
      style.size_px *= kLargeText;
      style.max_lines = lines + 1;
    }
    style.colour = c;
    style.align = a;
    AddTextInBox(text, measure, s, Px(box), style);
  }
};

// `r` less a margin on each side (fractions of the canvas).
FracRect Inset(const FracRect& r, float dx, float dy) {
  return {r.x0 + dx, r.y0 + dy, r.x1 - dx, r.y1 - dy};
}

raster::StickFigureStyle FigureStyle(float line_width) {
  raster::StickFigureStyle style;
  style.line_width = line_width;
  return style;
}

void DrawButton(Ctx& c, const FracRect& r, const char* label, bool pressed) {
  c.Panel(r, pressed ? c.pal.button_pressed : c.pal.button);
  c.Text(label, Inset(r, 0.006f, 0.006f), 0.03f, c.pal.text, TextAlign::kCentre, 2);
}

// A button's label in the visitor's language (a language button: that language's own name).
const char* Label(Ctx& c, Button button, char* buf, std::size_t size) {
  const PlaybackState& p = c.flow.playback();
  switch (button) {
    case Button::kUndo:
      return c.T(Msg::kUndo);
    case Button::kClear:
      return c.T(Msg::kClear);
    case Button::kSearch:
      return c.T(Msg::kSearch);
    case Button::kKeepDrawing:
      return c.T(Msg::kKeepDrawing);
    case Button::kUseSketch:
      return c.T(Msg::kUseSketch);
    case Button::kAddPosture:
      return c.T(Msg::kAddPosture);
    case Button::kFindMotions:
      return c.T(Msg::kFindMotions);
    case Button::kNewSketch:
      return c.T(Msg::kStartAgain);
    case Button::kBackToStrip:
      return c.T(Msg::kBack);
    case Button::kPlayPause:
      return c.T(p.playing ? Msg::kPause : Msg::kPlay);
    case Button::kSpeed: {
      char speed[16];
      return c.F(Msg::kSpeed, {{"speed", c.Number("%g", p.speed, speed, sizeof speed)}}, buf, size);
    }
    case Button::kLoop:
      return c.T(p.loop ? Msg::kLoopOn : Msg::kLoopOff);
    case Button::kBackToResults:
      return c.T(Msg::kResults);
    case Button::kLanguage0:
    case Button::kLanguage1:
    case Button::kLanguage2:
    case Button::kLanguage3: {
      const std::size_t k = static_cast<std::size_t>(LanguageOf(button));
      return k < c.languages.size() ? c.languages[k].Text(Msg::kLanguageName) : "";
    }
    case Button::kNone:
      break;
  }
  return "";
}

void DrawButtons(Ctx& c) {
  for (const ButtonPlace& b : kButtons) {
    if (b.screen != c.flow.screen() || !c.buttons.Has(b)) continue;
    char buf[kMaxMessageBytes + 16];
    // The language in use is shown as pressed.
    const bool lit = c.flow.pressed_button() == b.button || LanguageOf(b.button) == c.flow.language();
    DrawButton(c, c.buttons.Place(b), Label(c, b.button, buf, sizeof buf), lit);
  }
}

// A figure seen by an orbit camera, fitted into `target` by `frame` (posture units).
void DrawPosture(Ctx& c, const Posture2D& p, const RectI& target, const raster::Bounds2& frame,
                 const raster::StickFigureStyle& style) {
  raster::FigureFit fit;
  if (!raster::FitFigure(frame, target, style, &fit).ok()) return;
  c.Note(raster::DrawStickFigure(c.canvas, p, fit, target, style));
}

// A 3D pose seen by an orbit camera, fitted into `target` (bounds `fit_to` when given).
void DrawPose(Ctx& c, const Pose3D& pose, double azimuth, double elevation, const RectI& target,
              const raster::Bounds2* fit_to, float line_width) {
  Posture2D p;
  if (!raster::ProjectOrbit(pose, {azimuth, elevation}, &p).ok()) return;
  DrawPosture(c, p, target, fit_to ? *fit_to : raster::PostureBounds(p), FigureStyle(line_width));
}

// Bounds of a motion's frames (every 10th) under one camera, so previews do not breathe.
raster::Bounds2 MotionBounds(const Bundle& bundle, const BundleMotion& m, double az, double el) {
  raster::Bounds2 all{};
  bool first = true;
  for (int f = 0; f < m.playback_frames; f += 10) {
    Posture2D p;
    if (!raster::ProjectOrbit(bundle.PlaybackFrame(m, f), {az, el}, &p).ok()) continue;
    const raster::Bounds2 b = raster::PostureBounds(p);
    all = first ? b : raster::Union(all, b);
    first = false;
  }
  return all;
}

int FrameAt(const BundleMotion& m, double t) {
  if (m.playback_frames < 1) return 0;
  const int f = static_cast<int>(std::floor(t * m.playback_fps));
  return std::clamp(f, 0, m.playback_frames - 1);
}

const BundleMotion* MotionOf(const Flow& flow, int motion) {
  const Bundle* bundle = flow.bundle();
  if (!bundle || motion < 0 || motion >= static_cast<int>(bundle->motions.size())) return nullptr;
  return &bundle->motions[static_cast<std::size_t>(motion)];
}

// `fit_to`: the frame to fit (posture units); null: the motion's own bounds.
void DrawMotionFigure(Ctx& c, int motion, double t, double az, double el, const RectI& target,
                      float line_width, const raster::Bounds2* fit_to = nullptr) {
  const BundleMotion* m = MotionOf(c.flow, motion);
  if (!m) return;
  const Bundle& bundle = *c.flow.bundle();
  const raster::Bounds2 b = fit_to ? *fit_to : MotionBounds(bundle, *m, az, el);
  DrawPose(c, bundle.PlaybackFrame(*m, FrameAt(*m, t)), az, el, target, &b, line_width);
}

// "CMU motion 49_18": where a motion came from, in small print.
const char* MotionId(Ctx& c, const BundleMotion& m, char* out, std::size_t size) {
  return c.F(Msg::kMotionId, {{"id", m.name.c_str()}}, out, size);
}

void DrawMessage(Ctx& c) {
  if (c.flow.message().empty()) return;
  const FracRect r{0.15f, 0.74f, 0.85f, 0.85f};
  c.Note(raster::FillRect(c.canvas, c.Px(r), c.pal.warning));
  char buf[2 * kMaxMessageBytes];
  c.Text(c.Localised(c.flow.message(), buf, sizeof buf), Inset(r, 0.01f, 0.005f), 0.028f,
         c.pal.text, TextAlign::kCentre, 2);
}

// A hand holding a pen whose tip is at `tip` (pixels), `size` the pen's length: the pen leans
// up and to the right, as held by a right hand; lifted a little while it travels.
void DrawHand(Ctx& c, Vec2 tip, bool pen_down, float size) {
  if (!pen_down) tip.y -= 0.1f * size;
  const Vec2 d{0.5f, -0.866f}, across{0.866f, 0.5f};  // along the pen, and to its right
  auto at = [&](float along, float side) {
    return Vec2{tip.x + size * (d.x * along + across.x * side),
                tip.y + size * (d.y * along + across.y * side)};
  };
  constexpr Rgba kPen{70, 82, 104, 255}, kPenTip{200, 204, 214, 255}, kSkin{232, 186, 150, 255};
  const raster::Capsule pen[2] = {{at(0.12f, 0), at(1.0f, 0), 0.05f * size, 0.06f * size},
                                  {tip, at(0.14f, 0), 0.01f * size, 0.05f * size}};
  c.Note(raster::FillCapsules(c.canvas, {&pen[0], 1}, kPen));
  c.Note(raster::FillCapsules(c.canvas, {&pen[1], 1}, kPenTip));
  // Fingers round the pen, the palm behind them.
  const raster::Capsule hand[4] = {
      {at(0.64f, 0.26f), at(0.64f, 0.26f), 0.17f * size, 0.17f * size},
      {at(0.55f, 0.18f), at(0.24f, 0.04f), 0.07f * size, 0.06f * size},
      {at(0.60f, 0.30f), at(0.30f, 0.12f), 0.07f * size, 0.06f * size},
      {at(0.50f, -0.06f), at(0.30f, -0.06f), 0.06f * size, 0.05f * size}};
  c.Note(raster::FillCapsules(c.canvas, hand, kSkin));
}

// The lesson box (kLessonBoxWidth x kLessonBoxHeight units, y down) fitted into `area`.
struct LessonFit {
  float scale = 1, x0 = 0, y0 = 0;
  Vec2 Map(const Point2& p) const {
    return {x0 + scale * static_cast<float>(p.x), y0 + scale * static_cast<float>(p.y)};
  }
};

LessonFit FitLesson(const RectF& area) {
  const float s = std::min(area.w / static_cast<float>(kLessonBoxWidth),
                           area.h / static_cast<float>(kLessonBoxHeight));
  return {s, area.x + 0.5f * (area.w - s * static_cast<float>(kLessonBoxWidth)),
          area.y + 0.5f * (area.h - s * static_cast<float>(kLessonBoxHeight))};
}

// A lesson's caption in the catalogue (lessons.h keeps the English one, for its tests).
Msg LessonCaption(const Lesson& lesson) {
  static constexpr struct {
    const char* habit;
    Msg msg;
  } kCaptions[] = {{"paper", Msg::kLessonPaper},
                   {"head-loop", Msg::kLessonHeadLoop},
                   {"arms-one-stroke", Msg::kLessonArmsOneStroke},
                   {"legs-one-stroke", Msg::kLessonLegsOneStroke},
                   {"three-strokes", Msg::kLessonThreeStrokes},
                   {"body-anywhere", Msg::kLessonBodyAnywhere}};
  for (const auto& c : kCaptions)
    if (std::strcmp(c.habit, lesson.habit) == 0) return c.msg;
  return Msg::kLessonPaper;
}

// A lesson being drawn: the strokes so far on a sheet, and the hand at the pen.
void DrawLesson(Ctx& c, const Lesson& lesson, double t) {
  const FracRect sheet{0.34f, 0.115f, 0.66f, 0.79f};
  c.Panel(sheet, c.pal.panel);
  const LessonFit fit = FitLesson(c.Px(Inset(sheet, 0.01f, 0.02f)));
  const LessonMoment now = LessonAt(lesson, t);
  std::array<Point2, kLessonPointsMax> pts;
  std::array<raster::StrokePoint, kLessonPointsMax> px;
  const float width = 0.0065f * c.h;
  for (int i = 0; i <= now.done && i < lesson.stroke_count; ++i) {
    const double fraction = i < now.done ? 1.0 : now.fraction;
    if (fraction <= 0) continue;
    const int n =
        LessonStrokePoints(lesson.strokes[static_cast<std::size_t>(i)], fraction, 4.0, pts);
    for (int k = 0; k < n; ++k) {
      const Vec2 v = fit.Map(pts[static_cast<std::size_t>(k)]);
      px[static_cast<std::size_t>(k)] = {v.x, v.y, width};
    }
    c.Note(raster::DrawPolyline(c.canvas, {px.data(), static_cast<std::size_t>(n)}, c.pal.ink));
  }
  DrawHand(c, fit.Map(now.pen), now.pen_down, 0.2f * c.h);
  c.Text(c.T(LessonCaption(lesson)), {0.05f, 0.87f, 0.95f, 0.925f}, 0.034f, c.pal.text,
         TextAlign::kCentre, 1, 0.024f);
  c.Text(c.T(Msg::kLessonYourTurn), {0.1f, 0.93f, 0.9f, 0.97f}, 0.024f, c.pal.dim,
         TextAlign::kCentre);
}

void Attract(Ctx& c) {
  c.Text(c.T(Msg::kAttractTitle), {0.03f, 0.015f, 0.97f, 0.105f}, 0.055f, c.pal.text,
         TextAlign::kCentre);
  c.Text(c.T(Msg::kAttractInvite), {0.03f, 0.80f, 0.97f, 0.865f}, 0.035f,
         c.pal.accent, TextAlign::kCentre);
  if (c.flow.attract_teaching()) {
    const std::span<const Lesson> lessons = Lessons();
    const int i = c.flow.attract_lesson();
    if (i >= 0 && i < static_cast<int>(lessons.size()))
      DrawLesson(c, lessons[static_cast<std::size_t>(i)], c.flow.attract_time_s());
  } else {
    const RectI figure = c.PxI({0.25f, 0.12f, 0.75f, 0.78f});
    DrawMotionFigure(c, c.flow.attract_motion(), c.flow.attract_time_s(),
                     0.4 + 0.1 * c.flow.attract_time_s(), 0.15, figure, 0.012f * c.h);
  }
  if (const BundleMotion* m = MotionOf(c.flow, c.flow.attract_motion())) {
    c.Text(m->title.c_str(), {0.1f, 0.87f, 0.9f, 0.92f}, 0.034f, c.pal.text, TextAlign::kCentre);
    c.Text(m->subtitle.c_str(), {0.1f, 0.92f, 0.9f, 0.958f}, 0.024f, c.pal.dim, TextAlign::kCentre);
    char id[kMaxMessageBytes];
    c.Text(MotionId(c, *m, id, sizeof id), {0.1f, 0.96f, 0.9f, 0.99f}, 0.017f, c.pal.dim, TextAlign::kCentre);
  }
}

void DrawStrokes(Ctx& c, float scale) {
  std::array<raster::StrokePoint, kMaxFlowStrokePoints> pts;
  const int n = c.flow.stroke_count() + (c.flow.drawing_stroke() ? 1 : 0);
  for (int i = 0; i < n; ++i) {
    const FlowStroke& s = c.flow.stroke(i);
    for (int k = 0; k < s.count; ++k) {
      const float width = (2.0f + 8.0f * s.pressure[static_cast<std::size_t>(k)]) * scale;
      pts[static_cast<std::size_t>(k)] = {
          static_cast<float>(s.points[static_cast<std::size_t>(k)].x),
          static_cast<float>(s.points[static_cast<std::size_t>(k)].y), width};
    }
    c.Note(raster::DrawPolyline(c.canvas, {pts.data(), static_cast<std::size_t>(s.count)}, c.pal.ink));
  }
}

// The joints recognised so far and the bones between them (the provisional labelling while
// drawing, the whole figure once labelled).
void DrawOverlay(Ctx& c) {
  const std::uint16_t known = c.flow.overlay_known();
  const auto& j = c.flow.overlay();
  const float r = 0.008f * c.h;
  auto v = [&](int k) {
    return Vec2{static_cast<float>(j[static_cast<std::size_t>(k)].x),
                static_cast<float>(j[static_cast<std::size_t>(k)].y)};
  };
  auto has = [&](int k) { return (known >> k & 1u) != 0; };
  for (const JointPair& b : kBones)
    if (has(b.from) && has(b.to))
      c.Note(raster::DrawLine(c.canvas, v(b.from), v(b.to), 0.004f * c.h, c.pal.overlay));
  for (int k = 0; k < kJointCount; ++k)
    if (has(k)) c.Note(raster::FillDisc(c.canvas, v(k), r, c.pal.overlay));
}

// What is drawn so far, as five marks: the body, two arms, two legs.
void DrawPartsDrawn(Ctx& c) {
  const SketchProgress& p = c.flow.progress();
  const bool filled[5] = {p.has_body, p.arms >= 1, p.arms >= 2, p.legs >= 1, p.legs >= 2};
  for (int i = 0; i < 5; ++i) {
    const Vec2 at{(0.80f + 0.035f * static_cast<float>(i)) * c.w, 0.05f * c.h};
    if (filled[i])
      c.Note(raster::FillDisc(c.canvas, at, 0.012f * c.h, c.pal.accent));
    else
      c.Note(raster::DrawRing(c.canvas, at, 0.012f * c.h, 0.003f * c.h, c.pal.dim));
  }
}

// Provisional candidates while drawing, small, in the bottom bar between Clear and Search:
// a preview of what Search would bring, not something to tap.
void DrawProvisional(Ctx& c) {
  const Bundle* b = c.flow.bundle();
  const auto prov = c.flow.provisional();
  if (!b || prov.empty()) return;
  // The group (x 0.335 .. 0.80) moves with the mirrored buttons, still read left to right.
  const float dx = c.buttons.left_handed ? (1.0f - 0.80f) - 0.335f : 0.0f;
  c.Text(c.T(Msg::kLooksLike), {0.335f + dx, 0.895f, 0.425f + dx, 0.975f}, 0.022f, c.pal.dim,
         TextAlign::kLeft, 2);
  for (int i = 0; i < static_cast<int>(prov.size()); ++i) {
    const Candidate& k = prov[static_cast<std::size_t>(i)];
    if (k.keypose < 0 || k.keypose >= static_cast<int>(b->keyposes.size())) continue;
    const float x0 = 0.43f + 0.095f * static_cast<float>(i) + dx;
    const FracRect t{x0, 0.875f, x0 + 0.085f, 0.99f};
    c.Panel(t, c.pal.panel);
    DrawPose(c, b->KeyposePose(k.keypose), ViewAzimuth(k.view), 0.0, c.PxI(t), nullptr,
             0.004f * c.h);
  }
}

void Drawing(Ctx& c) {
  c.Panel({0, 0, 1, kDrawArea.y0}, c.pal.panel);
  const bool complete = c.flow.progress().complete;
  char buf[2 * kMaxMessageBytes];
  c.Text(c.flow.stroke_count() == 0 ? c.T(Msg::kDrawingStart)
                                    : c.Localised(c.flow.prompt(), buf, sizeof buf),
         {0.02f, 0.005f, complete ? 0.57f : 0.78f, 0.095f}, 0.035f, c.pal.text, TextAlign::kLeft, 2);
  if (complete)
    c.Text(c.T(Msg::kDrawingReady), {0.58f, 0.005f, 0.78f, 0.095f}, 0.028f, c.pal.accent,
           TextAlign::kRight, 2);
  DrawPartsDrawn(c);
  DrawStrokes(c, c.h / 1080.0f);
  DrawOverlay(c);
  DrawProvisional(c);
  if (c.flow.sequence_size() > 0) {
    char n[16], line[kMaxMessageBytes];
    std::snprintf(n, sizeof n, "%d", c.flow.sequence_size() + 1);
    c.Text(c.F(Msg::kPostureOfSequence, {{"n", n}}, line, sizeof line), {0.02f, 0.82f, 0.40f, 0.86f}, 0.026f, c.pal.dim);
  }
  DrawMessage(c);
}

// The parts of a candidate, result or sketch tile (fractions of the canvas): a top line
// (rank, partial match), the figure, the title, the subtitle and the small print.
struct TileParts {
  FracRect top, figure, title, subtitle, small;
};

TileParts PartsOf(const FracRect& t) {
  constexpr float m = 0.006f;
  return {{t.x0 + m, t.y0 + 0.004f, t.x1 - m, t.y0 + 0.044f},
          {t.x0, t.y0 + 0.044f, t.x1, t.y1 - 0.155f},
          {t.x0 + m, t.y1 - 0.155f, t.x1 - m, t.y1 - 0.09f},
          {t.x0 + m, t.y1 - 0.09f, t.x1 - m, t.y1 - 0.032f},
          {t.x0 + m, t.y1 - 0.032f, t.x1 - m, t.y1 - 0.004f}};
}

// Title, subtitle and the CMU id of a motion in its tile.
void DrawMotionText(Ctx& c, const TileParts& p, const BundleMotion& m) {
  c.Text(m.title.c_str(), p.title, 0.03f, c.pal.text, TextAlign::kCentre, 2, 0.02f);
  c.Text(m.subtitle.c_str(), p.subtitle, 0.021f, c.pal.dim, TextAlign::kCentre, 2, 0.015f);
  char id[kMaxMessageBytes];
  c.Text(MotionId(c, m, id, sizeof id), p.small, 0.016f, c.pal.dim, TextAlign::kCentre);
}

// Figure line widths on the tiles, in fractions of the canvas height.
constexpr float kTileLine = 0.008f;

// The visitor's posture in the candidates' pose frame: pelvis at the origin, y up (as the
// orbit projection gives them), scaled so that its torso (pelvis to neck) is `torso_m` long.
Posture2D InPoseFrame(const Posture2D& sketch, double torso_m) {
  const Point2 pelvis = sketch[kPelvis], neck = sketch[kNeck];
  const double torso = std::hypot(neck.x - pelvis.x, neck.y - pelvis.y);
  const double s = torso > 1e-9 ? torso_m / torso : 0.0;
  Posture2D out;
  for (int j = 0; j < kJointCount; ++j)
    out[static_cast<std::size_t>(j)] = {(sketch[static_cast<std::size_t>(j)].x - pelvis.x) * s,
                                        (sketch[static_cast<std::size_t>(j)].y - pelvis.y) * s};
  return out;
}

double TorsoLength(const Pose3D& p) {
  const Point3 a = p[kPelvis], b = p[kNeck];
  return std::sqrt((b.x - a.x) * (b.x - a.x) + (b.y - a.y) * (b.y - a.y) +
                   (b.z - a.z) * (b.z - a.z));
}

// Which colour is the figure's left and which its right: two swatches and their words.
void DrawSideLegend(Ctx& c, const FracRect& area, const raster::StickFigureStyle& style) {
  const float row = (area.y1 - area.y0) / 2;
  const Rgba colours[2] = {style.left, style.right};
  const char* words[2] = {c.T(Msg::kFigureLeft), c.T(Msg::kFigureRight)};
  for (int i = 0; i < 2; ++i) {
    const float y = area.y0 + row * static_cast<float>(i);
    const float mid = (y + row / 2) * c.h;
    c.Note(raster::DrawLine(c.canvas, {(area.x0 + 0.004f) * c.w, mid},
                            {(area.x0 + 0.03f) * c.w, mid}, kTileLine * c.h, colours[i]));
    c.Text(words[i], {area.x0 + 0.04f, y, area.x1, y + row}, 0.02f, c.pal.text, TextAlign::kLeft, 1,
           0.014f);
  }
}

// The visitor's posture beside the answers, at tile size, in the tiles' frame and colours.
void DrawSketchTile(Ctx& c, const Posture2D& frame_posture, const raster::Bounds2& frame,
                    const char* label) {
  const FracRect t = SketchTileRect();
  c.Panel(t, c.pal.sketch_panel);
  const TileParts p = PartsOf(t);
  const raster::StickFigureStyle style = FigureStyle(kTileLine * c.h);
  DrawPosture(c, frame_posture, c.PxI(p.figure), frame, style);
  c.Text(label, p.title, 0.03f, c.pal.overlay, TextAlign::kCentre, 2, 0.02f);
  DrawSideLegend(c, {p.subtitle.x0, p.subtitle.y0, p.subtitle.x1, p.small.y1}, style);
}

void Candidates(Ctx& c) {
  c.Text(c.T(Msg::kCandidatesTitle), {0.03f, 0.025f, 0.97f, 0.12f},
         0.04f, c.pal.text, TextAlign::kCentre, 2);
  const Bundle* b = c.flow.bundle();
  const auto cands = c.flow.candidates();
  // Every figure in one frame: the union of their bounds, so one scale serves every tile and
  // a figure's size can be compared with the others' and with the sketch.
  std::array<Posture2D, kTileCount> shown{};
  std::array<bool, kTileCount> has{};
  double torso_sum = 0;
  int torsos = 0;
  raster::Bounds2 frame{};
  bool any = false;
  for (int i = 0; i < static_cast<int>(cands.size()) && b; ++i) {
    const Candidate& k = cands[static_cast<std::size_t>(i)];
    if (k.keypose < 0 || k.keypose >= static_cast<int>(b->keyposes.size())) continue;
    const Pose3D pose = b->KeyposePose(k.keypose);
    if (!raster::ProjectOrbit(pose, {ViewAzimuth(k.view), 0.0}, &shown[static_cast<std::size_t>(i)]).ok())
      continue;
    has[static_cast<std::size_t>(i)] = true;
    const raster::Bounds2 bi = raster::PostureBounds(shown[static_cast<std::size_t>(i)]);
    frame = any ? raster::Union(frame, bi) : bi;
    any = true;
    torso_sum += TorsoLength(pose);
    ++torsos;
  }
  const Posture2D sketch = InPoseFrame(c.flow.sketch_posture(), torsos ? torso_sum / torsos : 1.0);
  frame = any ? raster::Union(frame, raster::PostureBounds(sketch)) : raster::PostureBounds(sketch);
  DrawSketchTile(c, sketch, frame, c.T(Msg::kYourSketch));
  const raster::StickFigureStyle style = FigureStyle(kTileLine * c.h);
  for (int i = 0; i < static_cast<int>(cands.size()); ++i) {
    const FracRect t = TileRect(i);
    c.Panel(t, c.pal.panel);
    if (!has[static_cast<std::size_t>(i)]) continue;
    const TileParts p = PartsOf(t);
    DrawPosture(c, shown[static_cast<std::size_t>(i)], c.PxI(p.figure), frame, style);
    char rank[16];
    std::snprintf(rank, sizeof rank, "%d", i + 1);
    c.Text(rank, p.top, 0.026f, c.pal.dim);
    const Candidate& k = cands[static_cast<std::size_t>(i)];
    DrawMotionText(c, p, b->motions[static_cast<std::size_t>(k.motion)]);
  }
}

void Strip(Ctx& c) {
  c.Text(c.T(Msg::kStripTitle), {0.03f, 0.04f, 0.97f, 0.115f}, 0.045f, c.pal.text,
         TextAlign::kCentre);
  c.Text(c.T(Msg::kStripHint), {0.03f, 0.12f, 0.97f, 0.165f},
         0.028f, c.pal.dim, TextAlign::kCentre);
  const Bundle* b = c.flow.bundle();
  for (int i = 0; i < std::min(c.flow.sequence_size(), kStripSlots); ++i) {
    const FracRect s = StripSlotRect(i);
    c.Panel(s, c.pal.panel);
    const SequenceEntry& e = c.flow.sequence(i);
    raster::StickFigureStyle style = FigureStyle(0.006f * c.h);
    c.Note(raster::DrawStickFigure(c.canvas, e.posture, c.PxI({s.x0, s.y0, s.x1, s.y1 - 0.06f}),
                                   style));
    char label[kMaxMessageBytes + 160], n[16];
    std::snprintf(n, sizeof n, "%d", i + 1);
    const BundleMotion* m = e.has_pick && b ? MotionOf(c.flow, e.pick.motion) : nullptr;
    if (m) {
      c.F(Msg::kStripSlotPick, {{"n", n}, {"title", m->title.c_str()}}, label, sizeof label);
    } else {
      c.F(Msg::kStripSlotDrawn, {{"n", n}}, label, sizeof label);
    }
    c.Text(label, {s.x0 + 0.004f, s.y1 - 0.06f, s.x1 - 0.004f, s.y1 - 0.004f}, 0.022f, c.pal.text,
           TextAlign::kCentre, 2, 0.014f);
    DrawButton(c, StripRemoveRect(i), c.T(Msg::kRemove), false);
  }
  DrawMessage(c);
}

// Seconds each of the visitor's postures is shown on the results' sketch tile.
constexpr double kSketchTileCycleS = 2.0;

void Results(Ctx& c) {
  c.Text(c.T(Msg::kResultsTitle), {0.03f, 0.025f, 0.97f, 0.12f}, 0.04f,
         c.pal.text, TextAlign::kCentre, 2);
  const Bundle* b = c.flow.bundle();
  const auto res = c.flow.results();
  const int n = c.flow.sequence_size();
  // One frame for every tile, as on the candidates screen; previews keep their whole
  // motion's bounds so they do not breathe.
  raster::Bounds2 frame{};
  bool any = false;
  double torso_sum = 0;
  int torsos = 0;
  for (int i = 0; i < static_cast<int>(res.size()) && b; ++i) {
    const SequenceMatch& m = res[static_cast<std::size_t>(i)];
    const BundleMotion* bm = MotionOf(c.flow, m.motion);
    if (!bm) continue;
    const int view = m.view[0] >= 1 ? m.view[0] : 1;
    const raster::Bounds2 bi = MotionBounds(*b, *bm, ViewAzimuth(view), 0.1);
    frame = any ? raster::Union(frame, bi) : bi;
    any = true;
    torso_sum += TorsoLength(b->PlaybackFrame(*bm, 0));
    ++torsos;
  }
  const double torso = torsos ? torso_sum / torsos : 1.0;
  // The visitor's postures in turn, when there are several.
  const int shown = n > 0 ? static_cast<int>(c.flow.screen_age_s() / kSketchTileCycleS) % n : 0;
  const Posture2D sketch = InPoseFrame(n > 0 ? c.flow.sequence(shown).posture : Posture2D{}, torso);
  if (n > 0) {
    raster::Bounds2 all_sketches = raster::PostureBounds(sketch);
    for (int k = 0; k < n; ++k)
      all_sketches = raster::Union(all_sketches,
                                   raster::PostureBounds(InPoseFrame(c.flow.sequence(k).posture, torso)));
    frame = any ? raster::Union(frame, all_sketches) : all_sketches;
    char label[kMaxMessageBytes], k[16], count[16];
    std::snprintf(k, sizeof k, "%d", shown + 1);
    std::snprintf(count, sizeof count, "%d", n);
    DrawSketchTile(c, sketch, frame,
                   n == 1 ? c.T(Msg::kYourSketch)
                          : c.F(Msg::kYourPostureOf, {{"n", k}, {"count", count}}, label,
                                sizeof label));
  }
  for (int i = 0; i < static_cast<int>(res.size()); ++i) {
    const FracRect t = TileRect(i);
    c.Panel(t, c.pal.panel);
    const SequenceMatch& m = res[static_cast<std::size_t>(i)];
    const BundleMotion* bm = MotionOf(c.flow, m.motion);
    if (!bm) continue;
    const TileParts p = PartsOf(t);
    const int view = m.view[0] >= 1 ? m.view[0] : 1;
    DrawMotionFigure(c, m.motion, c.flow.screen_age_s(), ViewAzimuth(view), 0.1, c.PxI(p.figure),
                     kTileLine * c.h, &frame);
    char rank[16];
    std::snprintf(rank, sizeof rank, "%d", i + 1);
    c.Text(rank, p.top, 0.026f, c.pal.dim);
    // A motion that holds only some of the postures says so (issue 12: partial matches).
    if (m.matched < n) {
      char partial[kMaxMessageBytes], matched[16], count[16];
      std::snprintf(matched, sizeof matched, "%d", m.matched);
      std::snprintf(count, sizeof count, "%d", n);
      c.Text(c.F(Msg::kPartialMatch, {{"matched", matched}, {"count", count}}, partial,
                 sizeof partial), {p.top.x0 + 0.03f, p.top.y0, p.top.x1, p.top.y1}, 0.022f, c.pal.accent,
             TextAlign::kRight);
    }
    DrawMotionText(c, p, *bm);
  }
}

// Playback's scene: matched postures within this many seconds of the playhead show as ghosts
// (fading with the distance), and the trails reach this far back.
constexpr double kGhostWindowS = 0.75;
constexpr double kTrailS = 0.5;
constexpr int kTrailJoints[] = {kLHand, kRHand, kLFoot, kRFoot};

// The floor's height: the lowest any joint gets in the motion (every 10th frame).
double FloorHeight(const Bundle& bundle, const BundleMotion& m) {
  double lowest = 0;
  bool first = true;
  for (int f = 0; f < m.playback_frames; f += 10) {
    for (const Point3& p : bundle.PlaybackFrame(m, f)) {
      if (!std::isfinite(p.y)) continue;
      lowest = first ? p.y : std::min(lowest, p.y);
      first = false;
    }
  }
  return lowest;
}

// `pose` seen around `origin` (the pelvis of the frame shown), so a ghost stands where the
// figure stood at its moment, not on top of the figure.
bool ProjectAround(const Pose3D& pose, const Point3& origin, const raster::OrbitCamera& camera,
                   Posture2D* out) {
  for (int j = 0; j < kJointCount; ++j) {
    const Point3& p = pose[static_cast<std::size_t>(j)];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return false;
    (*out)[static_cast<std::size_t>(j)] = raster::ProjectOrbitPoint(p, origin, camera);
  }
  return true;
}

raster::Rgba WithAlpha(raster::Rgba c, double share) {
  c.a = static_cast<std::uint8_t>(std::lround(std::clamp(share, 0.0, 1.0) * c.a));
  return c;
}

// What the scene functions draw into and what they read.
struct Scene {
  const Canvas& canvas;
  const Bundle& bundle;
  const PlaybackState& playback;
  const BundleMotion& motion;
  raster::FigureFit fit;
  raster::OrbitCamera camera;
  RectI clip;  // the figure's area
  Pose3D now;  // the frame shown
  RasterResult first_error{};
  void Note(RasterResult r) {
    if (!r.ok() && first_error.ok()) first_error = r;
  }
};

// The key postures of the sequence matched in the playing motion, as ghost figures while the
// playhead is near them.
void DrawGhosts(Scene& s, float line_width) {
  const BundleMotion& m = s.motion;
  const PlaybackState& p = s.playback;
  for (int k = 0; k < p.keypose_count; ++k) {
    const double share = GhostShare(s.bundle, p, k);
    if (share <= 0) continue;
    const int kp = p.keyposes[static_cast<std::size_t>(k)];
    Posture2D ghost;
    const double at = s.bundle.keyposes[static_cast<std::size_t>(kp)].time_s;
    if (!ProjectAround(s.bundle.PlaybackFrame(m, FrameAt(m, at)), s.now[kPelvis], s.camera, &ghost))
      continue;
    raster::StickFigureStyle style = FigureStyle(line_width);
    style.body = WithAlpha(kStandard.accent, share);  // the same in every mode: a ghost
    style.left = WithAlpha(style.left, share);
    style.right = WithAlpha(style.right, share);
    s.Note(raster::DrawStickFigure(s.canvas, ghost, s.fit, s.clip, style));
  }
}

// Where the hands and feet were over the last kTrailS seconds, thinning into the past.
void DrawTrails(Scene& s, int frame, float width) {
  const BundleMotion& m = s.motion;
  const int back =
      std::clamp(static_cast<int>(kTrailS * m.playback_fps), 1, raster::kMaxTrailPoints - 1);
  const int first = std::max(0, frame - back);
  const int n = frame - first + 1;
  if (n < 2) return;
  std::array<std::array<Point3, raster::kMaxTrailPoints>, std::size(kTrailJoints)> paths;
  for (int f = first; f <= frame; ++f) {
    const Pose3D pose = s.bundle.PlaybackFrame(m, f);
    for (std::size_t t = 0; t < std::size(kTrailJoints); ++t)
      paths[t][static_cast<std::size_t>(f - first)] =
          pose[static_cast<std::size_t>(kTrailJoints[t])];
  }
  const raster::StickFigureStyle style = FigureStyle(width);
  for (std::size_t t = 0; t < std::size(kTrailJoints); ++t) {
    const bool left = kTrailJoints[t] == kLHand || kTrailJoints[t] == kLFoot;
    s.Note(raster::DrawTrail(s.canvas, {paths[t].data(), static_cast<std::size_t>(n)},
                             s.now[kPelvis], s.fit, s.camera, s.clip, width,
                             WithAlpha(left ? style.left : style.right, 0.45)));
  }
}

// The timeline: track, played part, the matched postures' marks (the ones shown as ghosts
// now drawn taller), the head, and a legend for the marks.
void DrawTimeline(Ctx& c, const BundleMotion& m) {
  const PlaybackState& p = c.flow.playback();
  const Bundle* b = c.flow.bundle();
  const RectF tl = c.Px(kTimeline);
  const double length = m.playback_frames > 1 ? (m.playback_frames - 1) / m.playback_fps : 0;
  const float f = length > 0 ? static_cast<float>(p.time_s / length) : 0;
  const float mid = tl.y + tl.h / 2;
  c.Note(raster::FillRect(c.canvas, {tl.x, mid - tl.h * 0.15f, tl.w, tl.h * 0.3f}, c.pal.panel));
  c.Note(raster::FillRect(c.canvas, {tl.x, mid - tl.h * 0.15f, tl.w * f, tl.h * 0.3f}, c.pal.dim));
  int marks = 0;
  for (int k = 0; k < p.keypose_count; ++k) {
    const int kp = p.keyposes[static_cast<std::size_t>(k)];
    if (kp < 0 || kp >= static_cast<int>(b->keyposes.size()) || length <= 0) continue;
    const double at = b->keyposes[static_cast<std::size_t>(kp)].time_s;
    const float x = tl.x + tl.w * static_cast<float>(at / length);
    const float grow = GhostShare(*b, p, k) > 0 ? 0.12f * tl.h : 0.0f;
    c.Note(raster::FillRect(
        c.canvas, {x - 0.003f * c.w, tl.y - grow, 0.006f * c.w, tl.h + 2 * grow}, c.pal.accent));
    ++marks;
  }
  c.Note(raster::FillDisc(c.canvas, {tl.x + tl.w * f, mid}, tl.h * 0.35f, c.pal.text));
  if (marks > 0) {
    const FracRect legend{kTimeline.x0, kTimeline.y1 + 0.002f, kTimeline.x1, 0.878f};
    const RectF sw = c.Px({legend.x0, legend.y0 + 0.006f, legend.x0 + 0.004f, legend.y1 - 0.004f});
    c.Note(raster::FillRect(c.canvas, sw, c.pal.accent));
    c.Text(c.T(marks == 1 ? Msg::kPlaybackLegendOne : Msg::kPlaybackLegendMany),
           {legend.x0 + 0.01f, legend.y0, legend.x1, legend.y1}, 0.02f, c.pal.dim, TextAlign::kLeft,
           1, 0.014f);
  }
  char t[kMaxMessageBytes], now[16], total[16];
  c.F(Msg::kPlaybackTime, {{"time", c.Number("%.1f", p.time_s, now, sizeof now)},
                           {"length", c.Number("%.1f", length, total, sizeof total)}}, t, sizeof t);
  c.Text(t, c.Side({0.43f, 0.89f, 0.59f, 0.97f}), 0.028f, c.pal.dim, TextAlign::kCentre);
}

}  // namespace

double GhostShare(const Bundle& bundle, const PlaybackState& playback, int k) {
  if (k < 0 || k >= playback.keypose_count) return 0;
  const int kp = playback.keyposes[static_cast<std::size_t>(k)];
  if (kp < 0 || kp >= static_cast<int>(bundle.keyposes.size())) return 0;
  const double dt =
      std::fabs(bundle.keyposes[static_cast<std::size_t>(kp)].time_s - playback.time_s);
  const double u = dt / kGhostWindowS;
  return u < 1.0 ? 0.55 * (1.0 - u * u) : 0.0;
}

raster::RasterResult DrawPlaybackScene(const raster::Canvas& canvas, const Bundle& bundle,
                                       const PlaybackState& p, bool trail) {
  if (p.motion < 0 || p.motion >= static_cast<int>(bundle.motions.size())) return {};
  const BundleMotion& m = bundle.motions[static_cast<std::size_t>(p.motion)];
  const float h = static_cast<float>(canvas.height), w = static_cast<float>(canvas.width);
  auto px = [&](const FracRect& f) {
    const int x0 = static_cast<int>(std::lround(f.x0 * w)),
              y0 = static_cast<int>(std::lround(f.y0 * h));
    return RectI{x0, y0, static_cast<int>(std::lround(f.x1 * w)) - x0,
                 static_cast<int>(std::lround(f.y1 * h)) - y0};
  };
  const int frame = FrameAt(m, p.time_s);
  Scene s{canvas,
          bundle,
          p,
          m,
          {},
          {p.azimuth, p.elevation},
          px(kPlaybackFigure),
          bundle.PlaybackFrame(m, frame)};
  const float line_width = 0.012f * h;
  const raster::StickFigureStyle style = FigureStyle(line_width);
  const raster::FloorStyle floor;
  // Room below the lowest pose for the near half of the shadow, so the fit does not breathe
  // and the shadow is not cut.
  raster::Bounds2 bounds = MotionBounds(bundle, m, p.azimuth, p.elevation);
  bounds.y0 -= floor.shadow_radius_m * std::max(std::fabs(std::sin(p.elevation)), 0.02);
  if (!raster::FitFigure(bounds, s.clip, style, &s.fit).ok()) return {};
  // The floor may reach down to the timeline.
  const RectI floor_clip =
      px({kPlaybackFigure.x0, kPlaybackFigure.y0, kPlaybackFigure.x1, kTimeline.y0});
  s.Note(
      raster::DrawFloor(canvas, s.now, FloorHeight(bundle, m), s.fit, s.camera, floor_clip, floor));
  DrawGhosts(s, line_width);
  if (trail) DrawTrails(s, frame, 0.008f * h);
  Posture2D shown;
  if (raster::ProjectOrbit(s.now, s.camera, &shown).ok())
    s.Note(raster::DrawStickFigure(canvas, shown, s.fit, s.clip, style));
  return s.first_error;
}

namespace {

void Playback(Ctx& c) {
  const PlaybackState& p = c.flow.playback();
  const BundleMotion* mp = MotionOf(c.flow, p.motion);
  if (!mp) return;
  const BundleMotion& m = *mp;
  c.Note(DrawPlaybackScene(c.canvas, *c.flow.bundle(), p, c.flow.config().trail));
  c.Text(m.title.c_str(), {0.02f, 0.004f, 0.62f, 0.05f}, 0.038f, c.pal.text);
  c.Text(m.subtitle.c_str(), {0.02f, 0.05f, 0.62f, 0.082f}, 0.024f, c.pal.dim);
  char id[kMaxMessageBytes];
  c.Text(MotionId(c, m, id, sizeof id), {0.64f, 0.05f, 0.98f, 0.082f}, 0.017f, c.pal.dim, TextAlign::kRight);
  c.Text(c.T(Msg::kPlaybackHint), {0.64f, 0.004f, 0.98f, 0.05f}, 0.022f, c.pal.dim,
         TextAlign::kRight, 2);  // 2 lines: the longer languages on a small canvas
  DrawTimeline(c, m);
}

// A figure lying on its back, one knee up, an arm behind the head (y up): the exhibit resting.
constexpr Posture2D kRestingFigure = {{
    {0.80, 0.00},   // Pelvis
    {0.50, 0.03},   // Spine
    {0.22, 0.06},   // Neck
    {0.00, 0.12},   // Head
    {0.05, 0.34},   // LElbow
    {-0.14, 0.20},  // LHand
    {0.40, 0.00},   // RElbow
    {0.62, 0.04},   // RHand
    {1.05, 0.30},   // LKnee
    {1.30, 0.00},   // LFoot
    {1.15, 0.02},   // RKnee
    {1.50, 0.00},   // RFoot
}};

// The next line of `text` from `*pos`, at most `width` characters, broken at a space when
// there is one; advances *pos past it. False at the end of the text.
bool NextLine(const std::string& text, std::size_t* pos, std::size_t width, char* out,
              std::size_t out_size) {
  while (*pos < text.size() && text[*pos] == ' ') ++*pos;
  if (*pos >= text.size()) return false;
  std::size_t n = std::min(width, text.size() - *pos);
  if (*pos + n < text.size()) {
    const std::size_t space = text.rfind(' ', *pos + n);
    if (space != std::string::npos && space > *pos) n = space - *pos;
  }
  n = std::min(n, out_size - 1);
  std::memcpy(out, text.data() + *pos, n);
  out[n] = '\0';
  *pos += n;
  return true;
}

// No bundle to search: a calm notice for visitors, and the error for staff at the bottom.
void OutOfOrder(Ctx& c) {
  const RectI figure = c.PxI({0.28f, 0.50f, 0.72f, 0.665f});
  const raster::StickFigureStyle style = FigureStyle(0.012f * c.h);
  raster::FigureFit fit;
  if (raster::FitFigure(raster::PostureBounds(kRestingFigure), figure, style, &fit).ok())
    c.Note(raster::DrawStickFigure(c.canvas, kRestingFigure, fit, figure, style));
  c.Note(raster::FillRect(c.canvas, c.Px({0.22f, 0.665f, 0.78f, 0.672f}), c.pal.dim));  // the floor
  c.Text("z", {0.40f, 0.505f, 0.44f, 0.555f}, 0.035f, c.pal.dim, TextAlign::kCentre);
  c.Text("z", {0.38f, 0.44f, 0.42f, 0.50f}, 0.045f, c.pal.dim, TextAlign::kCentre);
  c.Text(c.T(Msg::kOutOfOrderTitle), {0.03f, 0.11f, 0.97f, 0.21f}, 0.075f, c.pal.text,
         TextAlign::kCentre);
  c.Text(c.T(Msg::kOutOfOrderSorry), {0.03f, 0.23f, 0.97f, 0.29f},
         0.035f, c.pal.text, TextAlign::kCentre);
  c.Text(c.T(Msg::kOutOfOrderLater),
         {0.03f, 0.73f, 0.97f, 0.79f}, 0.035f, c.pal.accent, TextAlign::kCentre);
  // The staff line: the error, wrapped to three lines at most.
  const std::string& note = c.flow.message();
  std::size_t pos = 0;
  // The prefix is the visitor's language; the reason stays English (the report's words).
  char line[kMaxMessageBytes + 128];
  const std::size_t prefix = std::min(std::strlen(c.T(Msg::kForStaff)), kMaxMessageBytes);
  std::memcpy(line, c.T(Msg::kForStaff), prefix);
  line[prefix] = ' ';
  for (int i = 0; i < 3; ++i) {
    const std::size_t used = i == 0 ? prefix + 1 : 0;
    if (!NextLine(note, &pos, used < 80 ? 110 - used : 30, line + used, sizeof line - used)) break;
    const float y = 0.87f + 0.035f * static_cast<float>(i);
    c.Text(line, {0.02f, y - 0.0175f, 0.98f, y + 0.0175f}, 0.022f, c.pal.dim);
  }
}

// How far the current screen has faded in, in [0, 1] (smoothstep of its age; the flow's time,
// so replays and screenshots are deterministic).
float FadeIn(const Flow& flow) {
  const double t = std::clamp(flow.screen_age_s() / kScreenFadeInS, 0.0, 1.0);
  return static_cast<float>(t * t * (3 - 2 * t));
}

// The screen drawn so far, pixels and text, shown at `share` of its strength over the
// background.
void Fade(Ctx& c, float share) {
  if (share >= 1.0f) return;
  const raster::Rgba veil{c.pal.background.r, c.pal.background.g, c.pal.background.b,
                          static_cast<std::uint8_t>(std::lround(255.0f * (1.0f - share)))};
  c.Note(raster::Veil(c.canvas, veil));
  c.text->ScaleAlpha(share);
}

void Common(Ctx& c) {
  if (c.flow.hovering() && !c.flow.drawing_stroke()) {
    const Point2 h = c.flow.hover_point();
    c.Note(raster::DrawRing(c.canvas, {static_cast<float>(h.x), static_cast<float>(h.y)},
                            0.012f * c.h, 0.003f * c.h, c.pal.accent));
  }
  if (!c.flow.device_connected()) {
    c.Note(raster::FillRect(c.canvas, c.Px({0.25f, 0.40f, 0.75f, 0.56f}), c.pal.warning));
    c.Text(c.T(Msg::kTabletDisconnected), {0.26f, 0.41f, 0.74f, 0.485f}, 0.045f, c.pal.text,
           TextAlign::kCentre);
    c.Text(c.T(Msg::kAskStaff), {0.26f, 0.49f, 0.74f, 0.545f}, 0.028f, c.pal.text,
           TextAlign::kCentre);
  }
}

}  // namespace

raster::RasterResult RenderScreen(const Flow& flow, const raster::Canvas& canvas, TextList* text,
                                  TextMeasure* measure, const ScreenLook* look) {
  text->Clear();
  const RasterResult v = raster::ValidateCanvas(canvas);
  if (!v.ok()) return v;
  static const Catalogue kEnglish;
  const std::span<const Catalogue> languages =
      look ? look->languages : std::span<const Catalogue>{};
  const std::size_t language = static_cast<std::size_t>(flow.language());
  Ctx c{flow,
        canvas,
        text,
        measure,
        static_cast<float>(canvas.width),
        static_cast<float>(canvas.height),
        look && look->high_contrast ? kHighContrast : kStandard,
        language < languages.size() ? languages[language] : kEnglish,
        languages,
        look && look->large_text,
        flow.buttons()};
  c.Note(raster::Clear(canvas, c.pal.background));
  switch (flow.screen()) {
    case Screen::kAttract:
      Attract(c);
      break;
    case Screen::kDrawing:
      Drawing(c);
      break;
    case Screen::kCandidates:
      Candidates(c);
      break;
    case Screen::kStrip:
      Strip(c);
      break;
    case Screen::kResults:
      Results(c);
      break;
    case Screen::kPlayback:
      Playback(c);
      break;
    case Screen::kOutOfOrder:
      OutOfOrder(c);
      return c.first_error;  // no buttons, and no tablet notice over it
  }
  DrawButtons(c);
  Fade(c, FadeIn(flow));
  Common(c);
  return c.first_error;
}

}  // namespace sketchmo::kiosk
