// SPDX-License-Identifier: MIT
#include "core/index/posture_index.h"

#include <nanoflann.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <system_error>
#include <thread>
#include <variant>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define SKETCHMO_X86 1
#endif

namespace sketchmo {
namespace index_internal {

// The least worst distance that any part of a split search has had, as the bits of a float
// >= 0 (which order as the floats do). Each part tightens it with its own sink's worst and
// prunes by the least of the two: every value it ever holds is a bound the answer is within
// (see SearchManySplit), so reading a stale one is only less pruning, and relaxed order will do.
class SharedWorst {
 public:
  float Load() const { return std::bit_cast<float>(bits_.load(std::memory_order_relaxed)); }
  void Tighten(float worst) {
    const std::uint32_t b = std::bit_cast<std::uint32_t>(worst);
    std::uint32_t held = bits_.load(std::memory_order_relaxed);
    while (b < held && !bits_.compare_exchange_weak(held, b, std::memory_order_relaxed)) {
    }
  }

 private:
  std::atomic<std::uint32_t> bits_{
      std::bit_cast<std::uint32_t>(std::numeric_limits<float>::infinity())};
};

// What the two parts of a split search share, on the caller's stack: the next ranked group
// position to take (VisitBlocks), the worst, and what the helper did (written by the helper,
// read by the caller after it has left the search).
struct SplitScan {
  std::atomic<std::size_t> next{0};
  SharedWorst worst;
  std::size_t helper_groups = 0;
};

}  // namespace index_internal

namespace {

// The dataset as nanoflann sees it: n points of `padded` dims, reading zeros past `dims`.
// Point i's row is data + row[i] * dims: the caller's order while the tree is built, then the
// index's own copy in leaf order, so that a leaf's points are read from consecutive memory.
// Read-only once built: any number of searches may read it at once.
struct Dataset {
  const float* data = nullptr;
  const std::uint32_t* row = nullptr;  // null: the identity
  std::size_t n = 0;
  int dims = 0;
  const float* head = nullptr;  // after the build: kHead values per row, see PartialDistSq
  std::size_t Row(std::size_t i) const { return row ? row[i] : i; }
  std::size_t kdtree_get_point_count() const { return n; }
  float kdtree_get_pt(std::size_t i, std::size_t d) const {
    return d < static_cast<std::size_t>(dims) ? data[Row(i) * dims + d] : 0.0f;
  }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const {
    return false;
  }
};

// One search's state, on the searching thread's stack: the query padded with zeros to the
// tree's dimension, followed by the current worst squared distance. nanoflann hands the metric
// only the query pointer, so the worst travels in the same array, at kWorstSlot past every
// supported dimension; the metric reads it there to stop distances early (see EarlyExitL2)
// without calling the sink for every point, and nothing shared is written.
constexpr int kWorstSlot = PostureIndex::kMaxDims;
using SearchState = std::array<float, kWorstSlot + 1>;

// nanoflann's result-set protocol, forwarded to our sink.
struct SinkAdaptor {
  ResultSink* sink;
  SearchState* state;
  bool addPoint(float dist, std::uint32_t index) {
    sink->Add(dist, index);
    (*state)[kWorstSlot] = sink->WorstDistSq();
    return true;
  }
  float worstDist() const { return (*state)[kWorstSlot]; }
  bool full() const { return true; }
};

// Squared L2 over the real dims, stopping as soon as the partial sum passes the search's
// current worst: a point that far can no longer be a result, and nanoflann 1.4.3 only keeps
// points below the worst. Padded dims are zero on both sides. The first kHead dims are read
// from `head` (the same values as the row's, packed densely): with the points in principal
// axes about 95% of the distances stop there (counted on the default bundle), so most of a
// search touches 32 bytes per point instead of a whole row.
constexpr int kHead = 8;

float PartialDistSq(const float* a, const float* head, const float* row, int dims, float worst) {
  float r = 0;
  int d = 0;
  if (dims >= kHead) {
    for (int i = 0; i < kHead; ++i) {
      const float diff = a[i] - head[i];
      r += diff * diff;
    }
    if (r >= worst) return r;
    d = kHead;
  }
  for (; d + 8 <= dims; d += 8) {
    float block = 0;
    for (int i = 0; i < 8; ++i) {
      const float diff = a[d + i] - row[d + i];
      block += diff * diff;
    }
    r += block;
    if (r >= worst) return r;
  }
  for (; d < dims; ++d) r += (a[d] - row[d]) * (a[d] - row[d]);
  return r;
}

struct EarlyExitL2 {
  using ElementType = float;
  using DistanceType = float;
  const Dataset& dataset;
  explicit EarlyExitL2(const Dataset& d) : dataset(d) {}
  // `a` is always a SearchState's data (PostureIndex::Search passes nothing else).
  float evalMetric(const float* a, std::uint32_t index, std::size_t) const {
    const std::size_t row = dataset.Row(index);
    return PartialDistSq(a, dataset.head + row * kHead, dataset.data + row * dataset.dims,
                         dataset.dims, a[kWorstSlot]);
  }
  template <typename U, typename V>
  float accum_dist(const U a, const V b, std::size_t) const {
    return (a - b) * (a - b);
  }
};

template <int kDim>
using KdTree = nanoflann::KDTreeSingleIndexAdaptor<EarlyExitL2, Dataset, kDim, std::uint32_t>;

// Supported compile-time sizes; a bundle's dims is padded up to the first that fits.
constexpr int kSizes[] = {16, 32, 64, 81, 96, 128, 256, PostureIndex::kMaxDims};


// ---- The quantised scan (INDEX.md) ----
//
// Each of a point's first 48 coordinates (fewer if it has fewer) is stored as 2c, c its 7-bit
// cell: the value x lies in [low + c step, low + (c + 1) step), one step for all of them. A
// query coordinate q gets its half cell h, q in [low + h step/2, low + (h + 1) step/2)
// (clamped to 0..255). In half steps, then,
//   |q - x| > max(0, 2c - (h + 1), (h - 2) - 2c)        (the gap g)
// for every real q and x in those cells, and still for a clamped h (checked at both ends:
// h + 1 is capped at 255 >= 2c, h - 2 at 0). The kernels compute g with two saturating byte
// subtractions (one of them is always 0), cap it at 127 (maddubs reads a signed byte; a smaller
// gap is still a bound), and sum L = sum g^2 in saturating 16 bits, so (step/2)^2 L is a lower
// bound on the squared distance. A point is skipped only when (step/2)^2 L exceeds the sink's
// worst by a margin (kBoundMargin) far larger than the float distance's rounding; every other
// point gets the float distance of the brute-force scan, so the scan offers what the
// brute-force scan offers, at bitwise equal distances. Block and group boxes (exact float
// bounds, same margin) skip whole blocks before their codes are read.

constexpr int kBlock = PostureIndex::kBlockPoints;
// Three tiers of codes per block, each its own array: the first 4 coded dimensions (one cache
// line per block: most blocks are ruled out there, so the scan streams 4 bytes per point),
// the next 12, and the next 32 (only when the points have more than 16 dimensions).
constexpr int kTiers = 3;
constexpr int kTierDims[kTiers] = {4, 12, 32};
constexpr int kTierFirstDim[kTiers] = {0, 4, 16};
constexpr int kAllCodes = 48;
constexpr int kAllPairs = kAllCodes / 2;
constexpr int kPairBytes = 2 * kBlock;  // one pair of dimensions of a block's points
static_assert(kTierFirstDim[2] + kTierDims[2] == kAllCodes &&
              kAllCodes == PostureIndex::kCodeDims + PostureIndex::kExtraCodeDims);
int TierOf(int d) { return d < kTierFirstDim[1] ? 0 : d < kTierFirstDim[2] ? 1 : 2; }

// The tiers' arrays, and where things are in them.
struct Codes {
  const std::uint8_t* tier[kTiers];
  std::size_t blocks;
  int pairs;  // pairs coded (8, or 24 with the third tier)
  // Pair j of block b: 32 bytes, (dim 2j, dim 2j+1) of each of the block's points in turn.
  const std::uint8_t* Pair(std::size_t b, int j) const {
    const int t = TierOf(2 * j);
    return tier[t] + b * kBlock * kTierDims[t] + (2 * j - kTierFirstDim[t]) / 2 * kPairBytes;
  }
};
// Where the code of dimension d < kAllCodes of a block's point p is, in its block of its tier.
std::size_t CodeAt(int d, std::size_t p) {
  const int e = d - kTierFirstDim[TierOf(d)];
  return static_cast<std::size_t>(e / 2) * kPairBytes + 2 * p + e % 2;
}
constexpr int kMaxCode = 127;  // 7 bits: 2c fits a byte
// Float distances of at most 805 terms err by a relative 805 * 2^-23 < 1e-4 (each difference,
// square and partial sum rounds once); 1e-3 is ten times that.
constexpr double kBoundMargin = 1e-3;
constexpr std::uint32_t kNoPruning = 65536;  // above every (saturated) 16-bit L
// Bounding boxes over the first kBoxDims coordinates, per block and per group of kGroupBlocks
// blocks, let the scan skip blocks without reading their codes; the points are stored in an
// order that keeps near points in the same block (PartitionOrder), so the boxes are small.
constexpr int kBoxDims = 4;
constexpr std::size_t kGroupBlocks = 32;

std::uint8_t CellOf(double v, double low, double step, int max_cell = kMaxCode) {
  const double c = std::floor((v - low) / step);
  if (!(c >= 0)) return 0;  // below the range, or NaN (whose distance is never offered)
  return static_cast<std::uint8_t>(std::min(c, static_cast<double>(max_cell)));
}

using index_internal::SplitScan;

// Four floats, one per query (GCC's vector extension: SSE on x86-64, NEON on ARM).
using BoxLanes = float __attribute__((vector_size(16)));
static_assert(kBoxDims == 4 && PostureIndex::kMaxQueries == 4);

// One search's scan state, on the caller's stack.
struct ScanState {
  std::span<const float* const> queries;
  const float* rows;
  const float* head;
  const std::uint32_t* order;
  int dims;
  std::size_t n;
  double inv_step_sq;  // (1 + kBoundMargin) / (step / 2)^2: L counts half cells
  ResultSink* sink;
  const float* box;  // per block then per group: kBoxDims lows, then kBoxDims highs
  std::size_t blocks;
  Codes codes;
  // The queries' first kBoxDims coordinates, dimension by dimension, a query per lane (query 0
  // again in unused lanes, zeros past dims): the box bounds of all queries at once.
  std::array<BoxLanes, kBoxDims> box_query;
  SplitScan* split = nullptr;   // shared with the other part of a split search, else null
  float worst = 0;              // the sink's worst, or the shared one when that is less
  std::uint32_t threshold = 0;  // skip a point whose L >= threshold
  float box_limit = 0;          // skip a box whose float lower bound is above this
  std::size_t groups_visited = 0;

  // After the sink has changed.
  void UpdateWorst() {
    float w = sink->WorstDistSq();
    if (split) {
      split->worst.Tighten(w);
      w = std::min(w, split->worst.Load());
    }
    SetWorst(w);
  }
  // Takes the other part's worst when it is less.
  void Refresh() {
    if (!split) return;
    const float w = split->worst.Load();
    if (w < worst) SetWorst(w);
  }
  void SetWorst(float w) {
    worst = w;
    const double t = std::ceil(static_cast<double>(worst) * inv_step_sq);
    threshold = t < kNoPruning ? static_cast<std::uint32_t>(t) : kNoPruning;
    box_limit = static_cast<float>(worst * (1 + kBoundMargin));
  }

  // Whether box `at` (kBoxDims lows, then highs) may hold a point nearer than the worst for
  // some query: its float lower bound (rounding far below kBoundMargin) against box_limit.
  bool BoxIn(std::size_t at) const {
    const auto in = BoxBounds(at) <= box_limit;
    return (in[0] | in[1] | in[2] | in[3]) != 0;
  }
  // The float lower bounds of box `at` for each query (its squared distance over kBoxDims; a
  // coordinate the points lack spans everything, so adds 0).
  BoxLanes BoxBounds(std::size_t at) const {
    const float* lo = box + at * 2 * kBoxDims;
    const float* hi = lo + kBoxDims;
    BoxLanes lb = {0, 0, 0, 0};
    for (int d = 0; d < kBoxDims; ++d) {
      const BoxLanes below = lo[d] - box_query[d], above = box_query[d] - hi[d];
      const BoxLanes gap = below > 0 ? below : above > 0 ? above : 0;
      lb += gap * gap;
    }
    return lb;
  }
  // Their least.
  float BoxBound(std::size_t at) const {
    const BoxLanes lb = BoxBounds(at);
    return std::min(std::min(lb[0], lb[1]), std::min(lb[2], lb[3]));
  }

  // The block starting at `first_row`, with L[q][i] for query q and the block's point i:
  // the float distance of every (point, query) whose L is below the current threshold.
  void Refine(std::size_t first_row, const std::uint16_t (&L)[PostureIndex::kMaxQueries][kBlock]) {
    const std::size_t end = std::min(first_row + kBlock, n);
    for (std::size_t row = first_row; row < end; ++row) {
      const std::size_t i = row - first_row;
      // The point's limit, asked once for all its queries until the sink changes. (At most
      // worst: a split search's shared worst may be below the sink's own.)
      float limit = -1;
      for (std::size_t q = 0; q < queries.size(); ++q) {
        if (L[q][i] >= threshold) continue;
        sink->SetQuery(static_cast<int>(q));
        if (limit < 0) limit = std::min(sink->WorstDistSqFor(order[row]), worst);
        const float d2 = PartialDistSq(queries[q], head + row * kHead, rows + row * dims, dims,
                                       limit);
        if (d2 < limit) {
          sink->Add(d2, order[row]);
          UpdateWorst();
          limit = -1;
        }
      }
    }
  }
};

// The query's cells, repeated for the kernels: pair j of query q is the bytes (Q[2j], Q[2j+1]).
struct QueryCells {
  std::array<std::array<std::uint16_t, kAllPairs>, PostureIndex::kMaxQueries> above{}, below{};
};

// Groups ranked at once: their bounds and numbers on the stack (32 KB); a larger index is
// ranked in runs of this many groups.
constexpr std::size_t kRankedGroups = 4096;

// Groups [first, end) as keys nearest first: the box bound (the least over the queries, as its
// bits: a float >= 0 orders as its bits do) above, the group number below. Every key differs,
// so the two parts of a split search, ranking the same groups, get the same list.
void RankGroups(const ScanState& state, std::size_t first, std::size_t end, std::uint64_t* ranked) {
  for (std::size_t g = first; g < end; ++g) {
    const float lb = state.BoxBound(state.blocks + g);
    ranked[g - first] = static_cast<std::uint64_t>(std::bit_cast<std::uint32_t>(lb)) << 32 | g;
  }
  std::sort(ranked, ranked + (end - first));
}

// Group g's blocks whose boxes are in, their first two tiers fetched ahead (the blocks
// visited are scattered, so a cache miss per tier would otherwise stall every block).
template <class BlockFn>
inline void VisitGroup(ScanState& state, std::size_t g, BlockFn&& block) {
  ++state.groups_visited;
  std::size_t in[kGroupBlocks];
  std::size_t count = 0;
  const std::size_t end = std::min(state.blocks, (g + 1) * kGroupBlocks);
  for (std::size_t b = g * kGroupBlocks; b < end; ++b) {
    if (!state.BoxIn(b)) continue;
    in[count++] = b;
    __builtin_prefetch(state.codes.Pair(b, 0));
    const std::uint8_t* tier1 = state.codes.Pair(b, kTierFirstDim[1] / 2);
    for (int line = 0; line < kBlock * kTierDims[1]; line += 64) __builtin_prefetch(tier1 + line);
  }
  for (std::size_t i = 0; i < count; ++i) block(in[i]);
}

// Visits the blocks group by group, nearest group box first, calling block(b) for each block
// whose box may hold a point nearer than the worst. Visiting the near groups first gives the
// sink its final worst distance soon (in storage order it came, for the slowest queries, only
// after most of the index), and once a group's bound passes the worst, so does every later
// group's of its run: the visit skips the rest. In a split search the two parts take ranked
// positions from one counter, so each group is visited by one of them (or skipped by a bound).
template <class BlockFn>
inline void VisitBlocks(ScanState& state, BlockFn&& block) {
  const std::size_t groups = (state.blocks + kGroupBlocks - 1) / kGroupBlocks;
  std::atomic<std::size_t>* shared = state.split ? &state.split->next : nullptr;
  std::size_t own = 0;
  const auto take = [&] {
    return shared ? shared->fetch_add(1, std::memory_order_relaxed) : own++;
  };
  const auto skip_to = [&](std::size_t end) {
    if (!shared) {
      own = end;
      return;
    }
    std::size_t at = shared->load(std::memory_order_relaxed);
    while (at < end && !shared->compare_exchange_weak(at, end, std::memory_order_relaxed)) {
    }
  };
  std::uint64_t ranked[kRankedGroups];
  std::size_t ranked_run = groups;  // the run `ranked` holds (none yet)
  for (std::size_t at = take(); at < groups; at = take()) {
    const std::size_t run = at / kRankedGroups * kRankedGroups;
    const std::size_t run_end = std::min(groups, run + kRankedGroups);
    if (run != ranked_run) {
      RankGroups(state, run, run_end, ranked);
      ranked_run = run;
    }
    state.Refresh();
    const std::uint64_t key = ranked[at - run];
    if (!(std::bit_cast<float>(static_cast<std::uint32_t>(key >> 32)) <= state.box_limit)) {
      skip_to(run_end);
      continue;
    }
    VisitGroup(state, static_cast<std::uint32_t>(key), block);
  }
}

// Portable kernel (also the reference for the SIMD ones in tests): the first two tiers.
void ScanPortable(const Codes& codes, const QueryCells& cells, ScanState& state) {
  const std::size_t nq = state.queries.size();
  VisitBlocks(state, [&](std::size_t b) {
    std::uint16_t L[PostureIndex::kMaxQueries][kBlock];
    bool any = false;
    for (std::size_t q = 0; q < nq; ++q) {
      for (int i = 0; i < kBlock; ++i) {
        std::uint32_t sum = 0;
        for (int j = 0; j < 8; ++j) {
          for (int h = 0; h < 2; ++h) {
            const int c = codes.Pair(b, j)[2 * i + h];
            const int a = (cells.above[q][j] >> (8 * h)) & 0xff;
            const int w = (cells.below[q][j] >> (8 * h)) & 0xff;
            const int d = std::max({0, c - a, w - c});
            sum += static_cast<std::uint32_t>(d * d);
          }
        }
        L[q][i] = static_cast<std::uint16_t>(std::min<std::uint32_t>(sum, 65535));
        any |= L[q][i] < state.threshold;
      }
    }
    if (any) state.Refine(b * kBlock, L);
  });
}

#if SKETCHMO_X86
// Baseline x86-64 kernel, the first two tiers: 8 points per 16 bytes, squares summed in 32
// bits.
void ScanSse2(const Codes& codes, const QueryCells& cells, ScanState& state) {
  const std::size_t nq = state.queries.size();
  __m128i above[PostureIndex::kMaxQueries][8], below[PostureIndex::kMaxQueries][8];
  for (std::size_t q = 0; q < nq; ++q) {
    for (int j = 0; j < 8; ++j) {
      above[q][j] = _mm_set1_epi16(static_cast<short>(cells.above[q][j]));
      below[q][j] = _mm_set1_epi16(static_cast<short>(cells.below[q][j]));
    }
  }
  const __m128i zero = _mm_setzero_si128();
  VisitBlocks(state, [&](std::size_t b) {
    __m128i acc[PostureIndex::kMaxQueries][4];
    for (std::size_t q = 0; q < nq; ++q)
      for (auto& a : acc[q]) a = zero;
    for (int j = 0; j < 8; ++j) {
      const std::uint8_t* pair = codes.Pair(b, j);
      for (int h = 0; h < 2; ++h) {
        const __m128i c = _mm_loadu_si128(reinterpret_cast<const __m128i*>(pair + h * 16));
        for (std::size_t q = 0; q < nq; ++q) {
          const __m128i d = _mm_or_si128(_mm_subs_epu8(c, above[q][j]), _mm_subs_epu8(below[q][j], c));
          const __m128i lo = _mm_unpacklo_epi8(d, zero), hi = _mm_unpackhi_epi8(d, zero);
          acc[q][2 * h] = _mm_add_epi32(acc[q][2 * h], _mm_madd_epi16(lo, lo));
          acc[q][2 * h + 1] = _mm_add_epi32(acc[q][2 * h + 1], _mm_madd_epi16(hi, hi));
        }
      }
    }
    // (Unsaturated here, L may pass kNoPruning: then every point goes on.)
    const __m128i t = _mm_set1_epi32(static_cast<int>(state.threshold));
    int any = state.threshold >= kNoPruning;
    for (std::size_t q = 0; q < nq && !any; ++q)
      for (const __m128i& a : acc[q]) any |= _mm_movemask_epi8(_mm_cmplt_epi32(a, t));
    if (!any) return;
    // Signed saturation to 32767 only lowers L: still a lower bound.
    std::uint16_t L[PostureIndex::kMaxQueries][kBlock];
    for (std::size_t q = 0; q < nq; ++q) {
      _mm_storeu_si128(reinterpret_cast<__m128i*>(&L[q][0]), _mm_packs_epi32(acc[q][0], acc[q][1]));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(&L[q][8]), _mm_packs_epi32(acc[q][2], acc[q][3]));
    }
    state.Refine(b * kBlock, L);
  });
}

// AVX2 kernel (chosen at run time): a block's 16 points per register, a dimension pair's two
// squares summed by maddubs, L saturated at 65535; tier by tier, each read only while some
// point of the block is still in. (A lambda would not inherit the target.)
struct Avx2Query {
  __m256i above[PostureIndex::kMaxQueries][kAllPairs], below[PostureIndex::kMaxQueries][kAllPairs];
};

// NQ, the number of queries, is a template argument so that the accumulators stay in registers.
template <std::size_t nq>
__attribute__((target("avx2"))) inline void AddPairs(const std::uint8_t* codes, int first,
                                                      int count, const Avx2Query& qv,
                                                      __m256i* acc) {
  const __m256i max_gap = _mm256_set1_epi8(127);  // maddubs reads one side as signed
  for (int j = 0; j < count; ++j) {
    const __m256i c = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(codes + j * kPairBytes));
    for (std::size_t q = 0; q < nq; ++q) {
      __m256i d = _mm256_or_si256(_mm256_subs_epu8(c, qv.above[q][first + j]),
                                  _mm256_subs_epu8(qv.below[q][first + j], c));
      d = _mm256_min_epu8(d, max_gap);  // a smaller gap is still a lower bound
      acc[q] = _mm256_adds_epu16(acc[q], _mm256_maddubs_epi16(d, d));
    }
  }
}

// Whether some point of the block has L below the threshold for some query.
template <std::size_t nq>
__attribute__((target("avx2"))) inline bool AnyBelow(const __m256i* acc, __m256i threshold) {
  const __m256i zero = _mm256_setzero_si256();
  int any = 0;
  for (std::size_t q = 0; q < nq; ++q)  // acc < threshold <=> threshold -sat acc != 0
    any |= ~_mm256_movemask_epi8(_mm256_cmpeq_epi16(_mm256_subs_epu16(threshold, acc[q]), zero));
  return any != 0;
}

template <std::size_t nq>
__attribute__((target("avx2"))) void BlockAvx2(const Codes& codes, std::size_t b,
                                                const Avx2Query& qv, ScanState& state) {
  __m256i acc[nq];
  for (std::size_t q = 0; q < nq; ++q) acc[q] = _mm256_setzero_si256();
  const bool pruning = state.threshold < kNoPruning;
  const __m256i t = _mm256_set1_epi16(static_cast<short>(pruning ? state.threshold : 0));
  for (int tier = 0; tier < kTiers; ++tier) {
    const int first = kTierFirstDim[tier] / 2;
    if (first >= codes.pairs) break;
    AddPairs<nq>(codes.Pair(b, first), first, kTierDims[tier] / 2, qv, acc);
    if (pruning && !AnyBelow<nq>(acc, t)) return;
  }
  std::uint16_t L[PostureIndex::kMaxQueries][kBlock];
  for (std::size_t q = 0; q < nq; ++q)
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(&L[q][0]), acc[q]);
  state.Refine(b * kBlock, L);
}

__attribute__((target("avx2"))) void ScanAvx2(const Codes& codes, const QueryCells& cells,
                                               ScanState& state) {
  Avx2Query qv;
  for (std::size_t q = 0; q < state.queries.size(); ++q)
    for (int j = 0; j < kAllPairs; ++j) {
      qv.above[q][j] = _mm256_set1_epi16(static_cast<short>(cells.above[q][j]));
      qv.below[q][j] = _mm256_set1_epi16(static_cast<short>(cells.below[q][j]));
    }
  switch (state.queries.size()) {
    case 1: return VisitBlocks(state, [&](std::size_t b) { BlockAvx2<1>(codes, b, qv, state); });
    case 2: return VisitBlocks(state, [&](std::size_t b) { BlockAvx2<2>(codes, b, qv, state); });
    case 3: return VisitBlocks(state, [&](std::size_t b) { BlockAvx2<3>(codes, b, qv, state); });
    default: return VisitBlocks(state, [&](std::size_t b) { BlockAvx2<4>(codes, b, qv, state); });
  }
}
#endif

// A storage order that keeps near points together: split the points at the median of their
// widest coordinate among the first kSplitDims, recursively, down to groups of a block, every
// split on a block boundary (a k-d tree's leaf order, built in O(n log n) with nth_element).
void PartitionOrder(const float* data, std::size_t n, int dims, std::vector<std::uint32_t>* order) {
  constexpr int kSplitDims = 8;
  const int split_dims = std::min(dims, kSplitDims);
  // The split coordinates beside each point's number, in one array that the partition moves
  // (reading them through `order` would miss the cache at every step).
  struct Item {
    float x[kSplitDims];
    std::uint32_t point;
  };
  std::vector<Item> items(n);
  for (std::size_t i = 0; i < n; ++i) {
    items[i].point = static_cast<std::uint32_t>(i);
    for (int d = 0; d < kSplitDims; ++d) items[i].x[d] = d < split_dims ? data[i * dims + d] : 0;
  }
  struct Range {
    std::size_t begin, end;
  };
  std::vector<Range> todo = {{0, n}};
  while (!todo.empty()) {
    const Range r = todo.back();
    todo.pop_back();
    if (r.end - r.begin <= static_cast<std::size_t>(kBlock)) continue;
    float lo[kSplitDims], hi[kSplitDims];
    std::copy_n(items[r.begin].x, kSplitDims, lo);
    std::copy_n(items[r.begin].x, kSplitDims, hi);
    for (std::size_t i = r.begin; i < r.end; ++i) {
      for (int d = 0; d < kSplitDims; ++d) {
        lo[d] = std::min(lo[d], items[i].x[d]);
        hi[d] = std::max(hi[d], items[i].x[d]);
      }
    }
    int widest = 0;
    for (int d = 1; d < split_dims; ++d)
      if (hi[d] - lo[d] > hi[widest] - lo[widest]) widest = d;
    const std::size_t half_blocks = (r.end - r.begin + kBlock - 1) / kBlock / 2;
    const std::size_t mid = r.begin + std::max<std::size_t>(1, half_blocks) * kBlock;
    std::nth_element(items.begin() + static_cast<std::ptrdiff_t>(r.begin),
                     items.begin() + static_cast<std::ptrdiff_t>(mid),
                     items.begin() + static_cast<std::ptrdiff_t>(r.end),
                     [widest](const Item& a, const Item& b) {
                       return a.x[widest] != b.x[widest] ? a.x[widest] < b.x[widest]
                                                         : a.point < b.point;
                     });
    todo.push_back({r.begin, mid});
    todo.push_back({mid, r.end});
  }
  for (std::size_t i = 0; i < n; ++i) (*order)[i] = items[i].point;
}

// The code byte (2c) of value x in the cells of origin `low` and width `step`: its cell c,
// checked in double so that the value lies in its cell exactly (the bound's premise).
std::uint8_t CodeOf(float x, float low, float step) {
  const double lo = low, s = step;
  std::uint8_t c = CellOf(x, lo, s);
  while (c > 0 && x < lo + c * s) --c;
  while (c < kMaxCode && x >= lo + (c + 1) * s) ++c;
  return static_cast<std::uint8_t>(2 * c);
}

// Bytes of code tier t for `blocks` blocks: uncoded dims and padding points hold cell 0, and
// the third tier exists only when there are dims for it.
std::size_t TierBytes(int t, std::size_t blocks, int dims) {
  return t < 2 || dims > kTierFirstDim[2] ? blocks * kBlock * kTierDims[t] : 0;
}

// Boxes: one per block, then one per group of kGroupBlocks blocks.
std::size_t BoxCount(std::size_t n) {
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  return blocks + (blocks + kGroupBlocks - 1) / kGroupBlocks;
}

// Box b's kBoxDims lows then highs over rows (n x dims, storage order); a coordinate the rows
// lack spans everything (so it adds 0 to a bound).
void BoxOf(const float* rows, std::size_t n, int dims, std::size_t b, float* out) {
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  const bool group = b >= blocks;
  const std::size_t first = group ? (b - blocks) * kGroupBlocks * kBlock : b * kBlock;
  const std::size_t end = std::min(n, first + (group ? kGroupBlocks * kBlock : kBlock));
  float* lo = out;
  float* hi = out + kBoxDims;
  for (int d = 0; d < kBoxDims; ++d) {
    if (d >= dims) {
      lo[d] = -std::numeric_limits<float>::infinity();
      hi[d] = std::numeric_limits<float>::infinity();
      continue;
    }
    lo[d] = hi[d] = rows[first * dims + d];
    for (std::size_t i = first; i < end; ++i) {
      lo[d] = std::min(lo[d], rows[i * dims + d]);
      hi[d] = std::max(hi[d], rows[i * dims + d]);
    }
  }
}

}  // namespace

struct PostureIndex::Tree {
  Dataset dataset;
  std::variant<std::unique_ptr<KdTree<16>>, std::unique_ptr<KdTree<32>>,
               std::unique_ptr<KdTree<64>>, std::unique_ptr<KdTree<81>>,
               std::unique_ptr<KdTree<96>>, std::unique_ptr<KdTree<128>>,
               std::unique_ptr<KdTree<256>>, std::unique_ptr<KdTree<PostureIndex::kMaxDims>>>
      tree;
  int padded = 0;
};

PostureIndex::PostureIndex() = default;
PostureIndex::~PostureIndex() = default;

Status PostureIndex::Build(const float* data, std::size_t n, int dims,
                           const IndexBuildOptions& options) {
  const bool sizes_ok = dims >= 1 && dims <= kMaxDims && n > 0 &&
                        n <= std::numeric_limits<std::uint32_t>::max();
  // Bad sizes are refused below, before any row is read.
  std::vector<float> copy(data, data + (sizes_ok ? n * static_cast<std::size_t>(dims) : 0));
  return Build(std::move(copy), n, dims, options);
}

Status PostureIndex::Build(std::vector<float>&& owned, std::size_t n, int dims,
                           const IndexBuildOptions& options) {
  if (dims < 1 || dims > kMaxDims) {
    return Status::Fail("index: dims " + std::to_string(dims) + " outside 1.." +
                        std::to_string(kMaxDims));
  }
  if (n == 0 || n > std::numeric_limits<std::uint32_t>::max()) {
    return Status::Fail("index: " + std::to_string(n) + " points");
  }
  if (owned.size() != n * static_cast<std::size_t>(dims)) {
    return Status::Fail("index: " + std::to_string(owned.size()) + " values for " +
                        std::to_string(n) + " points of " + std::to_string(dims) + " dims");
  }
  const float* data = owned.data();
  for (std::size_t i = 0; i < n * dims; ++i) {
    if (!std::isfinite(data[i])) {
      return Status::Fail("index: point " + std::to_string(i / dims) + " dimension " +
                          std::to_string(i % dims) + " is not a finite number");
    }
  }
  tree_.reset();
  auto image = std::make_shared<IndexImage>();
  image->points = n;
  image->dims = dims;
  std::vector<std::uint32_t>& order = image->order;
  order.resize(n);
  std::unique_ptr<Tree> tree;
  if (options.tree) {
    tree = std::make_unique<Tree>();
    tree->dataset.data = data;
    tree->dataset.n = n;
    tree->dataset.dims = dims;
    const nanoflann::KDTreeSingleIndexAdaptorParams params(64);
    bool built = false;
    auto make = [&]<int kDim>() {
      if (built || dims > kDim) return;
      tree->tree = std::make_unique<KdTree<kDim>>(kDim, tree->dataset, params);
      tree->padded = kDim;
      built = true;
    };
    [&]<std::size_t... I>(std::index_sequence<I...>) {
      (make.template operator()<kSizes[I]>(), ...);
    }(std::make_index_sequence<std::size(kSizes)>{});
    // Store the rows in the tree's leaf order (nanoflann's vAcc) and read them from there.
    std::visit([&](const auto& t) { order.assign(t->vAcc.begin(), t->vAcc.end()); }, tree->tree);
  } else {
    PartitionOrder(data, n, dims, &order);
  }
  // The rows in storage order, in place: row i takes point order[i], cycle by cycle.
  std::vector<float>& rows = image->rows;
  rows = std::move(owned);
  {
    std::vector<bool> placed(n, false);
    std::vector<float> held(dims);
    for (std::size_t start = 0; start < n; ++start) {
      if (placed[start] || order[start] == start) continue;
      // Walk the cycle start <- order[start] <- ...: each row takes its point's values.
      std::copy_n(&rows[start * dims], dims, held.data());
      std::size_t i = start;
      while (true) {
        const std::size_t from = order[i];
        placed[i] = true;
        if (from == start) {
          std::copy_n(held.data(), dims, &rows[i * dims]);
          break;
        }
        std::copy_n(&rows[from * dims], dims, &rows[i * dims]);
        i = from;
      }
    }
  }
  // The scan's cells: one step for every coded dimension, 128 cells over the widest range.
  const int coded = std::min(dims, kAllCodes);
  double widest = 0;
  for (int d = 0; d < coded; ++d) {
    float lo = rows[d], hi = rows[d];
    for (std::size_t i = 0; i < n; ++i) {
      lo = std::min(lo, rows[i * dims + d]);
      hi = std::max(hi, rows[i * dims + d]);
    }
    image->low[d] = lo;
    widest = std::max(widest, static_cast<double>(hi) - lo);
  }
  // Slightly more than widest / 128, so the top of the range is still in cell 127.
  image->step = widest > 0 ? static_cast<float>(widest / (kMaxCode + 0.5)) : 1.0f;
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  // Uncoded dims and padding points: cell 0. The third tier only when there are such dims.
  for (int t = 0; t < kTiers; ++t) image->tiers[t].assign(TierBytes(t, blocks, dims), 0);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t b = i / kBlock, p = i % kBlock;
    for (int d = 0; d < coded; ++d) {
      const int t = TierOf(d);
      image->tiers[t][b * kBlock * kTierDims[t] + CodeAt(d, p)] =
          CodeOf(rows[i * dims + d], image->low[d], image->step);
    }
  }
  // Boxes over the first kBoxDims coordinates: per block, then per group of blocks.
  image->boxes.assign(BoxCount(n) * 2 * kBoxDims, 0.0f);
  for (std::size_t b = 0; b < BoxCount(n); ++b)
    BoxOf(rows.data(), n, dims, b, &image->boxes[b * 2 * kBoxDims]);
  Use(image, options);
  if (tree) {
    tree->dataset.data = image_->rows.data();
    tree->dataset.head = head_.data();
    tree->dataset.row = row_of_.data();
  }
  tree_ = std::move(tree);
  return Status::Ok();
}

Status PostureIndex::Adopt(std::shared_ptr<const IndexImage> image,
                           const IndexBuildOptions& options) {
  const auto fail = [](const std::string& why) { return Status::Fail("index image: " + why); };
  if (!image) return fail("none");
  if (options.tree) return fail("has no k-d tree");
  const std::size_t n = image->points;
  const int dims = image->dims;
  if (dims < 1 || dims > kMaxDims) return fail("dims " + std::to_string(dims));
  if (n == 0 || n > std::numeric_limits<std::uint32_t>::max())
    return fail(std::to_string(n) + " points");
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  if (image->rows.size() != n * dims || image->order.size() != n ||
      image->boxes.size() != BoxCount(n) * 2 * kBoxDims)
    return fail("array sizes do not fit " + std::to_string(n) + " points of " +
                std::to_string(dims) + " dims");
  for (int t = 0; t < kTiers; ++t)
    if (image->tiers[t].size() != TierBytes(t, blocks, dims))
      return fail("code tier " + std::to_string(t) + " has the wrong size");
  {
    std::vector<bool> seen(n, false);
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t p = image->order[i];
      if (p >= n || seen[p])
        return fail("row order is not a permutation (row " + std::to_string(i) + ")");
      seen[p] = true;
    }
  }
  bool finite = true;
  for (const float v : image->rows) finite &= std::isfinite(v);
  if (!finite) return fail("a row value is not finite");
  if (!(std::isfinite(image->step) && image->step > 0)) return fail("cell step");
  const int coded = std::min(dims, kAllCodes);
  for (int d = 0; d < coded; ++d)
    if (!std::isfinite(image->low[d])) return fail("cell origin");
  std::uint8_t odd = 0, over = 0;
  for (int t = 0; t < kTiers; ++t)
    for (const std::uint8_t c : image->tiers[t]) {
      odd |= c & 1;
      over |= c > 2 * kMaxCode;
    }
  if (odd || over) return fail("a code byte is not a code");
  // Every box exactly (cheap: four coordinates per point), the codes of a sample of rows.
  float box[2 * kBoxDims];
  for (std::size_t b = 0; b < BoxCount(n); ++b) {
    BoxOf(image->rows.data(), n, dims, b, box);
    if (std::memcmp(box, &image->boxes[b * 2 * kBoxDims], sizeof box) != 0)
      return fail("box " + std::to_string(b) + " is not its rows' box");
  }
  constexpr std::size_t kSampledRows = 1024;
  const std::size_t stride = std::max<std::size_t>(1, n / kSampledRows);
  for (std::size_t i = 0; i < n; i += stride) {
    const std::size_t b = i / kBlock, p = i % kBlock;
    for (int d = 0; d < coded; ++d) {
      const int t = TierOf(d);
      if (image->tiers[t][b * kBlock * kTierDims[t] + CodeAt(d, p)] !=
          CodeOf(image->rows[i * dims + d], image->low[d], image->step))
        return fail("row " + std::to_string(i) + "'s codes are not its values'");
    }
  }
  tree_.reset();
  Use(std::move(image), options);
  return Status::Ok();
}

void PostureIndex::Use(std::shared_ptr<const IndexImage> image, const IndexBuildOptions& options) {
  helper_.reset();
  image_ = std::move(image);
  n_ = image_->points;
  dims_ = image_->dims;
  row_of_.resize(n_);
  for (std::size_t i = 0; i < n_; ++i) row_of_[image_->order[i]] = static_cast<std::uint32_t>(i);
  // Appended row by row (zeros past a short row's dims), so each fresh page is written once.
  head_.clear();
  head_.reserve(n_ * kHead);
  const int head = std::min(dims_, kHead);
  for (std::size_t i = 0; i < n_; ++i) {
    head_.insert(head_.end(), &image_->rows[i * dims_], &image_->rows[i * dims_] + head);
    head_.insert(head_.end(), static_cast<std::size_t>(kHead - head), 0.0f);
  }
  avx2_ = sse2_ = false;
#if SKETCHMO_X86
  using Kernel = IndexBuildOptions::Kernel;
  avx2_ = options.kernel == Kernel::kBest && __builtin_cpu_supports("avx2");
  sse2_ = options.kernel != Kernel::kPortable;
#else
  (void)options;
#endif
  // A system that cannot start the thread gets an index that searches alone (search_threads 1).
  if (options.search_threads >= 2) {
    try {
      helper_ = std::make_unique<Helper>(this);
    } catch (const std::system_error&) {
      helper_.reset();
    }
  }
}

const char* PostureIndex::scan_kernel() const {
  return avx2_ ? "avx2" : sse2_ ? "sse2" : "portable";
}

void PostureIndex::Search(const float* query, ResultSink& sink, IndexMethod method) const {
  SearchMany(std::span<const float* const>(&query, 1), sink, method);
}

void PostureIndex::SearchMany(std::span<const float* const> queries, ResultSink& sink,
                              IndexMethod method) const {
  if (n_ == 0 || queries.empty()) return;
  if (queries.size() > static_cast<std::size_t>(kMaxQueries)) queries = queries.first(kMaxQueries);
  switch (method) {
    case IndexMethod::kBruteForce:
      BruteForceMany(queries, sink);
      return;
    case IndexMethod::kTree:
      if (tree_) {
        for (std::size_t q = 0; q < queries.size(); ++q) {
          sink.SetQuery(static_cast<int>(q));
          // The tree reads tree_->padded dims: pad the query with zeros on the stack (no
          // allocation, nothing shared written, so concurrent searches are safe).
          SearchState state{};
          std::copy_n(queries[q], dims_, state.begin());
          state[kWorstSlot] = sink.WorstDistSq();
          SinkAdaptor adaptor{&sink, &state};
          std::visit([&](const auto& t) {
            t->findNeighbors(adaptor, state.data(), nanoflann::SearchParams());
          }, tree_->tree);
        }
        return;
      }
      break;  // no tree: the scan
    case IndexMethod::kAuto:
    case IndexMethod::kScan:
      break;
  }
  ScanMany(queries, sink, nullptr);
}

// The helper thread of split searches (IndexBuildOptions::search_threads 2): started by
// Build/Adopt, asleep in a futex wait between searches (std::atomic::wait), so that no thread
// is made on the query path. It takes ranked groups from the same counter as the caller, so a
// helper that the system runs late does less of the search, not none of it more slowly.
struct PostureIndex::Helper {
  explicit Helper(const PostureIndex* owner) : index(owner), thread([this] { Run(); }) {}
  ~Helper() {
    stop.store(true);
    go.fetch_add(1);
    go.notify_one();
    thread.join();
  }
  Helper(const Helper&) = delete;
  Helper& operator=(const Helper&) = delete;

  // Hands the helper a search: false (nothing done) when another caller's search has it.
  bool Start(std::span<const float* const> q, ResultSink* s, SplitScan* sp) {
    if (busy.exchange(true, std::memory_order_acquire)) return false;
    std::copy(q.begin(), q.end(), queries.begin());
    query_count = q.size();
    sink = s;
    split = sp;
    open.store(true);  // after the job: the helper reads it only when it sees it open
    go.fetch_add(1);
    go.notify_one();
    return true;
  }
  // After the caller's part: the helper takes no more of this search, and the caller waits
  // until it has left it (it may be inside a group), so the job's stack may go.
  void Finish() {
    open.store(false);
    for (int a = active.load(); a != 0; a = active.load()) active.wait(a);
    busy.store(false, std::memory_order_release);
  }

  void Run() {
    std::uint32_t seen = 0;
    while (true) {
      go.wait(seen);
      seen = go.load();
      if (stop.load()) return;
      // The caller closes (open false) before it checks active; sequentially consistent
      // order, so either the caller sees the helper active and waits, or the helper sees the
      // search closed and leaves it alone. (Entering a search twice is harmless: the counter
      // is shared, and the offers to the sink a set.)
      active.fetch_add(1);
      if (open.load())
        split->helper_groups +=
            index->ScanMany(std::span(queries.data(), query_count), *sink, split);
      active.fetch_sub(1);
      active.notify_one();
    }
  }

  const PostureIndex* index;
  std::array<const float*, kMaxQueries> queries{};
  std::size_t query_count = 0;
  ResultSink* sink = nullptr;
  SplitScan* split = nullptr;
  std::atomic<bool> busy{false}, open{false}, stop{false};
  std::atomic<int> active{0};
  std::atomic<std::uint32_t> go{0};
  std::thread thread;  // last: it starts once the rest is made
};

int PostureIndex::search_threads() const { return helper_ ? 2 : 1; }

std::size_t PostureIndex::SearchManySplit(std::span<const float* const> queries, ResultSink& first,
                                          ResultSink& second, IndexMethod method) const {
  const bool scan = method == IndexMethod::kAuto || method == IndexMethod::kScan ||
                    (method == IndexMethod::kTree && !tree_);
  if (queries.size() > static_cast<std::size_t>(kMaxQueries)) queries = queries.first(kMaxQueries);
  SplitScan split;
  if (!helper_ || !scan || n_ == 0 || queries.empty() ||
      !helper_->Start(queries, &second, &split)) {
    SearchMany(queries, first, method);
    return 0;
  }
  ScanMany(queries, first, &split);
  helper_->Finish();
  return split.helper_groups;
}

std::size_t PostureIndex::ScanMany(std::span<const float* const> queries, ResultSink& sink,
                                   SplitScan* split) const {
  QueryCells cells;
  const int coded = std::min(dims_, kAllCodes);
  for (std::size_t q = 0; q < queries.size(); ++q) {
    for (int d = 0; d < coded; ++d) {
      // The query's half cell h: q in [low + h step / 2, low + (h + 1) step / 2), clamped.
      const int h = CellOf(2 * (static_cast<double>(queries[q][d]) - image_->low[d]), 0,
                           image_->step, 255);
      const int shift = 8 * (d % 2);
      cells.above[q][d / 2] = static_cast<std::uint16_t>(cells.above[q][d / 2] | std::min(255, h + 1) << shift);
      cells.below[q][d / 2] = static_cast<std::uint16_t>(cells.below[q][d / 2] | std::max(0, h - 2) << shift);
    }
  }
  const IndexImage& im = *image_;
  const Codes codes{{im.tiers[0].data(), im.tiers[1].data(), im.tiers[2].data()},
                    im.tiers[0].size() / (kBlock * kTierDims[0]),
                    im.tiers[2].empty() ? 8 : kAllPairs};
  ScanState state{queries,
                  im.rows.data(),
                  head_.data(),
                  im.order.data(),
                  dims_,
                  n_,
                  4 * (1 + kBoundMargin) / (static_cast<double>(im.step) * im.step),
                  &sink,
                  im.boxes.data(),
                  codes.blocks,
                  codes,
                  {},
                  split};
  for (int d = 0; d < std::min(dims_, kBoxDims); ++d)
    for (int lane = 0; lane < kMaxQueries; ++lane)
      state.box_query[d][lane] = queries[lane < static_cast<int>(queries.size()) ? lane : 0][d];
  state.UpdateWorst();
#if SKETCHMO_X86
  if (avx2_) {
    ScanAvx2(codes, cells, state);
  } else if (sse2_) {
    ScanSse2(codes, cells, state);
  } else
#endif
  {
    ScanPortable(codes, cells, state);
  }
  return state.groups_visited;
}

void PostureIndex::BruteForceMany(std::span<const float* const> queries, ResultSink& sink) const {
  // Query by query, rows in storage order, each offered as its point.
  for (std::size_t q = 0; q < queries.size(); ++q) {
    sink.SetQuery(static_cast<int>(q));
    float worst = sink.WorstDistSq();
    for (std::size_t i = 0; i < n_; ++i) {
      const float d2 = PartialDistSq(queries[q], &head_[i * kHead],
                                     &image_->rows[i * static_cast<std::size_t>(dims_)], dims_,
                                     worst);
      if (d2 < worst) {
        sink.Add(d2, image_->order[i]);
        worst = sink.WorstDistSq();
      }
    }
  }
}

}  // namespace sketchmo
