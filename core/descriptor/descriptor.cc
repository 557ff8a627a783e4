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
  float UpperEdge(double v) const {
    double x = v * n_;
    x = x < last_ ? x : last_;
    x = x > -1.0 ? x : -1.0;  // cheaper than 0 here, and keeps the cast defined
    // x >= 0: truncation is floor, and needs no SSE4.1.
    const int k = static_cast<int>(x);
    return static_cast<float>((k + 1) * inv_n_);
  }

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

// atan2 within 0.007 rad (an odd cubic on the reduced octant): enough to bracket a direction
// between two sector centres at most 2 pi / 64 = 0.098 rad apart.
double RoughAtan2(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  const bool swap = ay > ax;
  const double num = swap ? ax : ay;
  const double den = swap ? ay : (ax > 0.0 ? ax : 1.0);
  const double t = num / den;
  double phi = t * (0.9673981633974482 - 0.182 * t * t);
  phi = swap ? kPi / 2 - phi : phi;
  phi = x < 0.0 ? kPi - phi : phi;
  return std::copysign(phi, y);
}

float Clamp01(double v) { return static_cast<float>(std::clamp(v, 0.0, 1.0)); }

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
  bool finite = true;
  for (const Point2& q : p) finite = finite && std::isfinite(q.x) && std::isfinite(q.y);
  if (!finite) return DescriptorStatus::kNonFiniteInput;

  // Structure of arrays throughout, so that the loops vectorise with baseline SSE2.
  std::array<double, kJointCount> px, py;
  for (int j = 0; j < kJointCount; ++j) {
    px[j] = p[j].x;
    py[j] = p[j].y;
  }

  // Pair distances first: lines, H and the joint-line distances all reuse them.
  std::array<double, kJointPairCount> dx, dy, len;
  for (int a = 0, i = 0; a < kJointCount; ++a) {  // kPairs order, contiguous in b
    for (int b = a + 1; b < kJointCount; ++b, ++i) {
      dx[i] = px[b] - px[a];
      dy[i] = py[b] - py[a];
    }
  }
  for (int i = 0; i < kJointPairCount; ++i) len[i] = std::sqrt(dx[i] * dx[i] + dy[i] * dy[i]);
  const double longest = MaxOf(len);
  auto pair_len = [&](int a, int b) { return len[kPairIndex[a][b]]; };

  const Point2 mid_feet = {(p[kLFoot].x + p[kRFoot].x) / 2, (p[kLFoot].y + p[kRFoot].y) / 2};
  const double head_to_feet = Length(p[kHead], mid_feet);
  const double unfolded = pair_len(kHead, kNeck) + pair_len(kNeck, kSpine) +
                          pair_len(kSpine, kPelvis) +
                          (pair_len(kPelvis, kLKnee) + pair_len(kLKnee, kLFoot) +
                           pair_len(kPelvis, kRKnee) + pair_len(kRKnee, kRFoot)) /
                              2;
  double h = std::max(head_to_feet, 0.5 * unfolded);
  if (h <= kDegenerate * longest) h = longest;  // a "point" body with a limb flung out
  out->body_height = h;
  const double inv_h = h > 0.0 ? 1.0 / h : 0.0;
  const double zero = kDegenerate * h;

  for (int i = 0; i < kJointPairCount; ++i) {
    out->distance[i] = std::min(len[i] * inv_h, 1.0);
    const double inv_len = len[i] <= zero ? 0.0 : 1.0 / len[i];  // (0, 0) when coincident
    out->direction[i] = {dx[i] * inv_len, dy[i] * inv_len};
  }

  // Line directions as angles, so that a line-line angle is one subtraction.
  std::array<double, kLineCount> lx, ly, base, theta, inv_base;
  for (int l = 0; l < kLineCount; ++l) {
    lx[l] = px[kLines[l].to] - px[kLines[l].from];
    ly[l] = py[kLines[l].to] - py[kLines[l].from];
    base[l] = pair_len(kLines[l].from, kLines[l].to);
  }
  // std::atan2 itself: a faster approximation would move angles that sit exactly on a bin edge
  // (integer sketches make many) into the other bin.
  for (int l = 0; l < kLineCount; ++l) theta[l] = std::atan2(ly[l], lx[l]);
  std::array<bool, kLineCount> degenerate;  // zero-length
  bool any_degenerate = false;
  for (int l = 0; l < kLineCount; ++l) {
    degenerate[l] = base[l] <= zero;
    any_degenerate |= degenerate[l];
    theta[l] = degenerate[l] ? 0.0 : theta[l];
    inv_base[l] = degenerate[l] ? 0.0 : inv_h / base[l];
  }

  // Every joint against every line (the 52 joint-on-own-line values are dropped below).
  // Twice the triangle's area over its base: more accurate than Heron's formula for the thin
  // triangles that near-collinear limbs make.
  std::array<std::array<double, kJointCount>, kLineCount> jl;
  for (int l = 0; l < kLineCount; ++l) {
    const double ax = px[kLines[l].from], ay = py[kLines[l].from];
    for (int j = 0; j < kJointCount; ++j) {
      const double cross = lx[l] * (py[j] - ay) - ly[l] * (px[j] - ax);
      jl[l][j] = std::min(std::abs(cross) * inv_base[l], 1.0);
    }
  }
  for (int i = 0; i < kJointLineCount; ++i) {
    out->joint_line[i] = jl[kJointLines[i].line][kJointLines[i].joint];
  }

  // Row by row over the line pairs, so that the inner loop runs over contiguous memory.
  int row = 0;
#pragma GCC unroll 1  // unrolled, the inner loops stop vectorising and their mins turn to branches
  for (int a = 0; a < kLineCount; ++a) {
    double* angle = out->angle.data() + row;
    for (int b = a + 1; b < kLineCount; ++b) {
      const double d = std::abs(theta[a] - theta[b]);
      angle[b - a - 1] = std::clamp(std::min(d, 2 * kPi - d), 0.0, kPi);
    }
    row += kLineCount - 1 - a;
  }

  if (any_degenerate) {
    // Rare, so off the vectorised path: a zero-length line acts as its first point.
    for (int i = 0; i < kJointLineCount; ++i) {
      const JointPair line = kLines[kJointLines[i].line];
      if (degenerate[kJointLines[i].line])
        out->joint_line[i] = std::min(pair_len(line.from, kJointLines[i].joint) * inv_h, 1.0);
    }
    for (int i = 0; i < kLinePairCount; ++i) {
      if (degenerate[kLinePairs[i].first] || degenerate[kLinePairs[i].second])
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
  const double inv_pi = 1.0 / kPi;
  for (int i = 0; i < kLinePairCount; ++i) {
    d[kAngleOffset + i] = angle_bins.UpperEdge(raw.angle[i] * inv_pi);
  }

  // The nearest sector centre is the one with the largest dot product. A rough angle brackets
  // the direction between two adjacent centres; the same two dot products as a full search
  // then decide, so rounding and ties come out as they would over all n_s centres.
  const int n_s = q.params_.direction_sectors;
  const double sectors_per_radian = n_s / (2 * kPi);
  std::array<double, kJointPairCount> ux, uy, sector;  // sector: in about [n_s / 2, 3 n_s / 2]
  for (int i = 0; i < kJointPairCount; ++i) {
    ux[i] = raw.direction[i].x;
    uy[i] = raw.direction[i].y;
  }
  for (int i = 0; i < kJointPairCount; ++i) {
    const double s = RoughAtan2(uy[i], ux[i]) * sectors_per_radian + n_s;
    sector[i] = ((s >= 0.0) & (s < 2.0 * n_s)) ? s : 0.0;  // NaN
  }
  for (int i = 0; i < kJointPairCount; ++i) {
    const int k = static_cast<int>(sector[i]);
    const int lo = k - n_s * (k >= n_s);
    const int hi = (lo + 1) * (lo + 1 != n_s);
    const double xl = q.centre_x_[lo], yl = q.centre_y_[lo];
    const double xh = q.centre_x_[hi], yh = q.centre_y_[hi];
    const double dot_lo = ux[i] * xl + uy[i] * yl;
    const double dot_hi = ux[i] * xh + uy[i] * yh;
    const bool take_hi = (dot_hi > dot_lo) | ((dot_hi == dot_lo) & (hi < lo));
    const float cx = static_cast<float>(((take_hi ? xh : xl) + 1) / 2);
    const float cy = static_cast<float>(((take_hi ? yh : yl) + 1) / 2);
    const bool none = ux[i] == 0.0 && uy[i] == 0.0;
    d[kDirectionOffset + 2 * i] = none ? 0.5f : cx;
    d[kDirectionOffset + 2 * i + 1] = none ? 0.5f : cy;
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

std::string DimensionName(int dim) {
  auto joint = [](int j) { return std::string(kJointNames[j]); };
  auto line = [&](int l) { return joint(kLines[l].from) + "->" + joint(kLines[l].to); };
  if (dim < 0 || dim >= kDimensionCount) return "invalid(" + std::to_string(dim) + ")";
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
