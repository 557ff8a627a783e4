// SPDX-License-Identifier: MIT
// The kiosk's frame costs at 1920x1080, start-up and memory. Targets (issue 5): frame p99
// <= 8 ms in software for the drawing, candidates and playback screens; start-up to the first
// frame <= 500 ms with the default bundle; resident memory <= 200 MB.
// Each frame benchmark renders kFrames consecutive frames (time advancing 1/60 s, so playback
// and previews animate) and reports their median and p99 as counters (milliseconds); "screen"
// is the core/raster part, "frame" adds the text (SDL2_ttf, glyphs cached as in the kiosk).
// The bundle: $SKETCHMO_BUNDLE, else build/release/default.sketchmo (tools/kiosk builds it).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "firmware_app/app/frame.h"
#include "firmware_app/app/headless.h"
#include "firmware_app/app/kiosk_core.h"
#include "firmware_app/sdl/ttf_text.h"

namespace {

using namespace sketchmo::kiosk;
using sketchmo::Result;
using sketchmo::Status;
using Clock = std::chrono::steady_clock;

constexpr int kFrames = 600;  // 10 s at 60 fps

std::string BundlePath() {
  const char* env = std::getenv("SKETCHMO_BUNDLE");
  return env ? env : std::string(SKETCHMO_SOURCE_DIR) + "/build/release/default.sketchmo";
}

KioskOptions Options(const char* session) {
  KioskOptions o;
  o.bundle = BundlePath();
  o.headless = true;
  o.replay = std::string(SKETCHMO_SOURCE_DIR) + "/tests/data/sessions/" + session;
  return o;
}

double Percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(p * (v.size() - 1) + 0.5));
  return v[i];
}

// This thread's CPU time, in milliseconds.
double ThreadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

// Memory of this process from /proc/self/status, in MB.
double StatusMb(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(key, 0) == 0) return std::atof(line.c_str() + std::string(key).size()) / 1024.0;
  }
  return 0;
}

// The session of `o` replayed into `core`, loaded first.
Result<ReplayOutcome> LoadAndReplay(const KioskOptions& o, KioskCore* core) {
  const Status loaded = core->Load(o);
  return loaded.ok() ? ReplaySession(o, core) : Result<ReplayOutcome>::Fail(loaded.error);
}

// refade: every 15th frame (0.25 s) goes back to the results and opens the first one again,
// so that every frame is one of playback fading in (the screen transition's cost).
void FrameBench(benchmark::State& state, const char* session, bool text, bool trail = false,
                bool refade = false) {
  KioskOptions o = Options(session);
  o.trail = trail;
  KioskCore core;
  const Result<ReplayOutcome> replay = LoadAndReplay(o, &core);
  if (!replay.ok()) {
    state.SkipWithError(replay.error.c_str());
    return;
  }
  Flow& flow = *core.flow;
  FrameBuffer frame(o.width, o.height);
  TextList list;
  TtfText ttf;
  if (const Status font = text ? ttf.Open(o.font) : Status::Ok(); !font.ok()) {
    state.SkipWithError(font.error.c_str());
    return;
  }
  std::vector<double> ms, cpu_ms;
  std::int64_t t = replay.value->end_us;
  for (auto _ : state) {
    ms.clear();
    cpu_ms.clear();
    for (int i = 0; i < kFrames; ++i) {
      t += 16'667;
      flow.Tick(t);
      if (refade && i % 15 == 0) {
        flow.Press(Button::kBackToResults, t);
        flow.OpenResult(0, t);
      }
      const auto a = Clock::now();
      const double cpu_a = ThreadCpuMs();
      RenderFrame(flow, text ? &ttf : nullptr, &list, &frame);
      benchmark::DoNotOptimize(frame.data());
      cpu_ms.push_back(ThreadCpuMs() - cpu_a);
      ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - a).count());
    }
  }
  state.counters["median_ms"] = Percentile(ms, 0.5);
  state.counters["p99_ms"] = Percentile(ms, 0.99);
  state.counters["max_ms"] = Percentile(ms, 1.0);
  // The same frames in this thread's CPU time: on a shared machine the wall-clock tail holds
  // the time other processes ran, this does not.
  state.counters["cpu_median_ms"] = Percentile(cpu_ms, 0.5);
  state.counters["cpu_p99_ms"] = Percentile(cpu_ms, 0.99);
  state.SetLabel(ScreenName(flow.screen()));
}

void BM_Drawing(benchmark::State& s) { FrameBench(s, "refused_four_strokes.evemu", true); }
void BM_DrawingScreenOnly(benchmark::State& s) {
  FrameBench(s, "refused_four_strokes.evemu", false);
}
void BM_Candidates(benchmark::State& s) { FrameBench(s, "eraser_undo.evemu", true); }
void BM_CandidatesScreenOnly(benchmark::State& s) { FrameBench(s, "eraser_undo.evemu", false); }
void BM_Results(benchmark::State& s) { FrameBench(s, "sequence_of_three.evemu", true); }
void BM_Playback(benchmark::State& s) { FrameBench(s, "clean_to_playback.evemu", true); }
void BM_PlaybackScreenOnly(benchmark::State& s) { FrameBench(s, "clean_to_playback.evemu", false); }
// Playback with the trails on as well (the floor and the ghosts are always drawn; the 10 s
// pass the matched posture, so some frames hold a ghost).
void BM_PlaybackTrail(benchmark::State& s) { FrameBench(s, "clean_to_playback.evemu", true, true); }
void BM_PlaybackTrailScreenOnly(benchmark::State& s) {
  FrameBench(s, "clean_to_playback.evemu", false, true);
}
void BM_PlaybackFadingIn(benchmark::State& s) {
  FrameBench(s, "clean_to_playback.evemu", true, true, true);
}
void BM_Attract(benchmark::State& s) { FrameBench(s, "idle_timeout.evemu", true); }

// Load the bundle, build the index, start the flow, open the font, render the first frame:
// what the kiosk does before the visitor sees anything (window creation excluded).
void BM_StartupToFirstFrame(benchmark::State& state) {
  std::vector<double> ms;
  for (auto _ : state) {
    const auto a = Clock::now();
    auto core = std::make_unique<KioskCore>();
    KioskOptions o = Options("clean_to_playback.evemu");
    if (const Status loaded = core->Load(o); !loaded.ok()) {
      state.SkipWithError(loaded.error.c_str());
      return;
    }
    TtfText ttf;
    (void)ttf.Open(o.font);  // without the font the frame has no text, as in the kiosk
    FrameBuffer frame(o.width, o.height);
    TextList list;
    core->flow->Tick(0);
    RenderFrame(*core->flow, &ttf, &list, &frame);
    benchmark::DoNotOptimize(frame.data());
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - a).count());
  }
  state.counters["median_ms"] = Percentile(ms, 0.5);
  state.counters["max_ms"] = Percentile(ms, 1.0);
  state.counters["rss_mb"] = StatusMb("VmRSS:");
  state.counters["peak_rss_mb"] = StatusMb("VmHWM:");
}

// Frames in which a stroke ends while drawing: the flow reads the partial figure again and
// asks for provisional candidates (core/retrieval/partial.h) inside the frame, then renders.
// The drawing_in_progress session leaves the body and both arms drawn; each frame here undoes
// the last arm and draws it again (a leg-less figure: provisional candidates every time).
void BM_DrawingStrokeEndFrame(benchmark::State& state) {
  KioskOptions o = Options("drawing_in_progress.evemu");
  KioskCore core;
  const Result<ReplayOutcome> replay = LoadAndReplay(o, &core);
  if (!replay.ok()) {
    state.SkipWithError(replay.error.c_str());
    return;
  }
  Flow& flow = *core.flow;
  TtfText ttf;
  (void)ttf.Open(o.font);  // without the font the frame has no text, as in the kiosk
  FrameBuffer frame(o.width, o.height);
  TextList list;
  const int last = flow.stroke_count() - 1;
  std::vector<PointerSample> stroke;
  for (int k = 0; k < flow.stroke(last).count; ++k)
    stroke.push_back({static_cast<float>(flow.stroke(last).points[k].x),
                      static_cast<float>(flow.stroke(last).points[k].y), 0.5f, 0});
  std::vector<double> ms;
  std::int64_t t = replay.value->end_us;
  int provisional = 0;
  for (auto _ : state) {
    for (int i = 0; i < 200; ++i) {
      t += 16'667;
      flow.Undo(t);
      for (PointerSample& p : stroke) p.time_us = t;
      const auto a = Clock::now();
      flow.PointerDown(stroke.front());
      for (std::size_t k = 1; k + 1 < stroke.size(); ++k) flow.PointerMove(stroke[k]);
      flow.PointerUp(stroke.back());  // the stroke ends: progress + provisional query
      flow.Tick(t);
      RenderFrame(flow, &ttf, &list, &frame);
      ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - a).count());
      provisional += flow.provisional().empty() ? 0 : 1;
    }
  }
  state.counters["median_ms"] = Percentile(ms, 0.5);
  state.counters["p99_ms"] = Percentile(ms, 0.99);
  state.counters["max_ms"] = Percentile(ms, 1.0);
  state.counters["frames_with_provisional"] = provisional;
}

BENCHMARK(BM_StartupToFirstFrame)->Iterations(5)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DrawingStrokeEndFrame)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Drawing)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DrawingScreenOnly)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Candidates)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CandidatesScreenOnly)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Results)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Playback)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlaybackScreenOnly)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlaybackTrail)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlaybackTrailScreenOnly)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlaybackFadingIn)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Attract)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
