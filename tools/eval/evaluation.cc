// SPDX-License-Identifier: MIT
#include "tools/eval/evaluation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include "core/descriptor/descriptor.h"
#include "core/projection/projection.h"
#include "core/retrieval/view_fit.h"
#include "core/sketch/sketch.h"

namespace sketchmo::eval {
namespace {

constexpr double kPi = std::numbers::pi;

// Labels the simulated strokes exactly as the kiosk does (default SketchParams).
bool Label(const SimulatedSketch& s, Posture2D* joints, int* status = nullptr) {
  std::vector<StrokeView> views;
  for (const auto& st : s.strokes) views.push_back({st.data(), static_cast<int>(st.size())});
  LabelledSketch out;
  const SketchStatus st = LabelSketch(views, SketchParams{}, &out);
  if (status) *status = static_cast<int>(st);
  if (st != SketchStatus::kOk) return false;
  *joints = out.joints;
  return true;
}

// The simulator's generator for query i of a stream.
Rng SketchRng(std::uint64_t seed, std::uint64_t stream, int i) {
  return Rng(seed * 0x9e3779b97f4a7c15ull + stream * 0x100000001b3ull +
             static_cast<std::uint64_t>(i));
}

}  // namespace

double PoseError(const Pose3D& query, const Pose3D& candidate, bool any_labelling) {
  const double h = std::max(ChainHeight(query), 1e-9);
  double best = std::numeric_limits<double>::infinity();
  for (int l = 0; l < (any_labelling ? kLabellingCount : 1); ++l) {
    std::array<Point3, kJointCount> a, b;
    for (int j = 0; j < kJointCount; ++j) {
      const Point3& q = query[j];
      const Point3& c = candidate[kLabellingJoint[l][j]];
      a[j] = {q.x - query[kPelvis].x, q.y - query[kPelvis].y, q.z - query[kPelvis].z};
      b[j] = {c.x - candidate[kPelvis].x, c.y - candidate[kPelvis].y, c.z - candidate[kPelvis].z};
    }
    // The yaw turning b onto a in the least-squares sense, in the x-z plane.
    double cs = 0, sn = 0;
    for (int j = 0; j < kJointCount; ++j) {
      cs += b[j].x * a[j].x + b[j].z * a[j].z;
      sn += b[j].x * a[j].z - b[j].z * a[j].x;
    }
    const double t = std::atan2(sn, cs), c = std::cos(t), s = std::sin(t);
    double sum = 0;
    for (int j = 0; j < kJointCount; ++j) {
      const double x = c * b[j].x - s * b[j].z, z = s * b[j].x + c * b[j].z;
      sum += std::sqrt((x - a[j].x) * (x - a[j].x) + (b[j].y - a[j].y) * (b[j].y - a[j].y) +
                       (z - a[j].z) * (z - a[j].z));
    }
    best = std::min(best, sum / kJointCount / h);
  }
  return best;
}

double ViewError(const Pose3D& query, double azimuth, double elevation, const Pose3D& candidate,
                 int view) {
  const double h = std::max(ChainHeight(query), 1e-9);
  const Posture2D a = ProjectPose(query, azimuth, elevation);
  const std::array<Posture2D, 4> bs =
      LeftRightLabellings(ProjectPose(candidate, ViewAzimuth(view)));
  double best = std::numeric_limits<double>::infinity();
  for (const Posture2D& b : bs) {
    double sum = 0;
    for (int j = 0; j < kJointCount; ++j) sum += std::hypot(a[j].x - b[j].x, a[j].y - b[j].y);
    best = std::min(best, sum / kJointCount / h);
  }
  return best;
}

double ViewOffsetDeg(double azimuth) {
  const double step = 2 * kPi / kViewCount;
  double r = std::fmod(azimuth, step);
  if (r < 0) r += step;
  return std::min(r, step - r) * 180 / kPi;
}

void LimbDirectionFeatures(const Posture2D& p, float* out) {
  // Unit bone directions, stored as the 2GPD stores directions: (u + 1) / 2.
  for (int b = 0; b < kBoneCount; ++b) {
    const Point2 a = p[kBones[b].from], c = p[kBones[b].to];
    const double dx = c.x - a.x, dy = c.y - a.y, l = std::hypot(dx, dy);
    out[2 * b] = static_cast<float>(l > 0 ? (dx / l + 1) / 2 : 0.5);
    out[2 * b + 1] = static_cast<float>(l > 0 ? (dy / l + 1) / 2 : 0.5);
  }
}

void JointCoordinateFeatures(const Posture2D& p, float* out) {
  // Pelvis-relative joints over the descriptor's body height H, mapped from [-1, 1] to [0, 1].
  RawDescriptor raw;
  const double h = ComputeRawDescriptor(p, &raw) == DescriptorStatus::kOk && raw.body_height > 0
                       ? raw.body_height
                       : 1.0;
  for (int j = 0; j < kJointCount; ++j) {
    out[2 * j] = static_cast<float>(((p[j].x - p[kPelvis].x) / h + 1) / 2);
    out[2 * j + 1] = static_cast<float>(((p[j].y - p[kPelvis].y) / h + 1) / 2);
  }
}

std::vector<SingleQuery> MakeSingleQueries(const Bundle& bundle, const EvalOptions& o) {
  Rng rng(o.seed * 2 + 1);
  std::vector<SingleQuery> out;
  const int motions = static_cast<int>(bundle.motions.size());
  for (int i = 0; i < o.queries && motions > 0; ++i) {
    SingleQuery q;
    q.motion = rng.Below(motions);
    const BundleMotion& m = bundle.motions[static_cast<std::size_t>(q.motion)];
    q.frame = rng.Below(std::max(m.playback_frames, 1));
    q.time_s = q.frame / m.playback_fps;
    q.azimuth = rng.Uniform(0, 2 * kPi);
    q.elevation = rng.Uniform(o.sim.elevation_min_deg, o.sim.elevation_max_deg) * kPi / 180;
    q.view_offset_deg = ViewOffsetDeg(q.azimuth);
    q.pose = bundle.PlaybackFrame(m, q.frame);
    Rng sim = SketchRng(o.seed, 1, i);
    const SimulatedSketch sketch = SimulateSketch(q.pose, q.azimuth, q.elevation, o.sim, sim);
    q.strokes = static_cast<int>(sketch.strokes.size());
    q.labelled = Label(sketch, &q.joints, &q.sketch_status);
    if (o.rarity_draws > 0) {
      Rng draws = SketchRng(o.seed, 4, i);
      q.random_match_share =
          RandomMatchShare(bundle, q.pose, o.rarity_draws, o.accept_error, draws);
      q.rare = q.random_match_share < o.rare_share;
    }
    out.push_back(q);
  }
  return out;
}

std::vector<SequenceQuery> MakeSequenceQueries(const Bundle& bundle, const EvalOptions& o) {
  Rng rng(o.seed * 2 + 2);
  std::vector<SequenceQuery> out;
  const int motions = static_cast<int>(bundle.motions.size());
  for (int i = 0; i < o.sequences && motions > 0; ++i) {
    SequenceQuery q;
    const int n = 2 + rng.Below(3);
    const BundleMotion* m = nullptr;
    int gap = 1;
    for (int tries = 0; tries < 1000; ++tries) {  // a motion long enough for n spaced frames
      q.motion = rng.Below(motions);
      m = &bundle.motions[static_cast<std::size_t>(q.motion)];
      gap = std::max(1, static_cast<int>(std::lround(o.sequence_gap_s * m->playback_fps)));
      if (m->playback_frames > (n - 1) * gap) break;
    }
    if (m->playback_frames <= (n - 1) * gap) continue;
    // n sorted frames at least `gap` apart: draw from the shortened range, then spread.
    const int span = m->playback_frames - (n - 1) * gap;
    for (int k = 0; k < n; ++k) q.frames.push_back(rng.Below(span));
    std::sort(q.frames.begin(), q.frames.end());
    for (int k = 0; k < n; ++k) q.frames[k] += k * gap;
    q.azimuth = rng.Uniform(0, 2 * kPi);
    q.elevation = rng.Uniform(o.sim.elevation_min_deg, o.sim.elevation_max_deg) * kPi / 180;
    q.labelled = true;
    Rng sim = SketchRng(o.seed, 2, i);
    for (int f : q.frames) {
      Posture2D joints{};
      q.poses.push_back(bundle.PlaybackFrame(*m, f));
      q.labelled &=
          Label(SimulateSketch(q.poses.back(), q.azimuth, q.elevation, o.sim, sim), &joints);
      q.joints.push_back(joints);
    }
    out.push_back(std::move(q));
  }
  return out;
}

const char* RankingName(RowRanking ranking) {
  switch (ranking) {
    case RowRanking::kDescriptorDistance:
      return "descriptor";
    case RowRanking::kReranked:
      return "reranked";
    case RowRanking::kRerankedByFit:
      return "reranked-by-fit";
  }
  return "?";
}

namespace {
// The row's ranking in the engine's options.
void ApplyRanking(RowRanking ranking, QueryOptions* single, SequenceOptions* sequence) {
  const QueryOptions::RankMethod method = ranking == RowRanking::kDescriptorDistance
                                              ? QueryOptions::RankMethod::kDescriptor
                                              : QueryOptions::RankMethod::kReranked;
  if (single) {
    single->method = method;
    if (ranking == RowRanking::kRerankedByFit) {
      single->pool = 32;
      single->scan_pool = 0;
      single->consensus.sigma = 0;
    }
  }
  if (sequence) sequence->method = method;
}
}  // namespace

double RandomMatchShare(const Bundle& bundle, const Pose3D& pose, int draws, double accept_error,
                        Rng& rng) {
  const int n = static_cast<int>(bundle.keyposes.size());
  if (draws <= 0 || n == 0) return 1;
  int hits = 0;
  for (int d = 0; d < draws; ++d)
    hits += PoseError(pose, bundle.KeyposePose(rng.Below(n)), true) <= accept_error;
  return static_cast<double>(hits) / draws;
}

bool MotionHoldsInOrder(const Bundle& bundle, int motion, const std::vector<Pose3D>& poses,
                        double accept_error) {
  if (motion < 0 || static_cast<std::size_t>(motion) >= bundle.motions.size()) return false;
  const BundleMotion& m = bundle.motions[static_cast<std::size_t>(motion)];
  std::vector<int> keys(static_cast<std::size_t>(m.keypose_count));
  for (int k = 0; k < m.keypose_count; ++k) keys[static_cast<std::size_t>(k)] = m.first_keypose + k;
  std::stable_sort(keys.begin(), keys.end(), [&](int a, int b) {
    return bundle.keyposes[static_cast<std::size_t>(a)].time_s <
           bundle.keyposes[static_cast<std::size_t>(b)].time_s;
  });
  // Greedy: each drawn posture takes the earliest acceptable key posture at or after the
  // previous one's; if any in-order choice exists, this one does.
  std::size_t at = 0;
  for (const Pose3D& p : poses) {
    while (at < keys.size() && PoseError(p, bundle.KeyposePose(keys[at]), true) > accept_error)
      ++at;
    if (at == keys.size()) return false;
  }
  return true;
}

Result<std::unique_ptr<Method>> Method::Started(std::unique_ptr<Method> m, const Bundle* bundle) {
  if (Status s = m->engine_.Init(bundle); !s.ok()) {
    return Result<std::unique_ptr<Method>>::Fail(std::move(s.error));
  }
  return Result<std::unique_ptr<Method>>::Ok(std::move(m));
}

Result<std::unique_ptr<Method>> Method::FromBundle(std::string name, const Bundle* bundle,
                                                   RowRanking ranking) {
  auto m = std::make_unique<Method>();
  m->name_ = std::move(name);
  m->ranking_ = ranking;
  return Started(std::move(m), bundle);
}

namespace {
// A bundle with `base`'s motions and key postures, without playback or features.
std::unique_ptr<Bundle> Skeleton(const Bundle& base) {
  auto b = std::make_unique<Bundle>();
  b->params = base.params;
  b->playback_fps = base.playback_fps;
  b->every_frame = base.every_frame;
  b->motions = base.motions;
  b->keyposes = base.keyposes;
  b->point_keypose = base.point_keypose;
  b->point_view = base.point_view;
  return b;
}
}  // namespace

Result<std::unique_ptr<Method>> Method::From2gpd(std::string name, const Bundle& base,
                                                 const std::vector<float>& full,
                                                 const std::vector<int>& dims,
                                                 RowRanking ranking) {
  auto m = std::make_unique<Method>();
  m->name_ = std::move(name);
  m->ranking_ = ranking;
  m->owned_ = Skeleton(base);
  Bundle& b = *m->owned_;
  b.dims = static_cast<int>(dims.size());
  b.selected_dims = dims;
  b.selection = "eval";
  const std::size_t n = b.point_count();
  b.features.resize(n * dims.size());
  for (std::size_t p = 0; p < n; ++p)
    for (std::size_t i = 0; i < dims.size(); ++i)
      b.features[p * dims.size() + i] =
          full[p * kDimensionCount + static_cast<std::size_t>(dims[i])];
  return Started(std::move(m), &b);
}

Result<std::unique_ptr<Method>> Method::FromFeatures(std::string name, const Bundle& base,
                                                     FeatureKind kind, RowRanking ranking) {
  auto m = std::make_unique<Method>();
  m->name_ = std::move(name);
  m->kind_ = kind;
  m->ranking_ = ranking;
  m->owned_ = Skeleton(base);
  Bundle& b = *m->owned_;
  b.dims = kind == FeatureKind::kLimbDirections ? kLimbDirectionDims : kJointCoordinateDims;
  for (int i = 0; i < b.dims; ++i) b.selected_dims.push_back(i);  // not used: Prepare() fills
  b.selection = "eval";
  const std::size_t n = b.point_count();
  b.features.resize(n * static_cast<std::size_t>(b.dims));
  for (std::size_t p = 0; p < n; ++p) {
    const Posture2D view =
        ProjectPose(base.KeyposePose(b.point_keypose[p]), ViewAzimuth(b.point_view[p]));
    float* out = &b.features[p * static_cast<std::size_t>(b.dims)];
    if (kind == FeatureKind::kLimbDirections) {
      LimbDirectionFeatures(view, out);
    } else {
      JointCoordinateFeatures(view, out);
    }
  }
  return Started(std::move(m), &b);
}

static_assert(kLimbDirectionDims <= kJointCoordinateDims);  // Prepare()'s buffer fits both

bool Method::Prepare(const Posture2D& joints, SketchQuery* out) const {
  if (kind_ == FeatureKind::k2gpd) return engine_.PrepareQuery(joints, out) == QueryStatus::kOk;
  const std::array<Posture2D, 4> labellings = LeftRightLabellings(joints);
  for (int l = 0; l < kLabellingCount; ++l) {
    for (const Point2& p : labellings[l])
      if (!std::isfinite(p.x) || !std::isfinite(p.y)) return false;
    float f[kJointCoordinateDims];
    if (kind_ == FeatureKind::kLimbDirections) {
      LimbDirectionFeatures(labellings[l], f);
    } else {
      JointCoordinateFeatures(labellings[l], f);
    }
    engine_.SetQueryFeatures(l, f, out);
  }
  // SetQueryFeatures leaves the query without joints; a re-ranked row fits them as the
  // kiosk's queries do.
  if (ranking_ != RowRanking::kDescriptorDistance)
    out->has_joints = PrepareSketchJoints(labellings, &out->joints);
  return true;
}

std::vector<float> KeyposeDescriptors(const Bundle& bundle) {
  std::vector<float> out(bundle.point_count() * kDimensionCount);
  DescriptorQuantiser q;
  if (PrepareQuantiser(bundle.params, &q) != DescriptorStatus::kOk) return {};
  for (std::size_t p = 0; p < bundle.point_count(); ++p) {
    Descriptor d{};
    ComputeDescriptor(
        ProjectPose(bundle.KeyposePose(bundle.point_keypose[p]), ViewAzimuth(bundle.point_view[p])),
        q, &d);
    std::copy(d.begin(), d.end(), out.begin() + static_cast<std::ptrdiff_t>(p * kDimensionCount));
  }
  return out;
}

MethodResult RunMethod(Method& method, const std::vector<SingleQuery>& singles,
                       const std::vector<SequenceQuery>& sequences, const EvalOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  MethodResult r;
  r.name = method.name();
  r.dims = method.dims();
  r.ranking = method.ranking();
  const Bundle& b = method.engine().bundle();
  std::vector<Candidate> cands(kMaxTopK);
  for (const SingleQuery& q : singles) {
    SingleOutcome s;
    SketchQuery sq;
    if (q.labelled && method.Prepare(q.joints, &sq)) {
      for (const bool several : {false, true}) {
        QueryOptions qo;
        qo.top_k = 4;
        qo.distinct_motions = !several;
        qo.brute_force = o.brute_force || method.dims() > 128;
        ApplyRanking(method.ranking(), &qo, nullptr);
        const int found = method.engine().QueryPosture(sq, qo, cands);
        for (int c = 0; c < found; ++c) {
          const Pose3D cand = b.KeyposePose(cands[c].keypose);
          const double e = PoseError(q.pose, cand, true);
          const bool ok = e <= o.accept_error;
          if (several) {
            s.top4_several |= ok;
            continue;
          }
          s.best_error = std::min(s.best_error, e);
          if (c == 0) s.first_error = e;
          s.top4 |= ok;
          s.top1 |= ok && c == 0;
          const bool tight = e <= o.strict_accept_error;
          s.tight4 |= tight;
          s.tight1 |= tight && c == 0;
          const bool view_ok =
              ViewError(q.pose, q.azimuth, q.elevation, cand, cands[c].view) <= o.accept_error;
          s.view4 |= view_ok;
          s.view1 |= view_ok && c == 0;
          s.top4_strict |= PoseError(q.pose, cand, false) <= o.accept_error;
          const bool same = cands[c].motion == q.motion &&
                            std::abs(b.keyposes[static_cast<std::size_t>(cands[c].keypose)].time_s -
                                     q.time_s) <= o.same_motion_s;
          s.same4 |= same;
          s.same1 |= same && c == 0;
        }
      }
    }
    r.single.push_back(s);
  }
  std::vector<SequenceMatch> matches(4);
  QueryScratch scratch = method.engine().MakeScratch();
  for (const SequenceQuery& q : sequences) {
    std::uint8_t rank = 0, equiv = 0;
    std::vector<SketchQuery> sq(q.joints.size());
    bool ok = q.labelled;
    for (std::size_t i = 0; ok && i < q.joints.size(); ++i)
      ok = method.Prepare(q.joints[i], &sq[i]);
    if (ok) {
      SequenceOptions so;
      so.top_k = 4;
      ApplyRanking(method.ranking(), nullptr, &so);
      QueryStatus status;
      const int found = method.engine().QuerySequence(sq, {}, so, scratch, matches, &status);
      for (int i = 0; i < found && !rank; ++i)
        if (matches[i].motion == q.motion) rank = static_cast<std::uint8_t>(i + 1);
      // The source motion counts as holding its own frames, whatever the key-posture sampling.
      for (int i = 0; i < found && !equiv; ++i)
        if (matches[i].motion == q.motion ||
            MotionHoldsInOrder(b, matches[i].motion, q.poses, o.accept_error))
          equiv = static_cast<std::uint8_t>(i + 1);
    }
    r.seq_rank.push_back(rank);
    r.seq_equiv_rank.push_back(equiv);
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

std::vector<int> SketchFisherRanking(const Bundle& bundle, const EvalOptions& o, int samples) {
  DescriptorQuantiser quantiser;
  if (PrepareQuantiser(bundle.params, &quantiser) != DescriptorStatus::kOk ||
      bundle.keyposes.empty())
    return {};
  Rng pick(o.seed * 2 + 5);
  std::vector<double> sum(kDimensionCount), sum_sq(kDimensionCount), change(kDimensionCount);
  int used = 0;
  for (int i = 0; i < samples; ++i) {
    const int k = pick.Below(static_cast<int>(bundle.keyposes.size()));
    const double az = pick.Uniform(0, 2 * kPi);
    const double el = pick.Uniform(o.sim.elevation_min_deg, o.sim.elevation_max_deg) * kPi / 180;
    const Pose3D pose = bundle.KeyposePose(k);
    Descriptor clean{};
    ComputeDescriptor(ProjectPose(pose, az, el), quantiser, &clean);
    Rng sim = SketchRng(o.seed, 3, i);
    Posture2D joints{};
    if (!Label(SimulateSketch(pose, az, el, o.sim, sim), &joints)) continue;
    // The labelling nearest the clean descriptor: the engine would match that one.
    Descriptor best{};
    double best_d = std::numeric_limits<double>::infinity();
    for (const Posture2D& l : LeftRightLabellings(joints)) {
      Descriptor d{};
      ComputeDescriptor(l, quantiser, &d);
      double dist = 0;
      for (int j = 0; j < kDimensionCount; ++j) dist += (d[j] - clean[j]) * (d[j] - clean[j]);
      if (dist < best_d) best_d = dist, best = d;
    }
    for (int j = 0; j < kDimensionCount; ++j) {
      sum[j] += clean[j];
      sum_sq[j] += clean[j] * clean[j];
      change[j] += (best[j] - clean[j]) * (best[j] - clean[j]);
    }
    ++used;
  }
  std::vector<double> score(kDimensionCount, 0);
  std::vector<int> ranked;
  for (int j = 0; j < kDimensionCount && used > 1; ++j) {
    const double mean = sum[j] / used, var = sum_sq[j] / used - mean * mean;
    if (var <= 1e-12) continue;  // constant: never selected
    score[j] = var / (change[j] / used + 1e-6);
    ranked.push_back(j);
  }
  std::stable_sort(ranked.begin(), ranked.end(), [&](int a, int b) { return score[a] > score[b]; });
  return ranked;
}

double OracleShare(const Bundle& bundle, const std::vector<SingleQuery>& singles,
                   double accept_error) {
  if (singles.empty()) return 0;
  int hits = 0;
  std::vector<Pose3D> poses;
  for (std::size_t k = 0; k < bundle.keyposes.size(); ++k)
    poses.push_back(bundle.KeyposePose(static_cast<int>(k)));
  for (const SingleQuery& q : singles) {
    for (const Pose3D& p : poses) {
      if (PoseError(q.pose, p, true) <= accept_error) {
        ++hits;
        break;
      }
    }
  }
  return static_cast<double>(hits) / singles.size();
}

}  // namespace sketchmo::eval
