// SPDX-License-Identifier: MIT
#include "core/retrieval/partial.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>

#include "core/bundle/huge_pages.h"
#include "core/projection/projection.h"
#include "core/retrieval/best_sink.h"
#include "core/sketch/sketch.h"

#if defined(__x86_64__) || defined(__i386__)
#define SKETCHMO_X86 1
#endif

// The scan's loops are written once over a block's lanes and forced inline into each kernel,
// so that each is vectorised for its own instruction set.
#define SKETCHMO_LANES_INLINE [[gnu::always_inline]] inline

namespace sketchmo {
namespace {

// A block is one key posture's views: its points share a motion, and a bundle's point count is
// a whole number of blocks (Init's MapPointsToMotions checks the order).
constexpr int kLanes = kViewCount;
constexpr std::size_t kBlockFloats = 2 * kJointCount * kLanes;

// The labellings swap the arms, the legs, both or neither (sketch.h): labelling l takes the
// body's joints from labelling 0, the arms' from labelling l & 1 and the legs' from l & 2. So
// its sums are the body's, then one of two for the arms, then one of two for the legs: five
// terms per point instead of four times twelve joints.
constexpr int kParts = 3;       // the body, the arms, the legs
constexpr int kPartJoints = 4;  // part p: joints 4p .. 4p + 3
static_assert(kLElbow == kPartJoints && kLKnee == 2 * kPartJoints &&
              kJointCount == kParts * kPartJoints);
constexpr int PartSource(int labelling, int part) {
  return part == 0 ? 0 : part == 1 ? (labelling & 1) : (labelling & 2);
}
constexpr bool LabellingsSplitIntoParts() {
  for (std::size_t l = 0; l < kLabellingCount; ++l)
    for (std::size_t j = 0; j < kJointCount; ++j) {
      const int source = PartSource(static_cast<int>(l), static_cast<int>(j) / kPartJoints);
      if (kLabellingJoint[l][j] != kLabellingJoint[static_cast<std::size_t>(source)][j])
        return false;
    }
  return true;
}
static_assert(LabellingsSplitIntoParts());

// One part's joints drawn under one labelling, with the centred sketch's coordinates there.
struct Term {
  int count = 0;
  std::array<int, kPartJoints> joint{};
  std::array<float, kPartJoints> u{}, v{};
};

// A query's drawn joints, per part and labelling. The body has one term; the arms and the legs
// two, or one when none of their joints is drawn (the labellings that differ only there are
// then the same, and only the first is scanned: the sink would keep it on the tie anyway).
struct Plan {
  std::array<std::array<Term, 2>, kParts> term{};
  std::array<int, kParts> variants{};
  int n = 0;           // joints drawn (the same in every labelling)
  double norm_sq = 0;  // the centred sketch's squared norm (the same too)
};

// Fails as Query does: too few joints, one not finite, or all on one point.
bool MakePlan(const Posture2D& sketch, std::uint16_t known, Plan& plan) {
  double mx = 0, my = 0;
  for (int j = 0; j < kJointCount; ++j) {
    if (!(known >> j & 1u)) continue;
    if (!std::isfinite(sketch[j].x) || !std::isfinite(sketch[j].y)) return false;
    mx += sketch[j].x;
    my += sketch[j].y;
    ++plan.n;
  }
  if (plan.n < kMinPartialJoints) return false;
  mx /= plan.n;
  my /= plan.n;
  std::array<float, kJointCount> u{}, v{};  // the sketch's joints, centred
  for (std::size_t j = 0; j < kJointCount; ++j) {
    if (!(known >> j & 1u)) continue;
    u[j] = static_cast<float>(sketch[static_cast<int>(j)].x) - static_cast<float>(mx);
    v[j] = static_cast<float>(sketch[static_cast<int>(j)].y) - static_cast<float>(my);
    plan.norm_sq += double{u[j]} * u[j] + double{v[j]} * v[j];
  }
  if (!(plan.norm_sq > 0)) return false;
  for (int part = 0; part < kParts; ++part) {
    int drawn = 0;
    for (int variant = 0; variant < (part == 0 ? 1 : 2); ++variant) {
      // Variant 1 takes the part's joints as labelling 3 (both swapped) does.
      const int source = PartSource(variant == 0 ? 0 : kLabellingCount - 1, part);
      const auto& labelling = kLabellingJoint[static_cast<std::size_t>(source)];
      Term& t = plan.term[static_cast<std::size_t>(part)][static_cast<std::size_t>(variant)];
      for (int j = kPartJoints * part; j < kPartJoints * (part + 1); ++j) {
        const int src = labelling[static_cast<std::size_t>(j)];
        if (!(known >> src & 1u)) continue;
        const std::size_t k = static_cast<std::size_t>(t.count++);
        t.joint[k] = j;
        t.u[k] = u[static_cast<std::size_t>(src)];
        t.v[k] = v[static_cast<std::size_t>(src)];
      }
      drawn += t.count;
    }
    plan.variants[static_cast<std::size_t>(part)] = part > 0 && drawn > 0 ? 2 : 1;
  }
  return true;
}

// W floats of one quantity, one per point, as one vector (GCC's vector extension): W = 4 in
// the portable kernel (an SSE2 register on x86-64), 8 in the AVX2 one. Never passed or
// returned by value, which would depend on the caller's instruction set.
template <int W>
struct VecOf;
template <>
struct VecOf<4> {
  typedef float type __attribute__((vector_size(16)));
};
template <>
struct VecOf<8> {
  typedef float type __attribute__((vector_size(32)));
};
template <int W>
using Vec = typename VecOf<W>::type;

// One labelling's sums for one block, per point. With the sketch centred, a = sum s.q and
// b = sum s x q need no centring of q, and the similarity's residual is
// |s|^2 - (a^2 + b^2) / |q - mean q|^2.
struct LaneSums {
  std::array<float, kLanes> sx, sy, qq, a, b;
};
template <int W>
struct Sums {
  static constexpr int kChunks = kLanes / W;
  Vec<W> sx[kChunks]{}, sy[kChunks]{}, qq[kChunks]{}, a[kChunks]{}, b[kChunks]{};
  void Store(LaneSums& out) const {
    std::memcpy(out.sx.data(), sx, sizeof sx);
    std::memcpy(out.sy.data(), sy, sizeof sy);
    std::memcpy(out.qq.data(), qq, sizeof qq);
    std::memcpy(out.a.data(), a, sizeof a);
    std::memcpy(out.b.data(), b, sizeof b);
  }
};

// Adds a term's joints in joint order, each as the plain per-point loop did (so each point's
// sums are the plain loop's floats).
template <int W>
SKETCHMO_LANES_INLINE void AddTerm(const float* block, const Term& t, Sums<W>& s) {
  for (int k = 0; k < t.count; ++k) {
    const float* p = block + 2 * kLanes * t.joint[static_cast<std::size_t>(k)];
    const float u = t.u[static_cast<std::size_t>(k)], v = t.v[static_cast<std::size_t>(k)];
    for (int c = 0; c < Sums<W>::kChunks; ++c) {
      Vec<W> x, y;
      std::memcpy(&x, p + W * c, sizeof x);
      std::memcpy(&y, p + kLanes + W * c, sizeof y);
      s.sx[c] += x;
      s.sy[c] += y;
      s.qq[c] += x * x + y * y;
      s.a[c] += u * x + v * y;
      s.b[c] += v * x - u * y;
    }
  }
}

// A conservative float test of whether some point of the block may be nearer than the sink's
// bound w: fine < w <=> residual < w^2 |s|^2 <=> a^2 + b^2 > c |q - mean q|^2, c = (1 - w^2)|s|^2.
// The float sums' rounding moves either side by a few 1e-7 |s|^2 sum q^2 (a^2 + b^2 is at most
// |s|^2 |q - mean q|^2 and n |mean q|^2 at most sum q^2); the margin, 1e-4 |s|^2 sum q^2, is far
// above that, so every point the measure would take is passed on (and a few more).
constexpr double kGateMargin = 1e-4;
struct Gate {
  bool open = true;  // w > 1: every point may enter (the measure is at most 1)
  float c = 0, margin = 0;
};
Gate MakeGate(float w, double norm_sq) {
  if (!(w <= 1.0f)) return {};
  return {false, static_cast<float>((1.0 - double{w} * w) * norm_sq),
          static_cast<float>(kGateMargin * norm_sq)};
}

template <int W>
SKETCHMO_LANES_INLINE bool MayEnter(const Sums<W>& s, const Gate& gate, float inv_n) {
  if (gate.open) return true;
  int any = 0;
  for (int c = 0; c < Sums<W>::kChunks; ++c) {
    const Vec<W> q_norm = s.qq[c] - (s.sx[c] * s.sx[c] + s.sy[c] * s.sy[c]) * inv_n;
    const auto enter = s.a[c] * s.a[c] + s.b[c] * s.b[c] + gate.margin * s.qq[c] >= gate.c * q_norm;
    for (int i = 0; i < W; ++i) any |= enter[i];
  }
  return any != 0;
}

using Top = detail::BestSink<kMaxTopK>;       // Query: one entry per motion
using PoolTop = detail::BestSink<kMaxPool>;   // QueryKeyposes: one per key posture

// The measure of each point of a block that passed the gate, as the plain loop computed it
// (in double from the float sums), offered to the sink.
template <class Sink>
void OfferBlock(const LaneSums& s, const Plan& plan, std::uint32_t first, int labelling,
                const std::int32_t* point_motion, Sink& top) {
  for (int i = 0; i < kLanes; ++i) {
    const double q_norm =
        s.qq[i] - (double{s.sx[i]} * s.sx[i] + double{s.sy[i]} * s.sy[i]) / plan.n;
    const double residual =
        q_norm > 1e-12
            ? std::max(0.0,
                       plan.norm_sq - (double{s.a[i]} * s.a[i] + double{s.b[i]} * s.b[i]) / q_norm)
            : plan.norm_sq;
    // RMS over the drawn joints, relative to the sketch's own RMS spread: scale-free.
    const float fine = static_cast<float>(std::sqrt(residual / plan.norm_sq));
    if (!(fine < top.WorstDistSq())) continue;
    const std::uint32_t point = first + static_cast<std::uint32_t>(i);
    top.Offer({fine, point, point_motion[point], labelling, 0, fine, ViewFit{}});
  }
}

// Every block, every labelling scanned. The gate is the sink's bound for the block's key (a
// motion or key posture already held is kept at its best), renewed when the sink takes
// something and when the key changes: with `per_block` (a sink by key posture) at every
// block, whose key posture no sink holds yet, so its bound is the k-th's.
template <int W, class Sink>
SKETCHMO_LANES_INLINE void ScanBlocks(const Plan& plan, const float* blocks, std::size_t count,
                                      const std::int32_t* point_motion, bool per_block, Sink& top) {
  const float inv_n = 1.0f / static_cast<float>(plan.n);
  Gate gate;
  std::int32_t gate_motion = -1;
  for (std::size_t k = 0; k < count; ++k) {
    const float* block = blocks + k * kBlockFloats;
    const std::uint32_t first = static_cast<std::uint32_t>(k * kLanes);
    if (per_block) {
      gate = MakeGate(top.WorstDistSq(), plan.norm_sq);
    } else if (point_motion[first] != gate_motion) {
      gate_motion = point_motion[first];
      gate = MakeGate(top.WorstDistSqFor(first), plan.norm_sq);
    }
    Sums<W> body;
    AddTerm(block, plan.term[0][0], body);
    for (int arms = 0; arms < plan.variants[1]; ++arms) {
      Sums<W> with_arms = body;
      AddTerm(block, plan.term[1][static_cast<std::size_t>(arms)], with_arms);
      for (int legs = 0; legs < plan.variants[2]; ++legs) {
        Sums<W> s = with_arms;
        AddTerm(block, plan.term[2][static_cast<std::size_t>(legs)], s);
        if (!MayEnter(s, gate, inv_n)) continue;
        LaneSums lanes;
        s.Store(lanes);
        OfferBlock(lanes, plan, first, arms | legs << 1, point_motion, top);
        gate = MakeGate(top.WorstDistSqFor(first), plan.norm_sq);
      }
    }
  }
}

// With every joint drawn, a point's sums of x, y and |q|^2 are the same in every labelling
// (they run over all its joints), and a key posture's 8 views are turns about the vertical
// axis: x_v = X cos a_v - Z sin a_v, y = Y (ProjectPose). So a = sum s.q and b = sum s x q at
// view v are cos a_v UX - sin a_v UZ + VY and cos a_v VX - sin a_v VZ - UY, from six sums over
// the key posture's 3D joints (UX = sum u X, ...): the body's once, the arms' and the legs' once
// per variant, then added per labelling. Init stores, per group of kLanes key postures (one
// per lane), each joint's X, Y and Z (pelvis at 0), then each key posture's sum |P|^2, then
// per view each point's |q - mean q|^2 (`kGroupFloats`). The measure is the block scan's, to
// float rounding.
constexpr std::size_t kGroupPoseFloats = 3 * kJointCount * kLanes;
constexpr std::size_t kGroupFloats = kGroupPoseFloats + kLanes + kViewCount * kLanes;

template <int W>
struct PoseSums {
  static constexpr int kChunks = kLanes / W;
  Vec<W> ux[kChunks]{}, uz[kChunks]{}, vy[kChunks]{}, vx[kChunks]{}, vz[kChunks]{}, uy[kChunks]{};
};
template <int W>
SKETCHMO_LANES_INLINE void AddPoseTerm(const float* group, const Term& t, PoseSums<W>& s) {
  for (int k = 0; k < t.count; ++k) {
    const float* p = group + 3 * kLanes * t.joint[static_cast<std::size_t>(k)];
    const float u = t.u[static_cast<std::size_t>(k)], v = t.v[static_cast<std::size_t>(k)];
    for (int c = 0; c < PoseSums<W>::kChunks; ++c) {
      Vec<W> x, y, z;
      std::memcpy(&x, p + W * c, sizeof x);
      std::memcpy(&y, p + kLanes + W * c, sizeof y);
      std::memcpy(&z, p + 2 * kLanes + W * c, sizeof z);
      s.ux[c] += u * x;
      s.uz[c] += u * z;
      s.vy[c] += v * y;
      s.vx[c] += v * x;
      s.vz[c] += v * z;
      s.uy[c] += u * y;
    }
  }
}

// One labelling of a group (the arms' and the legs' variants given), view by view: the gate
// (as MakeGate's, with the margin over sum |P|^2, which bounds every view's sum |q|^2), then
// the measure of each valid lane's point, offered to the sink.
template <int W, class Sink>
SKETCHMO_LANES_INLINE void OfferPoseLabelling(const Plan& plan, const PoseSums<W>& body,
                                              const PoseSums<W>& arms, const PoseSums<W>& legs,
                                              const float* group, const float* cos_sin,
                                              std::uint32_t first_keypose, int valid,
                                              int labelling, const std::int32_t* point_motion,
                                              Gate& gate, Sink& top) {
  PoseSums<W> s;
  for (int c = 0; c < PoseSums<W>::kChunks; ++c) {
    s.ux[c] = body.ux[c] + arms.ux[c] + legs.ux[c];
    s.uz[c] = body.uz[c] + arms.uz[c] + legs.uz[c];
    s.vy[c] = body.vy[c] + arms.vy[c] + legs.vy[c];
    s.vx[c] = body.vx[c] + arms.vx[c] + legs.vx[c];
    s.vz[c] = body.vz[c] + arms.vz[c] + legs.vz[c];
    s.uy[c] = body.uy[c] + arms.uy[c] + legs.uy[c];
  }
  const float* pp = group + kGroupPoseFloats;
  for (int view = 0; view < kViewCount; ++view) {
    const float ca = cos_sin[2 * view], sa = cos_sin[2 * view + 1];
    const float* q_norm = pp + kLanes + view * kLanes;
    Vec<W> a[PoseSums<W>::kChunks], b[PoseSums<W>::kChunks];
    int any = 0;
    for (int c = 0; c < PoseSums<W>::kChunks; ++c) {
      a[c] = ca * s.ux[c] - sa * s.uz[c] + s.vy[c];
      b[c] = ca * s.vx[c] - sa * s.vz[c] - s.uy[c];
      Vec<W> qn, p2;
      std::memcpy(&qn, q_norm + W * c, sizeof qn);
      std::memcpy(&p2, pp + W * c, sizeof p2);
      const auto enter = a[c] * a[c] + b[c] * b[c] + gate.margin * p2 >= gate.c * qn;
      for (int i = 0; i < W; ++i) any |= enter[i];
    }
    if (!gate.open && !any) continue;
    std::array<float, kLanes> fa, fb;
    std::memcpy(fa.data(), a, sizeof a);
    std::memcpy(fb.data(), b, sizeof b);
    for (int i = 0; i < valid; ++i) {
      const double qn = q_norm[i];
      const double ab = double{fa[static_cast<std::size_t>(i)]} * fa[static_cast<std::size_t>(i)] +
                        double{fb[static_cast<std::size_t>(i)]} * fb[static_cast<std::size_t>(i)];
      const double residual = qn > 1e-12 ? std::max(0.0, plan.norm_sq - ab / qn) : plan.norm_sq;
      const float fine = static_cast<float>(std::sqrt(residual / plan.norm_sq));
      if (!(fine < top.WorstDistSq())) continue;
      const std::uint32_t point =
          (first_keypose + static_cast<std::uint32_t>(i)) * kViewCount + static_cast<std::uint32_t>(view);
      top.Offer({fine, point, point_motion[point], labelling, 0, fine, ViewFit{}});
    }
    gate = MakeGate(top.WorstDistSq(), plan.norm_sq);
  }
}

// The gate is the sink's k-th, which bounds every key posture's (the sink keeps each at its
// best), renewed whenever the sink may have taken something.
template <int W, class Sink>
SKETCHMO_LANES_INLINE void ScanPosesAllJoints(const Plan& plan, const float* groups,
                                              const float* cos_sin, std::size_t keyposes,
                                              const std::int32_t* point_motion, Sink& top) {
  for (std::size_t g = 0; g * kLanes < keyposes; ++g) {
    const float* group = groups + g * kGroupFloats;
    const std::uint32_t first = static_cast<std::uint32_t>(g * kLanes);
    const int valid = static_cast<int>(std::min<std::size_t>(kLanes, keyposes - g * kLanes));
    Gate gate = MakeGate(top.WorstDistSq(), plan.norm_sq);
    // Named, not an array: the compiler keeps them in registers.
    PoseSums<W> body, arms0, arms1, legs0, legs1;
    AddPoseTerm(group, plan.term[0][0], body);
    AddPoseTerm(group, plan.term[1][0], arms0);
    AddPoseTerm(group, plan.term[1][1], arms1);
    AddPoseTerm(group, plan.term[2][0], legs0);
    AddPoseTerm(group, plan.term[2][1], legs1);
    // Labelling l swaps the arms when l & 1, the legs when l & 2 (arms | legs << 1).
    OfferPoseLabelling(plan, body, arms0, legs0, group, cos_sin, first, valid, 0, point_motion,
                       gate, top);
    OfferPoseLabelling(plan, body, arms1, legs0, group, cos_sin, first, valid, 1, point_motion,
                       gate, top);
    OfferPoseLabelling(plan, body, arms0, legs1, group, cos_sin, first, valid, 2, point_motion,
                       gate, top);
    OfferPoseLabelling(plan, body, arms1, legs1, group, cos_sin, first, valid, 3, point_motion,
                       gate, top);
  }
}

template <class Sink>
void ScanPortable(const Plan& plan, const float* blocks, std::size_t count,
                  const std::int32_t* point_motion, bool per_block, Sink& top) {
  ScanBlocks<4>(plan, blocks, count, point_motion, per_block, top);
}
template <class Sink>
void ScanPortableAllJoints(const Plan& plan, const float* groups, const float* cos_sin,
                           std::size_t keyposes, const std::int32_t* point_motion, Sink& top) {
  ScanPosesAllJoints<4>(plan, groups, cos_sin, keyposes, point_motion, top);
}

#if SKETCHMO_X86
// The same loops with a block's 8 lanes in one AVX2 register. Without FMA, so both kernels
// round alike (the tests compare them bitwise).
template <class Sink>
__attribute__((target("avx2"))) void ScanAvx2(const Plan& plan, const float* blocks,
                                              std::size_t count, const std::int32_t* point_motion,
                                              bool per_block, Sink& top) {
  ScanBlocks<8>(plan, blocks, count, point_motion, per_block, top);
}
template <class Sink>
__attribute__((target("avx2"))) void ScanAvx2AllJoints(const Plan& plan, const float* groups,
                                                       const float* cos_sin, std::size_t keyposes,
                                                       const std::int32_t* point_motion,
                                                       Sink& top) {
  ScanPosesAllJoints<8>(plan, groups, cos_sin, keyposes, point_motion, top);
}
#endif

// Every block with the best kernel this build and machine run.
template <class Sink>
void ScanAll(const Plan& plan, const float* blocks, std::size_t count,
             const std::int32_t* point_motion, bool avx2, bool per_block, Sink& top) {
#if SKETCHMO_X86
  if (avx2) return ScanAvx2(plan, blocks, count, point_motion, per_block, top);
#else
  (void)avx2;
#endif
  ScanPortable(plan, blocks, count, point_motion, per_block, top);
}

}  // namespace

Status PartialMatcher::Init(const Bundle* bundle, Kernel kernel) {
  bundle_ = bundle;
  Result<std::vector<std::int32_t>> point_motion = MapPointsToMotions(*bundle);
  if (!point_motion.ok()) return Status::Fail(std::move(point_motion.error));
  point_motion_ = std::move(*point_motion.value);
  const std::size_t n = bundle->point_count();  // kLanes per key posture (checked)
  // Made a block at a time and appended, so each fresh page is written once (zero-filling
  // first cost a tenth of a 750k-point bundle's open).
  blocks_.clear();
  ReserveHuge(&blocks_, n * 2 * kJointCount);
  std::array<float, kBlockFloats> block;
  for (std::size_t p = 0; p < n; ++p) {
    const Posture2D q = ProjectPose(bundle->KeyposePose(static_cast<int>(p / kLanes)),
                                    ViewAzimuth(bundle->point_view[p]));
    for (int j = 0; j < kJointCount; ++j) {
      block[2 * kLanes * j + p % kLanes] = static_cast<float>(q[j].x);
      block[2 * kLanes * j + kLanes + p % kLanes] = static_cast<float>(q[j].y);
    }
    if (p % kLanes == kLanes - 1) blocks_.insert(blocks_.end(), block.begin(), block.end());
  }
  avx2_ = false;
#if SKETCHMO_X86
  avx2_ = kernel == Kernel::kBest && __builtin_cpu_supports("avx2");
#else
  (void)kernel;
#endif
  // The all-joints scan's groups: kLanes key postures each (the last one padded with lanes
  // that are never offered), pelvis-relative 3D joints, sum |P|^2, and each view's |q - q mean|^2
  // of the projection in double.
  const std::size_t keyposes = n / kLanes;
  groups_.assign((keyposes + kLanes - 1) / kLanes * kGroupFloats, 0.0f);
  for (std::size_t k = 0; k < keyposes; ++k) {
    const Pose3D pose = bundle->KeyposePose(static_cast<int>(k));
    float* group = &groups_[k / kLanes * kGroupFloats];
    const std::size_t lane = k % kLanes;
    double pp = 0;
    for (int j = 0; j < kJointCount; ++j) {
      const float x = static_cast<float>(pose[j].x - pose[kPelvis].x);
      const float y = static_cast<float>(pose[j].y - pose[kPelvis].y);
      const float z = static_cast<float>(pose[j].z - pose[kPelvis].z);
      group[3 * kLanes * j + lane] = x;
      group[3 * kLanes * j + kLanes + lane] = y;
      group[3 * kLanes * j + 2 * kLanes + lane] = z;
      pp += double{x} * x + double{y} * y + double{z} * z;
    }
    group[kGroupPoseFloats + lane] = static_cast<float>(pp);
    for (int view = 0; view < kViewCount; ++view) {
      const Posture2D q = ProjectPose(pose, ViewAzimuth(view + 1));
      double sx = 0, sy = 0, qq = 0;
      for (const Point2& p : q) sx += p.x, sy += p.y, qq += p.x * p.x + p.y * p.y;
      group[kGroupPoseFloats + kLanes + view * kLanes + lane] =
          static_cast<float>(qq - (sx * sx + sy * sy) / kJointCount);
    }
  }
  for (int view = 0; view < kViewCount; ++view) {
    cos_sin_[2 * view] = static_cast<float>(std::cos(ViewAzimuth(view + 1)));
    cos_sin_[2 * view + 1] = static_cast<float>(std::sin(ViewAzimuth(view + 1)));
  }
  return Status::Ok();
}

namespace {

// A sink's entry as a candidate: Candidate::fine is the measure, distance 0.
template <class Entry>
Candidate PartialCandidate(const Entry& e) {
  Candidate c;
  c.point = e.point;
  c.keypose = static_cast<int>(e.point / kViewCount);
  c.motion = e.motion;
  c.view = static_cast<int>(e.point % kViewCount) + 1;
  c.labelling = e.labelling;
  c.fine = e.d2;
  c.azimuth = static_cast<float>(ViewAzimuth(c.view));
  return c;
}

}  // namespace

int PartialMatcher::Query(const Posture2D& sketch, std::uint16_t known_joints,
                          std::span<Candidate> out) const {
  if (out.size() > static_cast<std::size_t>(kMaxTopK)) out = out.first(kMaxTopK);
  if (!bundle_ || out.empty()) return 0;
  Plan plan;
  if (!MakePlan(sketch, known_joints, plan)) return 0;
  // One entry per motion at its best point; the ranking distance is the measure itself.
  Top top(static_cast<int>(out.size()), detail::SinkKey::kMotion, point_motion_.data());
  ScanAll(plan, blocks_.data(), point_count() / kLanes, point_motion_.data(), avx2_, false, top);
  for (int i = 0; i < top.count(); ++i) out[static_cast<std::size_t>(i)] = PartialCandidate(top.entry(i));
  return top.count();
}

int PartialMatcher::QueryKeyposes(const Posture2D& sketch, std::uint16_t known_joints,
                                  int per_motion, std::span<Candidate> out) const {
  if (out.size() > static_cast<std::size_t>(kMaxPool)) out = out.first(kMaxPool);
  if (!bundle_ || out.empty()) return 0;
  Plan plan;
  if (!MakePlan(sketch, known_joints, plan)) return 0;
  PoolTop top(static_cast<int>(out.size()), detail::SinkKey::kKeypose, point_motion_.data(),
              std::max(0, per_motion));
  const std::size_t blocks = point_count() / kLanes;
  if (plan.n < kJointCount) {
    ScanAll(plan, blocks_.data(), blocks, point_motion_.data(), avx2_, true, top);
  } else {
#if SKETCHMO_X86
    if (avx2_) {
      ScanAvx2AllJoints(plan, groups_.data(), cos_sin_.data(), blocks, point_motion_.data(), top);
    } else {
      ScanPortableAllJoints(plan, groups_.data(), cos_sin_.data(), blocks, point_motion_.data(), top);
    }
#else
    ScanPortableAllJoints(plan, groups_.data(), cos_sin_.data(), blocks, point_motion_.data(), top);
#endif
  }
  for (int i = 0; i < top.count(); ++i) out[static_cast<std::size_t>(i)] = PartialCandidate(top.entry(i));
  return top.count();
}

}  // namespace sketchmo
