// SPDX-License-Identifier: MIT
#include "core/index/posture_index.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>
#include <vector>

#include "tests/support/alloc_counter.h"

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
  std::string error;
  ASSERT_TRUE(index.Build(data.data(), n, dims, &error)) << error;
  for (int q = 0; q < 20; ++q) {
    std::vector<float> query(dims);
    for (float& v : query) v = bin(rng) / 16.0f;
    if (q % 5 == 0) std::copy_n(&data[q * dims], dims, query.begin());  // an exact hit
    for (int k : {1, 4, 32}) {
      TopK tree(k), brute(k);
      index.Search(query.data(), tree);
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
  std::string error;
  {
    std::vector<float> temporary = kept;
    ASSERT_TRUE(index.Build(temporary.data(), n, dims, &error)) << error;
    std::fill(temporary.begin(), temporary.end(), 99.0f);  // then freed
  }
  for (std::uint32_t p = 0; p < n; ++p)
    ASSERT_TRUE(std::equal(kept.begin() + p * dims, kept.begin() + (p + 1) * dims, index.Point(p)))
        << "point " << p;
  for (int q = 0; q < 10; ++q) {
    std::vector<float> query(dims);
    for (float& v : query) v = u(rng);
    for (bool brute : {false, true}) {
      TopK sink(8);
      brute ? index.SearchBruteForce(query.data(), sink) : index.Search(query.data(), sink);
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

INSTANTIATE_TEST_SUITE_P(Dims, IndexVsBruteForce, ::testing::Values(3, 16, 40, 81, 100, 783));

TEST(PostureIndex, RejectsBadSizes) {
  PostureIndex index;
  std::string error;
  std::vector<float> data(10, 0.5f);
  EXPECT_FALSE(index.Build(data.data(), 0, 5, &error));
  EXPECT_FALSE(index.Build(data.data(), 2, 0, &error));
  EXPECT_FALSE(index.Build(data.data(), 2, 784, &error));
  EXPECT_NE(error.find("dims 784"), std::string::npos) << error;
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
  std::string error;
  ASSERT_TRUE(index.Build(data.data(), 5000, dims, &error));
  std::vector<float> query(dims, 0.5f);
  testing::AllocationScope scope;
  Nearest sink;
  for (int i = 0; i < 50; ++i) index.Search(query.data(), sink);
  EXPECT_EQ(scope.Count(), 0u);
  EXPECT_LT(sink.best, std::numeric_limits<float>::infinity());
}

}  // namespace
}  // namespace sketchmo
