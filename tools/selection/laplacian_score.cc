// SPDX-License-Identifier: MIT
#include "tools/selection/laplacian_score.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <new>
#include <numeric>
#include <random>
#include <string>
#include <utility>

#include "tools/parallel/parallel_for.h"

namespace sketchmo::selection {
namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Rows per Gram block. Fixed, so that the rounding of every block product (and therefore the
// result) does not depend on the thread count.
constexpr int kBlockRows = 128;
// Slack on Gram-trick distances when collecting kNN candidates, relative to the squared norms.
// The Gram products are float (twice the speed of double): a dot product of d <= 783 float
// terms errs by at most about d * 2^-24 * (|a|^2 + |b|^2) / 2 < 2.4e-5 (|a|^2 + |b|^2), and a
// true neighbour can be off by twice that against the k-th candidate; 1e-3 is 20 times more,
// so no true neighbour is missed, and the exact re-ranking makes the result the same as with
// double products (the builder's content hash is unchanged).
constexpr double kCandidateSlack = 1e-3;
// f~'Df~ at or below this fraction of sum_i D_i f_i^2 counts as constant (SELECTION.md).
constexpr double kConstantRelEps = 1e-24;

struct Neighbour {
  double d2;
  int j;
};

struct Edge {
  int i, j;  // sample positions, i < j
  double w;
};

// Uniform integer in [0, bound) from the raw, standard-specified mt19937_64 stream by rejection,
// so the sample is the same with every standard library (std::uniform_int_distribution is not).
std::uint64_t Below(std::mt19937_64& rng, std::uint64_t bound) {
  const std::uint64_t excess = (std::uint64_t{0} - bound) % bound;  // 2^64 mod bound
  const std::uint64_t last_accepted = std::numeric_limits<std::uint64_t>::max() - excess;
  std::uint64_t x;
  do {
    x = rng();
  } while (x > last_accepted);
  return x % bound;
}

double ExactSquaredDistance(const float* a, const float* b, int d) {
  double s = 0;
  for (int c = 0; c < d; ++c) {
    const double diff = static_cast<double>(a[c]) - static_cast<double>(b[c]);
    s += diff * diff;
  }
  return s;
}

std::string PairText(int index, const LabelledPair& p) {
  return "pair " + std::to_string(index) + " (" + std::to_string(p.a) + ", " + std::to_string(p.b) +
         ")";
}

std::string Validate(const float* X, int n, int d, const std::vector<LabelledPair>& pairs,
                     const LaplacianScoreParams& params) {
  if (n < 2) return "laplacian score: need at least 2 samples, got n = " + std::to_string(n);
  if (d < 1) return "laplacian score: need at least 1 dimension, got d = " + std::to_string(d);
  if (X == nullptr) return "laplacian score: X is null";
  if (params.k < 1) return "laplacian score: k must be >= 1, got " + std::to_string(params.k);
  if (!std::isfinite(params.t) || params.t < 0)
    return "laplacian score: t must be finite and >= 0, got " + std::to_string(params.t);
  if (params.max_samples < 2)
    return "laplacian score: max_samples must be >= 2, got " + std::to_string(params.max_samples);
  if (params.threads < 1)
    return "laplacian score: threads must be >= 1, got " + std::to_string(params.threads);
  for (size_t p = 0; p < pairs.size(); ++p) {
    const LabelledPair& q = pairs[p];
    if (q.a < 0 || q.a >= n || q.b < 0 || q.b >= n)
      return "laplacian score: " + PairText(static_cast<int>(p), q) + " has a row outside [0, " +
             std::to_string(n) + ")";
    if (q.a == q.b)
      return "laplacian score: " + PairText(static_cast<int>(p), q) + " joins a row to itself";
  }
  return {};
}

// SELECTION.md "Sampling": rows of labelled pairs first (pair by pair while both fit), then a
// partial Fisher-Yates draw over the other rows; ascending.
std::vector<int> ChooseSample(int n, const std::vector<LabelledPair>& pairs,
                              const LaplacianScoreParams& params) {
  std::vector<int> rows;
  if (n <= params.max_samples) {
    rows.resize(n);
    std::iota(rows.begin(), rows.end(), 0);
    return rows;
  }
  std::vector<char> taken(n, 0);
  int count = 0;
  for (const LabelledPair& p : pairs) {
    const int extra = (taken[p.a] ? 0 : 1) + (taken[p.b] ? 0 : 1);
    if (count + extra > params.max_samples) continue;
    for (int r : {p.a, p.b}) {
      if (!taken[r]) {
        taken[r] = 1;
        rows.push_back(r);
        ++count;
      }
    }
  }
  std::vector<int> pool;
  pool.reserve(n - count);
  for (int r = 0; r < n; ++r)
    if (!taken[r]) pool.push_back(r);
  std::mt19937_64 rng(params.seed);
  const int wanted = params.max_samples - count;
  for (int i = 0; i < wanted; ++i) {
    const auto j = i + static_cast<int>(Below(rng, pool.size() - i));
    std::swap(pool[i], pool[j]);
    rows.push_back(pool[i]);
  }
  std::sort(rows.begin(), rows.end());
  return rows;
}

// Exact k nearest neighbours of every sample position, by (squared distance, position).
// Candidates come from Gram-trick distances on centred data (one Eigen product per block of
// rows); the candidates are re-ranked on exact distances computed from the float input.
std::vector<std::vector<Neighbour>> NearestNeighbours(const float* X, int d,
                                                      const std::vector<int>& rows, int k,
                                                      int threads) {
  const int m = static_cast<int>(rows.size());
  const int kk = std::min(k, m - 1);
  RowMatrix xc(m, d);
  for (int i = 0; i < m; ++i)
    for (int c = 0; c < d; ++c) xc(i, c) = X[static_cast<size_t>(rows[i]) * d + c];
  xc.rowwise() -= xc.colwise().mean();
  const Eigen::VectorXd norms = xc.rowwise().squaredNorm();
  const double max_norm = norms.maxCoeff();
  const Eigen::MatrixXf xf = xc.cast<float>();

  std::vector<std::vector<Neighbour>> knn(m);
  const int blocks = (m + kBlockRows - 1) / kBlockRows;
  // Each block of rows fills its own rows of knn, so the result does not depend on threads.
  ParallelFor(blocks, threads, [&](int b) {
    std::vector<double> g(m);
    std::vector<int> order(m - 1);
    std::vector<Neighbour> cand;
    const int r0 = b * kBlockRows;
    const int rn = std::min(kBlockRows, m - r0);
    const Eigen::MatrixXf gram = xf.middleRows(r0, rn) * xf.transpose();
    for (int li = 0; li < rn; ++li) {
      const int i = r0 + li;
      for (int j = 0; j < m; ++j) g[j] = norms[i] + norms[j] - 2.0 * gram(li, j);
      int o = 0;
      for (int j = 0; j < m; ++j)
        if (j != i) order[o++] = j;
      std::nth_element(order.begin(), order.begin() + (kk - 1), order.end(),
                       [&](int a, int c) { return g[a] < g[c]; });
      const double limit = g[order[kk - 1]] + kCandidateSlack * (norms[i] + max_norm);
      cand.clear();
      const float* xi = X + static_cast<size_t>(rows[i]) * d;
      for (int j = 0; j < m; ++j) {
        if (j == i || g[j] > limit) continue;
        cand.push_back({ExactSquaredDistance(xi, X + static_cast<size_t>(rows[j]) * d, d), j});
      }
      std::sort(cand.begin(), cand.end(), [](const Neighbour& a, const Neighbour& c) {
        return a.d2 < c.d2 || (a.d2 == c.d2 && a.j < c.j);
      });
      knn[i].assign(cand.begin(), cand.begin() + kk);
    }
  });
  return knn;
}

Result<LaplacianScore> Compute(const float* X, int n, int d, const std::vector<LabelledPair>& pairs,
                               const LaplacianScoreParams& params) {
  LaplacianScore result;
  result.sample_rows = ChooseSample(n, pairs, params);
  const std::vector<int>& rows = result.sample_rows;
  const int m = static_cast<int>(rows.size());
  for (int i = 0; i < m; ++i) {
    const float* x = X + static_cast<size_t>(rows[i]) * d;
    for (int c = 0; c < d; ++c) {
      if (!std::isfinite(x[c])) {
        return Result<LaplacianScore>::Fail("laplacian score: non-finite value at row " +
                                            std::to_string(rows[i]) + ", column " +
                                            std::to_string(c));
      }
    }
  }

  // kNN edges, symmetrised, each once as (i < j), with their exact squared lengths.
  const int threads = std::min(params.threads, std::max(1, (m + kBlockRows - 1) / kBlockRows));
  const auto knn = NearestNeighbours(X, d, rows, params.k, threads);
  std::vector<Edge> edges;
  for (int i = 0; i < m; ++i)
    for (const Neighbour& nb : knn[i])
      edges.push_back({std::min(i, nb.j), std::max(i, nb.j), nb.d2});
  auto by_ends = [](const Edge& a, const Edge& b) {
    return a.i < b.i || (a.i == b.i && a.j < b.j);
  };
  auto same_ends = [](const Edge& a, const Edge& b) { return a.i == b.i && a.j == b.j; };
  std::sort(edges.begin(), edges.end(), by_ends);
  edges.erase(std::unique(edges.begin(), edges.end(), same_ends), edges.end());

  double t = params.t;
  if (t == 0) {
    double sum = 0;
    for (const Edge& e : edges) sum += e.w;
    t = sum / static_cast<double>(edges.size());
    if (!(t > 0)) t = 1;  // every kNN edge has length 0: all weights are 1 for any t
  }
  result.t_used = t;
  for (Edge& e : edges) e.w = std::exp(-e.w / t);

  // Labelled pairs whose rows are both sampled: weight 1, overriding or adding the edge.
  std::vector<int> position(n, -1);
  for (int i = 0; i < m; ++i) position[rows[i]] = i;
  std::vector<Edge> labelled;
  for (const LabelledPair& p : pairs) {
    const int a = position[p.a], b = position[p.b];
    if (a >= 0 && b >= 0) labelled.push_back({std::min(a, b), std::max(a, b), 1.0});
  }
  std::sort(labelled.begin(), labelled.end(), by_ends);
  labelled.erase(std::unique(labelled.begin(), labelled.end(), same_ends), labelled.end());
  result.pairs_used = static_cast<int>(labelled.size());
  std::vector<Edge> merged;
  merged.reserve(edges.size() + labelled.size());
  auto e = edges.begin();
  for (const Edge& l : labelled) {
    while (e != edges.end() && by_ends(*e, l)) merged.push_back(*e++);
    if (e != edges.end() && same_ends(*e, l)) ++e;
    merged.push_back(l);
  }
  merged.insert(merged.end(), e, edges.end());
  result.edges = static_cast<int>(merged.size());

  // D = diag(S 1). f~'Lf~ = sum over undirected edges of w (f_i - f_j)^2 (L1 = 0, so the
  // centring does not change it); f~'Df~ from values shifted by the first sampled row, which is
  // exact for constant columns and leaves f~ unchanged.
  std::vector<double> degree(m, 0);
  for (const Edge& ed : merged) {
    degree[ed.i] += ed.w;
    degree[ed.j] += ed.w;
  }
  const double total = std::accumulate(degree.begin(), degree.end(), 0.0);
  auto value = [&](int i, int c) {
    return static_cast<double>(X[static_cast<size_t>(rows[i]) * d + c]);
  };
  std::vector<double> num(d, 0), mean(d, 0), den(d, 0), second(d, 0);
  for (const Edge& ed : merged) {
    for (int c = 0; c < d; ++c) {
      const double diff = value(ed.i, c) - value(ed.j, c);
      num[c] += ed.w * diff * diff;
    }
  }
  for (int i = 0; i < m; ++i)
    for (int c = 0; c < d; ++c) mean[c] += degree[i] * (value(i, c) - value(0, c));
  for (int c = 0; c < d; ++c) mean[c] /= total;
  for (int i = 0; i < m; ++i) {
    for (int c = 0; c < d; ++c) {
      const double f = value(i, c);
      const double centred = f - value(0, c) - mean[c];
      den[c] += degree[i] * centred * centred;
      second[c] += degree[i] * f * f;
    }
  }
  result.score.resize(d);
  result.constant.resize(d);
  for (int c = 0; c < d; ++c) {
    result.constant[c] = den[c] <= kConstantRelEps * second[c];
    result.score[c] =
        result.constant[c] ? std::numeric_limits<double>::quiet_NaN() : num[c] / den[c];
  }
  return Result<LaplacianScore>::Ok(std::move(result));
}

}  // namespace

Result<LaplacianScore> ComputeLaplacianScore(const float* X, int n, int d,
                                             const std::vector<LabelledPair>& pairs,
                                             const LaplacianScoreParams& params) {
  const std::string invalid = Validate(X, n, d, pairs, params);
  if (!invalid.empty()) return Result<LaplacianScore>::Fail(invalid);
  try {
    return Compute(X, n, d, pairs, params);
  } catch (const std::bad_alloc&) {
    return Result<LaplacianScore>::Fail("laplacian score: out of memory for n = " +
                                        std::to_string(n) + ", d = " + std::to_string(d));
  }
}

std::vector<int> RankDimensions(const LaplacianScore& result, bool highest) {
  std::vector<int> dims;
  for (size_t c = 0; c < result.score.size(); ++c) {
    const bool constant = c < result.constant.size() && result.constant[c];
    if (!constant && std::isfinite(result.score[c])) dims.push_back(static_cast<int>(c));
  }
  std::stable_sort(dims.begin(), dims.end(), [&](int a, int b) {
    return highest ? result.score[a] > result.score[b] : result.score[a] < result.score[b];
  });
  return dims;
}

std::vector<int> SelectDimensions(const LaplacianScore& result, int count, bool highest) {
  std::vector<int> dims = RankDimensions(result, highest);
  dims.resize(std::min<size_t>(dims.size(), static_cast<size_t>(std::max(count, 0))));
  std::sort(dims.begin(), dims.end());
  return dims;
}

std::vector<int> SelectUncorrelated(const std::vector<int>& ranked, const float* X, int n, int d,
                                    int count, double max_abs_correlation, int max_rows) {
  std::vector<int> kept;
  if (count <= 0 || n < 1 || d < 1) return kept;
  if (max_abs_correlation >= 1) {  // off: the plain ranking
    kept.assign(ranked.begin(), ranked.begin() + std::min<std::size_t>(ranked.size(), count));
    std::sort(kept.begin(), kept.end());
    return kept;
  }
  const int step = (n + std::max(max_rows, 1) - 1) / std::max(max_rows, 1);
  const int rows = (n + step - 1) / step;
  // Kept columns, centred and scaled to unit length, one after another: a correlation is then
  // one dot product.
  std::vector<double> unit;
  std::vector<double> column(static_cast<std::size_t>(rows));
  std::vector<int> skipped;  // redundant ones, in rank order
  for (const int dim : ranked) {
    if (static_cast<int>(kept.size()) >= count) break;
    if (dim < 0 || dim >= d) continue;
    double mean = 0;
    for (int r = 0; r < rows; ++r) {
      column[r] = X[static_cast<std::size_t>(r) * step * d + dim];
      mean += column[r];
    }
    mean /= rows;
    double sum_sq = 0;
    for (double& v : column) {
      v -= mean;
      sum_sq += v * v;
    }
    if (!(sum_sq > 0)) continue;  // constant over the rows used
    const double inv_norm = 1 / std::sqrt(sum_sq);
    for (double& v : column) v *= inv_norm;
    bool redundant = false;
    for (std::size_t k = 0; k < kept.size() && !redundant; ++k) {
      const double* other = &unit[k * rows];
      double c = 0;
      for (int r = 0; r < rows; ++r) c += column[r] * other[r];
      redundant = std::abs(c) >= max_abs_correlation;
    }
    if (redundant) {
      skipped.push_back(dim);
      continue;
    }
    unit.insert(unit.end(), column.begin(), column.end());
    kept.push_back(dim);
  }
  // Too few left uncorrelated (a large count): the skipped ones follow, best first.
  for (std::size_t i = 0; i < skipped.size() && static_cast<int>(kept.size()) < count; ++i)
    kept.push_back(skipped[i]);
  std::sort(kept.begin(), kept.end());
  return kept;
}

}  // namespace sketchmo::selection
