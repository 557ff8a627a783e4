// SPDX-License-Identifier: MIT
#include "core/index/posture_index.h"

#include <nanoflann.hpp>

#include <algorithm>
#include <array>
#include <limits>
#include <variant>

namespace sketchmo {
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
constexpr int kSizes[] = {16, 32, 64, 81, 96, 128, 256, 783};

}  // namespace

struct PostureIndex::Tree {
  Dataset dataset;
  std::variant<std::unique_ptr<KdTree<16>>, std::unique_ptr<KdTree<32>>,
               std::unique_ptr<KdTree<64>>, std::unique_ptr<KdTree<81>>,
               std::unique_ptr<KdTree<96>>, std::unique_ptr<KdTree<128>>,
               std::unique_ptr<KdTree<256>>, std::unique_ptr<KdTree<783>>>
      tree;
  int padded = 0;
};

PostureIndex::PostureIndex() = default;
PostureIndex::~PostureIndex() = default;

bool PostureIndex::Build(const float* data, std::size_t n, int dims, std::string* error) {
  if (dims < 1 || dims > kMaxDims) {
    *error = "index: dims " + std::to_string(dims) + " outside 1.." + std::to_string(kMaxDims);
    return false;
  }
  if (n == 0 || n > std::numeric_limits<std::uint32_t>::max()) {
    *error = "index: " + std::to_string(n) + " points";
    return false;
  }
  auto tree = std::make_unique<Tree>();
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
  // Copy the rows in the tree's leaf order (nanoflann's vAcc) and read them from there.
  std::visit([&](const auto& t) { order_.assign(t->vAcc.begin(), t->vAcc.end()); }, tree->tree);
  rows_.resize(n * dims);
  head_.assign(n * kHead, 0.0f);
  row_of_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::copy_n(data + static_cast<std::size_t>(order_[i]) * dims, dims, &rows_[i * dims]);
    std::copy_n(&rows_[i * dims], std::min(dims, kHead), &head_[i * kHead]);
    row_of_[order_[i]] = static_cast<std::uint32_t>(i);
  }
  tree->dataset.data = rows_.data();
  tree->dataset.head = head_.data();
  tree->dataset.row = row_of_.data();
  tree_ = std::move(tree);
  n_ = n;
  dims_ = dims;
  return true;
}

void PostureIndex::Search(const float* query, ResultSink& sink) const {
  if (!tree_) return;
  // The tree reads tree_->padded dims: pad the query with zeros on the stack (no allocation,
  // nothing shared written, so concurrent searches are safe).
  SearchState state{};
  std::copy_n(query, dims_, state.begin());
  state[kWorstSlot] = sink.WorstDistSq();
  SinkAdaptor adaptor{&sink, &state};
  std::visit(
      [&](const auto& t) { t->findNeighbors(adaptor, state.data(), nanoflann::SearchParams()); },
      tree_->tree);
}

void PostureIndex::SearchBruteForce(const float* query, ResultSink& sink) const {
  // Rows in storage order (the tree's leaf order), each offered as its point.
  float worst = sink.WorstDistSq();
  for (std::size_t i = 0; i < n_; ++i) {
    const float d2 = PartialDistSq(query, &head_[i * kHead], &rows_[i * static_cast<std::size_t>(dims_)],
                                   dims_, worst);
    if (d2 < worst) {
      sink.Add(d2, order_[i]);
      worst = sink.WorstDistSq();
    }
  }
}

}  // namespace sketchmo
