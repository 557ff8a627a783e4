// SPDX-License-Identifier: MIT
#include "core/retrieval/partial.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "core/projection/projection.h"
#include "core/retrieval/best_sink.h"
#include "core/sketch/sketch.h"

namespace sketchmo {
namespace {

// The drawn joints of one labelling, centred on their mean, with their count and squared norm.
struct PartialSketch {
  std::array<float, 2 * kJointCount> s{};  // centred; 0 for joints not drawn
  std::uint16_t mask = 0;                  // joints drawn, in the labelling's joint order
  int n = 0;
  double norm_sq = 0;
};

}  // namespace

Status PartialMatcher::Init(const Bundle* bundle) {
  bundle_ = bundle;
  Result<std::vector<std::int32_t>> point_motion = MapPointsToMotions(*bundle);
  if (!point_motion.ok()) return Status::Fail(std::move(point_motion.error));
  point_motion_ = std::move(*point_motion.value);
  const std::size_t n = bundle->point_count();
  projected_.assign(n * 2 * kJointCount, 0.0f);
  for (std::size_t p = 0; p < n; ++p) {
    const std::size_t kp = p / kViewCount;
    const Posture2D q = ProjectPose(bundle->KeyposePose(static_cast<int>(kp)),
                                    ViewAzimuth(bundle->point_view[p]));
    for (int j = 0; j < kJointCount; ++j) {
      projected_[p * 2 * kJointCount + 2 * j] = static_cast<float>(q[j].x);
      projected_[p * 2 * kJointCount + 2 * j + 1] = static_cast<float>(q[j].y);
    }
  }
  return Status::Ok();
}

int PartialMatcher::Query(const Posture2D& sketch, std::uint16_t known_joints,
                          std::span<Candidate> out) const {
  if (out.size() > static_cast<std::size_t>(kMaxTopK)) out = out.first(kMaxTopK);
  if (!bundle_ || out.empty()) return 0;
  // The four labellings permute the sketch's joints (and which of them are drawn).
  std::array<PartialSketch, kLabellingCount> labelled{};
  for (int l = 0; l < kLabellingCount; ++l) {
    PartialSketch& ps = labelled[static_cast<std::size_t>(l)];
    double mx = 0, my = 0;
    for (int j = 0; j < kJointCount; ++j) {
      const int src = kLabellingJoint[static_cast<std::size_t>(l)][static_cast<std::size_t>(j)];
      if (!(known_joints >> src & 1u)) continue;
      if (!std::isfinite(sketch[src].x) || !std::isfinite(sketch[src].y)) return 0;
      ps.mask |= static_cast<std::uint16_t>(1u << j);
      ps.s[static_cast<std::size_t>(2 * j)] = static_cast<float>(sketch[src].x);
      ps.s[static_cast<std::size_t>(2 * j + 1)] = static_cast<float>(sketch[src].y);
      mx += sketch[src].x;
      my += sketch[src].y;
      ++ps.n;
    }
    if (ps.n < kMinPartialJoints) return 0;
    mx /= ps.n;
    my /= ps.n;
    for (int j = 0; j < kJointCount; ++j) {
      if (!(ps.mask >> j & 1u)) continue;
      ps.s[static_cast<std::size_t>(2 * j)] -= static_cast<float>(mx);
      ps.s[static_cast<std::size_t>(2 * j + 1)] -= static_cast<float>(my);
      ps.norm_sq += double{ps.s[static_cast<std::size_t>(2 * j)]} * ps.s[static_cast<std::size_t>(2 * j)] +
                    double{ps.s[static_cast<std::size_t>(2 * j + 1)]} * ps.s[static_cast<std::size_t>(2 * j + 1)];
    }
    if (!(ps.norm_sq > 0)) return 0;
  }

  // One entry per motion at its best point; the ranking distance is the measure itself.
  detail::BestSink<kMaxTopK> top(static_cast<int>(out.size()), detail::SinkKey::kMotion,
                                 point_motion_.data());
  const std::size_t n = point_count();
  for (std::size_t p = 0; p < n; ++p) {
    const float* q = &projected_[p * 2 * kJointCount];
    for (int l = 0; l < kLabellingCount; ++l) {
      const PartialSketch& ps = labelled[static_cast<std::size_t>(l)];
      // Similarity Procrustes of the pose's drawn joints onto the sketch's: with the sketch
      // centred, a = sum s.q and b = sum s x q need no centring of q; the residual is
      // |s|^2 - (a^2 + b^2) / |q - mean q|^2.
      float sx = 0, sy = 0, qq = 0, a = 0, b = 0;
      for (int j = 0; j < kJointCount; ++j) {
        if (!(ps.mask >> j & 1u)) continue;
        const float x = q[2 * j], y = q[2 * j + 1];
        const float u = ps.s[static_cast<std::size_t>(2 * j)],
                    v = ps.s[static_cast<std::size_t>(2 * j + 1)];
        sx += x;
        sy += y;
        qq += x * x + y * y;
        a += u * x + v * y;
        b += v * x - u * y;
      }
      const double q_norm = qq - (double{sx} * sx + double{sy} * sy) / ps.n;
      const double residual =
          q_norm > 1e-12 ? std::max(0.0, ps.norm_sq - (double{a} * a + double{b} * b) / q_norm)
                         : ps.norm_sq;
      // RMS over the drawn joints, relative to the sketch's own RMS spread: scale-free.
      const float fine = static_cast<float>(std::sqrt(residual / ps.norm_sq));
      if (!(fine < top.WorstDistSq())) continue;
      const std::uint32_t point = static_cast<std::uint32_t>(p);
      top.Offer({fine, point, point_motion_[p], l, 0, fine, ViewFit{}});
    }
  }
  for (int i = 0; i < top.count(); ++i) {
    const auto& e = top.entry(i);
    Candidate& c = out[static_cast<std::size_t>(i)];
    c = Candidate{};
    c.point = e.point;
    c.keypose = static_cast<int>(e.point / kViewCount);
    c.motion = e.motion;
    c.view = static_cast<int>(e.point % kViewCount) + 1;
    c.labelling = e.labelling;
    c.fine = e.d2;
    c.azimuth = static_cast<float>(ViewAzimuth(c.view));
  }
  return top.count();
}

}  // namespace sketchmo
