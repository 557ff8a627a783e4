// SPDX-License-Identifier: MIT
#include "core/descriptor/descriptor.h"

#include <algorithm>
#include <cmath>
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

// Bin of v in [0, 1] among n equal bins, half-open on the right, the last bin closed; returns
// the bin's upper edge (k + 1) / n.
float UpperEdge(double v, int n, double inv_n) {
  // v >= 0, so truncation is floor (and avoids a libm call without SSE4.1).
  int k = static_cast<int>(v * n);
  k = std::min(k, n - 1);
  return static_cast<float>((k + 1) * inv_n);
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
  for (const Point2& q : p) {
    if (!std::isfinite(q.x) || !std::isfinite(q.y)) return DescriptorStatus::kNonFiniteInput;
  }

  // Pair distances first: lines, H and the joint-line distances all reuse them.
  std::array<double, kJointPairCount> len;
  double longest = 0.0;
  for (int i = 0; i < kJointPairCount; ++i) {
    len[i] = Length(p[kPairs[i].from], p[kPairs[i].to]);
    longest = std::max(longest, len[i]);
  }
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
    const Point2 a = p[kPairs[i].from], b = p[kPairs[i].to];
    const double inv_len = len[i] <= zero ? 0.0 : 1.0 / len[i];  // (0, 0) when coincident
    out->direction[i] = {(b.x - a.x) * inv_len, (b.y - a.y) * inv_len};
  }

  // Line directions as angles, so that a line-line angle is one subtraction.
  std::array<double, kLineCount> theta;
  std::array<double, kLineCount> inv_base;  // 0 for a zero-length line
  std::array<bool, kLineCount> degenerate;
  for (int l = 0; l < kLineCount; ++l) {
    const Point2 a = p[kLines[l].from], b = p[kLines[l].to];
    const double base = pair_len(kLines[l].from, kLines[l].to);
    degenerate[l] = base <= zero;
    theta[l] = degenerate[l] ? 0.0 : std::atan2(b.y - a.y, b.x - a.x);
    inv_base[l] = degenerate[l] ? 0.0 : inv_h / base;
  }

  for (int i = 0; i < kJointLineCount; ++i) {
    const int l = kJointLines[i].line;
    const JointPair line = kLines[l];
    const Point2 a = p[line.from], b = p[line.to], q = p[kJointLines[i].joint];
    double d;
    if (degenerate[l]) {
      d = pair_len(line.from, kJointLines[i].joint) * inv_h;
    } else {
      // Twice the triangle's area over its base (more accurate than Heron's formula for the
      // thin triangles that near-collinear limbs make).
      d = std::abs((b.x - a.x) * (q.y - a.y) - (b.y - a.y) * (q.x - a.x)) * inv_base[l];
    }
    out->joint_line[i] = std::min(d, 1.0);
  }

  // Branch-free on the common path: random postures make `a > pi` a coin flip.
  bool any_degenerate = false;
  for (int l = 0; l < kLineCount; ++l) any_degenerate |= degenerate[l];
  for (int i = 0; i < kLinePairCount; ++i) {
    const double a = std::abs(theta[kLinePairs[i].first] - theta[kLinePairs[i].second]);
    out->angle[i] = std::clamp(std::min(a, 2 * kPi - a), 0.0, kPi);
  }
  if (any_degenerate) {
    for (int i = 0; i < kLinePairCount; ++i) {
      if (degenerate[kLinePairs[i].first] || degenerate[kLinePairs[i].second])
        out->angle[i] = kPi / 2;
    }
  }
  return DescriptorStatus::kOk;
}

void DiscretiseDescriptor(const RawDescriptor& raw, const DescriptorQuantiser& q,
                          Descriptor* out) {
  Descriptor& d = *out;
  const int n_d = q.params_.distance_bins, n_a = q.params_.angle_bins;
  const int n_s = q.params_.direction_sectors;
  for (int i = 0; i < kJointPairCount; ++i) {
    d[kDistanceOffset + i] = UpperEdge(raw.distance[i], n_d, q.inv_distance_bins_);
    const Point2 u = raw.direction[i];
    float cx = 0.5f, cy = 0.5f;
    if (u.x != 0.0 || u.y != 0.0) {
      // The nearest sector centre has the largest dot product; at most 64 of them, and no
      // atan2/cos/sin per direction.
      int best = 0;
      double best_dot = -2.0;
      for (int s = 0; s < n_s; ++s) {
        const double dot = u.x * q.centre_x_[s] + u.y * q.centre_y_[s];
        if (dot > best_dot) {
          best_dot = dot;
          best = s;
        }
      }
      cx = static_cast<float>((q.centre_x_[best] + 1) / 2);
      cy = static_cast<float>((q.centre_y_[best] + 1) / 2);
    }
    d[kDirectionOffset + 2 * i] = cx;
    d[kDirectionOffset + 2 * i + 1] = cy;
  }
  for (int i = 0; i < kJointLineCount; ++i) {
    d[kJointLineOffset + i] = UpperEdge(raw.joint_line[i], n_d, q.inv_distance_bins_);
  }
  const double inv_pi = 1.0 / kPi;
  for (int i = 0; i < kLinePairCount; ++i) {
    d[kAngleOffset + i] = UpperEdge(raw.angle[i] * inv_pi, n_a, q.inv_angle_bins_);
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
  for (int i = 0; i < kLinePairCount; ++i) d[kAngleOffset + i] = Clamp01(raw.angle[i] * (1.0 / kPi));
}

DescriptorStatus ComputeDescriptor(const Posture2D& posture, const DescriptorQuantiser& quantiser,
                                   Descriptor* out) {
  RawDescriptor raw;
  const DescriptorStatus status = ComputeRawDescriptor(posture, &raw);
  if (status != DescriptorStatus::kOk) return status;
  DiscretiseDescriptor(raw, quantiser, out);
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
    return std::string(k % 2 ? "jj_dir_y(" : "jj_dir_x(") + joint(q.from) + "," + joint(q.to) +
           ")";
  }
  if (dim < kAngleOffset) {
    const JointLineEntry e = kJointLines[dim - kJointLineOffset];
    return "jl_dist(" + joint(e.joint) + ";" + line(e.line) + ")";
  }
  const LinePair lp = kLinePairs[dim - kAngleOffset];
  return "ll_angle(" + line(lp.first) + "," + line(lp.second) + ")";
}

}  // namespace sketchmo
