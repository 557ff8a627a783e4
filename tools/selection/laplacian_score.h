// SPDX-License-Identifier: MIT
// Semi-supervised Laplacian Score feature selection (docs/METHOD.md §3; He, Cai & Niyogi 2005).
// Offline code for the bundle builder: it allocates freely and uses Eigen. The definition, the
// graph, t, the sampling and the selection rules are specified in SELECTION.md beside this file.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/result/result.h"

namespace sketchmo::selection {

struct LaplacianScoreParams {
  int k = 5;               // k-NN graph: edge i-j if either is among the other's k nearest
  double t = 0;            // heat kernel exp(-|xi-xj|^2 / t); 0 = mean squared kNN-edge length
  int max_samples = 3000;  // above this, a deterministic random sample (SELECTION.md)
  std::uint64_t seed = 1;  // seeds that sample (std::mt19937_64)
  int threads = 1;         // worker threads for the kNN search; results do not depend on it
};

// Two rows of X labelled similar: their edge gets weight 1, added if the kNN graph lacks it.
struct LabelledPair {
  int a, b;
};

struct LaplacianScore {
  // One entry per dimension. score[r] is LS_r; NaN where constant[r] is set.
  std::vector<double> score;
  std::vector<bool> constant;
  // Rows of X the graph was built on, ascending (all rows when n <= max_samples).
  std::vector<int> sample_rows;
  double t_used = 0;   // the kernel width actually used
  int edges = 0;       // undirected edges of the final graph (kNN union labelled pairs)
  int pairs_used = 0;  // labelled pairs that ended in the graph (distinct, both rows sampled)
};

// X: n rows (samples) x d columns (dimensions), row-major float, owned by the caller and only
// read. Fails (with the reason) on n < 2, d < 1, a null X, k < 1, a negative or non-finite t,
// max_samples < 2, threads < 1, a non-finite value in a sampled row, or a pair whose rows are
// out of [0, n) or equal. Deterministic: the same input and params give the same result for
// any thread count.
Result<LaplacianScore> ComputeLaplacianScore(const float* X, int n, int d,
                                           const std::vector<LabelledPair>& pairs,
                                           const LaplacianScoreParams& params);

// Every non-constant dimension, best first: ascending score by default, descending when
// highest == true; equal scores keep the lower dimension index first.
std::vector<int> RankDimensions(const LaplacianScore& result, bool highest);

// The `count` best dimensions of RankDimensions (fewer when fewer are non-constant; none when
// count <= 0), returned sorted ascending by dimension index, the order the bundle stores them.
std::vector<int> SelectDimensions(const LaplacianScore& result, int count, bool highest);

// Walks `ranked` (best first) and keeps a dimension unless the absolute Pearson correlation
// between its column of X and that of a dimension already kept reaches max_abs_correlation,
// until `count` are kept; if fewer than `count` pass, the skipped ones are added back in rank
// order. Returns them sorted ascending by dimension index. The correlations
// use every step-th row of X (step = ceil(n / max_rows)), so that the cost stays bounded;
// columns constant over those rows are skipped. max_abs_correlation >= 1 keeps the first
// `count` of `ranked` unchanged. Why: the Laplacian Score rates each dimension alone, and many
// 2GPD dimensions nearly repeat each other (SELECTION.md, "Redundancy").
std::vector<int> SelectUncorrelated(const std::vector<int>& ranked, const float* X, int n, int d,
                                    int count, double max_abs_correlation, int max_rows = 4000);

}  // namespace sketchmo::selection
