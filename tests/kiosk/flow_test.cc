// SPDX-License-Identifier: MIT
// The screen state machine without SDL or a bundle: a fake retriever, pointer input in canvas
// pixels, time passed in.
#include "firmware_app/flow/flow.h"

#include <gtest/gtest.h>

#include <bit>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdio>
#include <string_view>
#include <vector>

#include "firmware_app/pen/axis_map.h"
#include "firmware_app/pen/pen_input.h"
#include "firmware_app/flow/layout.h"
#include "firmware_app/flow/lessons.h"
#include "tests/support/result_assert.h"
#include "tools/session_gen/pen_script.h"

namespace sketchmo::kiosk {
namespace {

constexpr int kW = 1920, kH = 1080;

// Answers every sketch with `candidates` candidates of motions 0, 1, 2, ... and every sequence
// with `matches` motions; remembers what it was asked.
class FakeRetriever : public Retriever {
 public:
  int candidates = 4;
  int matches = 2;
  int prepared = 0;
  int last_sketches = 0, last_picks = 0;
  QueryStatus Prepare(const Posture2D&, SketchQuery*) override {
    ++prepared;
    return QueryStatus::kOk;
  }
  int Candidates(const SketchQuery&, std::span<Candidate> out) override {
    const int n = std::min<int>(candidates, static_cast<int>(out.size()));
    for (int i = 0; i < n; ++i) {
      out[static_cast<std::size_t>(i)] = Candidate{static_cast<std::uint32_t>(i * 8), i, i, 1,
                                                   0.1f * static_cast<float>(i + 1),  0};
    }
    return n;
  }
  int Sequence(std::span<const SketchQuery> s, std::span<const Pick> picks,
               std::span<SequenceMatch> out, QueryStatus* status) override {
    *status = QueryStatus::kOk;
    last_sketches = static_cast<int>(s.size());
    last_picks = static_cast<int>(picks.size());
    const int n = std::min<int>(picks.empty() ? matches : 1, static_cast<int>(out.size()));
    for (int i = 0; i < n; ++i) {
      SequenceMatch m{};
      m.motion = picks.empty() ? i : 1;
      m.matched = static_cast<int>(s.size());
      m.keypose.fill(-1);
      m.view.fill(0);
      m.keypose[0] = 0;
      m.view[0] = 3;
      out[static_cast<std::size_t>(i)] = m;
    }
    return n;
  }
};

// Two motions of 31 frames at 30 fps (1 s each), a standing pose, one keypose each.
Bundle TinyBundle() {
  Bundle b;
  for (int m = 0; m < 2; ++m) {
    BundleMotion bm;
    bm.name.push_back(static_cast<char>('A' + m));
    bm.playback_fps = 30;
    bm.playback_frames = 31;
    bm.first_playback_frame = static_cast<std::size_t>(m * 31);
    bm.first_keypose = m;
    bm.keypose_count = 1;
    b.motions.push_back(bm);
    BundleKeypose k;
    k.motion = m;
    b.keyposes.push_back(k);
  }
  b.playback.assign(62 * 36, 0.0f);
  for (int f = 0; f < 62; ++f) {
    for (int j = 0; j < kJointCount; ++j)
      b.playback[static_cast<std::size_t>(f * 36 + j * 3 + 1)] = 0.1f * j;
  }
  return b;
}

// The five strokes of a figure facing the viewer, in canvas pixels.
std::vector<std::vector<Point2>> Figure() {
  return {{{960, 300}, {960, 450}, {960, 600}},    // body, head down
          {{960, 400}, {880, 470}, {820, 540}},    // arm
          {{960, 400}, {1040, 470}, {1100, 540}},  // arm
          {{960, 600}, {900, 720}, {880, 840}},    // leg
          {{960, 600}, {1020, 720}, {1040, 840}}};
}

class KioskFlow : public ::testing::Test {
 protected:
  void SetUp() override {
    bundle_ = TinyBundle();
    FlowConfig c;
    c.width = kW;
    c.height = kH;
    c.idle_timeout_us = 90'000'000;
    ASSERT_TRUE(IsOk(flow_.Init(c, &bundle_, &fake_)));
    flow_.Tick(0);
  }
  void Stroke(const std::vector<Point2>& pts) {
    t_ += 100'000;
    flow_.PointerDown({float(pts[0].x), float(pts[0].y), 0.5f, t_});
    for (std::size_t i = 1; i < pts.size(); ++i) {
      t_ += 10'000;
      flow_.PointerMove({float(pts[i].x), float(pts[i].y), 0.5f, t_});
    }
    t_ += 10'000;
    flow_.PointerUp({float(pts.back().x), float(pts.back().y), 0.5f, t_});
    flow_.Tick(t_);
  }
  // A tap as a person makes one: more than the tap grace time after whatever came before.
  void TapAt(float fx, float fy) {
    const float x = fx * kW, y = fy * kH;
    t_ += 700'000;
    flow_.Tick(t_);  // the frames in between
    flow_.PointerDown({x, y, 0.5f, t_});
    flow_.PointerUp({x, y, 0.5f, t_ + 20'000});
    t_ += 20'000;
    flow_.Tick(t_);
  }
  void Tap(Button b) {
    FracRect r;
    ASSERT_TRUE(FindButton(flow_.screen(), b, &r)) << ButtonLabel(b);
    TapAt((r.x0 + r.x1) / 2, (r.y0 + r.y1) / 2);
  }
  // The five strokes, then Search (nothing is searched before the visitor asks).
  void DrawFigure() {
    for (const auto& s : Figure()) Stroke(s);
    Tap(Button::kSearch);
  }
  Bundle bundle_;
  FakeRetriever fake_;
  Flow flow_;
  std::int64_t t_ = 0;
};

TEST_F(KioskFlow, StartsInAttractAndTheFirstContactStartsDrawing) {
  EXPECT_EQ(flow_.screen(), Screen::kAttract);
  Stroke(Figure()[0]);
  EXPECT_EQ(flow_.screen(), Screen::kDrawing);
  EXPECT_EQ(flow_.stroke_count(), 1);
  // After the body: Pelvis, Spine, Neck and Head are shown; the neck at kNeckFraction from
  // the pelvis. The prompt asks for the limbs.
  const std::uint16_t body = 1u << kPelvis | 1u << kSpine | 1u << kNeck | 1u << kHead;
  ASSERT_EQ(flow_.overlay_known(), body);
  EXPECT_TRUE(flow_.progress().has_body);
  EXPECT_EQ(std::string(flow_.prompt()), "Now draw the arms and the legs.");
  EXPECT_NEAR(flow_.overlay()[kHead].y, 300, 1e-9);
  EXPECT_NEAR(flow_.overlay()[kPelvis].y, 600, 1e-9);
  EXPECT_NEAR(flow_.overlay()[kNeck].y, 600 - kNeckFraction * 300, 1e-6);
}

// A flow offering `languages` languages (starting in `start`), left-handed or not.
class KioskFlowLanguages : public KioskFlow {
 protected:
  void Restart(int languages, int start, bool left_handed) {
    FlowConfig c;
    c.width = kW;
    c.height = kH;
    c.languages = languages;
    c.start_language = start;
    c.left_handed = left_handed;
    ASSERT_TRUE(IsOk(flow_.Init(c, &bundle_, &fake_)));
    flow_.Tick(0);
  }
  void TapLanguage(int k) {
    FracRect r;
    ASSERT_TRUE(FindButton(Screen::kAttract, static_cast<Button>(static_cast<int>(Button::kLanguage0) + k),
                           &r, flow_.buttons()));
    TapAt((r.x0 + r.x1) / 2, (r.y0 + r.y1) / 2);
  }
};

TEST_F(KioskFlowLanguages, ALanguageButtonSwitchesAndTheTimeoutReturnsToTheStartLanguage) {
  Restart(4, 1, false);
  EXPECT_EQ(flow_.language(), 1);
  TapLanguage(3);
  EXPECT_EQ(flow_.screen(), Screen::kAttract) << "a language tap does not start drawing";
  EXPECT_EQ(flow_.language(), 3);
  EXPECT_EQ(flow_.stroke_count(), 0);
  TapLanguage(0);
  EXPECT_EQ(flow_.language(), 0);
  // Any other contact still starts drawing, and the language stays the visitor's.
  Stroke(Figure()[0]);
  EXPECT_EQ(flow_.screen(), Screen::kDrawing);
  EXPECT_EQ(flow_.language(), 0);
  t_ += 91'000'000;
  flow_.Tick(t_);
  EXPECT_EQ(flow_.screen(), Screen::kAttract);
  EXPECT_EQ(flow_.language(), 1) << "the next visitor starts in the kiosk's language";
}

TEST_F(KioskFlowLanguages, WithOneLanguageThereAreNoLanguageButtons) {
  Restart(1, 0, false);
  FracRect r;
  EXPECT_FALSE(FindButton(Screen::kAttract, Button::kLanguage0, &r, flow_.buttons()));
  TapAt(0.91f, 0.27f);  // where the first language button would be
  EXPECT_EQ(flow_.screen(), Screen::kDrawing);
  // Only as many buttons as languages.
  Restart(2, 0, false);
  EXPECT_TRUE(FindButton(Screen::kAttract, Button::kLanguage1, &r, flow_.buttons()));
  EXPECT_FALSE(FindButton(Screen::kAttract, Button::kLanguage2, &r, flow_.buttons()));
}

TEST_F(KioskFlowLanguages, LeftHandedMirrorsEveryButton) {
  Restart(4, 0, true);
  for (const ButtonPlace& b : kButtons) {
    FracRect r;
    ASSERT_TRUE(FindButton(b.screen, b.button, &r, flow_.buttons()));
    EXPECT_FLOAT_EQ(r.x0, 1.0f - b.rect.x1);
    EXPECT_FLOAT_EQ(r.x1, 1.0f - b.rect.x0);
    EXPECT_EQ(r.y0, b.rect.y0);
  }
  // Undo is now where Search was, and Search at the left.
  for (const auto& s : Figure()) Stroke(s);
  ASSERT_EQ(flow_.stroke_count(), 5);
  TapAt(0.90f, 0.93f);
  EXPECT_EQ(flow_.screen(), Screen::kDrawing);
  EXPECT_EQ(flow_.stroke_count(), 4);
  Stroke(Figure()[4]);
  TapAt(0.10f, 0.93f);
  EXPECT_EQ(flow_.screen(), Screen::kCandidates);
}

TEST(KioskFlowConfig, LanguagesMustBeOneToFourAndTheStartAmongThem) {
  FlowConfig c;
  EXPECT_TRUE(c.Validate());
  c.languages = 0;
  EXPECT_FALSE(c.Validate());
  c.languages = 5;
  EXPECT_FALSE(c.Validate());
  c.languages = 2;
  c.start_language = 2;
  EXPECT_FALSE(c.Validate());
  c.start_language = 1;
  EXPECT_TRUE(c.Validate());
}

TEST_F(KioskFlow, LimbsShowTheirJointsBeforeTheFigureIsComplete) {
  const auto f = Figure();
  Stroke(f[0]);
  Stroke(f[3]);  // a leg, drawn from the hips, its foot to screen-left: the right leg
  std::vector<Point2> arm = f[1];
  std::reverse(arm.begin(), arm.end());  // an arm drawn from the hand, to screen-left
  Stroke(arm);
  const std::uint16_t known = flow_.overlay_known();
  EXPECT_TRUE(known >> kRKnee & 1u);
  EXPECT_TRUE(known >> kRHand & 1u);
  EXPECT_FALSE(known >> kLKnee & 1u);
  EXPECT_NEAR(flow_.overlay()[kRKnee].x, 900, 2.0);  // the knee: farthest from the chord (smoothed)
  EXPECT_NEAR(flow_.overlay()[kRFoot].y, 840, 2.0);
  EXPECT_NEAR(flow_.overlay()[kRHand].x, 820, 2.0);  // the hand, though drawn first
  EXPECT_EQ(flow_.progress().arms, 1);
  EXPECT_EQ(flow_.progress().legs, 1);
  EXPECT_FALSE(flow_.progress().complete);
  flow_.Undo(t_ += 1000);
  EXPECT_FALSE(flow_.overlay_known() >> kRHand & 1u);
  EXPECT_EQ(flow_.progress().arms, 0);
}

TEST_F(KioskFlow, AttractPlaysMotionsInTurn) {
  EXPECT_EQ(flow_.attract_motion(), 0);
  EXPECT_FALSE(flow_.attract_teaching());  // a motion first
  flow_.Tick(500'000);
  EXPECT_NEAR(flow_.attract_time_s(), 0.5, 1e-9);
  flow_.Tick(1'200'000);  // past motion A's 1 s
  EXPECT_EQ(flow_.attract_motion(), 1);
}

TEST(KioskFlowAttract, ShowsTheCuratedMotionsWhenThereAreSome) {
  Bundle b = TinyBundle();
  b.motions.push_back(b.motions[0]);
  b.motions.push_back(b.motions[1]);  // motions 0..3, of which 1 and 3 are curated
  b.motions[1].curated_title = b.motions[3].curated_title = true;
  b.motions[0].curated_title = b.motions[2].curated_title = false;
  FakeRetriever fake;
  Flow flow;
  FlowConfig c;
  ASSERT_TRUE(IsOk(flow.Init(c, &b, &fake)));
  std::int64_t t = 0;
  flow.Tick(t);
  std::vector<int> shown;
  for (int i = 0; i < 4000 && shown.size() < 3; ++i) {
    flow.Tick(t += 10'000);
    if (!flow.attract_teaching() && (shown.empty() || shown.back() != flow.attract_motion()))
      shown.push_back(flow.attract_motion());
  }
  EXPECT_EQ(shown, (std::vector<int>{1, 3, 1}));
}

TEST_F(KioskFlow, AttractAlternatesMotionsAndLessons) {
  std::int64_t t = 0;
  flow_.Tick(t);
  t += 1'100'000;  // past motion A's 1 s: the first lesson
  flow_.Tick(t);
  ASSERT_TRUE(flow_.attract_teaching());
  EXPECT_EQ(flow_.attract_lesson(), 0);
  EXPECT_EQ(flow_.attract_time_s(), 0.0);
  const double lesson = LessonDuration(Lessons()[0]);
  t += static_cast<std::int64_t>((lesson - 0.1) * 1e6);
  flow_.Tick(t);
  EXPECT_TRUE(flow_.attract_teaching()) << "still drawing";
  t += 200'000;
  flow_.Tick(t);
  EXPECT_FALSE(flow_.attract_teaching()) << "then the next motion";
  EXPECT_EQ(flow_.attract_motion(), 1);
  t += 1'100'000;
  flow_.Tick(t);
  ASSERT_TRUE(flow_.attract_teaching());
  EXPECT_EQ(flow_.attract_lesson(), 1) << "and the next lesson";
  // A visitor who leaves and times out comes back to a motion, not mid-lesson.
  flow_.PointerDown({500, 500, 1, t});
  flow_.PointerUp({500, 500, 1, t});
  EXPECT_EQ(flow_.screen(), Screen::kDrawing);
  t += 91'000'000;
  flow_.Tick(t);
  ASSERT_EQ(flow_.screen(), Screen::kAttract);
  EXPECT_FALSE(flow_.attract_teaching());
}

TEST_F(KioskFlow, ACompleteFigureWaitsForSearch) {
  for (const auto& s : Figure()) Stroke(s);
  // Complete, but nothing was searched: the visitor may still add a head or change a limb.
  EXPECT_EQ(flow_.screen(), Screen::kDrawing);
  EXPECT_TRUE(flow_.progress().complete);
  EXPECT_EQ(fake_.prepared, 0);
  Tap(Button::kSearch);
  EXPECT_EQ(flow_.screen(), Screen::kCandidates);
  EXPECT_EQ(fake_.prepared, 1);
  EXPECT_EQ(flow_.candidates().size(), 4u);
  EXPECT_EQ(flow_.overlay_known(), (1u << kJointCount) - 1);
  ASSERT_EQ(flow_.outcomes().size(), 1u);
  EXPECT_TRUE(flow_.outcomes()[0].answered);
  EXPECT_EQ(flow_.outcomes()[0].strokes, 5);
}

TEST_F(KioskFlow, FourStrokesAndSearchIsRefusedWithAReason) {
  const auto f = Figure();
  for (int i = 0; i < 4; ++i) Stroke(f[static_cast<std::size_t>(i)]);
  Tap(Button::kSearch);
  EXPECT_EQ(flow_.screen(), Screen::kDrawing);
  EXPECT_EQ(fake_.prepared, 0);
  ASSERT_EQ(flow_.outcomes().size(), 1u);
  EXPECT_FALSE(flow_.outcomes()[0].answered);
  // The reason names the missing part.
  EXPECT_EQ(flow_.message(), SketchStatusMessage(SketchStatus::kLegMissing)) << flow_.message();
  // The strokes stay so the visitor can go on.
  EXPECT_EQ(flow_.stroke_count(), 4);
  Stroke(f[4]);
  Tap(Button::kSearch);
  EXPECT_EQ(flow_.screen(), Screen::kCandidates);
}

TEST_F(KioskFlow, ALimbFarFromTheBodyIsRefused) {
  auto f = Figure();
  for (Point2& p : f[1]) p.x -= 500;  // an arm floating in the air
  for (const auto& s : f) Stroke(s);
  Tap(Button::kSearch);
  EXPECT_EQ(flow_.screen(), Screen::kDrawing);
  ASSERT_EQ(flow_.outcomes().size(), 1u);
  EXPECT_FALSE(flow_.outcomes()[0].answered);
  EXPECT_EQ(flow_.outcomes()[0].refusal, SketchStatusMessage(SketchStatus::kStrokeFarFromBody));
}

TEST_F(KioskFlow, UndoClearAndTapsOnTheCanvas) {
  const auto f = Figure();
  Stroke(f[0]);
  Stroke(f[1]);
  flow_.Undo(t_ += 1000);
  EXPECT_EQ(flow_.stroke_count(), 1);
  Tap(Button::kUndo);
  EXPECT_EQ(flow_.stroke_count(), 0);
  EXPECT_EQ(flow_.overlay_known(), 0);
  flow_.Undo(t_ += 1000);  // nothing left: no effect
  EXPECT_EQ(flow_.stroke_count(), 0);
  Stroke(f[0]);
  TapAt(0.5f, 0.5f);  // a tap in the drawing area draws nothing
  EXPECT_EQ(flow_.stroke_count(), 1);
  Tap(Button::kClear);
  EXPECT_EQ(flow_.stroke_count(), 0);
}

TEST_F(KioskFlow, AButtonFiresOnlyWhenTheContactEndsOnIt) {
  Stroke(Figure()[0]);
  FracRect r;
  ASSERT_TRUE(FindButton(Screen::kDrawing, Button::kClear, &r));
  flow_.PointerDown({(r.x0 + r.x1) / 2 * kW, (r.y0 + r.y1) / 2 * kH, 0.5f, t_ += 1000});
  EXPECT_EQ(flow_.pressed_button(), Button::kClear);
  flow_.PointerMove({0.5f * kW, 0.5f * kH, 0.5f, t_ += 1000});
  flow_.PointerUp({0.5f * kW, 0.5f * kH, 0.5f, t_ += 1000});
  EXPECT_EQ(flow_.stroke_count(), 1);  // slid off: not pressed, and not a stroke either
}

TEST_F(KioskFlow, KeepDrawingReturnsToTheStrokes) {
  DrawFigure();
  Tap(Button::kKeepDrawing);
  EXPECT_EQ(flow_.screen(), Screen::kDrawing);
  EXPECT_EQ(flow_.stroke_count(), 5);
  flow_.Undo(t_ += 1000);
  EXPECT_EQ(flow_.stroke_count(), 4);
}

TEST_F(KioskFlow, PickAddRemoveAndFindMotions) {
  DrawFigure();
  TapAt((TileRect(2).x0 + TileRect(2).x1) / 2, 0.5f);
  EXPECT_EQ(flow_.screen(), Screen::kStrip);
  ASSERT_EQ(flow_.sequence_size(), 1);
  EXPECT_TRUE(flow_.sequence(0).has_pick);
  EXPECT_EQ(flow_.sequence(0).pick.motion, 2);
  EXPECT_EQ(flow_.outcomes().back().picked, 2);
  Tap(Button::kAddPosture);
  EXPECT_EQ(flow_.screen(), Screen::kDrawing);
  EXPECT_EQ(flow_.stroke_count(), 0);
  DrawFigure();
  Tap(Button::kUseSketch);
  ASSERT_EQ(flow_.sequence_size(), 2);
  EXPECT_FALSE(flow_.sequence(1).has_pick);
  Tap(Button::kFindMotions);
  EXPECT_EQ(flow_.screen(), Screen::kResults);
  EXPECT_EQ(fake_.last_sketches, 2);
  // The picked motion first (pinned query), then the unpinned ranking without duplicates.
  ASSERT_EQ(flow_.results().size(), 2u);
  EXPECT_EQ(flow_.results()[0].motion, 1);
  EXPECT_EQ(flow_.results()[1].motion, 0);
  Tap(Button::kBackToStrip);
  const FracRect x = StripRemoveRect(0);
  TapAt((x.x0 + x.x1) / 2, (x.y0 + x.y1) / 2);
  ASSERT_EQ(flow_.sequence_size(), 1);
  EXPECT_FALSE(flow_.sequence(0).has_pick);
  TapAt((x.x0 + x.x1) / 2, (x.y0 + x.y1) / 2);
  EXPECT_EQ(flow_.sequence_size(), 0);
  EXPECT_EQ(flow_.screen(), Screen::kDrawing);  // an empty strip goes back to drawing
}

TEST_F(KioskFlow, PlaybackControls) {
  DrawFigure();
  Tap(Button::kUseSketch);
  Tap(Button::kFindMotions);
  TapAt((TileRect(0).x0 + TileRect(0).x1) / 2, 0.5f);
  ASSERT_EQ(flow_.screen(), Screen::kPlayback);
  const PlaybackState& p = flow_.playback();
  EXPECT_EQ(p.motion, 0);
  EXPECT_EQ(p.keypose_count, 1);
  EXPECT_NEAR(p.azimuth, 2 * 3.14159265358979 * 2 / 8, 1e-9);  // view 3
  const double t0 = p.time_s;
  flow_.Tick(t_ += 500'000);
  EXPECT_NEAR(p.time_s - t0, 0.5, 1e-6);
  Tap(Button::kSpeed);
  EXPECT_EQ(p.speed, 2.0);
  Tap(Button::kSpeed);
  EXPECT_EQ(p.speed, 0.5);
  Tap(Button::kSpeed);
  EXPECT_EQ(p.speed, 1.0);
  Tap(Button::kPlayPause);
  EXPECT_FALSE(p.playing);
  const double held = p.time_s;
  flow_.Tick(t_ += 300'000);
  EXPECT_EQ(p.time_s, held);
  // Scrub: the middle of the timeline is the middle of the motion.
  TapAt((kTimeline.x0 + kTimeline.x1) / 2, (kTimeline.y0 + kTimeline.y1) / 2);
  EXPECT_NEAR(p.time_s, 0.5, 1e-3);
  // Orbit: dragging right turns the camera.
  const double az = p.azimuth;
  flow_.PointerDown({900, 400, 0.5f, t_ += 1000});
  flow_.PointerMove({1000, 400, 0.5f, t_ += 1000});
  flow_.PointerUp({1000, 400, 0.5f, t_ += 1000});
  EXPECT_NEAR(p.azimuth, az - 1.0, 1e-6);
  // Without loop it stops at the end; with loop it wraps.
  Tap(Button::kLoop);
  EXPECT_FALSE(p.loop);
  Tap(Button::kPlayPause);
  flow_.Tick(t_ += 3'000'000);
  EXPECT_FALSE(p.playing);
  EXPECT_NEAR(p.time_s, 1.0, 1e-9);
  Tap(Button::kBackToResults);
  EXPECT_EQ(flow_.screen(), Screen::kResults);
}

TEST_F(KioskFlow, IdleTimeoutReturnsToAttractFromEveryScreen) {
  DrawFigure();
  ASSERT_EQ(flow_.screen(), Screen::kCandidates);
  flow_.Tick(t_ + 89'000'000);
  EXPECT_EQ(flow_.screen(), Screen::kCandidates);
  flow_.Tick(t_ + 90'000'000);
  EXPECT_EQ(flow_.screen(), Screen::kAttract);
  EXPECT_EQ(flow_.timeouts(), 1);
  EXPECT_EQ(flow_.stroke_count(), 0);
  EXPECT_EQ(flow_.sequence_size(), 0);
  // Hovering counts as someone being there.
  t_ += 90'000'000;
  Stroke(Figure()[0]);
  for (int i = 1; i <= 3; ++i) flow_.Hover(500, 500, t_ + i * 60'000'000LL);
  flow_.Tick(t_ + 3 * 60'000'000LL + 1000);
  EXPECT_EQ(flow_.screen(), Screen::kDrawing);
}

TEST_F(KioskFlow, DeviceLostDropsTheOpenStroke) {
  Stroke(Figure()[0]);
  flow_.PointerDown({960, 400, 0.5f, t_ += 1000});
  flow_.PointerMove({900, 450, 0.5f, t_ += 1000});
  EXPECT_TRUE(flow_.drawing_stroke());
  flow_.DeviceLost(t_ += 1000);
  EXPECT_FALSE(flow_.device_connected());
  EXPECT_FALSE(flow_.drawing_stroke());
  EXPECT_EQ(flow_.stroke_count(), 1);
  flow_.PointerUp({900, 450, 0.5f, t_ += 1000});  // a late lift changes nothing
  EXPECT_EQ(flow_.stroke_count(), 1);
  flow_.DeviceBack(t_ += 1000);
  EXPECT_TRUE(flow_.device_connected());
}

TEST_F(KioskFlow, StrokeLimitAndLongStrokes) {
  std::vector<Point2> line;
  for (int i = 0; i < 3000; ++i) line.push_back({100.0 + i * 0.5, 300});
  Stroke(line);
  EXPECT_EQ(flow_.stroke(0).count, kMaxFlowStrokePoints);
  EXPECT_EQ(flow_.stroke(0).points[kMaxFlowStrokePoints - 1].x, line.back().x);
  // Past kMaxFlowStrokes strokes the flow asks for an undo instead of drawing.
  Tap(Button::kClear);
  const auto f = Figure();
  std::vector<Point2> dash = {{100, 200}, {140, 200}};
  for (int i = 0; i < kMaxFlowStrokes + 3; ++i) Stroke(dash);
  EXPECT_EQ(flow_.stroke_count(), kMaxFlowStrokes);
  EXPECT_FALSE(flow_.message().empty());
}

// The surprise-tap case: a tap that comes right after a screen change was aimed at the screen
// before, and must not press what the new screen has in that place.
TEST_F(KioskFlow, TapsRightAfterAScreenChangeAreIgnored) {
  DrawFigure();
  ASSERT_EQ(flow_.screen(), Screen::kCandidates);
  // "Use my sketch" sits where Search was; a second tap 0.2 s after Search does nothing.
  FracRect r;
  ASSERT_TRUE(FindButton(Screen::kCandidates, Button::kUseSketch, &r));
  const float x = (r.x0 + r.x1) / 2 * kW, y = (r.y0 + r.y1) / 2 * kH;
  const std::int64_t changed = t_;
  flow_.PointerDown({x, y, 0.5f, changed + 200'000});
  flow_.PointerUp({x, y, 0.5f, changed + 220'000});
  EXPECT_EQ(flow_.screen(), Screen::kCandidates);
  EXPECT_EQ(flow_.sequence_size(), 0);
  EXPECT_EQ(flow_.ignored_taps(), 1);
  // Tiles too.
  flow_.PointerDown({(TileRect(1).x0 + TileRect(1).x1) / 2 * kW, 0.5f * kH, 0.5f, changed + 300'000});
  flow_.PointerUp({(TileRect(1).x0 + TileRect(1).x1) / 2 * kW, 0.5f * kH, 0.5f, changed + 320'000});
  EXPECT_EQ(flow_.screen(), Screen::kCandidates);
  EXPECT_EQ(flow_.ignored_taps(), 2);
  // After the grace time the same tap works.
  t_ = changed + 600'000;
  flow_.PointerDown({x, y, 0.5f, t_});
  flow_.PointerUp({x, y, 0.5f, t_ + 20'000});
  EXPECT_EQ(flow_.screen(), Screen::kStrip);
  EXPECT_EQ(flow_.sequence_size(), 1);
}

// A retriever that answers provisional queries and remembers what it was asked.
class ProvisionalRetriever : public FakeRetriever {
 public:
  int asked = 0;
  std::uint16_t last_known = 0;
  int Provisional(const Posture2D&, std::uint16_t known, std::span<Candidate> out) override {
    ++asked;
    last_known = known;
    out[0] = Candidate{8, 1, 1, 1, 0, 0};
    return 1;
  }
};

TEST(KioskFlowProvisional, CandidatesAppearOnceTheBodyAndTwoLimbsAreDrawn) {
  Bundle bundle = TinyBundle();
  ProvisionalRetriever r;
  Flow flow;
  ASSERT_TRUE(IsOk(flow.Init(FlowConfig{}, &bundle, &r)));
  std::int64_t t = 0;
  auto stroke = [&](const std::vector<Point2>& pts) {
    flow.PointerDown({float(pts[0].x), float(pts[0].y), 0.5f, t += 100'000});
    for (std::size_t i = 1; i < pts.size(); ++i)
      flow.PointerMove({float(pts[i].x), float(pts[i].y), 0.5f, t += 10'000});
    flow.PointerUp({float(pts.back().x), float(pts.back().y), 0.5f, t += 10'000});
  };
  const auto f = Figure();
  stroke(f[0]);
  stroke(f[1]);
  EXPECT_EQ(r.asked, 0);  // the body and one limb: too little to go on
  EXPECT_TRUE(flow.provisional().empty());
  stroke(f[3]);
  EXPECT_EQ(r.asked, 1);
  ASSERT_EQ(flow.provisional().size(), 1u);
  EXPECT_EQ(flow.provisional()[0].motion, 1);
  EXPECT_EQ(std::popcount(r.last_known), 8);  // the body's 4 joints and 2 per limb
  stroke(f[2]);
  EXPECT_EQ(r.asked, 2);  // refreshed after every stroke
  EXPECT_EQ(std::popcount(r.last_known), 10);
  flow.Undo(t += 1000);
  flow.Undo(t += 1000);
  EXPECT_TRUE(flow.provisional().empty());  // back to the body and one limb
  EXPECT_EQ(flow.screen(), Screen::kDrawing);
}

// Was: every raw event of a session was kept for --record-dir, so a live session that never
// returned to attract (a stuck or noisy device) grew without bound.
TEST_F(KioskFlow, ARecordingKeepsAtMostItsLimit) {
  DeviceDescription d;
  d.keys.set(evcode::kBtnToolPen);
  d.keys.set(evcode::kBtnTouch);
  d.SetAbs(evcode::kAbsX, 0, 1000);
  d.SetAbs(evcode::kAbsY, 0, 1000);
  d.SetAbs(evcode::kAbsPressure, 0, 1023);
  PenPipeline pen;
  ASSERT_TRUE(IsOk(pen.Init(d, PenConfig{}, 0, &flow_, true)));
  InputEvent e{0, evcode::kEvAbs, evcode::kAbsX, 0};
  for (std::size_t i = 0; i < kMaxRecordedEvents + 10; ++i) {
    e.time_us = static_cast<std::int64_t>(i);
    e.value = static_cast<std::int32_t>(i % 1000);
    pen.Feed(e);
  }
  EXPECT_TRUE(pen.recording_full());
  EXPECT_EQ(pen.recorded().size(), kMaxRecordedEvents);
  pen.recorded().clear();  // what the live kiosk does once it has written the file
  EXPECT_FALSE(pen.recording_full());
  pen.Feed(e);
  EXPECT_EQ(pen.recorded().size(), 1u);
}

TEST(KioskFlowInit, RefusesABadConfig) {
  Flow flow;
  FakeRetriever fake;
  FlowConfig c;
  c.width = 10;
  const std::string refusal =
      "kiosk flow: bad configuration (canvas at least 64x64, timeout > 0, a retriever)";
  EXPECT_EQ(flow.Init(c, nullptr, &fake).error, refusal);
  EXPECT_EQ(flow.Init(FlowConfig{}, nullptr, nullptr).error, refusal);
  EXPECT_TRUE(IsOk(flow.Init(FlowConfig{}, nullptr, &fake)));
}

TEST(KioskLayout, ButtonsAreOnScreenAndDoNotOverlap) {
  for (const ButtonPlace& a : kButtons) {
    EXPECT_GE(a.rect.x0, 0.0f);
    EXPECT_LE(a.rect.x1, 1.0f);
    EXPECT_LT(a.rect.x0, a.rect.x1);
    EXPECT_LT(a.rect.y0, a.rect.y1);
    for (const ButtonPlace& b : kButtons) {
      if (&a == &b || a.screen != b.screen) continue;
      const bool apart = a.rect.x1 <= b.rect.x0 || b.rect.x1 <= a.rect.x0 ||
                         a.rect.y1 <= b.rect.y0 || b.rect.y1 <= a.rect.y0;
      EXPECT_TRUE(apart) << ButtonLabel(a.button) << " / " << ButtonLabel(b.button);
    }
  }
  // Buttons sit below the drawing area, so no stroke starts on one.
  for (const ButtonPlace& b : kButtons) {
    if (b.screen == Screen::kDrawing) {
      EXPECT_GE(b.rect.y0, kDrawArea.y1);
    }
  }
}

// tools/session_gen keeps its own copy of the tap positions (tools may not include
// firmware_app): each must land on the button it names.
TEST(KioskLayout, SessionGeneratorTapsHitTheirButtons) {
  struct Named {
    const char* name;
    Screen screen;
    Button button;
  };
  const Named names[] = {{"drawing.undo", Screen::kDrawing, Button::kUndo},
                         {"drawing.clear", Screen::kDrawing, Button::kClear},
                         {"drawing.search", Screen::kDrawing, Button::kSearch},
                         {"candidates.keep_drawing", Screen::kCandidates, Button::kKeepDrawing},
                         {"candidates.use_sketch", Screen::kCandidates, Button::kUseSketch},
                         {"strip.new_sketch", Screen::kStrip, Button::kNewSketch},
                         {"strip.add_posture", Screen::kStrip, Button::kAddPosture},
                         {"strip.find_motions", Screen::kStrip, Button::kFindMotions},
                         {"results.new_sketch", Screen::kResults, Button::kNewSketch},
                         {"results.back", Screen::kResults, Button::kBackToStrip},
                         {"playback.play_pause", Screen::kPlayback, Button::kPlayPause},
                         {"playback.speed", Screen::kPlayback, Button::kSpeed},
                         {"playback.loop", Screen::kPlayback, Button::kLoop},
                         {"playback.results", Screen::kPlayback, Button::kBackToResults},
                         {"playback.new_sketch", Screen::kPlayback, Button::kNewSketch},
                         {"attract.language_0", Screen::kAttract, Button::kLanguage0},
                         {"attract.language_1", Screen::kAttract, Button::kLanguage1},
                         {"attract.language_2", Screen::kAttract, Button::kLanguage2},
                         {"attract.language_3", Screen::kAttract, Button::kLanguage3}};
  const ButtonSet all_languages{false, kLanguageButtons};
  int checked = 0;
  for (const session_gen::TapTarget& t : session_gen::kTapTargets) {
    for (const Named& n : names) {
      if (std::string_view(n.name) != std::string_view(t.name)) continue;
      EXPECT_EQ(HitButton(n.screen, float(t.fx), float(t.fy), all_languages), n.button) << t.name;
      ++checked;
    }
  }
  EXPECT_EQ(checked, static_cast<int>(std::size(session_gen::kTapTargets)));
  for (int i = 0; i < kTileCount; ++i) {
    EXPECT_TRUE(
        TileRect(i).Contains(float(session_gen::TileCentreX(i)), float(session_gen::kTileCentreY)));
  }
  for (int i = 0; i < kStripSlots; ++i) {
    EXPECT_TRUE(StripRemoveRect(i).Contains(float(session_gen::RemoveCentreX(i)),
                                            float(session_gen::kRemoveCentreY)));
  }
}

AbsInfo Axis(int max, int res = 0) { return AbsInfo{0, 0, max, 0, 0, res}; }

// Where raw (rx, ry) lands, as "x,y" rounded to 1e-3 px, so expectations read as one line.
std::string At(const AxisMap& m, int rx, int ry) {
  float x, y;
  m.Map(rx, ry, &x, &y);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3f,%.3f", x + 0.0, y + 0.0);
  return buf;
}

TEST(KioskAxisMap, KeepsAspectByCroppingTheTablet) {
  AxisMap m;
  // A 16:10 tablet on a 16:9 canvas: the top and bottom 5% of the tablet are unused.
  ASSERT_TRUE(m.Init(Axis(16000), Axis(10000), 0, 1921, 1081));
  EXPECT_EQ(At(m, 0, 500), "0.000,0.000");
  EXPECT_EQ(At(m, 16000, 9500), "1920.000,1080.000");
  EXPECT_EQ(At(m, 8000, 5000), "960.000,540.000");
  EXPECT_EQ(At(m, 8000, 0), "960.000,0.000");  // outside the used part: clamped
  // A square on the tablet is a square on the canvas.
  float x1, y1, x2, y2;
  m.Map(4000, 3000, &x1, &y1);
  m.Map(5000, 4000, &x2, &y2);
  EXPECT_NEAR(x2 - x1, y2 - y1, 1e-3);
}

TEST(KioskAxisMap, Rotations) {
  AxisMap m;
  // Turned 90 degrees clockwise: the tablet's top-left corner is the visitor's top-right.
  const struct {
    int rotate;
    const char* origin;
  } cases[] = {
      {0, "0.000,0.000"}, {90, "100.000,0.000"}, {180, "100.000,100.000"}, {270, "0.000,100.000"}};
  for (const auto& c : cases) {
    ASSERT_TRUE(m.Init(Axis(1000), Axis(1000), c.rotate, 101, 101));
    EXPECT_EQ(At(m, 0, 0), c.origin) << c.rotate;
    EXPECT_EQ(m.rotation(), c.rotate);
  }
  EXPECT_FALSE(m.Init(Axis(1000), Axis(1000), 45, 101, 101));
  EXPECT_FALSE(m.Init(Axis(0), Axis(1000), 0, 101, 101));
}

TEST(KioskAxisMap, ResolutionGivesThePhysicalAspect) {
  AxisMap m;
  // Same unit counts, but y has twice the resolution: physically 2:1 wide.
  ASSERT_TRUE(m.Init(Axis(2000, 100), Axis(2000, 200), 0, 201, 101));
  EXPECT_EQ(At(m, 0, 0), "0.000,0.000");
  EXPECT_EQ(At(m, 2000, 2000), "200.000,100.000");
}

// Was: max - min overflowed int32 in Map (axis_map.cc:43): the whole range mapped to x = 0.
TEST(KioskAxisMap, FullInt32RangesMapWithoutOverflow) {
  const AbsInfo wide{0, INT32_MIN, INT32_MAX, 0, 0, 0};
  AxisMap m;
  EXPECT_EQ(AxisMap::Problem(wide, wide, 0, 101, 101), nullptr);
  ASSERT_TRUE(m.Init(wide, wide, 0, 101, 101));
  EXPECT_EQ(At(m, INT32_MIN, INT32_MIN), "0.000,0.000");
  EXPECT_EQ(At(m, INT32_MAX, INT32_MAX), "100.000,100.000");
  EXPECT_EQ(At(m, 0, 0), "50.000,50.000");
  for (int rotate : {90, 180, 270}) {
    ASSERT_TRUE(m.Init(wide, wide, rotate, 101, 101));
    float x = -1, y = -1;
    m.Map(INT32_MAX, INT32_MIN, &x, &y);
    EXPECT_TRUE(x == 0 || x == 100) << rotate << " " << x;
    EXPECT_TRUE(y == 0 || y == 100) << rotate << " " << y;
  }
}

// Degenerate ranges are refused with a reason, not mapped to NaN.
TEST(KioskAxisMap, DegenerateRangesAreRefused) {
  const AbsInfo wide{0, INT32_MIN, INT32_MAX, 0, 0, 1};
  const AbsInfo unit_at_max_res{0, 0, 1, 0, 0, INT32_MAX};  // 1 unit at 2^31 units/mm
  EXPECT_STREQ(AxisMap::Problem(unit_at_max_res, wide, 0, 101, 101),
               "the position axes are degenerate (one is over 1000 times longer than the other)");
  AxisMap m;
  EXPECT_FALSE(m.Init(unit_at_max_res, wide, 0, 101, 101));
  EXPECT_FALSE(m.Init(wide, unit_at_max_res, 90, 101, 101));
  EXPECT_STREQ(AxisMap::Problem(Axis(1), Axis(1001), 0, 101, 101),
               "the position axes are degenerate (one is over 1000 times longer than the other)");
  EXPECT_EQ(AxisMap::Problem(Axis(1), Axis(1000), 0, 101, 101), nullptr);
  EXPECT_STREQ(AxisMap::Problem(AbsInfo{0, 5, 5, 0, 0, 0}, Axis(10), 0, 101, 101),
               "a position axis has no range (max <= min)");
  EXPECT_STREQ(AxisMap::Problem(Axis(10), Axis(10), 45, 101, 101),
               "--rotate is not 0, 90, 180 or 270");
  EXPECT_STREQ(AxisMap::Problem(Axis(10), Axis(10), 0, 1, 101),
               "the canvas is smaller than 2 x 2 pixels");
  // Resolutions that are negative are not used for the aspect (only both > 0 are).
  EXPECT_EQ(AxisMap::Problem(Axis(100, -5), Axis(100, 7), 0, 101, 101), nullptr);
}

// The generator's canvas -> tablet mapping inverts the kiosk's, at every rotation.
TEST(KioskAxisMap, SessionGeneratorInvertsIt) {
  pen_session::EvdevDevice d;
  d.absinfo[evcode::kAbsX] = Axis(44704);
  d.absinfo[evcode::kAbsY] = Axis(27940);
  d.absinfo[evcode::kAbsPressure] = Axis(2047);
  for (int rotate : {0, 90, 180, 270}) {
    session_gen::PenScript pen(d, kW, kH, rotate, 1);
    AxisMap m;
    ASSERT_TRUE(m.Init(d.absinfo[evcode::kAbsX], d.absinfo[evcode::kAbsY], rotate, kW, kH));
    for (const Point2 p : {Point2{0, 0}, Point2{1919, 1079}, Point2{300, 800}, Point2{960, 540}}) {
      int tx, ty;
      pen.ToTablet(p.x, p.y, &tx, &ty);
      float cx, cy;
      m.Map(tx, ty, &cx, &cy);
      EXPECT_NEAR(cx, p.x, 1.0) << rotate;
      EXPECT_NEAR(cy, p.y, 1.0) << rotate;
    }
  }
}

}  // namespace
}  // namespace sketchmo::kiosk
