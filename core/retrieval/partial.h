// SPDX-License-Identifier: MIT
// Provisional candidates while a visitor is still drawing (RETRIEVAL.md, "Provisional
// candidates"): a partial figure (the body and some limbs, from core/sketch's progress) is
// compared with every index point's key posture, projected in that point's database view,
// over the joints drawn so far only. The measure is the fine measure's, without the view
// refinement: the RMS distance of the drawn joints after a 2D similarity alignment (translation,
// rotation, scale), over the sketch's size, best of the four left/right labellings.
//
// Init() allocates (the projected joints of every point, 96 bytes each, in blocks of one key
// posture's kViewCount views, each coordinate's 8 values together; and for the pool's scan each
// key posture's 3D joints and sums, 180 bytes). Query() is const, never
// allocates and keeps no state, so threads may share one matcher. It scans every point with an
// AVX2 kernel when the CPU has one, else a portable one; both compute the same floats.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/bundle/bundle.h"
#include "core/projection/projection.h"
#include "core/retrieval/retrieval.h"

namespace sketchmo {

// At least this many joints must be drawn (the body's four and two limbs' two each).
inline constexpr int kMinPartialJoints = 8;

class PartialMatcher {
 public:
  // The scan's kernel: the best this machine runs, or the portable one (tests compare them).
  enum class Kernel : std::uint8_t { kBest, kPortable };

  // Fails when the bundle's points are not in FORMAT.md's order.
  Status Init(const Bundle* bundle, Kernel kernel = Kernel::kBest);

  // The best `out.size()` (at most kMaxTopK) candidates, one per motion, nearest first, for
  // the joints of `sketch` (any unit, y up) whose bit is set in `known_joints`. Candidate::fine
  // is the measure; distance is 0 (no descriptor is computed). Returns how many were written:
  // 0 when fewer than kMinPartialJoints are known, a joint is not finite or the known joints
  // all lie on one point.
  int Query(const Posture2D& sketch, std::uint16_t known_joints,
            std::span<Candidate> out) const;

  // The same measure over the key postures instead of the motions: the best `out.size()` (at
  // most kMaxPool) key postures, each at its best point, with at most `per_motion` of one
  // motion (0: no cap), nearest first. The re-ranking stage's second pool (QueryOptions::
  // scan_pool) takes them with every joint known.
  int QueryKeyposes(const Posture2D& sketch, std::uint16_t known_joints, int per_motion,
                    std::span<Candidate> out) const;

  std::size_t point_count() const { return point_motion_.size(); }
  // "avx2" or "portable", for benchmarks and tests.
  const char* kernel() const { return avx2_ ? "avx2" : "portable"; }

 private:
  const Bundle* bundle_ = nullptr;
  // Per key posture (kViewCount points, its views in order), per joint: the views' x, then
  // their y, in each view's projection, pelvis at 0.
  std::vector<float> blocks_;
  // For QueryKeyposes with every joint known (partial.cc, ScanPosesAllJoints): per group of
  // 8 key postures their 3D joints and sums (45 floats per key posture), and the 8 views'
  // cosines and sines of the azimuth.
  std::vector<float> groups_;
  std::array<float, 2 * kViewCount> cos_sin_{};
  std::vector<std::int32_t> point_motion_;
  bool avx2_ = false;
};

}  // namespace sketchmo
