// SPDX-License-Identifier: MIT
// Query side of docs/METHOD.md §5: a sketched posture (12 joints, y up) -> its descriptors under the
// four left/right labellings -> the nearest index points -> (by default) a pool of them
// re-ranked by the fine measure -> candidates, and ordered sequences of sketches -> motions
// (the paper's Algorithm 1, as dynamic programming over every motion that could hold them).
// The two stages and their measured choices: RETRIEVAL.md beside this file.
//
// Init() allocates (the index, built, or adopted from the bundle's stored one). After it the
// engine is immutable: PrepareQuery(), QueryPosture() and QuerySequence() are const and never
// allocate, so threads may share one const Engine. A sequence query's working memory is the
// caller's QueryScratch (ozz-animation's SamplingCache shape): made once per thread by
// Engine::MakeScratch(), then reused.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/bundle/bundle.h"
#include "core/descriptor/descriptor.h"
#include "core/index/posture_index.h"
#include "core/result/result.h"
#include "core/retrieval/consensus.h"
#include "core/retrieval/view_fit.h"

namespace sketchmo {

inline constexpr int kLabellingCount = 4;  // arms swapped or not x legs swapped or not
inline constexpr int kMaxTopK = 64;
inline constexpr int kMaxSequence = 8;
inline constexpr int kMaxPool = 256;  // candidates the re-ranking stage may re-score
// How much a joint-coordinate dimension (descriptor.h) counts in the index's distance. Their
// differences are a few times smaller than the 2GPD's, so unweighted they would hardly steer
// the pool; 8 was chosen on sketchmo-eval seeds 7 and 11 (RETRIEVAL.md, "Stage 1"). It is
// folded into the principal axes, so a stored index carries the weight it was built with.
inline constexpr float kJointCoordinateWeight = 8.0f;
// From this many index points on, the kiosk splits each posture query's scan over two threads
// (IndexBuildOptions::search_threads). Measured (README "Benchmarks"), the split shortens the
// query at every size, for a third more CPU; one thread's re-ranked p99 is 0.55 ms at 39k
// points, inside the 1 ms target, and 1.24 ms at 173k, past it (0.74 ms split).
inline constexpr std::size_t kSplitSearchPoints = 100'000;
// Up to this many index points, the engine keeps the full-joint scan of the pool's second
// search (QueryOptions::scan_pool; 8 bytes of sums + 96 of projected joints per point, about
// 11 ms of Init on the default bundle). The scan visits every point (about 0.2 ms CPU at 39k
// points), so on bigger bundles it would cost more than the query's budget: there the pool is
// the descriptor's alone, whatever scan_pool says.
inline constexpr std::size_t kScanPoolMaxPoints = 100'000;

// A sketch ready for search: the selected dimensions of its descriptor in each labelling,
// expressed in the engine's internal basis (see Engine::Rotate).
struct SketchQuery {
  std::array<std::array<float, kFeatureDimensionCount>, kLabellingCount> features;
  // The labelled 2D joints, for the re-ranking stage. PrepareQuery fills them;
  // SetQueryFeatures (features made elsewhere) clears has_joints, and such queries are ranked
  // by descriptor distance whatever the options say.
  SketchJoints joints;
  bool has_joints = false;
};

struct Candidate {
  std::uint32_t point = 0;  // index point in the bundle
  int keypose = 0;
  int motion = 0;
  int view = 0;       // 1..8
  float distance = 0;  // Euclidean, over the selected dimensions
  int labelling = 0;   // which of the four labellings matched (0 = as drawn)
  // The fine measure (RETRIEVAL.md; FitPosture), when the candidate was re-ranked: RMS joint
  // distance plus kBoneWeight x the across-bone error, over the sketch's unfolded body height
  // at the fitted view, else -1. With re-ranking,
  // `labelling` is the one that fitted best.
  float fine = -1;
  float azimuth = 0, elevation = 0;  // the fitted view, radians (re-ranked only)
};

struct QueryOptions {
  enum class RankMethod : std::uint8_t {
    kDescriptor,  // the paper: nearest by descriptor distance
    kReranked,    // the `pool` nearest points, re-ranked by the fine measure
  };
  int top_k = 4;                 // 1..kMaxTopK
  bool distinct_motions = true;  // at most one candidate per motion (the best)
  bool brute_force = false;      // scan every float row (the reference); overrides `index`
  IndexMethod index = IndexMethod::kAuto;  // which exact search (same results, speed differs)
  RankMethod method = RankMethod::kReranked;
  int pool = 64;  // top_k..kMaxPool: how many nearest entries by descriptor are re-ranked
  bool pool_per_keypose = true;  // one pool entry per key posture (its nearest view); else points
  // Entries of a second search that join the pool before the fine measure: the best
  // `scan_pool` key postures by the similarity residual of all 12 joints at their database
  // views (PartialMatcher::QueryKeyposes, a scan of every point), at most `scan_per_motion` of
  // one motion (0: no cap), those the descriptor pool already holds left out. At most
  // kMaxPool - pool; 0 is the descriptor pool alone, and so is any bundle of more than
  // kScanPoolMaxPoints points.
  int scan_pool = 32;  // RETRIEVAL.md, "The pool's second search"
  int scan_per_motion = 0;
  // How the re-ranked candidates are ordered: by fit alone (sigma 0), or the consensus of the
  // candidates that fit about equally well first (consensus.h).
  ConsensusParams consensus;
};

// A user's choice among a sketch's candidates, pinning that sketch to that index point.
struct Pick {
  int sketch = 0;
  std::uint32_t point = 0;
};

struct SequenceOptions {
  int top_k = 4;                  // motions returned, 1..kMaxTopK
  int candidates_per_sketch = 64;  // nearest index points taken per sketch (several per motion)
  IndexMethod index = IndexMethod::kAuto;  // which exact search (same results, speed differs)
  // A sketch counts as found in a motion when its distance there is at most this times the
  // distance of its candidates_per_sketch-th nearest point overall; the motions of those
  // points are the ones searched. 1.15 (1.1 before): RETRIEVAL.md "Sequences".
  double found_slack = 1.15;
  // At most this many points found per sketch, the nearest (by distance, then point): a sketch
  // far from every point has a wide radius that holds much of the index, and the cap keeps
  // its cost bounded (RETRIEVAL.md "Sequences"). 0: no cap. 512 since the scan's key
  // postures (scan_found) join the found points (768 before).
  int found_cap = 512;
  // Within a motion where some sketch is found, a sketch (with joints, not pinned by a pick)
  // also counts as found at any key posture view of that motion where its fine error is at
  // most this. A drawn posture of the source motion often lies just past the descriptor
  // radius while the motion's other sketches are found (RETRIEVAL.md "Sequences"). 0: off.
  float complete_fine = 0.0f;
  // Per sketch with joints (not pinned by a pick), the best `scan_found` key postures by the
  // full-joint scan (PartialMatcher::QueryKeyposes, the pool's second search) also count as
  // found, each at its best database view, whatever its descriptor distance: the scan's
  // measure is close to the fine one, so it finds the drawn posture where the descriptor's
  // radius misses it (RETRIEVAL.md "Sequences"). 0..kMaxPool; 0 (and any bundle without the
  // scan, above kScanPoolMaxPoints points): the radius alone. 64: chosen on rerank_experiment
  // seeds 7 and 11.
  int scan_found = 64;
  // Which database views the sketches of one match may take: kSame, one view for all;
  // kNeighbours, each the previous one's or next to it (a chain may drift around the circle);
  // kOneCamera, two neighbouring views for all, those the one camera's azimuth lies between
  // (RETRIEVAL.md "Sequences").
  enum class ViewRule : std::uint8_t { kSame, kNeighbours, kOneCamera };
  ViewRule views = ViewRule::kNeighbours;
  // kDescriptor (the paper, as first built): the motions of each sketch's
  // candidates_per_sketch nearest points, scored by descriptor distance. kReranked: every
  // motion where some sketch is found (an exact range search), each found sketch scored by
  // the fine measure (sketches without joints keep their descriptor distance).
  QueryOptions::RankMethod method = QueryOptions::RankMethod::kReranked;
};

struct SequenceMatch {
  int motion = 0;
  int matched = 0;         // sketches found in order; == the sketch count for a full match
  float cost = 0;          // summed distance (or fine measure) of the matched sketches
  std::array<int, kMaxSequence> keypose;  // per sketch; -1 when that sketch was not found
  std::array<int, kMaxSequence> view;
  std::array<float, kMaxSequence> distance;
};

enum class QueryStatus : std::uint8_t {
  kOk = 0,
  kNonFinite,
  kBadOptions,
  kTooManySketches,
  kTooManyPicks,  // more than kMaxSequence picks
  kBadScratch,    // the scratch was not made for this engine's bundle (MakeScratch())
};
const char* QueryStatusMessage(QueryStatus status);

class Engine;
class PartialMatcher;

// Checks that `bundle` stores its points as FORMAT.md orders them (point id = key posture * 8
// + view - 1) and gives each point's motion; fails saying which point is not (allocates).
Result<std::vector<std::int32_t>> MapPointsToMotions(const Bundle& bundle);

// Working memory of one sequence query at a time: per sketch, the points found and the costs
// of the motion being scored. Made by Engine::MakeScratch() (allocates, sized to the bundle:
// about 64 bytes per index point, 1.2 MB for the default bundle); owned by the caller, who
// keeps one per thread and passes it to every query.
class QueryScratch {
 public:
  QueryScratch() = default;  // empty: fits no engine until assigned from MakeScratch()

 private:
  friend class Engine;

  int max_keyposes_ = 0;  // the longest motion it fits
  std::size_t points_ = 0, motions_ = 0;  // the bundle it fits
  std::vector<float> cost_, best_;
  std::vector<std::int32_t> back_;
  // The exact search (kReranked): per sketch, the points found (sorted after the search) and
  // their squared descriptor distances (infinite elsewhere; reset after each query).
  std::vector<std::uint32_t> found_;
  std::array<int, kMaxSequence> found_count_{};
  std::vector<float> found_d2_;
  std::vector<std::uint8_t> motion_mask_;  // per motion: which sketches are found there
  // Per motion found (kReranked): a lower bound on its match (the DP over FitLowerBound's
  // costs) and where its points start in each sketch's list.
  struct MotionBound {
    int motion = 0, matched = 0;
    float cost = 0;
    std::array<int, kMaxSequence> start{};
    std::array<float, kMaxSequence> least{};  // each sketch's least bound there (or infinity)
  };
  std::vector<MotionBound> bounds_;
};

class Engine {
 public:
  // Readies the search over `bundle` (not copied: it must outlive the engine): the bundle's
  // stored search index when it has a sound one (index_origin() "stored"), else one built
  // from its points. Fails when the bundle's points are not stored as FORMAT.md orders them.
  // `index_options.tree` also builds the k-d tree (benchmarks; the scan is faster), and so
  // always builds; `index_options.search_threads` 2 splits the posture queries' scans over a
  // helper thread (large bundles; sequence queries search on the calling thread alone).
  Status Init(const Bundle* bundle, const IndexBuildOptions& index_options = {});
  // "stored", or "built" with why a stored index was not used ("built: ...").
  const std::string& index_origin() const { return index_origin_; }
  // The search state, as the builder stores it in a bundle (FORMAT.md "Search index").
  std::shared_ptr<const StoredSearch> ExportSearch() const;

  QueryStatus PrepareQuery(const Posture2D& sketch, SketchQuery* out) const;

  // For features computed elsewhere (baselines, tools): writes labelling `labelling` of `out`
  // from `features`, the bundle's dims values in the bundle's order (as Bundle::features).
  void SetQueryFeatures(int labelling, const float* features, SketchQuery* out) const;

  // The best top_k candidates, nearest first; returns how many were found.
  int QueryPosture(const SketchQuery& query, const QueryOptions& options,
                   std::span<Candidate> out) const;

  // Scratch for QuerySequence on this engine (allocates; call once per thread after Init).
  QueryScratch MakeScratch() const;

  // Motions containing the sketches in order, full matches first, then by cost; partial
  // matches (matched < sketches.size()) only fill the list when fewer full ones exist.
  // At most kMaxSequence picks. `scratch` must come from this engine's MakeScratch() (or
  // one at least as large); it is overwritten, so one scratch serves one query at a time.
  // Returns how many were written; *status explains a 0 caused by bad input.
  int QuerySequence(std::span<const SketchQuery> sketches, std::span<const Pick> picks,
                    const SequenceOptions& options, QueryScratch& scratch,
                    std::span<SequenceMatch> out, QueryStatus* status) const;

  const Bundle& bundle() const { return *bundle_; }
  const PostureIndex& index() const { return index_; }
  // The full-joint scan of the pool's second search (a PartialMatcher over this bundle, so the
  // kiosk's provisional candidates may share it); null above kScanPoolMaxPoints points.
  const PartialMatcher* scan() const { return scan_.get(); }
  int MotionOfPoint(std::uint32_t point) const { return point_motion_[point]; }
  // The fine measure of `query` (which must have joints) at index point `point`: the best fit
  // of its key posture near its view. For tests and tools; QueryPosture uses the same code.
  ViewFit FineFit(const SketchQuery& query, std::uint32_t point) const;

 private:
  // QuerySequence's stages, in order.
  QueryStatus ValidateSequence(std::span<const SketchQuery> sketches, std::span<const Pick> picks,
                               const SequenceOptions& options, const QueryScratch& scratch) const;
  // The motions to score (sorted, unique) and each sketch's squared "found" radius.
  int CandidateMotions(std::span<const SketchQuery> sketches, std::span<const Pick> picks,
                       const SequenceOptions& options, std::span<float, kMaxSequence> radius_sq,
                       std::span<int> motions) const;
  // scratch.cost_[sketch][cell]: the sketch's distance at each (key posture, view) of motion
  // m, infinite where it is not found (or a pick pins it elsewhere).
  void SketchCosts(const BundleMotion& m, std::span<const SketchQuery> sketches,
                   std::span<const Pick> picks, std::span<const float, kMaxSequence> radius_sq,
                   QueryScratch& scratch) const;
  // kReranked's stages: every point within each sketch's radius (scratch.found_), and the
  // costs of motion m from them.
  void FindAll(std::span<const SketchQuery> sketches, std::span<const Pick> picks,
               const SequenceOptions& options, QueryScratch& scratch) const;
  // SequenceOptions::scan_found: the scan's best `keyposes` key postures for `sketch` join its
  // found points (`count` of them in `found`, their squared distances in `d2`).
  void AddScanFound(const SketchQuery& sketch, int keyposes, float* d2, std::uint32_t* found,
                    int* count) const;
  // With `lower`, each found cell's cost is FitLowerBound's for its key posture, a lower bound
  // on the fine measure that FoundCosts gives it otherwise, and limit[i] gets sketch i's
  // least; else a cell whose fit is not below limit[i] is left out (infinite). The sketches
  // of `complete` (a bit each) are also found at every other cell of m whose fine error is at
  // most `complete_fine` (SequenceOptions::complete_fine).
  void FoundCosts(const BundleMotion& m, std::span<const SketchQuery> sketches, bool lower,
                  std::uint32_t complete, float complete_fine,
                  std::array<float, kMaxSequence>& limit, std::array<int, kMaxSequence>& cursor,
                  QueryScratch& scratch) const;
  // The least-cost ordered match of the sketches in motion `motion` (DP over its key
  // postures); false when no sketch is found there. *total (if given): the DP's least total,
  // each sketch left out counted as kSkip.
  bool BestOrderedMatch(int motion, int sketch_count, const SequenceOptions& options,
                        QueryScratch& scratch, SequenceMatch* match, float* total = nullptr) const;

  // The re-ranking stage of QueryPosture.
  int QueryReranked(const SketchQuery& query, const QueryOptions& options, int k,
                    std::span<Candidate> out) const;

  // Squared distance from a query's best labelling to one index point.
  float BestDistSq(const SketchQuery& q, std::uint32_t point, int* labelling) const;
  // Selected features (bundle order) -> the index's basis: centred on the points' mean and
  // projected on their principal axes, largest variance first. Distances are unchanged (the
  // basis is orthonormal), but the first coordinates carry most of the spread, so the k-d
  // tree's splits prune more and partial distances pass the current worst sooner. Points and
  // queries go through this one function, so equal features give bitwise-equal coordinates.
  void Rotate(const float* in, float* out) const;
  // Init's two ways to the search state: the principal axes and the index made from the
  // points, or a stored one taken after checking it against the bundle (failing with why not).
  Status BuildSearch(const IndexBuildOptions& index_options);
  Status AdoptSearch(const StoredSearch& stored, const IndexBuildOptions& index_options);

  const Bundle* bundle_ = nullptr;
  DescriptorQuantiser quantiser_;
  SelectedDescriptorPlan selected_;  // the bundle's dims, for PrepareQuery
  // The sampled points' mean (dims) and principal axes (row i = axis i, rows padded to a
  // multiple of 8 with zeros), for Rotate. The index holds the rotated points.
  std::vector<float> mean_, basis_;
  PostureIndex index_;
  std::vector<std::int32_t> point_motion_;
  std::vector<PoseShape> shapes_;  // per key posture, for the fine measure
  // The full-joint scan of the pool's second search (QueryOptions::scan_pool). Shared, so the
  // engine stays copyable with partial.h (which needs this header) declared only.
  std::shared_ptr<const PartialMatcher> scan_;
  int max_keyposes_ = 0;
  std::string index_origin_;
};

// Opens the bundle at PATH into `bundle` and readies `engine` on it, as the kiosk does: the
// scan split over two threads from kSplitSearchPoints on, and the bundle read without a second
// copy of its points' features when its stored search index passes the reader's checks
// (BundleLoadOptions::all_features false; FORMAT.md "Loading without every point's features").
// When the engine then refuses that index, the bundle is read again in full and the engine
// builds its own. Errors: "PATH: what", LoadBundle's or the engine's.
Status LoadForSearch(const std::string& path, BundleLoadOptions load_options, Bundle* bundle,
                     Engine* engine);

}  // namespace sketchmo
