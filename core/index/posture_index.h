// SPDX-License-Identifier: MIT
// Nearest-neighbour search over the bundle's index points, behind this one header: a quantised
// scan (the default, see INDEX.md), a nanoflann k-d tree (Debian ships nanoflann 1.4.3; nothing
// else in sketchmo includes it) and a brute-force scan of the float rows, the reference in tests
// and benchmarks. All three offer a sink every point the brute-force scan offers, with bitwise
// equal distances: they share one float distance function over the same stored rows.
//
// Build() and Adopt() allocate (once, at bundle load), and start the helper thread of split
// searches when asked to. The searches do not allocate: their state lives on the caller's stack
// and in its sinks, so any number of threads may search one index at once, each with its own
// sinks (one split search at a time gets the helper; the others search alone).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "core/result/result.h"

namespace sketchmo {
namespace index_internal {
struct SplitScan;  // what the two parts of a split search share (posture_index.cc)
}

// Receives candidate points during a search. The search skips every point whose squared
// distance is not below WorstDistSq(), so a sink that keeps "the best k of something" makes
// the search exact for that something (e.g. k distinct motions).
class ResultSink {
 public:
  virtual ~ResultSink() = default;
  virtual void Add(float dist_sq, std::uint32_t point) = 0;
  virtual float WorstDistSq() const = 0;
  // The same bound for one point, which may be tighter: a sink that keeps one entry per key
  // posture refuses a point whose key it already holds nearer. The scan asks before refining
  // a point in float, so the points it would refuse cost no distance (exact either way). It
  // may depend on the point, not on the query (SetQuery): the scan asks once for all of a
  // point's queries, again only after an Add.
  virtual float WorstDistSqFor(std::uint32_t /*point*/) const { return WorstDistSq(); }
  // SearchMany calls this before offering a point for query `query` (its place in the span).
  virtual void SetQuery(int /*query*/) {}
};

enum class IndexMethod : std::uint8_t {
  kAuto,        // the quantised scan (measured fastest at every bundle size, INDEX.md)
  kScan,        // the quantised scan with exact refinement
  kTree,        // the k-d tree (only when built with IndexBuildOptions::tree; else the scan)
  kBruteForce,  // every float row, the reference
};

struct IndexBuildOptions {
  bool tree = false;  // also build the k-d tree (seconds at 750k points; benchmarks, tests)
  // The scan's kernel: the best this machine runs (AVX2, else SSE2), or a lesser one (tests
  // compare them).
  enum class Kernel : std::uint8_t { kBest, kSse2, kPortable } kernel = Kernel::kBest;
  // 2: start a helper thread that takes part in SearchManySplit's scans (it costs a wake-up
  // per search and about a third more CPU; INDEX.md "Two threads"). 1: none, SearchManySplit
  // searches alone.
  int search_threads = 1;
};

// What Build computes from the points (INDEX.md), as a bundle may store it
// (core/bundle/FORMAT.md "Search index"), so that opening a bundle does not compute it again.
// An index searches the image it made (Build) or one it was given (Adopt): shared, not copied.
struct IndexImage {
  static constexpr std::uint32_t kVersion = 1;  // of this layout; readers rebuild another
  static constexpr int kCodedDims = 48;         // PostureIndex::kCodeDims + kExtraCodeDims
  std::size_t points = 0;
  int dims = 0;
  std::vector<float> rows;                         // points x dims, in storage order
  std::vector<std::uint32_t> order;                // the point each row holds
  std::array<std::vector<std::uint8_t>, 3> tiers;  // the scan's codes, by tier
  std::vector<float> boxes;                        // per block, then per group
  std::array<float, kCodedDims> low{};             // each coded dimension's lowest value
  float step = 1;                                  // one cell's width
};

class PostureIndex {
 public:
  PostureIndex();
  ~PostureIndex();
  PostureIndex(const PostureIndex&) = delete;
  PostureIndex& operator=(const PostureIndex&) = delete;

  // Indexes n points of `dims` floats each (row-major), keeping its own copy of them. Fails
  // when dims is outside [1, kMaxDims], n is 0, or a value is not finite.
  Status Build(const float* data, std::size_t n, int dims, const IndexBuildOptions& options = {});
  // The same, taking `data` (n * dims floats) over as its own storage, reordered in place: a
  // caller that made the rows for the index alone spares a copy (at bundle load every fresh
  // page costs a fault, a third of Engine::Init's time on the default bundle before).
  Status Build(std::vector<float>&& data, std::size_t n, int dims,
               const IndexBuildOptions& options = {});
  // Searches `image` (kept alive, never copied) after checking it as untrusted input: sizes,
  // `order` a permutation, every row value finite, every code a code, every box the box of its
  // rows, and the codes of an even sample of rows those of their values. Fails saying why
  // (the caller then builds). Not with options.tree (a stored image has no tree).
  Status Adopt(std::shared_ptr<const IndexImage> image, const IndexBuildOptions& options = {});
  // The image searched (to store it), or null before Build/Adopt.
  const std::shared_ptr<const IndexImage>& image() const { return image_; }

  // Exact search: every point closer than the sink's worst is offered.
  void Search(const float* query, ResultSink& sink, IndexMethod method = IndexMethod::kAuto) const;
  // The same result by scanning every float row.
  void SearchBruteForce(const float* query, ResultSink& sink) const {
    Search(query, sink, IndexMethod::kBruteForce);
  }
  // Up to kMaxQueries queries into one sink, as if searched one after the other, calling
  // sink.SetQuery(i) before each offer for queries[i]. The scan reads the points once for all
  // of them (the engine's four left/right labellings).
  static constexpr int kMaxQueries = 4;
  void SearchMany(std::span<const float* const> queries, ResultSink& sink,
                  IndexMethod method = IndexMethod::kAuto) const;
  // The same search over this thread and the helper thread (search_threads 2), each offering
  // its part of the points to its own sink (`first` here, `second` there) and pruning by the
  // least worst of the two: a point is skipped only when it is beyond one sink's k-th, so the
  // answer of a k-best sink is the k best of what the two sinks hold (the caller merges them;
  // core/retrieval's BestSink::Merge says why). Searches with `first` alone, leaving `second`
  // untouched, without a helper, when another split search has it, or for the brute force or
  // the tree. Returns how many groups of blocks the helper scanned (benchmarks, tests).
  std::size_t SearchManySplit(std::span<const float* const> queries, ResultSink& first,
                              ResultSink& second, IndexMethod method = IndexMethod::kAuto) const;
  // 2 with a helper thread, else 1.
  int search_threads() const;

  // Point `point`'s row (the `dims` values given to Build).
  const float* Point(std::uint32_t point) const {
    return &image_->rows[static_cast<std::size_t>(row_of_[point]) * dims_];
  }
  std::size_t size() const { return n_; }
  int dims() const { return dims_; }
  bool has_tree() const { return tree_ != nullptr; }
  // Which scan kernel this index runs ("avx2", "sse2" or "portable"), for benchmarks.
  const char* scan_kernel() const;
  static constexpr int kMaxDims = 805;  // the 2GPD and the joint coordinates (descriptor.h)

  // The scan's code blocks: kBlockPoints points, their first kCodeDims + kExtraCodeDims
  // coordinates as 7-bit cell numbers, two dimensions of one point side by side, in three
  // tiers (INDEX.md).
  static constexpr int kBlockPoints = 16;
  static constexpr int kCodeDims = 16;
  static constexpr int kExtraCodeDims = 32;

 private:
  struct Tree;
  struct Helper;
  // The scan, or one part of a split scan (`split` shared by both); returns the groups visited.
  std::size_t ScanMany(std::span<const float* const> queries, ResultSink& sink,
                       index_internal::SplitScan* split) const;
  void BruteForceMany(std::span<const float* const> queries, ResultSink& sink) const;

  // Makes head_, row_of_ and the kernel choice for image_.
  void Use(std::shared_ptr<const IndexImage> image, const IndexBuildOptions& options);

  std::unique_ptr<Tree> tree_;
  // The rows, codes and boxes. The scan: each tier holds ceil(n / kBlockPoints) blocks of its
  // dims' codes. A coordinate x of a coded dimension d lies in [low[d] + c step,
  // low[d] + (c + 1) step) for its code c; a query coordinate outside the range takes the
  // nearest end cell.
  std::shared_ptr<const IndexImage> image_;
  std::vector<float> head_;             // each row's first dims again, packed (see the .cc)
  std::vector<std::uint32_t> row_of_;   // row of each point
  bool avx2_ = false, sse2_ = false;
  std::size_t n_ = 0;
  int dims_ = 0;
  std::unique_ptr<Helper> helper_;  // last: stopped before the rest goes
};

}  // namespace sketchmo
