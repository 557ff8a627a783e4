// SPDX-License-Identifier: MIT
#include "core/retrieval/retrieval.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include <Eigen/Eigenvalues>

#include "core/bundle/huge_pages.h"
#include "core/projection/projection.h"
#include "core/retrieval/best_sink.h"
#include "core/retrieval/partial.h"
#include "core/retrieval/view_fit.h"
#include "core/sketch/sketch.h"

namespace sketchmo {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
// The sequence DP's price of a sketch left out (BestOrderedMatch says why this much).
constexpr float kSkip = 1000.0f;
using detail::BestSink;
using detail::SinkKey;

bool NeighbourViews(int a, int b) {  // views 1..8 on a circle
  const int d = std::abs(a - b);
  return d <= 1 || d == kViewCount - 1;
}

}  // namespace

const char* QueryStatusMessage(QueryStatus status) {
  switch (status) {
    case QueryStatus::kOk:
      return "ok";
    case QueryStatus::kNonFinite:
      return "the posture has a coordinate that is not a finite number";
    case QueryStatus::kBadOptions:
      return "query options out of range";
    case QueryStatus::kTooManySketches:
      return "a sequence has 1 to 8 sketches";
    case QueryStatus::kTooManyPicks:
      return "a sequence has at most 8 picks";
    case QueryStatus::kBadScratch:
      return "query scratch does not fit this engine (make it with Engine::MakeScratch)";
  }
  return "unknown query status";
}

Result<std::vector<std::int32_t>> MapPointsToMotions(const Bundle& bundle) {
  using Motions = Result<std::vector<std::int32_t>>;
  const std::size_t n = bundle.point_count();
  if (n != bundle.keyposes.size() * kViewCount) {
    return Motions::Fail("bundle points are not " + std::to_string(kViewCount) +
                         " views per key posture");
  }
  std::vector<std::int32_t> point_motion(n);
  for (std::size_t p = 0; p < n; ++p) {
    const std::size_t kp = p / kViewCount;
    if (bundle.point_keypose[p] != static_cast<std::int32_t>(kp) ||
        bundle.point_view[p] != p % kViewCount + 1) {
      return Motions::Fail("bundle point " + std::to_string(p) +
                           " is out of key posture/view order");
    }
    point_motion[p] = bundle.keyposes[kp].motion;
  }
  return Motions::Ok(std::move(point_motion));
}

Status Engine::Init(const Bundle* bundle, const IndexBuildOptions& index_options) {
  bundle_ = bundle;
  if (PrepareQuantiser(bundle->params, &quantiser_) != DescriptorStatus::kOk) {
    return Status::Fail("bundle descriptor parameters are out of range");
  }
  if (!PrepareSelectedPlan(bundle->selected_dims, &selected_))
    return Status::Fail("bundle selected dimensions are out of range");
  // The sequence search finds a (key posture, view) from its point id without a lookup table.
  Result<std::vector<std::int32_t>> point_motion = MapPointsToMotions(*bundle);
  if (!point_motion.ok()) return Status::Fail(std::move(point_motion.error));
  point_motion_ = std::move(*point_motion.value);
  // The pool's second search (QueryOptions::scan_pool), on bundles small enough for it.
  scan_.reset();
  if (point_motion_.size() <= kScanPoolMaxPoints) {
    auto scan = std::make_shared<PartialMatcher>();
    if (Status s = scan->Init(bundle); !s.ok()) return s;
    scan_ = std::move(scan);
  }
  max_keyposes_ = 0;
  for (const BundleMotion& m : bundle->motions) max_keyposes_ = std::max(max_keyposes_, m.keypose_count);
  // Appended, not resized and then filled: each fresh page is written once (94k key postures
  // are 39 MB of shapes).
  shapes_.clear();
  ReserveHuge(&shapes_, bundle->keyposes.size());
  for (std::size_t k = 0; k < bundle->keyposes.size(); ++k) {
    PoseShape shape;
    PreparePoseShape(bundle->KeyposePose(static_cast<int>(k)), &shape);
    shapes_.push_back(shape);
  }
  std::string why = bundle->search_problem;
  if (bundle->search && !index_options.tree) {
    Status adopted = AdoptSearch(*bundle->search, index_options);
    if (adopted.ok()) {
      index_origin_ = "stored";
      return Status::Ok();
    }
    why = std::move(adopted.error);
  }
  // Loaded with only the spot-check points' features (BundleLoadOptions::all_features false),
  // the bundle has nothing to build from: LoadForSearch then reads it again in full.
  if (!bundle->all_features)
    return Status::Fail("cannot build a search index: the bundle was loaded without its "
                        "points' features" + (why.empty() ? "" : " (" + why + ")"));
  index_origin_ = why.empty() ? "built" : "built: " + why;
  return BuildSearch(index_options);
}

Status LoadForSearch(const std::string& path, BundleLoadOptions load_options, Bundle* bundle,
                     Engine* engine) {
  load_options.all_features = false;
  for (;;) {
    if (Status loaded = LoadBundle(path, bundle, load_options); !loaded.ok()) return loaded;
    const int threads = bundle->point_count() >= kSplitSearchPoints ? 2 : 1;
    const Status init = engine->Init(bundle, {.search_threads = threads});
    if (init.ok()) return init;
    if (bundle->all_features) return Status::Fail(path + ": " + init.error);
    load_options.all_features = true;  // the engine refused the stored index: build one
  }
}

Status Engine::BuildSearch(const IndexBuildOptions& index_options) {
  const std::size_t n = bundle_->point_count();
  const int dims = bundle_->dims;
  // Principal axes of the index points (see Rotate); on the default bundle this alone took the
  // query's p99 from 3.7 ms to 0.84 ms. The axes only steer the search (any orthonormal basis
  // gives the same distances), so they come from an evenly spaced sample of at most
  // kAxisSamples points, which bounds the covariance's cost (Init measured 59 ms at 81 dims,
  // 2.4 s at 783, most of it the eigen-solve and rotating every point).
  constexpr std::size_t kAxisSamples = 4096;
  const std::size_t stride = (n + kAxisSamples - 1) / kAxisSamples;
  const Eigen::Index samples = static_cast<Eigen::Index>((n + stride - 1) / stride);
  // The distance weighs joint coordinates by kJointCoordinateWeight: the axes are those of
  // the weighted points, and each axis row is multiplied by the weights, so that Rotate maps
  // a feature row f to axes . (w * (f - mean)).
  std::vector<double> weight(static_cast<std::size_t>(dims), 1.0);
  for (int i = 0; i < dims; ++i)
    if (IsJointCoordinateDim(bundle_->selected_dims[static_cast<std::size_t>(i)]))
      weight[static_cast<std::size_t>(i)] = kJointCoordinateWeight;
  Eigen::MatrixXd x(samples, dims);
  for (Eigen::Index r = 0; r < samples; ++r)
    for (int i = 0; i < dims; ++i)
      x(r, i) = bundle_->features[static_cast<std::size_t>(r) * stride * dims + i];
  const Eigen::RowVectorXd mean = x.colwise().mean();
  x.rowwise() -= mean;
  for (int i = 0; i < dims; ++i) x.col(i) *= weight[static_cast<std::size_t>(i)];
  const Eigen::MatrixXd cov = x.transpose() * x;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(cov);
  mean_.resize(dims);
  const int padded = (dims + 7) / 8 * 8;  // rows padded with zeros for Rotate's lanes
  basis_.assign(static_cast<std::size_t>(dims) * padded, 0.0f);
  for (int i = 0; i < dims; ++i) {
    mean_[i] = static_cast<float>(mean[i]);
    const int col = dims - 1 - i;  // eigenvalues ascend
    for (int j = 0; j < dims; ++j)
      basis_[static_cast<std::size_t>(i) * padded + j] = static_cast<float>(
          eig.eigenvectors()(j, col) * weight[static_cast<std::size_t>(j)]);
  }
  // Appended row by row rather than zero-filled first: each fresh page is then touched once.
  std::vector<float> rotated;
  rotated.reserve(n * dims);
  std::array<float, kFeatureDimensionCount> row;
  for (std::size_t p = 0; p < n; ++p) {
    Rotate(&bundle_->features[p * dims], row.data());
    rotated.insert(rotated.end(), row.begin(), row.begin() + dims);
  }
  return index_.Build(std::move(rotated), n, dims, index_options);
}

Status Engine::AdoptSearch(const StoredSearch& stored, const IndexBuildOptions& index_options) {
  const int dims = bundle_->dims;
  const std::size_t padded = static_cast<std::size_t>((dims + 7) / 8 * 8);
  if (stored.mean.size() != static_cast<std::size_t>(dims) ||
      stored.basis.size() != dims * padded) {
    return Status::Fail("stored search index: axes do not fit the bundle's dims");
  }
  bool sound = true;
  for (const float v : stored.mean) sound &= std::isfinite(v);
  for (std::size_t i = 0; i < stored.basis.size(); ++i)
    sound &= std::isfinite(stored.basis[i]) && (i % padded < static_cast<std::size_t>(dims) ||
                                                stored.basis[i] == 0.0f);
  if (!sound) return Status::Fail("stored search index: axes are not finite or not zero-padded");
  mean_ = stored.mean;
  basis_ = stored.basis;
  if (const Status adopted = index_.Adopt(stored.index, index_options); !adopted.ok()) {
    return Status::Fail("stored search index: " + adopted.error);
  }
  // The rows must be the bundle's points on these axes, bitwise as Rotate makes them: checked
  // on an even sample (every value already finite, every code and box its rows'), which also
  // catches an index made by a build of sketchmo that rounds differently.
  // (The spot-check points: the ones a bundle loaded without all its features still holds.)
  const std::size_t n = bundle_->point_count();
  std::array<float, kFeatureDimensionCount> row;
  for (std::size_t p = 0; p < n; p += SpotCheckStride(n)) {
    const float* features = bundle_->PointFeatures(p);
    if (!features) return Status::Fail("stored search index: point " + std::to_string(p) + "'s features were not loaded");
    Rotate(features, row.data());
    if (std::memcmp(row.data(), index_.Point(static_cast<std::uint32_t>(p)),
                    sizeof(float) * dims) != 0) {
      return Status::Fail("stored search index: point " + std::to_string(p) +
                          " is not the bundle's point on its axes");
    }
  }
  return Status::Ok();
}

std::shared_ptr<const StoredSearch> Engine::ExportSearch() const {
  auto s = std::make_shared<StoredSearch>();
  s->mean = mean_;
  s->basis = basis_;
  s->index = index_.image();
  return s;
}

QueryScratch Engine::MakeScratch() const {
  QueryScratch s;
  s.max_keyposes_ = max_keyposes_;
  s.points_ = bundle_->point_count();
  s.motions_ = bundle_->motions.size();
  s.found_.assign(s.points_ * kMaxSequence, 0);
  s.found_d2_.assign(s.points_ * kMaxSequence, kInf);
  s.motion_mask_.assign(s.motions_, 0);
  s.bounds_.assign(s.motions_, {});
  const std::size_t cells = static_cast<std::size_t>(max_keyposes_) * kViewCount * kMaxSequence;
  s.cost_.assign(cells, kInf);
  s.best_.assign(cells, kInf);
  s.back_.assign(cells, -1);
  return s;
}

QueryStatus Engine::PrepareQuery(const Posture2D& sketch, SketchQuery* out) const {
  const std::array<Posture2D, 4> labellings = LeftRightLabellings(sketch);
  std::array<float, kFeatureDimensionCount> selected;
  for (int l = 0; l < kLabellingCount; ++l) {
    // Only the bundle's dims, bitwise as the full descriptor has them.
    if (ComputeSelected(labellings[l], quantiser_, selected_, selected.data()) !=
        DescriptorStatus::kOk)
      return QueryStatus::kNonFinite;
    Rotate(selected.data(), out->features[l].data());
  }
  // A sketch whose joints all coincide has no shape to fit: descriptor ranking only.
  out->has_joints = PrepareSketchJoints(labellings, &out->joints);
  return QueryStatus::kOk;
}

void Engine::SetQueryFeatures(int labelling, const float* features, SketchQuery* out) const {
  Rotate(features, out->features[labelling].data());
  out->has_joints = false;
}

ViewFit Engine::FineFit(const SketchQuery& query, std::uint32_t point) const {
  ViewFit fit;
  FitPosture(query.joints, shapes_[point / kViewCount], ViewAzimuth(point % kViewCount + 1),
             kInf, &fit);
  return fit;
}

void Engine::Rotate(const float* in, float* out) const {
  const int dims = bundle_->dims;
  // Eight partial sums in a fixed order: the compiler can vectorise them, and the result does
  // not depend on where the call comes from.
  constexpr int kLanes = 8;
  alignas(32) float centred[kFeatureDimensionCount + kLanes];
  const int padded = (dims + kLanes - 1) / kLanes * kLanes;
  for (int j = 0; j < dims; ++j) centred[j] = in[j] - mean_[j];
  for (int j = dims; j < padded; ++j) centred[j] = 0;  // meets the basis rows' zero padding
  for (int i = 0; i < dims; ++i) {
    const float* axis = &basis_[static_cast<std::size_t>(i) * padded];
    float lane[kLanes] = {};
    for (int j = 0; j < padded; j += kLanes)
      for (int k = 0; k < kLanes; ++k) lane[k] += axis[j + k] * centred[j + k];
    float r = 0;
    for (float v : lane) r += v;
    out[i] = r;
  }
}

float Engine::BestDistSq(const SketchQuery& q, std::uint32_t point, int* labelling) const {
  const int dims = bundle_->dims;
  const float* p = index_.Point(point);
  float best = kInf;
  for (int l = 0; l < kLabellingCount; ++l) {
    float d2 = 0;
    for (int i = 0; i < dims; ++i) {
      const float diff = p[i] - q.features[l][i];
      d2 += diff * diff;
    }
    if (d2 < best) {
      best = d2;
      *labelling = l;
    }
  }
  return best;
}

namespace {

// The four labellings of `query` into one sink, which keeps each key's best.
// (The index calls sink.SetQuery(l) before offering a point for labelling l.)
std::array<const float*, kLabellingCount> Labellings(const SketchQuery& query) {
  std::array<const float*, kLabellingCount> queries;
  for (int l = 0; l < kLabellingCount; ++l) queries[l] = query.features[l].data();
  return queries;
}
void SearchLabellings(const PostureIndex& index, const SketchQuery& query, IndexMethod method,
                      ResultSink& sink) {
  index.SearchMany(Labellings(query), sink, method);
}
// The same into a k-best sink, over two threads when the index has a helper: the other part
// fills a second sink, merged into this one (BestSink::Merge says why that is exact).
template <int N>
void SearchLabellings(const PostureIndex& index, const SketchQuery& query, IndexMethod method,
                      BestSink<N>& sink) {
  if (index.search_threads() < 2) return index.SearchMany(Labellings(query), sink, method);
  BestSink<N> second = sink.Empty();
  index.SearchManySplit(Labellings(query), sink, second, method);
  sink.Merge(second);
}

IndexMethod MethodOf(const QueryOptions& options) {
  return options.brute_force ? IndexMethod::kBruteForce : options.index;
}

// The sketch as drawn (labelling 0), centred: what the full-joint scan takes (it centres it
// anyway).
Posture2D DrawnJoints(const SketchQuery& query) {
  Posture2D drawn;
  for (int j = 0; j < kJointCount; ++j)
    drawn[j] = {query.joints.centred[0][static_cast<std::size_t>(2 * j)],
                query.joints.centred[0][static_cast<std::size_t>(2 * j + 1)]};
  return drawn;
}

template <class Entry>  // a BestSink<N>::Entry, whatever N
void WriteCandidate(const Bundle& bundle, const Entry& e, bool reranked, Candidate* c) {
  c->point = e.point;
  c->keypose = bundle.point_keypose[e.point];
  c->motion = e.motion;
  c->view = bundle.point_view[e.point];
  c->distance = std::sqrt(e.descriptor_d2);
  c->labelling = reranked ? e.fit.labelling : e.labelling;
  c->fine = reranked ? e.fit.error : -1;
  c->azimuth = reranked ? e.fit.azimuth : 0;
  c->elevation = reranked ? e.fit.elevation : 0;
}

}  // namespace

int Engine::QueryPosture(const SketchQuery& query, const QueryOptions& options,
                         std::span<Candidate> out) const {
  const int k = std::min<int>({options.top_k, kMaxTopK, static_cast<int>(out.size())});
  if (k < 1) return 0;
  if (options.method == QueryOptions::RankMethod::kReranked && query.has_joints)
    return QueryReranked(query, options, k, out);
  // One sink across the four labellings: it keeps each point's (or motion's) best.
  BestSink<kMaxTopK> sink(k, options.distinct_motions ? SinkKey::kMotion : SinkKey::kPoint,
                          point_motion_.data());
  SearchLabellings(index_, query, MethodOf(options), sink);
  for (int i = 0; i < sink.count(); ++i) WriteCandidate(*bundle_, sink.entry(i), false, &out[i]);
  return sink.count();
}

int Engine::QueryReranked(const SketchQuery& query, const QueryOptions& options, int k,
                          std::span<Candidate> out) const {
  // 1. The pool: the nearest entries by descriptor distance, exactly as the paper ranks them.
  const int pool_size = std::clamp(options.pool, k, kMaxPool);
  // With distinct motions, at most pool / k entries per motion, so that the pool always
  // holds k motions to choose from.
  BestSink<kMaxPool> pool(pool_size, options.pool_per_keypose ? SinkKey::kKeypose : SinkKey::kPoint,
                          point_motion_.data(), options.distinct_motions ? pool_size / k : 0);
  SearchLabellings(index_, query, MethodOf(options), pool);
  using Entry = BestSink<kMaxPool>::Entry;
  std::array<Entry, kMaxPool> pooled;
  int pooled_count = 0;
  for (int i = 0; i < pool.count(); ++i) pooled[static_cast<std::size_t>(pooled_count++)] = pool.entry(i);
  // 1b. The full-joint scan's best key postures that the descriptor pool missed.
  const int scan_count = scan_ ? std::clamp(options.scan_pool, 0, kMaxPool - pool_size) : 0;
  if (scan_count > 0) {
    std::array<Candidate, kMaxPool> scanned;
    const int found = scan_->QueryKeyposes(DrawnJoints(query), (1u << kJointCount) - 1,
                                           options.scan_per_motion,
                                           std::span(scanned.data(), static_cast<std::size_t>(scan_count)));
    for (int i = 0; i < found; ++i) {
      const Candidate& c = scanned[static_cast<std::size_t>(i)];
      if (pool.Holds(c.point)) continue;
      int l = 0;
      const float d2 = BestDistSq(query, c.point, &l);
      pooled[static_cast<std::size_t>(pooled_count++)] = {d2, c.point, c.motion, l, 0, d2, ViewFit{}};
    }
  }
  // 2. Every pooled entry that could matter, by the fine measure, nearest first so that the
  // bounds are soon small and FitView skips most of the rest: the plausible ones (the
  // consensus weighs them all, consensus.h) and those among the best 2k by fit (the list is
  // filled in fit order after the consensus has chosen up to k; with sigma 0 it is all fill).
  const SinkKey key = options.distinct_motions ? SinkKey::kMotion : SinkKey::kPoint;
  BestSink<2 * kMaxTopK> ranked(2 * k, key, point_motion_.data());
  std::array<Entry, kMaxPool> scored;
  int n = 0;
  float best = kInf;
  for (int i = 0; i < pooled_count; ++i) {
    Entry e = pooled[static_cast<std::size_t>(i)];
    const float worst = ranked.WorstDistSq();  // finite only once some entry is scored
    const float beat = worst == kInf ? kInf
                                     : std::max(std::sqrt(worst),
                                                ConsensusFitBound(best, options.consensus));
    if (!FitPosture(query.joints, shapes_[e.point / kViewCount],
                    ViewAzimuth(e.point % kViewCount + 1), beat, &e.fit))
      continue;
    e.d2 = e.fit.error * e.fit.error;
    ranked.Offer({e.d2, e.point, e.motion, e.labelling, 0, e.descriptor_d2, e.fit});
    scored[static_cast<std::size_t>(n++)] = e;
    best = std::min(best, e.fit.error);
  }
  // 3. The order: the consensus first, then fit (RETRIEVAL.md, stage 3).
  std::sort(scored.begin(), scored.begin() + n, BestSink<kMaxPool>::Better);
  std::array<ConsensusItem, kMaxPool> items;
  for (int i = 0; i < n; ++i) {
    const Entry& e = scored[static_cast<std::size_t>(i)];
    items[static_cast<std::size_t>(i)] = {e.fit.error, e.motion, &shapes_[e.point / kViewCount]};
  }
  std::array<int, kMaxTopK> order;
  const int count =
      ConsensusOrder(std::span(items.data(), static_cast<std::size_t>(n)), k,
                     options.distinct_motions, options.consensus, order);
  for (int i = 0; i < count; ++i)
    WriteCandidate(*bundle_, scored[static_cast<std::size_t>(order[static_cast<std::size_t>(i)])],
                   true, &out[static_cast<std::size_t>(i)]);
  return count;
}

QueryStatus Engine::ValidateSequence(std::span<const SketchQuery> sketches,
                                     std::span<const Pick> picks, const SequenceOptions& options,
                                     const QueryScratch& scratch) const {
  const int n = static_cast<int>(sketches.size());
  if (n < 1 || n > kMaxSequence) return QueryStatus::kTooManySketches;
  // CandidateMotions keeps one motion per pick in a fixed-size array.
  if (picks.size() > static_cast<std::size_t>(kMaxSequence)) return QueryStatus::kTooManyPicks;
  if (options.top_k < 1 || options.candidates_per_sketch < 1 ||
      options.candidates_per_sketch > kMaxTopK || !(options.found_slack >= 1.0) ||
      options.found_cap < 0 || options.scan_found < 0 || options.scan_found > kMaxPool)
    return QueryStatus::kBadOptions;
  for (const Pick& p : picks) {
    if (p.sketch < 0 || p.sketch >= n || p.point >= bundle_->point_count())
      return QueryStatus::kBadOptions;
  }
  if (scratch.max_keyposes_ < max_keyposes_ || scratch.points_ != bundle_->point_count() ||
      scratch.motions_ != bundle_->motions.size())
    return QueryStatus::kBadScratch;
  return QueryStatus::kOk;
}

int Engine::CandidateMotions(std::span<const SketchQuery> sketches, std::span<const Pick> picks,
                             const SequenceOptions& options,
                             std::span<float, kMaxSequence> radius_sq,
                             std::span<int> motions) const {
  // Each sketch's nearest points (several per motion) give its "found" radius and the
  // candidate motions: a sketch is found in a motion where it comes about as near as its
  // candidates_per_sketch-th nearest point anywhere.
  int motion_count = 0;
  QueryOptions q;
  q.top_k = options.candidates_per_sketch;
  q.distinct_motions = false;
  q.method = QueryOptions::RankMethod::kDescriptor;
  q.index = options.index;
  std::array<Candidate, kMaxTopK> cands;
  for (std::size_t i = 0; i < sketches.size(); ++i) {
    const int found = QueryPosture(sketches[i], q, cands);
    const float r = found ? cands[found - 1].distance * static_cast<float>(options.found_slack) : 0;
    radius_sq[i] = r * r;
    for (int c = 0; c < found; ++c) motions[motion_count++] = cands[c].motion;
  }
  // Picks pin the search to their motions.
  if (!picks.empty()) {
    motion_count = 0;
    for (const Pick& p : picks) motions[motion_count++] = point_motion_[p.point];
  }
  std::sort(motions.begin(), motions.begin() + motion_count);
  return static_cast<int>(std::unique(motions.begin(), motions.begin() + motion_count) -
                          motions.begin());
}

void Engine::SketchCosts(const BundleMotion& m, std::span<const SketchQuery> sketches,
                         std::span<const Pick> picks,
                         std::span<const float, kMaxSequence> radius_sq,
                         QueryScratch& scratch) const {
  const int cells = m.keypose_count * kViewCount;
  const std::uint32_t first = static_cast<std::uint32_t>(m.first_keypose) * kViewCount;
  for (std::size_t i = 0; i < sketches.size(); ++i) {
    const Pick* pick = nullptr;
    for (const Pick& p : picks)
      if (p.sketch == static_cast<int>(i)) pick = &p;
    for (int c = 0; c < cells; ++c) {
      int l = 0;
      const std::uint32_t point = first + static_cast<std::uint32_t>(c);
      float d2 = pick ? (pick->point == point ? BestDistSq(sketches[i], point, &l) : kInf)
                      : BestDistSq(sketches[i], point, &l);
      if (!pick && d2 > radius_sq[i]) d2 = kInf;  // not found here
      scratch.cost_[i * cells + c] = d2 == kInf ? kInf : std::sqrt(d2);
    }
  }
}

namespace {

// The sequence DP over one motion's cells (BestOrderedMatch), for one view rule: `window` -1
// admits every view (kSame, kNeighbours), w 0..7 only views w + 1 and w + 2 (kOneCamera).
// Returns the least total; *end_i, *end_cell: where its match ends (-1 when none).
float OrderedDp(int keyposes, int n, SequenceOptions::ViewRule rule, int window,
                const float* cost, float* best, std::int32_t* back, int* end_i, int* end_cell) {
  const int cells = keyposes * kViewCount;
  auto in_window = [window](int v) {  // v 0..7
    return window < 0 || v == window || v == (window + 1) % kViewCount;
  };
  // May sketch i match view v after sketch j matched view v2 (both 0..7)?
  auto follows = [rule, &in_window](int v, int v2) {
    switch (rule) {
      case SequenceOptions::ViewRule::kSame: return v == v2;
      case SequenceOptions::ViewRule::kNeighbours: return NeighbourViews(v + 1, v2 + 1);
      case SequenceOptions::ViewRule::kOneCamera: return in_window(v2);
    }
    return false;
  };
  float best_total = kInf;
  *end_i = -1;
  *end_cell = -1;
  // run_min[j][v]: least best of sketch j over the key postures before the current one in
  // view v, with the cell it came from; updated after each key posture, so the DP costs
  // O(key postures x views x sketches^2) per motion.
  std::array<std::array<float, kViewCount>, kMaxSequence> run_min;
  std::array<std::array<int, kViewCount>, kMaxSequence> run_arg;
  for (auto& r : run_min) r.fill(kInf);
  for (auto& r : run_arg) r.fill(-1);
  for (int kp = 0; kp < keyposes; ++kp) {
    for (int i = 0; i < n; ++i) {
      for (int v = 0; v < kViewCount; ++v) {
        const int c = kp * kViewCount + v;
        const std::size_t at = static_cast<std::size_t>(i) * cells + c;
        best[at] = kInf;
        back[at] = -1;
        const float own = cost[at];
        if (own == kInf || !in_window(v)) continue;
        float prev = kSkip * i;  // nothing matched before sketch i
        int prev_at = -1;
        for (int j = 0; j < i; ++j) {
          for (int v2 = 0; v2 < kViewCount; ++v2) {
            if (!follows(v, v2)) continue;
            const float value = run_min[j][v2] + kSkip * (i - j - 1);
            if (value < prev) {
              prev = value;
              prev_at = j * cells + run_arg[j][v2];
            }
          }
        }
        best[at] = own + prev;
        back[at] = prev_at;
        const float total = best[at] + kSkip * (n - 1 - i);
        if (total < best_total) {
          best_total = total;
          *end_i = i;
          *end_cell = c;
        }
      }
    }
    // Only now may this key posture's matches precede later ones (strictly earlier).
    for (int i = 0; i < n; ++i) {
      for (int v = 0; v < kViewCount; ++v) {
        const int c = kp * kViewCount + v;
        const float b = best[static_cast<std::size_t>(i) * cells + c];
        if (b < run_min[i][v]) {
          run_min[i][v] = b;
          run_arg[i][v] = c;
        }
      }
    }
  }
  return best_total;
}

}  // namespace

bool Engine::BestOrderedMatch(int motion, int n, const SequenceOptions& options,
                              QueryScratch& scratch, SequenceMatch* match, float* total) const {
  // DP over the motion's key postures in time order. best[i][cell] is the least cost of an
  // ordered match of a subsequence of sketches 0..i that ends with sketch i at `cell`
  // (= keypose * 8 + view - 1); every sketch left out costs kSkip, so a full match always
  // beats a partial one and partial matches rank by how many sketches they found. Larger
  // than any sum of matched distances (each at most sqrt(783) < 28, at most 8 of them), small
  // enough that float keeps the costs exact to ~1e-4.
  const BundleMotion& m = bundle_->motions[static_cast<std::size_t>(motion)];
  const int cells = m.keypose_count * kViewCount;
  const float* cost = scratch.cost_.data();
  float* best = scratch.best_.data();
  std::int32_t* back = scratch.back_.data();
  int best_i = -1, best_cell = -1;
  float best_total = kInf;
  if (options.views != SequenceOptions::ViewRule::kOneCamera) {
    best_total = OrderedDp(m.keypose_count, n, options.views, -1, cost, best, back, &best_i,
                           &best_cell);
  } else {
    // One camera: every matched view is one of two neighbours, the pair the camera's azimuth
    // lies between. The least window (the first on a tie) is run again for its path; with no
    // window holding a match, the last run left best_i at -1.
    int best_window = -1;
    for (int w = 0; w < kViewCount; ++w) {
      const float t =
          OrderedDp(m.keypose_count, n, options.views, w, cost, best, back, &best_i, &best_cell);
      if (t < best_total) {
        best_total = t;
        best_window = w;
      }
    }
    if (best_window >= 0)
      OrderedDp(m.keypose_count, n, options.views, best_window, cost, best, back, &best_i,
                &best_cell);
  }
  if (best_i < 0) return false;
  if (total) *total = best_total;
  match->motion = motion;
  match->keypose.fill(-1);
  match->view.fill(0);
  match->distance.fill(0);
  match->matched = 0;
  match->cost = 0;
  for (int at = best_i * cells + best_cell; at >= 0; at = back[static_cast<std::size_t>(at)]) {
    const int i = at / cells, c = at % cells;
    match->keypose[i] = m.first_keypose + c / kViewCount;
    match->view[i] = c % kViewCount + 1;
    match->distance[i] = cost[static_cast<std::size_t>(at)];
    match->cost += match->distance[i];
    ++match->matched;
  }
  return true;
}

namespace {

// In one search, a sketch's found radius and every point within it: keeps the k nearest
// points (their k-th distance times the slack is the radius), and records every point offered
// within slack x the current k-th distance, each once at its best squared distance (the four
// labellings offer a point up to four times; `d2` is indexed by point and infinite where not
// found yet). The k-th distance only shrinks, so the record holds every point of the final
// radius, and some beyond it that Radius() then drops.
class RadiusSink final : public ResultSink {
 public:
  RadiusSink(int k, float slack_sq, const std::int32_t* point_motion, float* d2,
             std::uint32_t* found, int* count)
      : nearest_(k, SinkKey::kPoint, point_motion),
        slack_sq_(slack_sq),
        d2_(d2),
        found_(found),
        count_(count) {}
  void Add(float d2, std::uint32_t point) override {
    // Every point the nearest k could hold is in the record (d2 < their k-th <= Limit), so the
    // record says whether the point is new to them, or already there at least as near.
    const float seen = d2_[point];
    if (d2 >= seen) return;
    nearest_.Add(d2, point);
    if (d2 > Limit()) return;
    if (seen == kInf) found_[(*count_)++] = point;
    d2_[point] = d2;
  }
  // The search keeps d2 < worst, the record d2 <= Limit().
  float WorstDistSq() const override { return std::nextafter(Limit(), kInf); }
  // Ends the search: the squared radius, with the points beyond it dropped from the record,
  // and beyond the `cap` nearest (by distance, then point; cap 0 keeps all).
  float Radius(int cap) {
    const float r = nearest_.count() ? Limit() : 0;
    int kept = 0;
    for (int c = 0; c < *count_; ++c) {
      if (d2_[found_[c]] <= r) {
        found_[kept++] = found_[c];
      } else {
        d2_[found_[c]] = kInf;
      }
    }
    if (cap > 0 && kept > cap) {
      const float* d2 = d2_;
      std::nth_element(found_, found_ + cap, found_ + kept, [d2](std::uint32_t a, std::uint32_t b) {
        return d2[a] != d2[b] ? d2[a] < d2[b] : a < b;
      });
      for (int c = cap; c < kept; ++c) d2_[found_[c]] = kInf;
      kept = cap;
    }
    *count_ = kept;
    return r;
  }

 private:
  float Limit() const { return nearest_.KthDistSq() * slack_sq_; }
  BestSink<kMaxTopK> nearest_;
  float slack_sq_;
  float* d2_;
  std::uint32_t* found_;
  int* count_;
};

// Per sketch i, the fit a cell of sketch i must beat to be on a match of `matched` sketches
// costing at most `cost`: cost less the matched - 1 least costs (`least`, per sketch) of the
// other sketches, with a margin above the rounding of the float sums (8 terms: 5e-7
// relative), rounded up so that a fit at or above it gives a match above `cost`.
void SketchBeats(const std::array<float, kMaxSequence>& least, int matched, int n, float cost,
                 std::array<float, kMaxSequence>& beat) {
  const double limit = static_cast<double>(cost) * (1 + 1e-5) + 1e-6;
  for (int i = 0; i < n; ++i) {
    std::array<float, kMaxSequence> others;
    int count = 0;
    for (int j = 0; j < n; ++j)
      if (j != i) others[static_cast<std::size_t>(count++)] = least[static_cast<std::size_t>(j)];
    const int take = std::min(count, matched - 1);
    std::partial_sort(others.begin(), others.begin() + take, others.begin() + count);
    double rest = 0;
    for (int j = 0; j < take; ++j) rest += others[static_cast<std::size_t>(j)];
    beat[static_cast<std::size_t>(i)] = std::nextafter(static_cast<float>(limit - rest), kInf);
  }
}

// Inserts into the ranked output (more sketches found first, then lower cost), keeping at
// most `limit`; returns the new count.
int InsertRanked(const SequenceMatch& match, std::span<SequenceMatch> out, int written, int limit) {
  // Ties go to the lower motion, so the list does not depend on the order of the inserts.
  auto better = [](const SequenceMatch& a, const SequenceMatch& b) {
    if (a.matched != b.matched) return a.matched > b.matched;
    return a.cost != b.cost ? a.cost < b.cost : a.motion < b.motion;
  };
  if (limit < 1) return 0;
  if (written < limit) {
    out[written++] = match;
  } else if (better(match, out[written - 1])) {
    out[written - 1] = match;
  } else {
    return written;
  }
  for (int i = written - 1; i > 0 && better(out[i], out[i - 1]); --i) std::swap(out[i], out[i - 1]);
  return written;
}

}  // namespace

void Engine::FindAll(std::span<const SketchQuery> sketches, std::span<const Pick> picks,
                     const SequenceOptions& options, QueryScratch& scratch) const {
  const std::size_t points = bundle_->point_count();
  for (std::size_t i = 0; i < sketches.size(); ++i) {
    float* d2 = &scratch.found_d2_[i * points];
    std::uint32_t* found = &scratch.found_[i * points];
    int& count = scratch.found_count_[i];
    count = 0;
    const Pick* pick = nullptr;
    for (const Pick& p : picks)
      if (p.sketch == static_cast<int>(i)) pick = &p;
    if (pick) {  // a pinned sketch is found at its pick only, however far
      int l = 0;
      d2[pick->point] = BestDistSq(sketches[i], pick->point, &l);
      found[count++] = pick->point;
    } else {
      // The radius is the one CandidateMotions computes: the same k-th distance, same slack.
      const float slack = static_cast<float>(options.found_slack);
      RadiusSink sink(options.candidates_per_sketch, slack * slack, point_motion_.data(), d2,
                      found, &count);
      SearchLabellings(index_, sketches[i], options.index, sink);
      sink.Radius(options.found_cap);
      if (scan_ && options.scan_found > 0 && sketches[i].has_joints)
        AddScanFound(sketches[i], options.scan_found, d2, found, &count);
    }
    std::sort(found, found + count);  // in point order = motion by motion, key postures in time
    for (int c = 0; c < count; ++c)
      scratch.motion_mask_[static_cast<std::size_t>(point_motion_[found[c]])] |=
          static_cast<std::uint8_t>(1u << i);
  }
}

void Engine::AddScanFound(const SketchQuery& sketch, int keyposes, float* d2,
                          std::uint32_t* found, int* count) const {
  std::array<Candidate, kMaxPool> scanned;
  const int n = scan_->QueryKeyposes(DrawnJoints(sketch), (1u << kJointCount) - 1, 0,
                                     std::span(scanned.data(), static_cast<std::size_t>(keyposes)));
  for (int c = 0; c < n; ++c) {
    const std::uint32_t p = scanned[static_cast<std::size_t>(c)].point;
    if (d2[p] != kInf) continue;  // within the radius already
    int l = 0;
    d2[p] = BestDistSq(sketch, p, &l);
    found[(*count)++] = p;
  }
}

void Engine::FoundCosts(const BundleMotion& m, std::span<const SketchQuery> sketches, bool lower,
                        std::uint32_t complete, float complete_fine,
                        std::array<float, kMaxSequence>& limit,
                        std::array<int, kMaxSequence>& cursor, QueryScratch& scratch) const {
  const int cells = m.keypose_count * kViewCount;
  const std::uint32_t first = static_cast<std::uint32_t>(m.first_keypose) * kViewCount;
  const std::uint32_t end = first + static_cast<std::uint32_t>(cells);
  const std::size_t points = bundle_->point_count();
  for (std::size_t i = 0; i < sketches.size(); ++i) {
    float* cost = &scratch.cost_[i * cells];
    std::fill(cost, cost + cells, kInf);
    const std::uint32_t* found = &scratch.found_[i * points];
    const float* d2 = &scratch.found_d2_[i * points];
    int& c = cursor[i];
    while (c < scratch.found_count_[i] && found[c] < first) ++c;
    std::uint32_t bound_keypose = ~0u;  // the points of a key posture are consecutive
    float bound = 0, least = kInf;
    const int found_from = c;
    for (; c < scratch.found_count_[i] && found[c] < end; ++c) {
      const std::uint32_t p = found[c];
      if (sketches[i].has_joints && lower) {
        if (p / kViewCount != bound_keypose) {
          bound_keypose = p / kViewCount;
          bound = FitLowerBound(sketches[i].joints, shapes_[bound_keypose]);
        }
        cost[p - first] = bound;
      } else if (sketches[i].has_joints) {
        // A fit that cannot beat the limit leaves its cell out (see QuerySequence).
        ViewFit fit;
        if (FitPosture(sketches[i].joints, shapes_[p / kViewCount],
                       ViewAzimuth(p % kViewCount + 1), limit[i], &fit))
          cost[p - first] = fit.error;
      } else {
        cost[p - first] = std::sqrt(d2[p]);
      }
      least = std::min(least, cost[p - first]);
    }
    // A sketch found nowhere in m: the cells within complete_fine (a key posture whose bound
    // passes it has none).
    if ((complete >> i & 1u) && c == found_from) {
      const float within = std::nextafter(complete_fine, kInf);  // FitPosture: error < beat
      for (int k = 0; k < m.keypose_count; ++k) {
        const std::uint32_t keypose = static_cast<std::uint32_t>(m.first_keypose + k);
        const float bound = FitLowerBound(sketches[i].joints, shapes_[keypose]);
        if (!(bound <= complete_fine)) continue;
        for (int v = 0; v < kViewCount; ++v) {
          float& cell = cost[k * kViewCount + v];
          if (cell != kInf) continue;  // found by its descriptor distance
          if (lower) {
            cell = bound;
          } else {
            ViewFit fit;
            if (FitPosture(sketches[i].joints, shapes_[keypose], ViewAzimuth(v + 1),
                           std::min(limit[i], within), &fit))
              cell = fit.error;
          }
          least = std::min(least, cell);
        }
      }
    }
    if (lower) limit[i] = least;
  }
}

int Engine::QuerySequence(std::span<const SketchQuery> sketches, std::span<const Pick> picks,
                          const SequenceOptions& options, QueryScratch& scratch,
                          std::span<SequenceMatch> out, QueryStatus* status) const {
  *status = ValidateSequence(sketches, picks, options, scratch);
  if (*status != QueryStatus::kOk) return 0;
  const int n = static_cast<int>(sketches.size());
  const int limit = std::min<int>(options.top_k, static_cast<int>(out.size()));
  int written = 0;
  if (options.method == QueryOptions::RankMethod::kReranked) {
    FindAll(sketches, picks, options, scratch);
    // Picks pin the search to their motion (all picks must agree).
    int pinned = -1;
    for (const Pick& p : picks) {
      const int m = point_motion_[p.point];
      pinned = pinned == -1 || pinned == m ? m : -2;
    }
    // Sketches that may also be found by their fine error (SequenceOptions::complete_fine).
    std::uint32_t complete = 0;
    for (int i = 0; i < n && options.complete_fine > 0; ++i) {
      bool picked = false;
      for (const Pick& p : picks) picked |= p.sketch == i;
      if (sketches[static_cast<std::size_t>(i)].has_joints && !picked) complete |= 1u << i;
    }
    // 1. Every motion where some sketch is found, with a lower bound on its match: the DP
    // over FitLowerBound's costs. Its matched count is the exact one's (it depends only on
    // which cells are found; with complete_fine, at least the exact one's: a cell whose bound
    // is within it may not fit within it), and its least total is at most the exact DP's
    // (float sums and minima are monotone in the costs).
    using MotionBound = QueryScratch::MotionBound;
    int bounded = 0;
    std::array<int, kMaxSequence> cursor{};
    for (std::size_t mi = 0; mi < scratch.motions_; ++mi) {
      if (!scratch.motion_mask_[mi]) continue;
      scratch.motion_mask_[mi] = 0;  // reset for the next query as we go
      const int motion = static_cast<int>(mi);
      if (pinned != -1 && pinned != motion) continue;
      MotionBound& b = scratch.bounds_[static_cast<std::size_t>(bounded)];
      b.start = cursor;
      FoundCosts(bundle_->motions[mi], sketches, true, complete, options.complete_fine, b.least,
                 cursor, scratch);
      SequenceMatch match;
      float total = 0;
      if (!BestOrderedMatch(motion, n, options, scratch, &match, &total)) continue;
      b.motion = motion;
      b.matched = match.matched;
      // The exact match's cost is its path's sum, which differs from the DP's total (less the
      // sketches left out) by at most ~3n roundings of the total: a margin of 4e-6 of it
      // (33 float ulps) keeps this below the exact cost.
      const double t = total;
      b.cost = static_cast<float>(t - static_cast<double>(kSkip) * (n - match.matched) - 4e-6 * t);
      ++bounded;
    }
    // 2. The fine measure, motion by motion from the least bound on, until a motion's bound
    // is worse than the limit-th exact match (then so are the rest's): the answer of fitting
    // every motion, since a motion is skipped only when its exact match could not enter.
    const auto bounds = std::span(scratch.bounds_).first(static_cast<std::size_t>(bounded));
    std::sort(bounds.begin(), bounds.end(), [](const MotionBound& a, const MotionBound& b) {
      if (a.matched != b.matched) return a.matched > b.matched;
      return a.cost != b.cost ? a.cost < b.cost : a.motion < b.motion;
    });
    for (const MotionBound& b : bounds) {
      if (limit < 1) break;
      if (written == limit) {
        const SequenceMatch& last = out[static_cast<std::size_t>(limit - 1)];
        if (b.matched < last.matched || (b.matched == last.matched && b.cost > last.cost)) break;
      }
      // Within a motion that can only tie the limit-th match's matched count, a cell is
      // left out when its fit plus the least costs of the other sketches such a match holds
      // passes that match's cost: no match through it could enter. The motion's best match
      // keeps every cell, so it is the same (the same path too: a cell left out was on no
      // path as good); a worse one may change, but cannot enter either way.
      std::array<float, kMaxSequence> beat;
      beat.fill(kInf);
      if (written == limit && b.matched == out[static_cast<std::size_t>(limit - 1)].matched)
        SketchBeats(b.least, b.matched, n, out[static_cast<std::size_t>(limit - 1)].cost, beat);
      cursor = b.start;
      FoundCosts(bundle_->motions[static_cast<std::size_t>(b.motion)], sketches, false, complete,
                 options.complete_fine, beat, cursor, scratch);
      SequenceMatch match;
      if (BestOrderedMatch(b.motion, n, options, scratch, &match))
        written = InsertRanked(match, out, written, limit);
    }
    const std::size_t points = bundle_->point_count();
    for (int i = 0; i < n; ++i) {
      for (int c = 0; c < scratch.found_count_[i]; ++c)
        scratch.found_d2_[i * points + scratch.found_[i * points + c]] = kInf;
    }
    return written;
  }
  std::array<float, kMaxSequence> radius_sq{};
  std::array<int, kMaxSequence * kMaxTopK> motions{};
  const int motion_count = CandidateMotions(sketches, picks, options, radius_sq, motions);
  for (int mc = 0; mc < motion_count; ++mc) {
    bool pinned_elsewhere = false;
    for (const Pick& p : picks) pinned_elsewhere |= point_motion_[p.point] != motions[mc];
    if (pinned_elsewhere) continue;
    SketchCosts(bundle_->motions[static_cast<std::size_t>(motions[mc])], sketches, picks,
                radius_sq, scratch);
    SequenceMatch match;
    if (BestOrderedMatch(motions[mc], n, options, scratch, &match))
      written = InsertRanked(match, out, written, limit);
  }
  return written;
}

}  // namespace sketchmo
