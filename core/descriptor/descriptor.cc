// SPDX-License-Identifier: MIT
#include "core/descriptor/descriptor.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <new>
#include <numbers>

namespace sketchmo {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kInvPi = 1.0 / kPi;
constexpr double kDegenerate = 1e-9;  // relative to H: below this a length counts as zero

constexpr std::array<JointPair, kJointPairCount> MakeJointPairs() {
  std::array<JointPair, kJointPairCount> t{};
  int n = 0;
  for (int a = 0; a < kJointCount; ++a)
    for (int b = a + 1; b < kJointCount; ++b)
      t[n++] = {static_cast<std::uint8_t>(a), static_cast<std::uint8_t>(b)};
  return t;
}

constexpr std::array<JointLineEntry, kJointLineCount> MakeJointLines() {
  std::array<JointLineEntry, kJointLineCount> t{};
  int n = 0;
  for (int l = 0; l < kLineCount; ++l)
    for (int j = 0; j < kJointCount; ++j)
      if (j != kLines[l].from && j != kLines[l].to)
        t[n++] = {static_cast<std::uint8_t>(l), static_cast<std::uint8_t>(j)};
  return t;
}

constexpr std::array<LinePair, kLinePairCount> MakeLinePairs() {
  std::array<LinePair, kLinePairCount> t{};
  int n = 0;
  for (int a = 0; a < kLineCount; ++a)
    for (int b = a + 1; b < kLineCount; ++b)
      t[n++] = {static_cast<std::uint8_t>(a), static_cast<std::uint8_t>(b)};
  return t;
}

constexpr auto kPairs = MakeJointPairs();
constexpr auto kJointLines = MakeJointLines();
constexpr auto kLinePairs = MakeLinePairs();

// pair_index[a][b] for a != b, so line lengths can reuse the pair distances.
constexpr std::array<std::array<std::uint8_t, kJointCount>, kJointCount> MakePairIndex() {
  std::array<std::array<std::uint8_t, kJointCount>, kJointCount> t{};
  for (int i = 0; i < kJointPairCount; ++i) {
    t[kPairs[i].from][kPairs[i].to] = static_cast<std::uint8_t>(i);
    t[kPairs[i].to][kPairs[i].from] = static_cast<std::uint8_t>(i);
  }
  return t;
}
constexpr auto kPairIndex = MakePairIndex();

// Plain sqrt rather than std::hypot: inputs are screen or metre coordinates, far from overflow,
// and hypot's care costs more than the rest of the descriptor.
double Length(Point2 a, Point2 b) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  return std::sqrt(dx * dx + dy * dy);
}

// Equal bins over [0, 1], half-open on the right with the last closed; a value is replaced by
// its bin's upper edge (k + 1) / n. Above 1 and NaN go to the last bin. Below 0 (never in a raw
// descriptor) gives 1/n down to -1/n, and 0 below that.
class Bins {
 public:
  Bins(int n, double inv_n) : n_(n), last_(n - 1), inv_n_(inv_n) {}
  float UpperEdge(double v) const { return Edge(Index(v * n_)); }
  // The bin of x = v n: floor(x) within [0, n - 1], -1 below -1; non-decreasing in x.
  int Index(double x) const {
    x = x < last_ ? x : last_;
    x = x > -1.0 ? x : -1.0;  // cheaper than 0 here, and keeps the cast defined
    // x >= 0: truncation is floor, and needs no SSE4.1.
    return static_cast<int>(x);
  }
  float Edge(int k) const { return static_cast<float>((k + 1) * inv_n_); }
  double count() const { return n_; }

 private:
  double n_, last_, inv_n_;
};

// The largest of a few non-negative values, in two lanes to halve the dependency chain.
template <std::size_t N>
double MaxOf(const std::array<double, N>& v) {
  double m0 = 0.0, m1 = 0.0;
  for (std::size_t i = 0; i + 1 < N; i += 2) {
    m0 = std::max(m0, v[i]);
    m1 = std::max(m1, v[i + 1]);
  }
  if (N % 2) m0 = std::max(m0, v[N - 1]);
  return std::max(m0, m1);
}

// atan2 from an approximation `atan` of atan(t) for t in [0, 1]: t is |y| / |x| or |x| / |y|,
// whichever is at most 1 (0 / 1 for y = x = 0), and the octant is restored exactly.
template <typename Atan>
double OctantAtan2(double y, double x, Atan atan) {
  const double ax = std::abs(x), ay = std::abs(y);
  const bool swap = ay > ax;
  const double num = swap ? ax : ay;
  const double den = swap ? ay : (ax > 0.0 ? ax : 1.0);
  double phi = atan(num / den);
  phi = swap ? kPi / 2 - phi : phi;
  phi = x < 0.0 ? kPi - phi : phi;
  return std::copysign(phi, y);
}

// atan2 within 0.007 rad (an odd cubic on the reduced octant): enough to bracket a direction
// between two sector centres at most 2 pi / 64 = 0.098 rad apart.
double RoughAtan2(double y, double x) {
  return OctantAtan2(y, x, [](double t) { return t * (0.9673981633974482 - 0.182 * t * t); });
}

// atan2 within 1e-9 rad: t P(t^2), P of degree 10 the Chebyshev interpolant of atan(t) / t on
// [0, 1] (error 4.4e-10; rounding adds under 1e-14; measured against std::atan2 over 2e8
// directions of every magnitude, 2.4e-10). ComputeSelected allows each angle kFineAtan2Error.
double FineAtan2(double y, double x) {
  return OctantAtan2(y, x, [](double t) {
    const double s = t * t;
    double p = 0.001057607438057242;
    for (double c : {-0.007030669470424213, 0.021912945865448393, -0.04392841073326746,
                     0.06685281517877424, -0.08785043282362845, 0.1105077127584966,
                     -0.14278576024807985, 0.19999558100363982, -0.33333322488911593,
                     0.9999999995535376})
      p = p * s + c;
    return t * p;
  });
}
constexpr double kFineAtan2Error = 1e-7;  // 100 times FineAtan2's bound

float Clamp01(double v) { return static_cast<float>(std::clamp(v, 0.0, 1.0)); }

// What every family starts from: the joints as arrays, each pair's vector and length, and H.
// Structure of arrays throughout, so that the loops vectorise with baseline SSE2.
struct PostureBase {
  std::array<double, kJointCount> px, py;
  std::array<double, kJointPairCount> dx, dy, len;
  double h, inv_h, zero;  // H, 1 / H (0 when H = 0), and below `zero` a length counts as zero
  double PairLen(int a, int b) const { return len[kPairIndex[a][b]]; }
};

// False when a coordinate is not finite. Every pair length is needed, whatever is wanted:
// their largest is H's fallback.
bool PreparePostureBase(const Posture2D& p, PostureBase* out) {
  PostureBase& b = *out;
  bool finite = true;
  for (const Point2& q : p) finite = finite && std::isfinite(q.x) && std::isfinite(q.y);
  if (!finite) return false;
  for (int j = 0; j < kJointCount; ++j) {
    b.px[j] = p[j].x;
    b.py[j] = p[j].y;
  }
  for (int a = 0, i = 0; a < kJointCount; ++a) {  // kPairs order, contiguous in b
    for (int c = a + 1; c < kJointCount; ++c, ++i) {
      b.dx[i] = b.px[c] - b.px[a];
      b.dy[i] = b.py[c] - b.py[a];
    }
  }
  for (int i = 0; i < kJointPairCount; ++i)
    b.len[i] = std::sqrt(b.dx[i] * b.dx[i] + b.dy[i] * b.dy[i]);
  const double longest = MaxOf(b.len);

  const Point2 mid_feet = {(p[kLFoot].x + p[kRFoot].x) / 2, (p[kLFoot].y + p[kRFoot].y) / 2};
  const double head_to_feet = Length(p[kHead], mid_feet);
  const double unfolded = b.PairLen(kHead, kNeck) + b.PairLen(kNeck, kSpine) +
                          b.PairLen(kSpine, kPelvis) +
                          (b.PairLen(kPelvis, kLKnee) + b.PairLen(kLKnee, kLFoot) +
                           b.PairLen(kPelvis, kRKnee) + b.PairLen(kRKnee, kRFoot)) /
                              2;
  double h = std::max(head_to_feet, 0.5 * unfolded);
  if (h <= kDegenerate * longest) h = longest;  // a "point" body with a limb flung out
  b.h = h;
  b.inv_h = h > 0.0 ? 1.0 / h : 0.0;
  b.zero = kDegenerate * h;
  return true;
}

// (v / H + 1) / 2 of joint j's coordinate `axis` (0 x, 1 y) relative to the pelvis, clamped.
float JointCoordinateValue(const PostureBase& b, int j, int axis) {
  const double v = axis == 0 ? b.px[j] - b.px[kPelvis] : b.py[j] - b.py[kPelvis];
  return static_cast<float>(std::clamp((v * b.inv_h + 1) / 2, 0.0, 1.0));
}

double PairDistance(const PostureBase& b, int i) { return std::min(b.len[i] * b.inv_h, 1.0); }

Point2 PairDirection(const PostureBase& b, int i) {
  const double inv_len = b.len[i] <= b.zero ? 0.0 : 1.0 / b.len[i];  // (0, 0) when coincident
  return {b.dx[i] * inv_len, b.dy[i] * inv_len};
}

// The 26 lines' vectors and lengths, and which are zero-length.
struct LineBase {
  std::array<double, kLineCount> lx, ly, base;
  std::array<bool, kLineCount> degenerate;
  bool any_degenerate;
};

void PrepareLines(const PostureBase& b, LineBase* out) {
  LineBase& l = *out;
  for (int i = 0; i < kLineCount; ++i) {
    l.lx[i] = b.px[kLines[i].to] - b.px[kLines[i].from];
    l.ly[i] = b.py[kLines[i].to] - b.py[kLines[i].from];
    l.base[i] = b.PairLen(kLines[i].from, kLines[i].to);
  }
  l.any_degenerate = false;
  for (int i = 0; i < kLineCount; ++i) {
    l.degenerate[i] = l.base[i] <= b.zero;
    l.any_degenerate |= l.degenerate[i];
  }
}

// 1 / (|to - from| H) of a line, 0 for a zero-length one.
double InvBase(const PostureBase& b, const LineBase& l, int line) {
  return l.degenerate[line] ? 0.0 : b.inv_h / l.base[line];
}

// Joint j's distance from a line that is not zero-length. Twice the triangle's area over its
// base: more accurate than Heron's formula for the thin triangles near-collinear limbs make.
double JointLineDistance(const PostureBase& b, const LineBase& l, int line, double inv_base,
                         int j) {
  const int from = kLines[line].from;
  const double cross = l.lx[line] * (b.py[j] - b.py[from]) - l.ly[line] * (b.px[j] - b.px[from]);
  return std::min(std::abs(cross) * inv_base, 1.0);
}

// The same for a zero-length line, which acts as its first point.
double JointPointDistance(const PostureBase& b, int line, int j) {
  return std::min(b.PairLen(kLines[line].from, j) * b.inv_h, 1.0);
}

// The angle in [0, pi] between two lines of direction angles ta and tb (neither zero-length).
double AngleBetween(double ta, double tb) {
  const double d = std::abs(ta - tb);
  return std::clamp(std::min(d, 2 * kPi - d), 0.0, kPi);
}

// The sector search of DiscretiseDescriptor. The nearest sector centre is the one with the
// largest dot product. A rough angle brackets the direction between two adjacent centres; the
// same two dot products as a full search then decide, so rounding and ties come out as they
// would over all n_s centres.
struct Sectors {
  int n;
  double per_radian;
  const double *centre_x, *centre_y;
};

// Where u lies, in sectors, in about [n_s / 2, 3 n_s / 2].
inline double SectorPosition(double ux, double uy, const Sectors& s) {
  const double v = RoughAtan2(uy, ux) * s.per_radian + s.n;
  return ((v >= 0.0) & (v < 2.0 * s.n)) ? v : 0.0;  // NaN
}

// (c + 1) / 2 of the chosen centre c, or (0.5, 0.5) for u = (0, 0).
inline void SectorCentre(double ux, double uy, double position, const Sectors& s, float* x,
                         float* y) {
  const int n_s = s.n;
  const int k = static_cast<int>(position);
  const int lo = k - n_s * (k >= n_s);
  const int hi = (lo + 1) * (lo + 1 != n_s);
  const double xl = s.centre_x[lo], yl = s.centre_y[lo];
  const double xh = s.centre_x[hi], yh = s.centre_y[hi];
  const double dot_lo = ux * xl + uy * yl;
  const double dot_hi = ux * xh + uy * yh;
  const bool take_hi = (dot_hi > dot_lo) | ((dot_hi == dot_lo) & (hi < lo));
  const float cx = static_cast<float>(((take_hi ? xh : xl) + 1) / 2);
  const float cy = static_cast<float>(((take_hi ? yh : yl) + 1) / 2);
  const bool none = ux == 0.0 && uy == 0.0;
  *x = none ? 0.5f : cx;
  *y = none ? 0.5f : cy;
}

}  // namespace

bool DescriptorParams::Validate() const {
  auto ok = [](int n) { return n >= 1 && n <= kMaxBins; };
  return ok(distance_bins) && ok(angle_bins) && direction_sectors >= 2 &&
         direction_sectors <= kMaxSectors && direction_sectors % 2 == 0;
}

DescriptorStatus PrepareQuantiser(const DescriptorParams& params, DescriptorQuantiser* out) {
  if (!params.Validate()) return DescriptorStatus::kBadParams;
  out->params_ = params;
  out->inv_distance_bins_ = 1.0 / params.distance_bins;
  out->inv_angle_bins_ = 1.0 / params.angle_bins;
  const double sector = 2 * kPi / params.direction_sectors;
  for (int s = 0; s < params.direction_sectors; ++s) {
    out->centre_x_[s] = std::cos(s * sector);
    out->centre_y_[s] = std::sin(s * sector);
  }
  return DescriptorStatus::kOk;
}

const char* DescriptorStatusMessage(DescriptorStatus status) {
  switch (status) {
    case DescriptorStatus::kOk:
      return "ok";
    case DescriptorStatus::kNonFiniteInput:
      return "joint coordinate is not finite";
    case DescriptorStatus::kBadParams:
      return "descriptor parameters out of range (bins 1..1024, an even sector count 2..64)";
  }
  return "unknown descriptor status";
}

const std::array<JointPair, kJointPairCount>& JointPairTable() { return kPairs; }
const std::array<JointLineEntry, kJointLineCount>& JointLineTable() { return kJointLines; }
const std::array<LinePair, kLinePairCount>& LinePairTable() { return kLinePairs; }
int JointPairIndex(int a, int b) { return kPairIndex[a][b]; }

DescriptorStatus ComputeRawDescriptor(const Posture2D& p, RawDescriptor* out) {
  PostureBase b;
  if (!PreparePostureBase(p, &b)) return DescriptorStatus::kNonFiniteInput;
  out->body_height = b.h;
  for (int i = 0; i < kJointPairCount; ++i) {
    out->distance[i] = PairDistance(b, i);
    out->direction[i] = PairDirection(b, i);
  }

  LineBase lines;
  PrepareLines(b, &lines);
  // Line directions as angles, so that a line-line angle is one subtraction. std::atan2
  // itself: a faster approximation would move angles that sit exactly on a bin edge (integer
  // sketches make many) into the other bin.
  std::array<double, kLineCount> theta;
  for (int l = 0; l < kLineCount; ++l) theta[l] = std::atan2(lines.ly[l], lines.lx[l]);

  // Every joint against every line (the 52 joint-on-own-line values are dropped below).
  std::array<double, kLineCount> inv_base;
  for (int l = 0; l < kLineCount; ++l) inv_base[l] = InvBase(b, lines, l);
  std::array<std::array<double, kJointCount>, kLineCount> jl;
  for (int l = 0; l < kLineCount; ++l) {
    for (int j = 0; j < kJointCount; ++j) jl[l][j] = JointLineDistance(b, lines, l, inv_base[l], j);
  }
  for (int i = 0; i < kJointLineCount; ++i) {
    out->joint_line[i] = jl[kJointLines[i].line][kJointLines[i].joint];
  }

  // Row by row over the line pairs, so that the inner loop runs over contiguous memory.
  int row = 0;
#pragma GCC unroll 1  // unrolled, the inner loops stop vectorising and their mins turn to branches
  for (int a = 0; a < kLineCount; ++a) {
    double* angle = out->angle.data() + row;
    for (int c = a + 1; c < kLineCount; ++c) angle[c - a - 1] = AngleBetween(theta[a], theta[c]);
    row += kLineCount - 1 - a;
  }

  if (lines.any_degenerate) {
    // Rare, so off the vectorised path: a zero-length line acts as its first point.
    for (int i = 0; i < kJointLineCount; ++i) {
      if (lines.degenerate[kJointLines[i].line])
        out->joint_line[i] = JointPointDistance(b, kJointLines[i].line, kJointLines[i].joint);
    }
    for (int i = 0; i < kLinePairCount; ++i) {
      if (lines.degenerate[kLinePairs[i].first] || lines.degenerate[kLinePairs[i].second])
        out->angle[i] = kPi / 2;
    }
  }
  return DescriptorStatus::kOk;
}

void DiscretiseDescriptor(const RawDescriptor& raw, const DescriptorQuantiser& q, Descriptor* out) {
  Descriptor& d = *out;
  const Bins distance_bins(q.params_.distance_bins, q.inv_distance_bins_);
  const Bins angle_bins(q.params_.angle_bins, q.inv_angle_bins_);
  for (int i = 0; i < kJointPairCount; ++i) {
    d[kDistanceOffset + i] = distance_bins.UpperEdge(raw.distance[i]);
  }
  for (int i = 0; i < kJointLineCount; ++i) {
    d[kJointLineOffset + i] = distance_bins.UpperEdge(raw.joint_line[i]);
  }
  for (int i = 0; i < kLinePairCount; ++i) {
    d[kAngleOffset + i] = angle_bins.UpperEdge(raw.angle[i] * kInvPi);
  }

  const Sectors sectors = {q.params_.direction_sectors, q.params_.direction_sectors / (2 * kPi),
                           q.centre_x_.data(), q.centre_y_.data()};
  std::array<double, kJointPairCount> ux, uy, position;
  for (int i = 0; i < kJointPairCount; ++i) {
    ux[i] = raw.direction[i].x;
    uy[i] = raw.direction[i].y;
  }
  for (int i = 0; i < kJointPairCount; ++i) position[i] = SectorPosition(ux[i], uy[i], sectors);
  for (int i = 0; i < kJointPairCount; ++i) {
    SectorCentre(ux[i], uy[i], position[i], sectors, &d[kDirectionOffset + 2 * i],
                 &d[kDirectionOffset + 2 * i + 1]);
  }
}


void ScaleDescriptor(const RawDescriptor& raw, Descriptor* out) {
  Descriptor& d = *out;
  for (int i = 0; i < kJointPairCount; ++i) {
    d[kDistanceOffset + i] = Clamp01(raw.distance[i]);
    d[kDirectionOffset + 2 * i] = Clamp01((raw.direction[i].x + 1) / 2);
    d[kDirectionOffset + 2 * i + 1] = Clamp01((raw.direction[i].y + 1) / 2);
  }
  for (int i = 0; i < kJointLineCount; ++i) d[kJointLineOffset + i] = Clamp01(raw.joint_line[i]);
  for (int i = 0; i < kLinePairCount; ++i)
    d[kAngleOffset + i] = Clamp01(raw.angle[i] * (1.0 / kPi));
}

DescriptorStatus ComputeDescriptor(const Posture2D& posture, const DescriptorQuantiser& quantiser,
                                   Descriptor* out) {
  // Raw storage rather than `RawDescriptor raw;`, whose member initialisers would clear 6 KB
  // per call that ComputeRawDescriptor overwrites anyway (a byte array implicitly creates the
  // aggregate, C++20 [intro.object]).
  alignas(RawDescriptor) std::byte storage[sizeof(RawDescriptor)];
  RawDescriptor* raw = std::launder(reinterpret_cast<RawDescriptor*>(storage));
  const DescriptorStatus status = ComputeRawDescriptor(posture, raw);
  if (status != DescriptorStatus::kOk) return status;
  DiscretiseDescriptor(*raw, quantiser, out);
  return DescriptorStatus::kOk;
}

DescriptorStatus ComputeDescriptor(const Posture2D& posture, const DescriptorParams& params,
                                   Descriptor* out) {
  DescriptorQuantiser quantiser;
  const DescriptorStatus status = PrepareQuantiser(params, &quantiser);
  if (status != DescriptorStatus::kOk) return status;
  return ComputeDescriptor(posture, quantiser, out);
}

bool PrepareSelectedPlan(std::span<const int> dims, SelectedDescriptorPlan* out) {
  using Plan = SelectedDescriptorPlan;
  if (dims.size() > static_cast<std::size_t>(kFeatureDimensionCount)) return false;
  for (int d : dims)
    if (d < 0 || d >= kFeatureDimensionCount) return false;
  auto family = [](int d) {
    return d < kDirectionOffset        ? Plan::kDistance
           : d < kJointLineOffset      ? Plan::kDirection
           : d < kAngleOffset          ? Plan::kJointLine
           : d < kJointCoordinateOffset ? Plan::kAngle
                                       : Plan::kJointCoordinate;
  };
  auto entry = [](std::size_t i, int a, int b) {
    return Plan::Entry{static_cast<std::uint16_t>(i), static_cast<std::uint8_t>(a),
                       static_cast<std::uint8_t>(b)};
  };
  Plan plan;
  int n = 0;
  std::array<int, kJointPairCount> direction_slot;
  direction_slot.fill(-1);
  std::array<bool, kLineCount> angle_line{};
  for (int f = 0; f < Plan::kFamilyCount; ++f) {
    for (std::size_t i = 0; i < dims.size(); ++i) {
      const int d = dims[i];
      if (family(d) != f) continue;
      switch (f) {
        case Plan::kDistance:
          plan.entries_[n++] = entry(i, d - kDistanceOffset, 0);
          break;
        case Plan::kDirection: {
          const int pair = (d - kDirectionOffset) / 2;
          if (direction_slot[pair] < 0) {
            direction_slot[pair] = plan.direction_pair_count_;
            plan.direction_pairs_[plan.direction_pair_count_++] = static_cast<std::uint8_t>(pair);
          }
          plan.entries_[n++] = entry(i, direction_slot[pair], (d - kDirectionOffset) % 2);
          break;
        }
        case Plan::kJointLine: {
          const JointLineEntry e = kJointLines[d - kJointLineOffset];
          plan.entries_[n++] = entry(i, e.line, e.joint);
          break;
        }
        case Plan::kAngle: {
          const LinePair lp = kLinePairs[d - kAngleOffset];
          plan.entries_[n++] = entry(i, lp.first, lp.second);
          angle_line[lp.first] = angle_line[lp.second] = true;
          break;
        }
        default:  // joint, axis
          plan.entries_[n++] = entry(i, 1 + (d - kJointCoordinateOffset) / 2,
                                     (d - kJointCoordinateOffset) % 2);
      }
    }
    plan.end_[f] = static_cast<std::uint16_t>(n);
  }
  for (int l = 0; l < kLineCount; ++l)
    if (angle_line[l]) plan.angle_lines_[plan.angle_line_count_++] = static_cast<std::uint8_t>(l);
  plan.count_ = n;
  *out = plan;
  return true;
}

DescriptorStatus ComputeSelected(const Posture2D& posture, const DescriptorQuantiser& q,
                                 const SelectedDescriptorPlan& plan, float* out) {
  using Plan = SelectedDescriptorPlan;
  // The same helpers as ComputeRawDescriptor and DiscretiseDescriptor, on the same doubles,
  // so each value is bitwise the full descriptor's.
  PostureBase b;
  if (!PreparePostureBase(posture, &b)) return DescriptorStatus::kNonFiniteInput;
  const Bins distance_bins(q.params_.distance_bins, q.inv_distance_bins_);
  const Plan::Entry* e = plan.entries_.data();
  for (int k = plan.end_[Plan::kAngle]; k < plan.end_[Plan::kJointCoordinate]; ++k)
    out[e[k].out] = JointCoordinateValue(b, e[k].a, e[k].b);
  int i = 0;
  for (; i < plan.end_[Plan::kDistance]; ++i)
    out[e[i].out] = distance_bins.UpperEdge(PairDistance(b, e[i].a));

  const Sectors sectors = {q.params_.direction_sectors, q.params_.direction_sectors / (2 * kPi),
                           q.centre_x_.data(), q.centre_y_.data()};
  // Structure of arrays over the wanted pairs, as DiscretiseDescriptor, so the loops vectorise.
  const int pairs = plan.direction_pair_count_;
  std::array<double, kJointPairCount> ux, uy, position;
  std::array<std::array<float, kJointPairCount>, 2> centre;  // x, y
  for (int k = 0; k < pairs; ++k) {
    const Point2 u = PairDirection(b, plan.direction_pairs_[k]);
    ux[k] = u.x;
    uy[k] = u.y;
  }
  for (int k = 0; k < pairs; ++k) position[k] = SectorPosition(ux[k], uy[k], sectors);
  for (int k = 0; k < pairs; ++k)
    SectorCentre(ux[k], uy[k], position[k], sectors, &centre[0][k], &centre[1][k]);
  for (; i < plan.end_[Plan::kDirection]; ++i) out[e[i].out] = centre[e[i].b][e[i].a];
  if (i == plan.end_[Plan::kAngle]) return DescriptorStatus::kOk;  // no line wanted

  LineBase lines;
  PrepareLines(b, &lines);
  for (; i < plan.end_[Plan::kJointLine]; ++i) {
    const int line = e[i].a, j = e[i].b;
    const double v = lines.degenerate[line]
                         ? JointPointDistance(b, line, j)
                         : JointLineDistance(b, lines, line, InvBase(b, lines, line), j);
    out[e[i].out] = distance_bins.UpperEdge(v);
  }
  // The lines' direction angles by FineAtan2 decide each bin unless the angle is within their
  // error of a bin edge; only there std::atan2 (of just those lines), as the full descriptor,
  // since then its last bit can decide. x = angle / pi n is off by at most
  // 2 kFineAtan2Error n / pi plus roundings far below 1e-12, so within `slack`.
  const int angle_lines = plan.angle_line_count_;
  std::array<double, kLineCount> ax, ay, fine, approx, exact;
  for (int k = 0; k < angle_lines; ++k) {
    ax[k] = lines.lx[plan.angle_lines_[k]];
    ay[k] = lines.ly[plan.angle_lines_[k]];
  }
  for (int k = 0; k < angle_lines; ++k) fine[k] = FineAtan2(ay[k], ax[k]);
  for (int k = 0; k < angle_lines; ++k) approx[plan.angle_lines_[k]] = fine[k];
  std::uint32_t have_exact = 0;  // bit l: exact[l] is std::atan2 of line l
  auto exact_angle = [&](int l) {
    if (!(have_exact >> l & 1u)) {
      exact[l] = std::atan2(lines.ly[l], lines.lx[l]);
      have_exact |= 1u << l;
    }
    return exact[l];
  };
  const Bins angle_bins(q.params_.angle_bins, q.inv_angle_bins_);
  const double slack = angle_bins.count() * (kFineAtan2Error * 2 / kPi + 1e-12);
  for (; i < plan.end_[Plan::kAngle]; ++i) {
    const int l1 = e[i].a, l2 = e[i].b;
    if (lines.degenerate[l1] || lines.degenerate[l2]) {
      out[e[i].out] = angle_bins.UpperEdge(kPi / 2 * kInvPi);
      continue;
    }
    const double x = AngleBetween(approx[l1], approx[l2]) * kInvPi * angle_bins.count();
    const int k = angle_bins.Index(x - slack);
    // NaN, which no finite line gives, would land both ends in the last bin.
    out[e[i].out] = k == angle_bins.Index(x + slack) && !std::isnan(x)
                        ? angle_bins.Edge(k)
                        : angle_bins.UpperEdge(AngleBetween(exact_angle(l1), exact_angle(l2)) *
                                               kInvPi);
  }
  return DescriptorStatus::kOk;
}

DescriptorStatus JointCoordinate(const Posture2D& posture, int dim, float* out) {
  PostureBase b;
  if (!IsJointCoordinateDim(dim)) return DescriptorStatus::kBadParams;
  if (!PreparePostureBase(posture, &b)) return DescriptorStatus::kNonFiniteInput;
  *out = JointCoordinateValue(b, 1 + (dim - kJointCoordinateOffset) / 2,
                              (dim - kJointCoordinateOffset) % 2);
  return DescriptorStatus::kOk;
}

std::string DimensionName(int dim) {
  auto joint = [](int j) { return std::string(kJointNames[j]); };
  auto line = [&](int l) { return joint(kLines[l].from) + "->" + joint(kLines[l].to); };
  if (dim < 0 || dim >= kFeatureDimensionCount) return "invalid(" + std::to_string(dim) + ")";
  if (IsJointCoordinateDim(dim)) {
    const int k = dim - kJointCoordinateOffset;
    return std::string(k % 2 ? "joint_y(" : "joint_x(") + joint(1 + k / 2) + ")";
  }
  if (dim < kDirectionOffset) {
    const JointPair q = kPairs[dim - kDistanceOffset];
    return "jj_dist(" + joint(q.from) + "," + joint(q.to) + ")";
  }
  if (dim < kJointLineOffset) {
    const int k = dim - kDirectionOffset;
    const JointPair q = kPairs[k / 2];
    return std::string(k % 2 ? "jj_dir_y(" : "jj_dir_x(") + joint(q.from) + "," + joint(q.to) + ")";
  }
  if (dim < kAngleOffset) {
    const JointLineEntry e = kJointLines[dim - kJointLineOffset];
    return "jl_dist(" + joint(e.joint) + ";" + line(e.line) + ")";
  }
  const LinePair lp = kLinePairs[dim - kAngleOffset];
  return "ll_angle(" + line(lp.first) + "," + line(lp.second) + ")";
}

}  // namespace sketchmo
