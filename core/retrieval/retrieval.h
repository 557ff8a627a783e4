// SPDX-License-Identifier: MIT
// Query side of docs/METHOD.md §5: a sketched posture (12 joints, y up) -> its descriptors under the
// four left/right labellings -> the nearest index points -> candidates, and ordered sequences
// of sketches -> motions (the paper's Algorithm 1, as dynamic programming).
//
// Init() allocates (index build, scratch sized to the largest motion). After it, PrepareQuery()
// and QueryPosture() never allocate; QuerySequence() reuses the engine's scratch, so one
// Engine serves one thread at a time.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/bundle/bundle.h"
#include "core/descriptor/descriptor.h"
#include "core/index/posture_index.h"

namespace sketchmo {

inline constexpr int kLabellingCount = 4;  // arms swapped or not x legs swapped or not
inline constexpr int kMaxTopK = 64;
inline constexpr int kMaxSequence = 8;

// A sketch ready for search: the selected dimensions of its descriptor in each labelling,
// expressed in the engine's internal basis (see Engine::Rotate).
struct SketchQuery {
  std::array<std::array<float, kDimensionCount>, kLabellingCount> features;
};

struct Candidate {
  std::uint32_t point = 0;  // index point in the bundle
  int keypose = 0;
  int motion = 0;
  int view = 0;       // 1..8
  float distance = 0;  // Euclidean, over the selected dimensions
  int labelling = 0;   // which of the four labellings matched (0 = as drawn)
};

struct QueryOptions {
  int top_k = 4;                 // 1..kMaxTopK
  bool distinct_motions = true;  // at most one candidate per motion (the best)
  bool brute_force = false;      // scan every point instead of the k-d tree (the reference)
};

// A user's choice among a sketch's candidates, pinning that sketch to that index point.
struct Pick {
  int sketch = 0;
  std::uint32_t point = 0;
};

struct SequenceOptions {
  int top_k = 4;                  // motions returned, 1..kMaxTopK
  int candidates_per_sketch = 64;  // nearest index points taken per sketch (several per motion)
  // A sketch counts as found in a motion when its distance there is at most this times the
  // distance of its candidates_per_sketch-th nearest point overall; the motions of those
  // points are the ones searched.
  double found_slack = 1.1;
  bool neighbour_views = true;  // later sketches may match the views next to the previous one
};

struct SequenceMatch {
  int motion = 0;
  int matched = 0;         // sketches found in order; == the sketch count for a full match
  float cost = 0;          // summed distance of the matched sketches
  std::array<int, kMaxSequence> keypose;  // per sketch; -1 when that sketch was not found
  std::array<int, kMaxSequence> view;
  std::array<float, kMaxSequence> distance;
};

enum class QueryStatus : std::uint8_t { kOk = 0, kNonFinite, kBadOptions, kTooManySketches };
const char* QueryStatusMessage(QueryStatus status);

class Engine {
 public:
  // Builds the index over `bundle` (not copied: it must outlive the engine). False with
  // *error when the bundle's points are not stored as FORMAT.md orders them.
  bool Init(const Bundle* bundle, std::string* error);

  QueryStatus PrepareQuery(const Posture2D& sketch, SketchQuery* out) const;

  // For features computed elsewhere (baselines, tools): writes labelling `labelling` of `out`
  // from `features`, the bundle's dims values in the bundle's order (as Bundle::features).
  void SetQueryFeatures(int labelling, const float* features, SketchQuery* out) const;

  // The best top_k candidates, nearest first; returns how many were found.
  int QueryPosture(const SketchQuery& query, const QueryOptions& options,
                   std::span<Candidate> out) const;

  // Motions containing the sketches in order, full matches first, then by cost; partial
  // matches (matched < sketches.size()) only fill the list when fewer full ones exist.
  // Returns how many were written; *status explains a 0 caused by bad input.
  int QuerySequence(std::span<const SketchQuery> sketches, std::span<const Pick> picks,
                    const SequenceOptions& options, std::span<SequenceMatch> out,
                    QueryStatus* status);

  const Bundle& bundle() const { return *bundle_; }
  const PostureIndex& index() const { return index_; }
  int MotionOfPoint(std::uint32_t point) const { return point_motion_[point]; }

 private:
  // Squared distance from a query's best labelling to one index point.
  float BestDistSq(const SketchQuery& q, std::uint32_t point, int* labelling) const;
  // Selected features (bundle order) -> the index's basis: centred on the points' mean and
  // projected on their principal axes, largest variance first. Distances are unchanged (the
  // basis is orthonormal), but the first coordinates carry most of the spread, so the k-d
  // tree's splits prune more and partial distances pass the current worst sooner. Points and
  // queries go through this one function, so equal features give bitwise-equal coordinates.
  void Rotate(const float* in, float* out) const;

  const Bundle* bundle_ = nullptr;
  DescriptorQuantiser quantiser_;
  // The sampled points' mean (dims) and principal axes (row i = axis i, rows padded to a
  // multiple of 8 with zeros), for Rotate. The index holds the rotated points.
  std::vector<float> mean_, basis_;
  PostureIndex index_;
  std::vector<std::int32_t> point_motion_;
  int max_keyposes_ = 0;
  // Sequence scratch: per sketch, per (keypose, view) of one motion.
  std::vector<float> cost_, best_;
  std::vector<std::int32_t> back_;
};

}  // namespace sketchmo
