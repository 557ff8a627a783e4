// SPDX-License-Identifier: MIT
#include "core/input/stroke_store.h"

namespace sketchmo {

StrokeStore::StrokeStore(std::span<StrokeInfo> strokes, std::span<StrokePoint> points)
    : strokes_(strokes), points_(points) {
  points_per_stroke_ = strokes.empty() ? 0 : static_cast<int>(points.size() / strokes.size());
}

std::span<const StrokePoint> StrokeStore::points(int i) const {
  return points_.subspan(static_cast<std::size_t>(i) * points_per_stroke_,
                         static_cast<std::size_t>(strokes_[i].point_count));
}

int StrokeStore::Begin(std::int64_t time_us, PenTool tool) {
  if (!valid() || full() || has_open_stroke()) return -1;
  StrokeInfo& s = strokes_[count_];
  s = StrokeInfo{};
  s.start_us = time_us;
  s.end_us = time_us;
  s.tool = tool;
  s.open = true;
  return count_++;
}

void StrokeStore::Store(StrokeInfo& s, const StrokePoint& p) {
  StrokePoint* base = points_.data() + static_cast<std::size_t>(count_ - 1) * points_per_stroke_;
  if (s.point_count == points_per_stroke_) {
    // Keep the even-indexed points: the density halves and stays uniform along the stroke.
    const int kept = (s.point_count + 1) / 2;
    for (int i = 1; i < kept; ++i) base[i] = base[2 * i];
    s.point_count = kept;
    s.stride *= 2;
  }
  base[s.point_count++] = p;
  s.skipped_since_stored = 0;
}

void StrokeStore::Append(const StrokePoint& p) {
  if (!has_open_stroke()) return;
  StrokeInfo& s = strokes_[count_ - 1];
  ++s.samples;
  tail_ = p;
  if (s.point_count > 0 && ++s.skipped_since_stored < s.stride) return;
  Store(s, p);
}

void StrokeStore::End(std::int64_t time_us) {
  if (!has_open_stroke()) return;
  StrokeInfo& s = strokes_[count_ - 1];
  if (s.skipped_since_stored > 0) {
    if (s.point_count == points_per_stroke_) {
      // No room left: the last stored point gives way to the real end of the stroke.
      StrokePoint* base =
          points_.data() + static_cast<std::size_t>(count_ - 1) * points_per_stroke_;
      base[s.point_count - 1] = tail_;
      s.skipped_since_stored = 0;
    } else {
      Store(s, tail_);
    }
  }
  s.end_us = time_us;
  s.open = false;
}

bool StrokeStore::PopLast() {
  if (count_ == 0 || strokes_[count_ - 1].open) return false;
  --count_;
  return true;
}

}  // namespace sketchmo
