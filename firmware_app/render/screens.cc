// SPDX-License-Identifier: MIT
#include "firmware_app/render/screens.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "core/projection/projection.h"
#include "core/raster/stick_figure.h"

namespace sketchmo::kiosk {
namespace {

using raster::Canvas;
using raster::RasterResult;
using raster::RectF;
using raster::RectI;
using raster::Rgba;
using raster::Vec2;

constexpr Rgba kBackground{22, 26, 34, 255};
constexpr Rgba kPanel{36, 42, 54, 255};
constexpr Rgba kButtonFill{58, 68, 88, 255};
constexpr Rgba kButtonPressed{96, 120, 160, 255};
constexpr Rgba kText{236, 238, 242, 255};
constexpr Rgba kDim{150, 158, 172, 255};
constexpr Rgba kInk{250, 250, 250, 255};
constexpr Rgba kOverlay{120, 230, 140, 200};
constexpr Rgba kWarning{150, 60, 40, 235};
constexpr Rgba kAccent{255, 200, 60, 255};

struct Ctx {
  const Flow& flow;
  const Canvas& canvas;
  TextList* text;
  float w, h;
  RasterResult first_error{};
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
  void Text(const char* s, float fx, float fy, float size_frac, Rgba c,
            TextAlign a = TextAlign::kLeft) {
    text->Add(s, fx * w, fy * h, size_frac * h, c, a);
  }
};

raster::StickFigureStyle FigureStyle(float line_width) {
  raster::StickFigureStyle style;
  style.line_width = line_width;
  return style;
}

void DrawButton(Ctx& c, const FracRect& r, const char* label, bool pressed) {
  c.Panel(r, pressed ? kButtonPressed : kButtonFill);
  c.Text(label, (r.x0 + r.x1) / 2, (r.y0 + r.y1) / 2, 0.03f, kText, TextAlign::kCentre);
}

void DrawButtons(Ctx& c) {
  for (const ButtonPlace& b : kButtons) {
    if (b.screen != c.flow.screen()) continue;
    const char* label = ButtonLabel(b.button);
    char buf[64];
    const PlaybackState& p = c.flow.playback();
    if (b.button == Button::kPlayPause) label = p.playing ? "Pause" : "Play";
    if (b.button == Button::kSpeed) {
      std::snprintf(buf, sizeof buf, "Speed %gx", p.speed);
      label = buf;
    }
    if (b.button == Button::kLoop) label = p.loop ? "Loop: on" : "Loop: off";
    DrawButton(c, b.rect, label, c.flow.pressed_button() == b.button);
  }
}

// A 3D pose seen by an orbit camera, fitted into `target` (bounds `fit_to` when given).
void DrawPose(Ctx& c, const Pose3D& pose, double azimuth, double elevation, const RectI& target,
              const raster::Bounds2* fit_to, float line_width) {
  Posture2D p;
  if (!raster::ProjectOrbit(pose, {azimuth, elevation}, &p).ok()) return;
  const raster::StickFigureStyle style = FigureStyle(line_width);
  raster::FigureFit fit;
  const raster::Bounds2 b = fit_to ? *fit_to : raster::PostureBounds(p);
  if (!raster::FitFigure(b, target, style, &fit).ok()) return;
  c.Note(raster::DrawStickFigure(c.canvas, p, fit, target, style));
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

void DrawMotionFigure(Ctx& c, int motion, double t, double az, double el, const RectI& target,
                      float line_width) {
  const Bundle* bundle = c.flow.bundle();
  if (!bundle || motion < 0 || motion >= static_cast<int>(bundle->motions.size())) return;
  const BundleMotion& m = bundle->motions[static_cast<std::size_t>(motion)];
  const raster::Bounds2 b = MotionBounds(*bundle, m, az, el);
  DrawPose(c, bundle->PlaybackFrame(m, FrameAt(m, t)), az, el, target, &b, line_width);
}

void DrawMessage(Ctx& c) {
  if (c.flow.message().empty()) return;
  const FracRect r{0.15f, 0.74f, 0.85f, 0.85f};
  c.Note(raster::FillRect(c.canvas, c.Px(r), kWarning));
  c.Text(c.flow.message().c_str(), 0.5f, 0.795f, 0.028f, kText, TextAlign::kCentre);
}

void Attract(Ctx& c) {
  const RectI figure = c.PxI({0.25f, 0.12f, 0.75f, 0.78f});
  DrawMotionFigure(c, c.flow.attract_motion(), c.flow.attract_time_s(),
                   0.4 + 0.1 * c.flow.attract_time_s(), 0.15, figure, 0.012f * c.h);
  c.Text("Draw a stick figure, find a motion", 0.5f, 0.06f, 0.055f, kText, TextAlign::kCentre);
  c.Text("Touch the tablet with the pen to start drawing", 0.5f, 0.86f, 0.035f, kAccent,
         TextAlign::kCentre);
  const Bundle* b = c.flow.bundle();
  if (b && c.flow.attract_motion() < static_cast<int>(b->motions.size())) {
    const BundleMotion& m = b->motions[static_cast<std::size_t>(c.flow.attract_motion())];
    c.Text((m.name + "  " + m.description).c_str(), 0.5f, 0.92f, 0.025f, kDim, TextAlign::kCentre);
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
    c.Note(raster::DrawPolyline(c.canvas, {pts.data(), static_cast<std::size_t>(s.count)}, kInk));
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
      c.Note(raster::DrawLine(c.canvas, v(b.from), v(b.to), 0.004f * c.h, kOverlay));
  for (int k = 0; k < kJointCount; ++k)
    if (has(k)) c.Note(raster::FillDisc(c.canvas, v(k), r, kOverlay));
}

// What is drawn so far, as five marks: the body, two arms, two legs.
void DrawPartsDrawn(Ctx& c) {
  const SketchProgress& p = c.flow.progress();
  const bool filled[5] = {p.has_body, p.arms >= 1, p.arms >= 2, p.legs >= 1, p.legs >= 2};
  for (int i = 0; i < 5; ++i) {
    const Vec2 at{(0.80f + 0.035f * static_cast<float>(i)) * c.w, 0.05f * c.h};
    if (filled[i])
      c.Note(raster::FillDisc(c.canvas, at, 0.012f * c.h, kAccent));
    else
      c.Note(raster::DrawRing(c.canvas, at, 0.012f * c.h, 0.003f * c.h, kDim));
  }
}

// Provisional candidates while drawing, small, in the bottom bar between Clear and Search:
// a preview of what Search would bring, not something to tap.
void DrawProvisional(Ctx& c) {
  const Bundle* b = c.flow.bundle();
  const auto prov = c.flow.provisional();
  if (!b || prov.empty()) return;
  c.Text("Looks like:", 0.345f, 0.935f, 0.022f, kDim);
  for (int i = 0; i < static_cast<int>(prov.size()); ++i) {
    const Candidate& k = prov[static_cast<std::size_t>(i)];
    if (k.keypose < 0 || k.keypose >= static_cast<int>(b->keyposes.size())) continue;
    const float x0 = 0.43f + 0.095f * static_cast<float>(i);
    const FracRect t{x0, 0.875f, x0 + 0.085f, 0.99f};
    c.Panel(t, kPanel);
    DrawPose(c, b->KeyposePose(k.keypose), ViewAzimuth(k.view), 0.0, c.PxI(t), nullptr,
             0.004f * c.h);
  }
}

void Drawing(Ctx& c) {
  c.Panel({0, 0, 1, kDrawArea.y0}, kPanel);
  c.Text(c.flow.stroke_count() == 0
             ? "Draw a stick figure: a body from the head to the hips, two arms, two legs"
             : c.flow.prompt(),
         0.02f, 0.05f, 0.035f, kText);
  if (c.flow.progress().complete)
    c.Text("Press Search when it is ready", 0.78f, 0.05f, 0.028f, kAccent, TextAlign::kRight);
  DrawPartsDrawn(c);
  DrawStrokes(c, c.h / 1080.0f);
  DrawOverlay(c);
  DrawProvisional(c);
  if (c.flow.sequence_size() > 0) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "Posture %d of your sequence", c.flow.sequence_size() + 1);
    c.Text(buf, 0.5f, 0.93f, 0.028f, kDim, TextAlign::kCentre);
  }
  DrawMessage(c);
}

void Candidates(Ctx& c) {
  c.Text("Is it one of these? Tap the closest, or keep drawing", 0.5f, 0.07f, 0.04f, kText,
         TextAlign::kCentre);
  const Bundle* b = c.flow.bundle();
  const auto cands = c.flow.candidates();
  for (int i = 0; i < static_cast<int>(cands.size()); ++i) {
    const FracRect t = TileRect(i);
    c.Panel(t, kPanel);
    const Candidate& k = cands[static_cast<std::size_t>(i)];
    if (b && k.keypose >= 0 && k.keypose < static_cast<int>(b->keyposes.size())) {
      DrawPose(c, b->KeyposePose(k.keypose), ViewAzimuth(k.view), 0.0,
               c.PxI({t.x0, t.y0, t.x1, t.y1 - 0.08f}), nullptr, 0.01f * c.h);
      const BundleMotion& m = b->motions[static_cast<std::size_t>(k.motion)];
      c.Text(m.name.c_str(), (t.x0 + t.x1) / 2, t.y1 - 0.055f, 0.028f, kText, TextAlign::kCentre);
      c.Text(m.description.c_str(), (t.x0 + t.x1) / 2, t.y1 - 0.022f, 0.02f, kDim,
             TextAlign::kCentre);
    }
  }
  // The sketch as recognised, small, top-left.
  raster::StickFigureStyle style = FigureStyle(0.004f * c.h);
  style.colour_sides = false;
  style.body = kOverlay;
  c.Note(raster::DrawStickFigure(c.canvas, c.flow.sketch_posture(),
                                 c.PxI({0.0f, 0.0f, 0.08f, 0.14f}), style));
}

void Strip(Ctx& c) {
  c.Text("Your key postures, in order", 0.5f, 0.08f, 0.045f, kText, TextAlign::kCentre);
  c.Text("Add another posture, remove one, or find the motions", 0.5f, 0.14f, 0.028f, kDim,
         TextAlign::kCentre);
  const Bundle* b = c.flow.bundle();
  for (int i = 0; i < std::min(c.flow.sequence_size(), kStripSlots); ++i) {
    const FracRect s = StripSlotRect(i);
    c.Panel(s, kPanel);
    const SequenceEntry& e = c.flow.sequence(i);
    raster::StickFigureStyle style = FigureStyle(0.006f * c.h);
    c.Note(raster::DrawStickFigure(c.canvas, e.posture, c.PxI({s.x0, s.y0, s.x1, s.y1 - 0.05f}),
                                   style));
    char label[64];
    if (e.has_pick && b) {
      std::snprintf(label, sizeof label, "%d: %s", i + 1,
                    b->motions[static_cast<std::size_t>(e.pick.motion)].name.c_str());
    } else {
      std::snprintf(label, sizeof label, "%d: as drawn", i + 1);
    }
    c.Text(label, (s.x0 + s.x1) / 2, s.y1 - 0.025f, 0.022f, kText, TextAlign::kCentre);
    DrawButton(c, StripRemoveRect(i), "Remove", false);
  }
  DrawMessage(c);
}

void Results(Ctx& c) {
  c.Text("Motions with your postures: tap one to play it", 0.5f, 0.07f, 0.04f, kText,
         TextAlign::kCentre);
  const Bundle* b = c.flow.bundle();
  const auto res = c.flow.results();
  for (int i = 0; i < static_cast<int>(res.size()); ++i) {
    const FracRect t = TileRect(i);
    c.Panel(t, kPanel);
    const SequenceMatch& m = res[static_cast<std::size_t>(i)];
    if (!b) continue;
    const int view = m.view[0] >= 1 ? m.view[0] : 1;
    DrawMotionFigure(c, m.motion, c.flow.screen_age_s(), ViewAzimuth(view), 0.1,
                     c.PxI({t.x0, t.y0, t.x1, t.y1 - 0.08f}), 0.008f * c.h);
    const BundleMotion& bm = b->motions[static_cast<std::size_t>(m.motion)];
    char label[96];
    // A motion that holds only some of the postures says so (issue 12: partial matches).
    if (m.matched < c.flow.sequence_size())
      std::snprintf(label, sizeof label, "%d. %s (%d of %d postures)", i + 1, bm.name.c_str(),
                    m.matched, c.flow.sequence_size());
    else
      std::snprintf(label, sizeof label, "%d. %s", i + 1, bm.name.c_str());
    c.Text(label, (t.x0 + t.x1) / 2, t.y1 - 0.055f, 0.028f, kText, TextAlign::kCentre);
    c.Text(bm.description.c_str(), (t.x0 + t.x1) / 2, t.y1 - 0.022f, 0.02f, kDim,
           TextAlign::kCentre);
  }
}

void Playback(Ctx& c) {
  const Bundle* b = c.flow.bundle();
  const PlaybackState& p = c.flow.playback();
  if (!b || p.motion < 0) return;
  const BundleMotion& m = b->motions[static_cast<std::size_t>(p.motion)];
  DrawMotionFigure(c, p.motion, p.time_s, p.azimuth, p.elevation, c.PxI(kPlaybackFigure),
                   0.012f * c.h);
  c.Text((m.name + "  " + m.description).c_str(), 0.02f, 0.04f, 0.035f, kText);
  c.Text("Drag the figure to turn it, drag the timeline to scrub", 0.98f, 0.04f, 0.022f, kDim,
         TextAlign::kRight);
  // Timeline: track, played part, key posture marks, head.
  const RectF tl = c.Px(kTimeline);
  const double length = m.playback_frames > 1 ? (m.playback_frames - 1) / m.playback_fps : 0;
  const float f = length > 0 ? static_cast<float>(p.time_s / length) : 0;
  const float mid = tl.y + tl.h / 2;
  c.Note(raster::FillRect(c.canvas, {tl.x, mid - tl.h * 0.15f, tl.w, tl.h * 0.3f}, kPanel));
  c.Note(raster::FillRect(c.canvas, {tl.x, mid - tl.h * 0.15f, tl.w * f, tl.h * 0.3f}, kDim));
  for (int k = 0; k < p.keypose_count; ++k) {
    const int kp = p.keyposes[static_cast<std::size_t>(k)];
    if (kp < 0 || kp >= static_cast<int>(b->keyposes.size()) || length <= 0) continue;
    const float x =
        tl.x + tl.w * static_cast<float>(b->keyposes[static_cast<std::size_t>(kp)].time_s / length);
    c.Note(raster::FillRect(c.canvas, {x - 0.003f * c.w, tl.y, 0.006f * c.w, tl.h}, kAccent));
  }
  c.Note(raster::FillDisc(c.canvas, {tl.x + tl.w * f, mid}, tl.h * 0.35f, kText));
  char t[48];
  std::snprintf(t, sizeof t, "%.1f / %.1f s", p.time_s, length);
  c.Text(t, 0.5f, 0.93f, 0.028f, kDim, TextAlign::kCentre);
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
  c.Note(raster::FillRect(c.canvas, c.Px({0.22f, 0.665f, 0.78f, 0.672f}), kDim));  // the floor
  c.Text("z", 0.42f, 0.53f, 0.035f, kDim, TextAlign::kCentre);
  c.Text("z", 0.40f, 0.47f, 0.045f, kDim, TextAlign::kCentre);
  c.Text("This exhibit is resting", 0.5f, 0.16f, 0.075f, kText, TextAlign::kCentre);
  c.Text("We are sorry: it cannot search for motions just now.", 0.5f, 0.26f, 0.035f, kText,
         TextAlign::kCentre);
  c.Text("Please come back a little later, or tell a member of staff.", 0.5f, 0.76f, 0.035f,
         kAccent, TextAlign::kCentre);
  // The staff line: the error, wrapped to three lines at most.
  const std::string& note = c.flow.message();
  std::size_t pos = 0;
  char line[128];
  static constexpr char kPrefix[] = "For staff: ";
  std::memcpy(line, kPrefix, sizeof kPrefix);
  for (int i = 0; i < 3; ++i) {
    const std::size_t used = i == 0 ? sizeof kPrefix - 1 : 0;
    if (!NextLine(note, &pos, 110 - used, line + used, sizeof line - used)) break;
    c.Text(line, 0.02f, 0.87f + 0.035f * static_cast<float>(i), 0.022f, kDim);
  }
}

void Common(Ctx& c) {
  if (c.flow.hovering() && !c.flow.drawing_stroke()) {
    const Point2 h = c.flow.hover_point();
    c.Note(raster::DrawRing(c.canvas, {static_cast<float>(h.x), static_cast<float>(h.y)},
                            0.012f * c.h, 0.003f * c.h, kAccent));
  }
  if (!c.flow.device_connected()) {
    c.Note(raster::FillRect(c.canvas, c.Px({0.25f, 0.40f, 0.75f, 0.56f}), kWarning));
    c.Text("Tablet disconnected", 0.5f, 0.45f, 0.045f, kText, TextAlign::kCentre);
    c.Text("Please ask a member of staff", 0.5f, 0.51f, 0.028f, kText, TextAlign::kCentre);
  }
}

}  // namespace

void TextList::Add(const char* text, float x, float y, float size_px, raster::Rgba colour,
                   TextAlign align) {
  if (count_ >= kCapacity || text == nullptr || text[0] == '\0') return;
  TextItem& t = items_[static_cast<std::size_t>(count_++)];
  std::strncpy(t.text.data(), text, t.text.size() - 1);
  t.text.back() = '\0';
  t.x = x;
  t.y = y;
  t.size_px = size_px;
  t.colour = colour;
  t.align = align;
}

raster::RasterResult RenderScreen(const Flow& flow, const raster::Canvas& canvas, TextList* text) {
  text->Clear();
  const RasterResult v = raster::ValidateCanvas(canvas);
  if (!v.ok()) return v;
  Ctx c{flow, canvas, text, static_cast<float>(canvas.width), static_cast<float>(canvas.height)};
  c.Note(raster::Clear(canvas, kBackground));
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
  Common(c);
  return c.first_error;
}

}  // namespace sketchmo::kiosk
