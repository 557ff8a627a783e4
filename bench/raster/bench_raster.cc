// SPDX-License-Identifier: MIT
// The kiosk's drawing costs at 1920x1080. Budget: a whole frame (clear, 5 stick figures, 5 pen
// strokes of 300 points) well under 8 ms, median, for 60 fps with room for the rest.
// Run with --benchmark_repetitions=10 --benchmark_report_aggregates_only=true for medians.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "core/raster/raster.h"
#include "core/raster/stick_figure.h"

namespace {

using namespace sketchmo;
using namespace sketchmo::raster;

constexpr int kWidth = 1920, kHeight = 1080;
constexpr double kPi = std::numbers::pi;

struct Screen {
  std::vector<std::uint8_t> bytes = std::vector<std::uint8_t>(std::size_t{4} * kWidth * kHeight);
  Canvas canvas{bytes.data(), kWidth, kHeight, 4 * kWidth};
};

// A walking-like pose in metres, Y up.
Pose3D WalkPose(double phase) {
  const double s = std::sin(phase), c = std::cos(phase);
  Pose3D p;
  p[kPelvis] = {0, 1.0, 0};
  p[kSpine] = {0, 1.3, 0.02};
  p[kNeck] = {0, 1.55, 0.03};
  p[kHead] = {0, 1.8, 0.05};
  p[kLElbow] = {0.2, 1.3, 0.15 * s};
  p[kLHand] = {0.25, 1.05, 0.3 * s};
  p[kRElbow] = {-0.2, 1.3, -0.15 * s};
  p[kRHand] = {-0.25, 1.05, -0.3 * s};
  p[kLKnee] = {0.1, 0.55, 0.2 * c};
  p[kLFoot] = {0.1, 0.08, 0.35 * c};
  p[kRKnee] = {-0.1, 0.55, -0.2 * c};
  p[kRFoot] = {-0.1, 0.08, -0.35 * c};
  return p;
}

// Five wavy pen strokes of 300 points, 2 to 12 px wide, across most of the screen.
std::vector<std::vector<StrokePoint>> Strokes() {
  std::vector<std::vector<StrokePoint>> out(5);
  for (int k = 0; k < 5; ++k) {
    for (int i = 0; i < 300; ++i) {
      const double t = i / 299.0;
      out[k].push_back({static_cast<float>(200 + 1500 * t),
                        static_cast<float>(150 + 180 * k + 80 * std::sin(9 * t + k)),
                        static_cast<float>(2 + 10 * std::sin(kPi * t))});
    }
  }
  return out;
}

const Rgba kBackground{18, 22, 30, 255};
const Rgba kInk{240, 240, 240, 160};

void BM_Clear1080p(benchmark::State& state) {
  Screen s;
  for (auto _ : state) {
    Clear(s.canvas, kBackground);
    benchmark::DoNotOptimize(s.bytes.data());
  }
}
BENCHMARK(BM_Clear1080p)->Unit(benchmark::kMicrosecond);

void BM_StickFigure1080pTall(benchmark::State& state) {
  Screen s;
  Clear(s.canvas, kBackground);
  Posture2D p;
  ProjectOrbit(WalkPose(0.7), {0.6, 0.2}, &p);
  StickFigureStyle style;
  style.line_width = 14;
  for (auto _ : state) {
    DrawStickFigure(s.canvas, p, {420, 0, 1080, 1080}, style);
    benchmark::DoNotOptimize(s.bytes.data());
  }
}
BENCHMARK(BM_StickFigure1080pTall)->Unit(benchmark::kMicrosecond);

void BM_Strokes5x300(benchmark::State& state) {
  Screen s;
  Clear(s.canvas, kBackground);
  const auto strokes = Strokes();
  for (auto _ : state) {
    for (const auto& st : strokes) DrawPolyline(s.canvas, st, kInk);
    benchmark::DoNotOptimize(s.bytes.data());
  }
}
BENCHMARK(BM_Strokes5x300)->Unit(benchmark::kMicrosecond);

// Playback: clear, the figure of the current frame in a 3D orbit view, the timeline bar.
void BM_PlaybackScreen(benchmark::State& state) {
  Screen s;
  StickFigureStyle style;
  style.line_width = 12;
  int frame = 0;
  for (auto _ : state) {
    Clear(s.canvas, kBackground);
    Posture2D p;
    ProjectOrbit(WalkPose(0.05 * frame), {0.01 * frame, 0.25}, &p);
    DrawStickFigure(s.canvas, p, {360, 40, 1200, 900}, style);
    const float progress = static_cast<float>(frame % 240) / 240.0f;
    FillRect(s.canvas, {160, 990, 1600, 16}, {70, 75, 90, 255});
    FillRect(s.canvas, {160, 990, 1600 * progress, 16}, {80, 170, 255, 255});
    FillDisc(s.canvas, {160 + 1600 * progress, 998}, 14, {255, 255, 255, 255});
    ++frame;
    benchmark::DoNotOptimize(s.bytes.data());
  }
}
BENCHMARK(BM_PlaybackScreen)->Unit(benchmark::kMicrosecond);

// The budget case: clear, 5 result figures and 5 strokes of 300 points.
void BM_KioskFrame(benchmark::State& state) {
  Screen s;
  const auto strokes = Strokes();
  StickFigureStyle style;
  style.line_width = 8;
  Posture2D figures[5];
  for (int k = 0; k < 5; ++k) ProjectOrbit(WalkPose(k), {0.8 * k, 0.1}, &figures[k]);
  for (auto _ : state) {
    Clear(s.canvas, kBackground);
    for (int k = 0; k < 5; ++k)
      DrawStickFigure(s.canvas, figures[k], {k * 384, 0, 384, 540}, style);
    for (const auto& st : strokes) DrawPolyline(s.canvas, st, kInk);
    benchmark::DoNotOptimize(s.bytes.data());
  }
}
BENCHMARK(BM_KioskFrame)->Unit(benchmark::kMicrosecond);

}  // namespace
BENCHMARK_MAIN();
