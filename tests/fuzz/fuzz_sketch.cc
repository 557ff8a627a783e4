// SPDX-License-Identifier: MIT
// core/sketch on raw strokes: any stroke and point counts, any double bits (NaN, inf,
// denormals, 1e308). LabelSketch and ReadSketchProgress must return a status and, when they
// accept, joints that are all finite.
#include <array>
#include <cmath>
#include <cstring>
#include <span>

#include "core/sketch/sketch.h"
#include "tests/fuzz/fuzz_target.h"

namespace {

// Input: one byte of stroke count (mod 10, so refusals for 0-2 and 8-9 are tried too), then per
// stroke a 16-bit point count followed by that many (x, y) double pairs, as far as bytes last.
constexpr int kMaxFuzzStrokes = 9;
constexpr int kMaxFuzzPoints = 4096;

void CheckFinite(const sketchmo::Posture2D& joints) {
  for (const auto& j : joints) {
    if (!std::isfinite(j.x) || !std::isfinite(j.y)) sketchmo::fuzz::Die("non-finite joint");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sketchmo;
  static std::array<std::array<Point2, kMaxFuzzPoints>, kMaxFuzzStrokes> points;
  std::array<StrokeView, kMaxFuzzStrokes> strokes{};
  if (size == 0) return 0;
  const int stroke_count = data[0] % (kMaxFuzzStrokes + 1);
  std::size_t at = 1;
  for (int s = 0; s < stroke_count; ++s) {
    int n = 0;
    if (at + 2 <= size) {
      n = (data[at] | (data[at + 1] << 8)) % (kMaxFuzzPoints + 1);
      at += 2;
    }
    int got = 0;
    for (; got < n && at + 2 * sizeof(double) <= size; ++got, at += 2 * sizeof(double)) {
      double xy[2];
      std::memcpy(xy, data + at, sizeof xy);
      points[s][got] = Point2{xy[0], xy[1]};
    }
    strokes[s] = StrokeView{points[s].data(), got};
  }
  const std::span<const StrokeView> view(strokes.data(), stroke_count);
  const SketchParams params;
  LabelledSketch labelled;
  if (LabelSketch(view, params, &labelled) == SketchStatus::kOk) CheckFinite(labelled.joints);
  SketchProgress progress;
  ReadSketchProgress(view, params, &progress);
  if (SketchProgressPrompt(progress) == nullptr) fuzz::Die("null prompt");
  if (progress.complete) CheckFinite(progress.labelling.joints);
  return 0;
}
