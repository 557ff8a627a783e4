// SPDX-License-Identifier: MIT
// The attract loop's lessons: each is a drawing the sketch reader accepts, in the habit it
// names, timed stroke by stroke; and the attract screen draws it growing, with the hand at the
// pen.
#include "firmware_app/flow/lessons.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/sketch/sketch.h"
#include "firmware_app/app/frame.h"
#include "firmware_app/app/headless.h"
#include "firmware_app/app/image.h"
#include "firmware_app/app/kiosk_core.h"
#include "firmware_app/sdl/ttf_text.h"
#include "tests/support/result_assert.h"

namespace sketchmo::kiosk {
namespace {

// The lesson as a visitor's pen would give it: pixels at 3 px a box unit, a point every 2 px.
SketchStatus Read(const Lesson& lesson, LabelledSketch* out) {
  static std::array<std::array<Point2, kLessonPointsMax>, kLessonMaxStrokes> pts;
  std::array<StrokeView, kLessonMaxStrokes> views;
  for (int i = 0; i < lesson.stroke_count; ++i) {
    auto& p = pts[static_cast<std::size_t>(i)];
    const int n = LessonStrokePoints(lesson.strokes[static_cast<std::size_t>(i)], 1.0, 0.7, p);
    for (int k = 0; k < n; ++k)
      p[static_cast<std::size_t>(k)] = {300 + 3 * p[k].x, 100 + 3 * p[k].y};
    views[static_cast<std::size_t>(i)] = {p.data(), n};
  }
  return LabelSketch({views.data(), static_cast<std::size_t>(lesson.stroke_count)}, SketchParams{},
                     out);
}

const Lesson& Named(const std::string& habit) {
  for (const Lesson& l : Lessons())
    if (habit == l.habit) return l;
  ADD_FAILURE() << "no lesson " << habit;
  return Lessons()[0];
}

TEST(Lessons, EveryOneIsAcceptedByTheSketchReader) {
  ASSERT_GE(Lessons().size(), 5u);
  for (const Lesson& l : Lessons()) {
    LabelledSketch s;
    const SketchStatus status = Read(l, &s);
    EXPECT_EQ(status, SketchStatus::kOk) << l.habit << ": " << SketchStatusMessage(status);
    EXPECT_GE(l.stroke_count, kMinSketchStrokes);
    EXPECT_LE(l.stroke_count, kMaxSketchStrokes);
  }
}

TEST(Lessons, EachShowsTheHabitItNames) {
  LabelledSketch s;
  ASSERT_EQ(Read(Named("paper"), &s), SketchStatus::kOk);
  EXPECT_EQ(s.body_stroke, 0);
  EXPECT_TRUE(s.head_first);
  EXPECT_EQ(s.arms_stroke, -1);
  ASSERT_EQ(Read(Named("head-loop"), &s), SketchStatus::kOk);
  EXPECT_EQ(s.head_shape, HeadShape::kLoop);
  EXPECT_EQ(s.head_stroke, 0);
  ASSERT_EQ(Read(Named("arms-one-stroke"), &s), SketchStatus::kOk);
  EXPECT_EQ(s.arms_stroke, 1);
  EXPECT_EQ(s.legs_stroke, -1);
  ASSERT_EQ(Read(Named("legs-one-stroke"), &s), SketchStatus::kOk);
  EXPECT_EQ(s.legs_stroke, 3);
  EXPECT_EQ(s.arms_stroke, -1);
  ASSERT_EQ(Read(Named("three-strokes"), &s), SketchStatus::kOk);
  EXPECT_EQ(s.arms_stroke, 1);
  EXPECT_EQ(s.legs_stroke, 2);
  ASSERT_EQ(Read(Named("body-anywhere"), &s), SketchStatus::kOk);
  EXPECT_EQ(s.body_stroke, 4) << "the body comes last";
  EXPECT_FALSE(s.head_first) << "drawn from the hips up";
}

TEST(Lessons, StrokeByStrokeTiming) {
  const Lesson& l = Named("paper");
  // The body: 110 units, then 0.35 s to travel to the first arm.
  const double body = 110 / kLessonPenSpeed;
  LessonMoment m = LessonAt(l, 0);
  EXPECT_EQ(m.done, 0);
  EXPECT_TRUE(m.pen_down);
  EXPECT_DOUBLE_EQ(m.pen.y, 40);
  m = LessonAt(l, body / 2);
  EXPECT_EQ(m.done, 0);
  EXPECT_NEAR(m.fraction, 0.5, 1e-9);
  EXPECT_NEAR(m.pen.y, 95, 1e-9);
  m = LessonAt(l, body + kLessonPauseS / 2);
  EXPECT_EQ(m.done, 1);
  EXPECT_FALSE(m.pen_down) << "travelling between strokes";
  EXPECT_NEAR(m.pen.y, (150 + 72) / 2.0, 1e-9);  // half way from the hips to the shoulder
  m = LessonAt(l, LessonDuration(l) - 0.1);
  EXPECT_EQ(m.done, l.stroke_count) << "every stroke drawn during the hold";
  EXPECT_FALSE(m.pen_down);
  EXPECT_GT(LessonDuration(l), kLessonHoldS + 5 * kLessonPauseS);
  EXPECT_LT(LessonDuration(l), 12.0);
  // Points: a partial stroke ends where the pen is.
  std::array<Point2, kLessonPointsMax> pts;
  const int n = LessonStrokePoints(l.strokes[0], 0.5, 4, pts);
  EXPECT_EQ(n, 1 + 14);  // 55 units in steps of at most 4
  EXPECT_NEAR(pts[static_cast<std::size_t>(n - 1)].y, 95, 1e-9);
}

int CountInk(const FrameBuffer& f, int w, int h) {
  int n = 0;
  for (int i = 0; i < w * h; ++i) {
    const std::uint8_t* p = f.canvas().pixels + 4 * i;
    n += p[0] > 240 && p[1] > 240 && p[2] > 240;
  }
  return n;
}

// The idle_timeout session (it ends back in attract, on a motion), played on until the first
// lesson starts; `t` is then the flow's time.
struct InLesson {
  KioskOptions o;
  KioskCore core;
  std::int64_t t = 0;
  bool Start(int width, int height) {
    o.width = width, o.height = height;
    o.headless = o.quiet = true;
    o.bundle = KIOSK_TEST_BUNDLE;
    o.replay = std::string(SKETCHMO_SOURCE_DIR) + "/tests/data/sessions/idle_timeout.evemu";
    const Status loaded = core.Load(o);
    const Result<ReplayOutcome> replay =
        loaded.ok() ? ReplaySession(o, &core) : Result<ReplayOutcome>::Fail(loaded.error);
    if (!replay.ok()) {
      ADD_FAILURE() << replay.error;
      return false;
    }
    EXPECT_EQ(core.flow->screen(), Screen::kAttract);
    EXPECT_FALSE(core.flow->attract_teaching()) << "a motion first";
    t = replay.value->end_us;
    for (int i = 0; i < 2000 && !core.flow->attract_teaching(); ++i) core.flow->Tick(t += 10'000);
    return core.flow->attract_teaching();
  }
};

TEST(AttractLesson, TheFigureGrowsStrokeByStrokeUnderTheHand) {
  InLesson run;
  ASSERT_TRUE(run.Start(960, 540)) << "a lesson follows the motion";
  const KioskOptions& o = run.o;
  Flow& flow = *run.core.flow;
  const std::int64_t t = run.t;
  const Lesson& lesson = Lessons()[static_cast<std::size_t>(flow.attract_lesson())];
  FrameBuffer frame(o.width, o.height);
  TextList text;
  std::vector<int> ink;
  const double start = flow.attract_time_s();
  for (double at : {0.5, 1.5, 3.0, LessonDuration(lesson) - 0.2}) {
    flow.Tick(t + static_cast<std::int64_t>((at - start) * 1e6));
    ASSERT_TRUE(flow.attract_teaching());
    ASSERT_TRUE(RenderScreen(flow, frame.canvas(), &text).ok());
    ink.push_back(CountInk(frame, o.width, o.height));
    // The pen's tip is where the lesson's pen is: not background there.
    const LessonMoment m = LessonAt(lesson, flow.attract_time_s());
    if (m.pen_down) {
      // The sheet's mapping: its inner area fitted by FitLesson; find the pen by its colour
      // instead: some skin-coloured pixels (the hand) exist.
      int skin = 0;
      for (int i = 0; i < o.width * o.height; ++i) {
        const std::uint8_t* p = frame.canvas().pixels + 4 * i;
        skin += p[0] == 232 && p[1] == 186 && p[2] == 150;
      }
      EXPECT_GT(skin, 200) << "the hand at " << at << " s";
    }
  }
  for (std::size_t i = 1; i < ink.size(); ++i)
    EXPECT_GT(ink[i], ink[i - 1]) << "more of the figure is drawn at each step";
  bool captioned = false;
  for (int i = 0; i < text.size(); ++i)
    captioned |= std::string(text[i].text.data()) == lesson.caption;
  EXPECT_TRUE(captioned);
}

// The first lesson 3 s in, at 1920 x 1080 with the real font: its caption fits its box. With
// SKETCHMO_SCREENS_DIR set, the frame is written there as attract_lesson.png (docs/screens/).
TEST(AttractLesson, FullFrameWithText) {
  InLesson run;
  ASSERT_TRUE(run.Start(1920, 1080));
  const KioskOptions& o = run.o;
  Flow& flow = *run.core.flow;
  flow.Tick(run.t + 3'000'000);
  TtfText font;
  ASSERT_TRUE(IsOk(font.Open(o.font)));
  FrameBuffer frame(o.width, o.height);
  TextList text;
  ASSERT_TRUE(RenderFrame(flow, &font, &text, &frame).ok());
  const Lesson& lesson = Lessons()[static_cast<std::size_t>(flow.attract_lesson())];
  int caption = -1;
  for (int i = 0; i < text.size(); ++i)
    if (std::string(text[i].text.data()) == lesson.caption) caption = i;
  ASSERT_GE(caption, 0) << "the caption is on one line, not cut";
  const TextItem& c = text[caption];
  EXPECT_TRUE(c.fitted);
  EXPECT_LE(font.Width(c.text.data(), static_cast<int>(c.size_px)), c.box.w);
  if (const char* dir = std::getenv("SKETCHMO_SCREENS_DIR")) {
    ASSERT_TRUE(IsOk(WritePng(frame.canvas(), std::string(dir) + "/attract_lesson.png")));
  }
}

}  // namespace
}  // namespace sketchmo::kiosk
