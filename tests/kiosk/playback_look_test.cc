// SPDX-License-Identifier: MIT
// Playback's scene on the shipped corpus: ghosts of the matched postures only near them, the
// trail option, and screens fading in on the flow's own time.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "firmware_app/app/frame.h"
#include "firmware_app/app/headless.h"
#include "firmware_app/app/kiosk_core.h"
#include "firmware_app/render/screens.h"

namespace sketchmo::kiosk {
namespace {

const std::string kSessions = std::string(SKETCHMO_SOURCE_DIR) + "/tests/data/sessions/";
constexpr int kW = 960, kH = 540;

// A quiet headless replay of `session` on the test bundle, at kW x kH.
KioskOptions Options(const std::string& session) {
  KioskOptions o;
  o.width = kW, o.height = kH;
  o.headless = o.quiet = true;
  o.bundle = KIOSK_TEST_BUNDLE;
  o.replay = kSessions + session;
  return o;
}

// The clean_to_playback session: the first motion playing, its matched posture marked.
struct Played {
  KioskCore core;
  ReplayOutcome replay;
  bool Load(const KioskOptions& o) {
    const Status loaded = core.Load(o);
    Result<ReplayOutcome> replayed =
        loaded.ok() ? ReplaySession(o, &core) : Result<ReplayOutcome>::Fail(loaded.error);
    if (!replayed.ok()) {
      ADD_FAILURE() << replayed.error;
      return false;
    }
    replay = std::move(*replayed.value);
    return core.flow->screen() == Screen::kPlayback;
  }
};

std::vector<std::uint8_t> Scene(const Bundle& b, const PlaybackState& p, bool trail) {
  FrameBuffer frame(kW, kH);
  raster::Clear(frame.canvas(), {22, 26, 34, 255});
  EXPECT_TRUE(DrawPlaybackScene(frame.canvas(), b, p, trail).ok());
  return {frame.data(), frame.data() + std::size_t{4} * kW * kH};
}

struct Diff {
  int pixels = 0;
  int outside = 0;  // pixels that differ outside `area`
};
Diff Compare(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b,
             const FracRect& area) {
  Diff d;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const std::size_t i = (static_cast<std::size_t>(y) * kW + x) * 4;
      if (a[i] == b[i] && a[i + 1] == b[i + 1] && a[i + 2] == b[i + 2]) continue;
      ++d.pixels;
      if (!area.Contains((x + 0.5f) / kW, (y + 0.5f) / kH)) ++d.outside;
    }
  return d;
}

TEST(PlaybackGhosts, ShareRisesToTheMatchedMomentAndIsZeroAwayFromIt) {
  Played run;
  ASSERT_TRUE(run.Load(Options("clean_to_playback.evemu")));
  PlaybackState p = run.core.flow->playback();
  ASSERT_GE(p.keypose_count, 1);
  const Bundle& b = run.core.bundle;
  const double at = b.keyposes[static_cast<std::size_t>(p.keyposes[0])].time_s;
  p.time_s = at;
  EXPECT_DOUBLE_EQ(GhostShare(b, p, 0), 0.55);
  p.time_s = at + 0.375;
  EXPECT_NEAR(GhostShare(b, p, 0), 0.4125, 1e-9);  // 0.55 (1 - 0.25)
  p.time_s = at - 0.375;
  EXPECT_NEAR(GhostShare(b, p, 0), 0.4125, 1e-9);  // 0.55 (1 - 0.25)
  p.time_s = at + 0.75;
  EXPECT_EQ(GhostShare(b, p, 0), 0.0);
  p.time_s = at - 2.0;
  EXPECT_EQ(GhostShare(b, p, 0), 0.0);
  EXPECT_EQ(GhostShare(b, p, 5), 0.0);  // no such matched posture
}

TEST(PlaybackGhosts, DrawnOnlyNearAMatchedPosture) {
  Played run;
  ASSERT_TRUE(run.Load(Options("clean_to_playback.evemu")));
  const Bundle& b = run.core.bundle;
  PlaybackState with = run.core.flow->playback();
  ASSERT_GE(with.keypose_count, 1);
  with.keypose_count = 1;
  const double at = b.keyposes[static_cast<std::size_t>(with.keyposes[0])].time_s;
  const BundleMotion& m = b.motions[static_cast<std::size_t>(with.motion)];
  const double length = (m.playback_frames - 1) / m.playback_fps;
  PlaybackState without = with;
  without.keypose_count = 0;
  // Near it (the figure has moved on from the matched pose, so the ghost shows beside it).
  const double near = at + (at + 0.4 < length ? 0.4 : -0.4);
  with.time_s = without.time_s = near;
  const Diff d_near = Compare(Scene(b, with, false), Scene(b, without, false), kPlaybackFigure);
  EXPECT_GT(d_near.pixels, 100) << "a ghost is drawn 0.4 s from the matched posture";
  EXPECT_EQ(d_near.outside, 0) << "ghosts stay in the figure's area";
  // Away from it: the same pixels as with nothing matched.
  const double far = at + 1.0 < length ? at + 1.0 : at - 1.0;
  ASSERT_GE(far, 0.0);
  with.time_s = without.time_s = far;
  EXPECT_EQ(Compare(Scene(b, with, false), Scene(b, without, false), kPlaybackFigure).pixels, 0);
}

TEST(PlaybackTrail, OptionReachesTheFlow) {
  KioskOptions o = Options("clean_to_playback.evemu");
  Played off;
  ASSERT_TRUE(off.Load(o));
  EXPECT_FALSE(off.core.flow->config().trail);
  o.trail = true;
  Played on;
  ASSERT_TRUE(on.Load(o));
  EXPECT_TRUE(on.core.flow->config().trail);
}

TEST(PlaybackTrail, OnDrawsThePastOfHandsAndFeetOffDrawsNothing) {
  Played run;
  ASSERT_TRUE(run.Load(Options("clean_to_playback.evemu")));
  Bundle& b = run.core.bundle;
  PlaybackState p = run.core.flow->playback();
  p.keypose_count = 0;  // no ghosts: only the trail can differ
  const BundleMotion& m = b.motions[static_cast<std::size_t>(p.motion)];
  p.time_s = 2.0;
  const int frame = static_cast<int>(std::floor(p.time_s * m.playback_fps));
  const std::vector<std::uint8_t> off = Scene(b, p, false), on = Scene(b, p, true);
  const Diff d = Compare(on, off, kPlaybackFigure);
  EXPECT_GT(d.pixels, 50) << "the trails show";
  EXPECT_EQ(d.outside, 0);
  // Move the hands and feet of the frames just before this one (not the every-10th frames the
  // fit and the floor read): off, nothing changes, since the past is not drawn; on, it does.
  for (int f = frame - 9; f < frame; ++f) {
    if (f % 10 == 0 || f < 0) continue;
    float* pose = &b.playback[(m.first_playback_frame + static_cast<std::size_t>(f)) * kPoseFloats];
    for (int j : {kLHand, kRHand, kLFoot, kRFoot}) pose[3 * j] += 0.3f;
  }
  EXPECT_EQ(Compare(Scene(b, p, false), off, kPlaybackFigure).pixels, 0);
  EXPECT_GT(Compare(Scene(b, p, true), on, kPlaybackFigure).pixels, 50);
}

TEST(ScreenTransitions, ANewScreenFadesInOnTheFlowsTime) {
  Played run;
  ASSERT_TRUE(run.Load(Options("clean_to_playback.evemu")));
  Flow& flow = *run.core.flow;
  const std::int64_t t = run.replay.end_us + 1'000'000;
  flow.Tick(t);
  flow.HoverEnd(t);  // no pen cursor over the screen
  flow.Press(Button::kBackToResults, t);
  ASSERT_EQ(flow.screen(), Screen::kResults);
  FrameBuffer frame(kW, kH);
  TextList text;
  auto count_not_background = [&] {
    EXPECT_TRUE(RenderScreen(flow, frame.canvas(), &text).ok());
    int n = 0;
    for (std::size_t i = 0; i < std::size_t{4} * kW * kH; i += 4)
      n += frame.data()[i] != 22 || frame.data()[i + 1] != 26 || frame.data()[i + 2] != 34;
    return n;
  };
  EXPECT_EQ(count_not_background(), 0) << "the first frame of a screen is the background";
  for (int i = 0; i < text.size(); ++i) EXPECT_EQ(text[i].colour.a, 0) << text[i].text.data();
  flow.Tick(t + 125'000);  // half way: smoothstep(0.5) = 0.5
  const int half = count_not_background();
  bool dimmed = false;
  for (int i = 0; i < text.size(); ++i) dimmed |= text[i].colour.a > 0 && text[i].colour.a < 255;
  EXPECT_TRUE(dimmed);
  flow.Tick(t + 300'000);  // done
  const int full = count_not_background();
  EXPECT_GT(half, full / 2) << "the tiles are there, dimmed";
  EXPECT_GT(full, kW * kH / 10);
  std::vector<int> alpha;
  for (int i = 0; i < text.size(); ++i) alpha.push_back(text[i].colour.a);
  flow.Tick(t + 1'000'000);  // long after: the text is as the screen asks
  count_not_background();
  ASSERT_EQ(static_cast<int>(alpha.size()), text.size());
  for (int i = 0; i < text.size(); ++i)
    EXPECT_EQ(alpha[i], text[i].colour.a) << text[i].text.data();
}

}  // namespace
}  // namespace sketchmo::kiosk
