// SPDX-License-Identifier: MIT
#include "core/index/posture_index.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <tuple>
#include <limits>
#include <random>
#include <vector>

#include "tests/support/alloc_counter.h"
#include "tests/support/result_assert.h"

namespace sketchmo {
namespace {

// Keeps the k smallest squared distances offered.
class TopK final : public ResultSink {
 public:
  explicit TopK(int k) : k_(k) {}
  void Add(float d2, std::uint32_t point) override {
    best_.push_back({d2, point});
    std::sort(best_.begin(), best_.end());
    if (static_cast<int>(best_.size()) > k_) best_.pop_back();
  }
  float WorstDistSq() const override {
    return static_cast<int>(best_.size()) < k_ ? std::numeric_limits<float>::infinity()
                                               : best_.back().first;
  }
  std::vector<std::pair<float, std::uint32_t>> best_;

 private:
  int k_;
};

// Plain reference: every distance, sorted.
std::vector<float> AllDistances(const std::vector<float>& data, int dims, const float* q) {
  std::vector<float> out;
  for (std::size_t i = 0; i < data.size() / dims; ++i) {
    double d2 = 0;
    for (int d = 0; d < dims; ++d) d2 += (data[i * dims + d] - q[d]) * (data[i * dims + d] - q[d]);
    out.push_back(static_cast<float>(d2));
  }
  std::sort(out.begin(), out.end());
  return out;
}

class IndexVsBruteForce : public ::testing::TestWithParam<int> {};

TEST_P(IndexVsBruteForce, KdTreeFindsTheSameDistances) {
  const int dims = GetParam();
  std::mt19937 rng(dims);
  // Quantised values like the descriptor's, so ties occur: compare distances, not indices.
  std::uniform_int_distribution<int> bin(1, 16);
  const std::size_t n = 3000;
  std::vector<float> data(n * dims);
  for (float& v : data) v = bin(rng) / 16.0f;
  PostureIndex index;
  ASSERT_TRUE(IsOk(index.Build(data.data(), n, dims, {.tree = true})));
  ASSERT_TRUE(index.has_tree());
  for (int q = 0; q < 20; ++q) {
    std::vector<float> query(dims);
    for (float& v : query) v = bin(rng) / 16.0f;
    if (q % 5 == 0) std::copy_n(&data[q * dims], dims, query.begin());  // an exact hit
    for (int k : {1, 4, 32}) {
      TopK tree(k), brute(k);
      index.Search(query.data(), tree, IndexMethod::kTree);
      index.SearchBruteForce(query.data(), brute);
      const std::vector<float> ref = AllDistances(data, dims, query.data());
      ASSERT_EQ(tree.best_.size(), static_cast<std::size_t>(k));
      ASSERT_EQ(brute.best_.size(), static_cast<std::size_t>(k));
      for (int i = 0; i < k; ++i) {
        EXPECT_NEAR(tree.best_[i].first, ref[i], 1e-4f * (1 + ref[i]));
        EXPECT_NEAR(brute.best_[i].first, ref[i], 1e-4f * (1 + ref[i]));
      }
      if (q % 5 == 0) {
        EXPECT_EQ(tree.best_[0].first, 0.0f);
      }
    }
  }
}

TEST(PostureIndex, KeepsItsOwnCopyAndReportsTheCallersPointNumbers) {
  // The index stores the rows in its leaf order; results and Point() must still speak of the
  // caller's point numbers, and the caller's array may go away after Build.
  const int dims = 24;
  const std::size_t n = 2000;
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-1, 1);
  std::vector<float> kept(n * dims);
  for (float& v : kept) v = u(rng);
  PostureIndex index;
  {
    std::vector<float> temporary = kept;
    ASSERT_TRUE(IsOk(index.Build(temporary.data(), n, dims, {.tree = true})));
    std::fill(temporary.begin(), temporary.end(), 99.0f);  // then freed
  }
  for (std::uint32_t p = 0; p < n; ++p)
    ASSERT_TRUE(std::equal(kept.begin() + p * dims, kept.begin() + (p + 1) * dims, index.Point(p)))
        << "point " << p;
  for (int q = 0; q < 10; ++q) {
    std::vector<float> query(dims);
    for (float& v : query) v = u(rng);
    for (IndexMethod method : {IndexMethod::kTree, IndexMethod::kScan, IndexMethod::kBruteForce}) {
      const bool brute = method == IndexMethod::kBruteForce;
      TopK sink(8);
      index.Search(query.data(), sink, method);
      ASSERT_EQ(sink.best_.size(), 8u);
      for (const auto& [d2, point] : sink.best_) {
        double ref = 0;
        for (int d = 0; d < dims; ++d)
          ref += (kept[point * dims + d] - query[d]) * (kept[point * dims + d] - query[d]);
        EXPECT_NEAR(d2, ref, 1e-4 * (1 + ref)) << "point " << point << (brute ? " brute" : " tree");
      }
    }
  }
}

// The k nearest (point, query) offers under a strict order (distance, point, query), so the
// result does not depend on the order of the offers, ties included; each point at most once
// per query (a second offer would show as a duplicate entry).
class StrictTopK final : public ResultSink {
 public:
  explicit StrictTopK(int k) : k_(k) {}
  void SetQuery(int query) override { query_ = query; }
  void Add(float d2, std::uint32_t point) override {
    offers_.emplace_back(d2, point, query_);
    best_.emplace_back(d2, point, query_);
    std::sort(best_.begin(), best_.end());
    if (static_cast<int>(best_.size()) > k_) best_.pop_back();
  }
  float WorstDistSq() const override {
    const float kth = static_cast<int>(best_.size()) < k_ ? std::numeric_limits<float>::infinity()
                                                          : std::get<0>(best_.back());
    return std::nextafter(kth, std::numeric_limits<float>::infinity());
  }
  std::vector<std::tuple<float, std::uint32_t, int>> best_, offers_;

 private:
  int k_;
  int query_ = 0;
};

// What the data looks like: descriptor-like values on a grid (many ties), the same with many
// duplicated points, or continuous values.
enum class Data { kGrid, kDuplicates, kContinuous };

struct ScanCase {
  std::size_t n;
  int dims;
  Data data;
};

std::vector<float> MakeData(const ScanCase& c, std::mt19937& rng) {
  std::uniform_int_distribution<int> bin(1, 16);
  std::normal_distribution<float> normal(0, 1);
  std::vector<float> data(c.n * c.dims);
  for (std::size_t i = 0; i < data.size(); ++i) {
    // Later dimensions spread less, as in principal axes.
    const float scale = 1.0f / (1 + static_cast<float>(i % c.dims) / 4);
    data[i] = c.data == Data::kContinuous ? normal(rng) * scale : bin(rng) / 16.0f;
  }
  if (c.data == Data::kDuplicates) {
    // Every point a copy of one of the first n / 8 + 1.
    std::uniform_int_distribution<std::size_t> source(0, c.n / 8);
    for (std::size_t p = c.n / 8 + 1; p < c.n; ++p)
      std::copy_n(&data[source(rng) * c.dims], c.dims, &data[p * c.dims]);
  }
  return data;
}

class ScanVsBruteForce : public ::testing::TestWithParam<ScanCase> {};

// The scan (every kernel) and the k-d tree offer what the brute-force scan offers: the same k
// nearest points per query, at bitwise equal distances, ties and duplicates included, one query
// or four at once; and the brute-force distances are the true ones.
TEST_P(ScanVsBruteForce, SameNearestPointsAndBitwiseEqualDistances) {
  const ScanCase c = GetParam();
  std::mt19937 rng(static_cast<unsigned>(c.n * 1000 + c.dims));
  const std::vector<float> data = MakeData(c, rng);
  using Kernel = IndexBuildOptions::Kernel;
  std::vector<std::unique_ptr<PostureIndex>> indexes;
  for (Kernel kernel : {Kernel::kBest, Kernel::kSse2, Kernel::kPortable}) {
    indexes.push_back(std::make_unique<PostureIndex>());
    ASSERT_TRUE(IsOk(indexes.back()->Build(data.data(), c.n, c.dims,
                                           {.tree = kernel == Kernel::kBest, .kernel = kernel})));
  }
  EXPECT_STREQ(indexes[1]->scan_kernel(), "sse2");
  EXPECT_STREQ(indexes[2]->scan_kernel(), "portable");
  // Indexes that search another's image, as one stored in a bundle is searched (the tree's
  // leaf order and the partition order): checked, then the same answers.
  for (int from : {0, 1}) {
    indexes.push_back(std::make_unique<PostureIndex>());
    ASSERT_TRUE(IsOk(indexes.back()->Adopt(indexes[from]->image())));
    EXPECT_FALSE(indexes.back()->has_tree());
  }
  const PostureIndex& reference = *indexes[0];
  std::uniform_int_distribution<std::size_t> point(0, c.n - 1);
  std::normal_distribution<float> noise(0, 0.05f);
  for (int q = 0; q < 12; ++q) {
    // Queries on points (distance 0, and ties among duplicates), near points, and far away.
    std::array<std::vector<float>, 4> queries;
    for (int l = 0; l < 4; ++l) {
      const std::size_t p = point(rng);
      queries[l].assign(data.begin() + p * c.dims, data.begin() + (p + 1) * c.dims);
      if (q % 3 == 1) for (float& v : queries[l]) v += noise(rng);
      if (q % 3 == 2 && l == 3) for (float& v : queries[l]) v = 40.0f;
    }
    const std::array<const float*, 4> many = {queries[0].data(), queries[1].data(),
                                              queries[2].data(), queries[3].data()};
    for (int k : {1, 5, 64}) {
      const int expected = std::min<int>(k, static_cast<int>(c.n) * 4);
      StrictTopK brute(k);
      reference.SearchMany(many, brute, IndexMethod::kBruteForce);
      ASSERT_EQ(static_cast<int>(brute.best_.size()), expected);
      for (const auto& [d2, p, l] : brute.best_) {
        double ref = 0;
        for (int d = 0; d < c.dims; ++d) {
          const double diff = double{data[p * c.dims + d]} - queries[l][d];
          ref += diff * diff;
        }
        ASSERT_NEAR(d2, ref, 1e-5 * (1 + ref));
      }
      for (const auto& index : indexes) {
        for (IndexMethod m : {IndexMethod::kAuto, IndexMethod::kScan, IndexMethod::kTree}) {
          if (m == IndexMethod::kTree && !index->has_tree()) continue;
          StrictTopK got(k);
          index->SearchMany(many, got, m);
          ASSERT_EQ(got.best_, brute.best_) << index->scan_kernel() << " method "
                                            << static_cast<int>(m) << " k " << k << " query " << q;
          // Nothing offered twice.
          std::vector<std::tuple<float, std::uint32_t, int>> offers = got.offers_;
          std::sort(offers.begin(), offers.end(), [](const auto& a, const auto& b) {
            return std::tie(std::get<1>(a), std::get<2>(a)) < std::tie(std::get<1>(b), std::get<2>(b));
          });
          for (std::size_t i = 1; i < offers.size(); ++i)
            ASSERT_FALSE(std::get<1>(offers[i]) == std::get<1>(offers[i - 1]) &&
                         std::get<2>(offers[i]) == std::get<2>(offers[i - 1]));
        }
      }
      // One query alone, as Search: the same as its entries in a 4-query brute force of it.
      StrictTopK one_scan(k), one_brute(k);
      indexes[0]->Search(many[1], one_scan, IndexMethod::kScan);
      indexes[0]->Search(many[1], one_brute, IndexMethod::kBruteForce);
      ASSERT_EQ(one_scan.best_, one_brute.best_);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    SizesAndDims, ScanVsBruteForce,
    ::testing::Values(ScanCase{1, 81, Data::kGrid}, ScanCase{15, 3, Data::kGrid},
                      ScanCase{17, 16, Data::kDuplicates}, ScanCase{33, 1, Data::kGrid},
                      ScanCase{1000, 17, Data::kContinuous}, ScanCase{3000, 81, Data::kGrid},
                      ScanCase{3000, 81, Data::kDuplicates}, ScanCase{20000, 81, Data::kGrid},
                      ScanCase{5000, 40, Data::kContinuous}, ScanCase{2000, 783, Data::kGrid}));

// All points equal: every distance ties, and the k smallest point numbers win.
TEST(PostureIndex, AllPointsEqualGiveTheLowestPointNumbers) {
  const int dims = 81;
  const std::size_t n = 500;
  std::vector<float> data(n * dims, 0.5f);
  PostureIndex index;
  ASSERT_TRUE(IsOk(index.Build(data.data(), n, dims)));
  std::vector<float> query(dims, 0.75f);
  StrictTopK sink(3);
  index.Search(query.data(), sink);
  const float d2 = 81 * 0.0625f;
  const std::vector<std::tuple<float, std::uint32_t, int>> expected = {
      {d2, 0u, 0}, {d2, 1u, 0}, {d2, 2u, 0}};
  EXPECT_EQ(sink.best_, expected);
}

// The scan prunes: on clustered data far fewer points reach the sink than exist.
TEST(PostureIndex, ScanRefinesFewPoints) {
  const ScanCase c{20000, 81, Data::kContinuous};
  std::mt19937 rng(5);
  const std::vector<float> data = MakeData(c, rng);
  PostureIndex index;
  ASSERT_TRUE(IsOk(index.Build(data.data(), c.n, c.dims)));
  StrictTopK sink(4);
  index.Search(&data[123 * c.dims], sink);
  EXPECT_EQ(std::get<1>(sink.best_[0]), 123u);
  EXPECT_LT(sink.offers_.size(), c.n / 20);
}

INSTANTIATE_TEST_SUITE_P(Dims, IndexVsBruteForce, ::testing::Values(3, 16, 40, 81, 100, 783, 805));

TEST(PostureIndex, RejectsBadSizes) {
  PostureIndex index;
  std::vector<float> data(10, 0.5f);
  EXPECT_EQ(index.Build(data.data(), 0, 5).error, "index: 0 points");
  EXPECT_EQ(index.Build(data.data(), 2, 0).error, "index: dims 0 outside 1..805");
  EXPECT_EQ(index.Build(data.data(), 2, 806).error, "index: dims 806 outside 1..805");
  data[7] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(index.Build(data.data(), 2, 5).error,
            "index: point 1 dimension 2 is not a finite number");
}

// A fixed-capacity sink, so the only allocations could come from the search itself.
class Nearest final : public ResultSink {
 public:
  void Add(float d2, std::uint32_t point) override {
    best = d2;
    index = point;
  }
  float WorstDistSq() const override { return best; }
  float best = std::numeric_limits<float>::infinity();
  std::uint32_t index = 0;
};

TEST(PostureIndex, SearchAllocatesNothing) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0, 1);
  const int dims = 81;
  std::vector<float> data(5000 * dims);
  for (float& v : data) v = u(rng);
  PostureIndex index;
  ASSERT_TRUE(IsOk(index.Build(data.data(), 5000, dims)));
  std::vector<float> query(dims, 0.5f);
  std::vector<float> other(dims, 0.25f);
  const std::array<const float*, 4> queries = {query.data(), other.data(), query.data(),
                                               other.data()};
  PostureIndex with_tree;
  ASSERT_TRUE(IsOk(with_tree.Build(data.data(), 5000, dims, {.tree = true})));
  PostureIndex split;  // its helper thread is made here, not by the searches
  ASSERT_TRUE(IsOk(split.Build(data.data(), 5000, dims, {.search_threads = 2})));
  testing::AllocationScope scope;
  Nearest sink;
  for (int i = 0; i < 50; ++i) index.Search(query.data(), sink);
  for (IndexMethod m : {IndexMethod::kScan, IndexMethod::kTree, IndexMethod::kBruteForce}) {
    Nearest many;
    with_tree.SearchMany(queries, many, m);
    EXPECT_LT(many.best, std::numeric_limits<float>::infinity());
  }
  for (int i = 0; i < 50; ++i) {
    Nearest first, second;
    split.SearchManySplit(queries, first, second);
    EXPECT_LT(std::min(first.best, second.best), std::numeric_limits<float>::infinity());
  }
  EXPECT_EQ(scope.Count(), 0u);
  EXPECT_LT(sink.best, std::numeric_limits<float>::infinity());
}

}  // namespace
}  // namespace sketchmo
