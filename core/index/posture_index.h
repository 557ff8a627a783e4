// SPDX-License-Identifier: MIT
// Nearest-neighbour search over the bundle's index points: a nanoflann k-d tree behind this one
// header (Debian ships nanoflann 1.4.3; nothing else in sketchmo includes it), and a brute-force
// search with the same interface, the reference in tests and benchmarks.
//
// Build() allocates (once, at bundle load). Search() does not allocate: the tree's dimension
// is a compile-time constant (the data is zero-padded to the next supported size) so nanoflann
// keeps its per-query state on the stack, and results go to a caller's ResultSink.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace sketchmo {

// Receives candidate points during a search. The search skips every point whose squared
// distance is not below WorstDistSq(), so a sink that keeps "the best k of something" makes
// the search exact for that something (e.g. k distinct motions).
class ResultSink {
 public:
  virtual ~ResultSink() = default;
  virtual void Add(float dist_sq, std::uint32_t point) = 0;
  virtual float WorstDistSq() const = 0;
};

class PostureIndex {
 public:
  PostureIndex();
  ~PostureIndex();
  PostureIndex(const PostureIndex&) = delete;
  PostureIndex& operator=(const PostureIndex&) = delete;

  // Builds the tree over n points of `dims` floats each (row-major), and keeps its own copy of
  // them in the tree's leaf order. False with *error when dims is outside [1, kMaxDims] or n
  // is 0.
  bool Build(const float* data, std::size_t n, int dims, std::string* error);

  // Exact search with the k-d tree: every point closer than the sink's worst is offered.
  // The search's state lives on the caller's stack and in its sink, so any number of threads
  // may search one index at once, each with its own sink.
  void Search(const float* query, ResultSink& sink) const;
  // The same result by scanning every point.
  void SearchBruteForce(const float* query, ResultSink& sink) const;

  // Point `point`'s row (the `dims` values given to Build).
  const float* Point(std::uint32_t point) const {
    return &rows_[static_cast<std::size_t>(row_of_[point]) * dims_];
  }
  std::size_t size() const { return n_; }
  int dims() const { return dims_; }
  static constexpr int kMaxDims = 783;

 private:
  struct Tree;
  std::unique_ptr<Tree> tree_;
  std::vector<float> rows_;             // the points' rows, in leaf order
  std::vector<float> head_;             // each row's first dims again, packed (see the .cc)
  std::vector<std::uint32_t> order_;    // point stored in each row
  std::vector<std::uint32_t> row_of_;   // row of each point
  std::size_t n_ = 0;
  int dims_ = 0;
};

}  // namespace sketchmo
