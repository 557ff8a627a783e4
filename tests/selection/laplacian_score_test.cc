// SPDX-License-Identifier: MIT
#include "tools/selection/laplacian_score.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <set>
#include <vector>

namespace sketchmo::selection {
namespace {

// Row-major n x d data.
struct Data {
  int n = 0, d = 0;
  std::vector<float> x;
  float& at(int i, int c) { return x[static_cast<size_t>(i) * d + c]; }
};

Data RandomData(int n, int d, unsigned seed) {
  Data data{n, d, std::vector<float>(static_cast<size_t>(n) * d)};
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (float& v : data.x) v = u(rng);
  return data;
}

struct Reference {
  std::vector<double> score;
  std::vector<bool> constant;
  double t = 0;
  int edges = 0;
};

// The definition, literally: dense n x n S, D and L, O(n^2) memory, kNN by sorting every row.
Reference DenseLaplacianScore(const Data& data, const std::vector<LabelledPair>& pairs, int k,
                              double t) {
  const int n = data.n;
  Eigen::MatrixXd x(n, data.d);
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < data.d; ++c) x(i, c) = data.x[static_cast<size_t>(i) * data.d + c];
  Eigen::MatrixXd d2(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) d2(i, j) = (x.row(i) - x.row(j)).squaredNorm();
  Eigen::MatrixXd adjacent = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    std::vector<int> others;
    for (int j = 0; j < n; ++j)
      if (j != i) others.push_back(j);
    std::sort(others.begin(), others.end(),
              [&](int a, int b) { return d2(i, a) < d2(i, b) || (d2(i, a) == d2(i, b) && a < b); });
    for (int q = 0; q < std::min<int>(k, others.size()); ++q)
      adjacent(i, others[q]) = adjacent(others[q], i) = 1;
  }
  Reference ref;
  if (t == 0) {
    double sum = 0;
    int count = 0;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j)
        if (adjacent(i, j) != 0) sum += d2(i, j), ++count;
    t = sum / count;
  }
  ref.t = t;
  Eigen::MatrixXd s = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (adjacent(i, j) != 0) s(i, j) = std::exp(-d2(i, j) / t);
  for (const LabelledPair& p : pairs) s(p.a, p.b) = s(p.b, p.a) = 1;
  s.diagonal().setZero();
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) ref.edges += s(i, j) != 0;
  const Eigen::VectorXd one = Eigen::VectorXd::Ones(n);
  const Eigen::MatrixXd dm = (s * one).asDiagonal();
  const Eigen::MatrixXd l = dm - s;
  for (int c = 0; c < data.d; ++c) {
    const Eigen::VectorXd f = x.col(c);
    const Eigen::VectorXd ft = f - (f.dot(dm * one) / one.dot(dm * one)) * one;
    const double den = ft.dot(dm * ft);
    ref.constant.push_back(den <= 1e-20 * f.dot(dm * f));
    ref.score.push_back(ft.dot(l * ft) / den);
  }
  return ref;
}

void ExpectMatchesReference(const Result<LaplacianScore>& r, const Reference& ref) {
  ASSERT_TRUE(r.ok()) << r.error;
  ASSERT_EQ(r.value->score.size(), ref.score.size());
  EXPECT_NEAR(r.value->t_used, ref.t, 1e-12 * ref.t);
  EXPECT_EQ(r.value->edges, ref.edges);
  for (size_t c = 0; c < ref.score.size(); ++c) {
    EXPECT_EQ(r.value->constant[c], ref.constant[c]) << "dimension " << c;
    if (ref.constant[c]) {
      EXPECT_TRUE(std::isnan(r.value->score[c])) << "dimension " << c;
    } else {
      EXPECT_NEAR(r.value->score[c], ref.score[c], 1e-9 * std::abs(ref.score[c])) << "dimension " << c;
    }
  }
}

TEST(LaplacianScore, MatchesDenseDefinitionOnRandomData) {
  Data data = RandomData(200, 30, 11);
  for (int i = 0; i < data.n; ++i) data.at(i, 7) = 0.25f;  // a constant column
  const std::vector<LabelledPair> pairs = {{0, 199}, {3, 50}, {10, 11}, {50, 3}, {120, 7}};
  LaplacianScoreParams params;
  const Result<LaplacianScore> r = ComputeLaplacianScore(data.x.data(), 200, 30, pairs, params);
  const Reference ref = DenseLaplacianScore(data, pairs, params.k, 0);
  ExpectMatchesReference(r, ref);
  EXPECT_TRUE(r.value->constant[7]);
  EXPECT_EQ(std::count(r.value->constant.begin(), r.value->constant.end(), true), 1);
  EXPECT_EQ(r.value->pairs_used, 4);  // {3,50} and {50,3} are one pair
  EXPECT_EQ(r.value->sample_rows.size(), 200u);
}

TEST(LaplacianScore, MatchesDenseDefinitionWithGivenTAndLargerK) {
  const Data data = RandomData(150, 12, 5);
  LaplacianScoreParams params;
  params.k = 9;
  params.t = 0.7;
  const Result<LaplacianScore> r = ComputeLaplacianScore(data.x.data(), 150, 12, {{1, 2}}, params);
  ExpectMatchesReference(r, DenseLaplacianScore(data, {{1, 2}}, 9, 0.7));
  EXPECT_EQ(r.value->t_used, 0.7);
}

// Values on a 3-level grid: many duplicate rows and equal distances, so the kNN tie rule
// (lower row first) decides the graph.
TEST(LaplacianScore, MatchesDenseDefinitionWithTies) {
  Data data = RandomData(90, 5, 3);
  for (float& v : data.x) v = std::round(v * 2) / 2;
  const Result<LaplacianScore> r =
      ComputeLaplacianScore(data.x.data(), 90, 5, {{4, 80}}, LaplacianScoreParams{});
  ExpectMatchesReference(r, DenseLaplacianScore(data, {{4, 80}}, 5, 0));
}

// Four points, k = 1: feature 0 takes 0, 1, 3, 6; feature 1 is 7 everywhere.
//   nearest: 0->1 (d2 1), 1->0 (1 < 4), 2->1 (4 < 9), 3->2 (9)
//   edges {0,1} d2 1, {1,2} d2 4, {2,3} d2 9;  t = (1 + 4 + 9) / 3 = 14/3
//   w = exp(-3/14) = 0.807118, exp(-12/14) = 0.424373, exp(-27/14) = 0.145356
//   D = (0.807118, 1.231491, 0.569729, 0.145356), 1'D1 = 2.753693
//   mean = (1 * 1.231491 + 3 * 0.569729 + 6 * 0.145356) / 2.753693 = 1.384617
//   f~'Lf~ = 0.807118 * 1 + 0.424373 * 4 + 0.145356 * 9 = 3.812810
//   f~'Df~ = sum D_i (f_i - 1.384617)^2 = 6.312569;  LS_0 = 0.604003
// With the pair (0, 1) labelled similar, w01 becomes 1 (t stays 14/3, edges stay 3):
//   D = (1, 1.424373, 0.569729, 0.145356), mean = 1.275919,
//   f~'Lf~ = 4.005693, f~'Df~ = 6.673796, LS_0 = 0.600212
TEST(LaplacianScore, HandComputedTinyCase) {
  const std::vector<float> x = {0, 7, 1, 7, 3, 7, 6, 7};
  LaplacianScoreParams params;
  params.k = 1;
  const Result<LaplacianScore> r = ComputeLaplacianScore(x.data(), 4, 2, {}, params);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_NEAR(r.value->t_used, 14.0 / 3.0, 1e-12);
  EXPECT_EQ(r.value->edges, 3);
  EXPECT_NEAR(r.value->score[0], 0.6040029344098882, 1e-12);
  EXPECT_FALSE(r.value->constant[0]);
  EXPECT_TRUE(r.value->constant[1]);
  EXPECT_TRUE(std::isnan(r.value->score[1]));

  const Result<LaplacianScore> p = ComputeLaplacianScore(x.data(), 4, 2, {{0, 1}}, params);
  ASSERT_TRUE(p.ok()) << p.error;
  EXPECT_NEAR(p.value->t_used, 14.0 / 3.0, 1e-12);
  EXPECT_EQ(p.value->edges, 3);
  EXPECT_EQ(p.value->pairs_used, 1);
  EXPECT_NEAR(p.value->score[0], 0.6002120435936977, 1e-12);
}

TEST(LaplacianScore, ConstantColumnsAreFlaggedAndNeverSelected) {
  Data data = RandomData(80, 8, 9);
  for (int i = 0; i < data.n; ++i) {
    data.at(i, 0) = 0.0f;
    data.at(i, 3) = 0.3f;
    data.at(i, 6) = 1000.5f;
  }
  const Result<LaplacianScore> r =
      ComputeLaplacianScore(data.x.data(), 80, 8, {{2, 70}}, LaplacianScoreParams{});
  ASSERT_TRUE(r.ok()) << r.error;
  for (int c = 0; c < 8; ++c) EXPECT_EQ(r.value->constant[c], c == 0 || c == 3 || c == 6) << c;
  for (bool highest : {false, true}) {
    const std::vector<int> all = SelectDimensions(*r.value, 8, highest);
    EXPECT_EQ(all, (std::vector<int>{1, 2, 4, 5, 7}));
    EXPECT_EQ(RankDimensions(*r.value, highest).size(), 5u);
  }
}

TEST(SelectDimensions, SmallestAndHighestOnKnownScores) {
  LaplacianScore r;
  // Dimension 2 is constant (with a score that would otherwise win both ways).
  r.score = {0.5, 0.2, 0.0, 0.2, 0.9, 0.1};
  r.constant = {false, false, true, false, false, false};
  EXPECT_EQ(RankDimensions(r, false), (std::vector<int>{5, 1, 3, 0, 4}));
  EXPECT_EQ(RankDimensions(r, true), (std::vector<int>{4, 0, 1, 3, 5}));
  EXPECT_EQ(SelectDimensions(r, 2, false), (std::vector<int>{1, 5}));  // 1 beats 3 on the tie
  EXPECT_EQ(SelectDimensions(r, 3, false), (std::vector<int>{1, 3, 5}));
  EXPECT_EQ(SelectDimensions(r, 2, true), (std::vector<int>{0, 4}));
  EXPECT_EQ(SelectDimensions(r, 3, true), (std::vector<int>{0, 1, 4}));  // 1 beats 3 again
  EXPECT_EQ(SelectDimensions(r, 10, true), (std::vector<int>{0, 1, 3, 4, 5}));
  EXPECT_TRUE(SelectDimensions(r, 0, false).empty());
  EXPECT_TRUE(SelectDimensions(r, -3, false).empty());
}

// The documented sampling, written again from SELECTION.md.
std::vector<int> DocumentedSample(int n, const std::vector<LabelledPair>& pairs, int max_samples,
                                  std::uint64_t seed) {
  std::vector<int> rows;
  std::set<int> taken;
  for (const LabelledPair& p : pairs) {
    const int extra = !taken.count(p.a) + !taken.count(p.b);
    if (static_cast<int>(taken.size()) + extra > max_samples) continue;
    for (int r : {p.a, p.b})
      if (taken.insert(r).second) rows.push_back(r);
  }
  std::vector<int> pool;
  for (int r = 0; r < n; ++r)
    if (!taken.count(r)) pool.push_back(r);
  std::mt19937_64 rng(seed);
  for (int i = 0; static_cast<int>(rows.size()) < max_samples; ++i) {
    const std::uint64_t bound = pool.size() - i;
    const std::uint64_t max = std::numeric_limits<std::uint64_t>::max();
    const std::uint64_t rem = (max % bound + 1) % bound;  // 2^64 mod bound
    std::uint64_t v = rng();
    while (v > max - rem) v = rng();
    std::swap(pool[i], pool[i + v % bound]);
    rows.push_back(pool[i]);
  }
  std::sort(rows.begin(), rows.end());
  return rows;
}

TEST(LaplacianScore, SamplingIsDeterministicAndKeepsPairRows) {
  const Data data = RandomData(500, 6, 21);
  const std::vector<LabelledPair> pairs = {{5, 400}, {17, 499}};
  LaplacianScoreParams params;
  params.max_samples = 100;
  params.seed = 7;
  const Result<LaplacianScore> a = ComputeLaplacianScore(data.x.data(), 500, 6, pairs, params);
  const Result<LaplacianScore> b = ComputeLaplacianScore(data.x.data(), 500, 6, pairs, params);
  ASSERT_TRUE(a.ok()) << a.error;
  EXPECT_EQ(a.value->sample_rows, b.value->sample_rows);
  EXPECT_EQ(a.value->score, b.value->score);
  EXPECT_EQ(a.value->sample_rows, DocumentedSample(500, pairs, 100, 7));
  EXPECT_EQ(a.value->sample_rows.size(), 100u);
  EXPECT_TRUE(std::is_sorted(a.value->sample_rows.begin(), a.value->sample_rows.end()));
  EXPECT_EQ(std::set<int>(a.value->sample_rows.begin(), a.value->sample_rows.end()).size(), 100u);
  for (int row : {5, 400, 17, 499})
    EXPECT_TRUE(std::binary_search(a.value->sample_rows.begin(), a.value->sample_rows.end(), row)) << row;
  EXPECT_EQ(a.value->pairs_used, 2);

  // The scores are those of the graph on the sampled rows alone.
  Data sub{100, 6, {}};
  std::vector<int> position(500, -1);
  for (int i = 0; i < 100; ++i) {
    position[a.value->sample_rows[i]] = i;
    for (int c = 0; c < 6; ++c) sub.x.push_back(data.x[a.value->sample_rows[i] * 6 + c]);
  }
  ExpectMatchesReference(
      a, DenseLaplacianScore(sub, {{position[5], position[400]}, {position[17], position[499]}},
                             params.k, 0));

  params.seed = 8;
  const Result<LaplacianScore> c = ComputeLaplacianScore(data.x.data(), 500, 6, pairs, params);
  EXPECT_NE(c.value->sample_rows, a.value->sample_rows);
  EXPECT_EQ(c.value->sample_rows, DocumentedSample(500, pairs, 100, 8));
}

TEST(LaplacianScore, PairsThatDoNotFitTheSampleAreDropped) {
  const Data data = RandomData(50, 3, 2);
  LaplacianScoreParams params;
  params.max_samples = 3;
  const std::vector<LabelledPair> pairs = {{0, 1}, {2, 3}, {4, 5}};
  const Result<LaplacianScore> r = ComputeLaplacianScore(data.x.data(), 50, 3, pairs, params);
  ASSERT_TRUE(r.ok()) << r.error;
  ASSERT_EQ(r.value->sample_rows.size(), 3u);
  EXPECT_EQ(r.value->sample_rows[0], 0);
  EXPECT_EQ(r.value->sample_rows[1], 1);
  EXPECT_EQ(r.value->pairs_used, 1);
}

TEST(LaplacianScore, ThreadCountDoesNotChangeTheResult) {
  const Data data = RandomData(300, 20, 4);  // 3 Gram blocks
  LaplacianScoreParams params;
  const Result<LaplacianScore> one = ComputeLaplacianScore(data.x.data(), 300, 20, {}, params);
  params.threads = 2;
  const Result<LaplacianScore> two = ComputeLaplacianScore(data.x.data(), 300, 20, {}, params);
  params.threads = 7;
  const Result<LaplacianScore> seven = ComputeLaplacianScore(data.x.data(), 300, 20, {}, params);
  ASSERT_TRUE(one.ok() && two.ok() && seven.ok());
  EXPECT_EQ(one.value->score, two.value->score);
  EXPECT_EQ(one.value->score, seven.value->score);
  EXPECT_EQ(one.value->edges, two.value->edges);
  EXPECT_EQ(one.value->t_used, seven.value->t_used);
}

// Two clusters 10 apart on feature 0, noise elsewhere; k = 3 keeps the graph inside the
// clusters. A pair joining one point of each adds an edge of weight 1 across a gap of ~10 in
// feature 0, so f~'Lf~ of feature 0 grows by ~100 and its score rises many times over, while
// the noise features, whose values differ by < 1 across the pair, barely move.
TEST(LaplacianScore, LabelledPairAcrossClustersRaisesTheSeparatingFeature) {
  Data data = RandomData(40, 3, 8);
  for (int i = 0; i < 40; ++i) data.at(i, 0) = (i < 20 ? 0.0f : 10.0f) + 0.1f * data.at(i, 0);
  LaplacianScoreParams params;
  params.k = 3;
  const Result<LaplacianScore> before = ComputeLaplacianScore(data.x.data(), 40, 3, {}, params);
  const Result<LaplacianScore> after = ComputeLaplacianScore(data.x.data(), 40, 3, {{0, 39}}, params);
  ASSERT_TRUE(before.ok() && after.ok());
  EXPECT_EQ(after.value->edges, before.value->edges + 1);
  EXPECT_EQ(after.value->t_used, before.value->t_used);
  EXPECT_GT(after.value->score[0], 10 * before.value->score[0]);
  for (int c : {1, 2}) EXPECT_NEAR(after.value->score[c], before.value->score[c], 0.2 * before.value->score[c]) << c;
  // The selection follows: feature 0 is the most graph-respecting before the pair.
  EXPECT_EQ(RankDimensions(*before.value, false).front(), 0);
  ExpectMatchesReference(after, DenseLaplacianScore(data, {{0, 39}}, 3, 0));
}

TEST(LaplacianScore, RejectsBadInputWithAMessage) {
  Data data = RandomData(10, 3, 1);
  const float* x = data.x.data();
  LaplacianScoreParams ok;
  auto error = [&](const float* xs, int n, int d, std::vector<LabelledPair> pairs,
                   LaplacianScoreParams p) {
    const Result<LaplacianScore> r = ComputeLaplacianScore(xs, n, d, pairs, p);
    EXPECT_TRUE(r.value->score.empty() && r.value->sample_rows.empty());
    return r.error;
  };
  EXPECT_NE(error(x, 1, 3, {}, ok).find("at least 2 samples"), std::string::npos);
  EXPECT_NE(error(x, 10, 0, {}, ok).find("at least 1 dimension"), std::string::npos);
  EXPECT_NE(error(nullptr, 10, 3, {}, ok).find("null"), std::string::npos);
  LaplacianScoreParams p = ok;
  p.k = 0;
  EXPECT_NE(error(x, 10, 3, {}, p).find("k must be"), std::string::npos);
  p = ok;
  p.t = -1;
  EXPECT_NE(error(x, 10, 3, {}, p).find("t must be"), std::string::npos);
  p.t = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(error(x, 10, 3, {}, p).find("t must be"), std::string::npos);
  p = ok;
  p.max_samples = 1;
  EXPECT_NE(error(x, 10, 3, {}, p).find("max_samples"), std::string::npos);
  p = ok;
  p.threads = 0;
  EXPECT_NE(error(x, 10, 3, {}, p).find("threads"), std::string::npos);
  EXPECT_NE(error(x, 10, 3, {{0, 1}, {2, 10}}, ok).find("pair 1 (2, 10)"), std::string::npos);
  EXPECT_NE(error(x, 10, 3, {{-1, 1}}, ok).find("pair 0"), std::string::npos);
  EXPECT_NE(error(x, 10, 3, {{4, 4}}, ok).find("itself"), std::string::npos);
  data.at(2, 1) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_NE(error(x, 10, 3, {}, ok).find("row 2, column 1"), std::string::npos);
  // Fewer rows than k + 1: every other row is a neighbour.
  const Result<LaplacianScore> small = ComputeLaplacianScore(x, 2, 3, {}, ok);
  ASSERT_TRUE(small.ok()) << small.error;
  EXPECT_EQ(small.value->edges, 1);
}

}  // namespace
}  // namespace sketchmo::selection

namespace sketchmo::selection {
namespace {

// Reference for SelectUncorrelated, written plainly: Eigen's column correlations over every
// row, then the greedy walk, then the skipped ones.
std::vector<int> PlainUncorrelated(const Data& data, const std::vector<int>& ranked, int count,
                                   double max_abs) {
  const Eigen::MatrixXd x =
      Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          data.x.data(), data.n, data.d)
          .cast<double>();
  const Eigen::MatrixXd centred = x.rowwise() - x.colwise().mean();
  const Eigen::VectorXd norm = centred.colwise().norm();
  std::vector<int> kept, skipped;
  for (int dim : ranked) {
    if (static_cast<int>(kept.size()) == count) break;
    if (norm[dim] == 0) continue;
    bool redundant = false;
    for (int k : kept) {
      const double c = centred.col(dim).dot(centred.col(k)) / (norm[dim] * norm[k]);
      redundant |= std::abs(c) >= max_abs;
    }
    (redundant ? skipped : kept).push_back(dim);
  }
  for (int dim : skipped)
    if (static_cast<int>(kept.size()) < count) kept.push_back(dim);
  std::sort(kept.begin(), kept.end());
  return kept;
}

TEST(SelectUncorrelated, SkipsNearCopiesAndAddsThemBackWhenShort) {
  Data data = RandomData(200, 6, 41);
  for (int i = 0; i < data.n; ++i) {
    data.at(i, 1) = 2 * data.at(i, 0) + 1;  // a copy of 0 (r = 1)
    data.at(i, 3) = -data.at(i, 2);         // a mirror of 2 (r = -1)
    data.at(i, 5) = 0.25f;                  // constant
  }
  const std::vector<int> ranked = {1, 0, 3, 2, 5, 4};
  EXPECT_EQ(SelectUncorrelated(ranked, data.x.data(), data.n, data.d, 3, 0.75),
            (std::vector<int>{1, 3, 4}));
  // Off: the ranking as it is, constant column included (RankDimensions removes those).
  EXPECT_EQ(SelectUncorrelated(ranked, data.x.data(), data.n, data.d, 3, 1.0),
            (std::vector<int>{0, 1, 3}));
  // More than the uncorrelated ones: the skipped follow in rank order; never the constant.
  EXPECT_EQ(SelectUncorrelated(ranked, data.x.data(), data.n, data.d, 4, 0.75),
            (std::vector<int>{0, 1, 3, 4}));
  EXPECT_EQ(SelectUncorrelated(ranked, data.x.data(), data.n, data.d, 9, 0.75),
            (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_TRUE(SelectUncorrelated(ranked, data.x.data(), data.n, data.d, 0, 0.75).empty());
}

TEST(SelectUncorrelated, MatchesThePlainReferenceOnMixedColumns) {
  // Columns built as random mixtures of 6 sources, so that correlations span [0, 1).
  const int n = 500, d = 40, sources = 6;
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0, 1);
  Eigen::MatrixXd src(n, sources), mix(sources, d);
  for (int i = 0; i < src.size(); ++i) src.data()[i] = g(rng);
  for (int i = 0; i < mix.size(); ++i) mix.data()[i] = g(rng);
  const Eigen::MatrixXd cols = src * mix;
  Data data{n, d, std::vector<float>(static_cast<std::size_t>(n) * d)};
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < d; ++c) data.at(i, c) = static_cast<float>(cols(i, c));
  std::vector<int> ranked(d);
  std::iota(ranked.begin(), ranked.end(), 0);
  std::shuffle(ranked.begin(), ranked.end(), rng);
  for (double max_abs : {0.3, 0.6, 0.75, 0.9}) {
    for (int count : {3, 10, 25}) {
      EXPECT_EQ(SelectUncorrelated(ranked, data.x.data(), n, d, count, max_abs, n),
                PlainUncorrelated(data, ranked, count, max_abs))
          << max_abs << " " << count;
    }
  }
  // With 6 sources at most 6 columns can be pairwise below a tight bound; the rest fill in.
  EXPECT_EQ(SelectUncorrelated(ranked, data.x.data(), n, d, 25, 0.3, n).size(), 25u);
}

TEST(SelectUncorrelated, UsesEveryStepthRowWhenThereAreMany) {
  // Column 1 equals column 0 on even rows only; with max_rows = n / 2 the filter sees the even
  // rows (step 2) and calls them copies, with every row it does not.
  Data data = RandomData(1000, 2, 3);
  for (int i = 0; i < data.n; i += 2) data.at(i, 1) = data.at(i, 0);
  const std::vector<int> ranked = {0, 1};
  EXPECT_EQ(SelectUncorrelated(ranked, data.x.data(), data.n, 2, 2, 0.9, 500),
            (std::vector<int>{0, 1}));  // 1 is skipped, then added back: 2 were asked for
  EXPECT_EQ(SelectUncorrelated(ranked, data.x.data(), data.n, 2, 1, 0.9, 500),
            (std::vector<int>{0}));
  Data three = RandomData(1000, 3, 4);
  for (int i = 0; i < three.n; i += 2) three.at(i, 1) = three.at(i, 0);
  EXPECT_EQ(SelectUncorrelated({0, 1, 2}, three.x.data(), three.n, 3, 2, 0.9, 500),
            (std::vector<int>{0, 2}));  // step 2: 1 is a copy of 0 there
  EXPECT_EQ(SelectUncorrelated({0, 1, 2}, three.x.data(), three.n, 3, 2, 0.9, 1000),
            (std::vector<int>{0, 1}));  // every row: r is about 0.5
}

}  // namespace
}  // namespace sketchmo::selection
