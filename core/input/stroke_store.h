// SPDX-License-Identifier: MIT
// Strokes in caller-owned memory: the store never allocates. The caller gives an array of
// stroke records (its size is the maximum number of strokes) and a pool of points split evenly
// between them (pool size / stroke count = the maximum points per stroke).
//
// Overflow, never a crash:
// - a stroke that reaches its point capacity is decimated: every other point is dropped (the
//   first is kept) and from then on only every stride-th sample is stored, stride doubling on
//   each decimation; the stroke's last sample is always stored when it ends;
// - when every stroke record is in use, Begin() refuses the new stroke (returns -1) and the
//   state machine reports it (PenEventKind::kStoreFull).
#pragma once

#include <cstdint>
#include <span>

namespace sketchmo {

// The tool in proximity. kPen covers the drawing tools (pen, pencil, brush, airbrush);
// kCursor covers mouse/lens pucks and the pad of old Wacom kernels, which never draw.
enum class PenTool : std::uint8_t { kNone = 0, kPen, kEraser, kFinger, kCursor };

// One sample of a stroke: device units, pressure normalised to [0, 1].
struct StrokePoint {
  std::int32_t x = 0;
  std::int32_t y = 0;
  float pressure = 0.0f;
  std::int64_t time_us = 0;
  friend bool operator==(const StrokePoint&, const StrokePoint&) = default;
};

struct StrokeInfo {
  std::int64_t start_us = 0;
  std::int64_t end_us = 0;  // start_us while the stroke is open
  std::int32_t point_count = 0;
  std::int32_t stride = 1;   // > 1 once decimated: one stored point per `stride` samples
  std::int32_t samples = 0;  // samples appended, stored or not
  std::int32_t skipped_since_stored = 0;
  PenTool tool = PenTool::kNone;
  bool open = false;
  bool decimated() const { return stride > 1; }
};

class StrokeStore {
 public:
  // `strokes` and `points` must outlive the store. Each stroke gets
  // points.size() / strokes.size() points; valid() is false when that is below 2.
  StrokeStore(std::span<StrokeInfo> strokes, std::span<StrokePoint> points);
  StrokeStore(const StrokeStore&) = delete;
  StrokeStore& operator=(const StrokeStore&) = delete;

  bool valid() const { return points_per_stroke_ >= 2; }
  int max_strokes() const { return static_cast<int>(strokes_.size()); }
  int points_per_stroke() const { return points_per_stroke_; }

  // Strokes held, the open one included.
  int size() const { return count_; }
  bool full() const { return count_ >= max_strokes(); }
  const StrokeInfo& info(int i) const { return strokes_[i]; }
  std::span<const StrokePoint> points(int i) const;
  // True when the last stroke is still being drawn.
  bool has_open_stroke() const { return count_ > 0 && strokes_[count_ - 1].open; }

  // Forgets every stroke. A stroke being drawn is dropped too; the rest of that contact draws
  // nothing.
  void Clear() { count_ = 0; }

  // Opens a stroke; returns its index, or -1 when the store is full, invalid, or a stroke is
  // already open.
  int Begin(std::int64_t time_us, PenTool tool);
  // Adds a sample to the open stroke (ignored when none is open).
  void Append(const StrokePoint& p);
  // Closes the open stroke, storing its last sample if decimation had skipped it.
  void End(std::int64_t time_us);
  // Removes the last closed stroke; false when there is none (an open stroke is kept).
  bool PopLast();

 private:
  void Store(StrokeInfo& s, const StrokePoint& p);

  std::span<StrokeInfo> strokes_;
  std::span<StrokePoint> points_;
  int points_per_stroke_ = 0;
  int count_ = 0;
  StrokePoint tail_{};  // the last sample of the open stroke, stored or not
};

// A store with its own memory, sized at compile time. It is large: keep it off the stack (the
// kiosk's pen pipeline holds one on the heap, made once at start-up).
template <int kStrokes, int kPointsPerStroke>
class StrokeStorage {
 public:
  static_assert(kStrokes >= 1 && kPointsPerStroke >= 2);
  StrokeStorage() : store_(strokes_, points_) {}
  StrokeStorage(const StrokeStorage&) = delete;
  StrokeStorage& operator=(const StrokeStorage&) = delete;
  StrokeStore& store() { return store_; }

 private:
  StrokeInfo strokes_[kStrokes];
  StrokePoint points_[kStrokes * kPointsPerStroke];
  StrokeStore store_;
};

}  // namespace sketchmo
