// SPDX-License-Identifier: MIT
#include "tools/eval/simulator.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/projection/projection.h"

namespace sketchmo::eval {
namespace {

constexpr double kPi = std::numbers::pi;

std::uint64_t SplitMix(std::uint64_t* x) {
  std::uint64_t z = (*x += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}
std::uint64_t Rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

Point2 Add(Point2 a, Point2 b) { return {a.x + b.x, a.y + b.y}; }
Point2 Sub(Point2 a, Point2 b) { return {a.x - b.x, a.y - b.y}; }
Point2 Scale(Point2 a, double s) { return {a.x * s, a.y * s}; }
double Len(Point2 a) { return std::hypot(a.x, a.y); }

double Length3(const Point3& a, const Point3& b) {
  return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) +
                   (a.z - b.z) * (a.z - b.z));
}

}  // namespace

double ChainHeight(const Pose3D& p) {
  const double spine =
      Length3(p[kHead], p[kNeck]) + Length3(p[kNeck], p[kSpine]) + Length3(p[kSpine], p[kPelvis]);
  const double legs = Length3(p[kPelvis], p[kLKnee]) + Length3(p[kLKnee], p[kLFoot]) +
                      Length3(p[kPelvis], p[kRKnee]) + Length3(p[kRKnee], p[kRFoot]);
  return spine + legs / 2;
}

namespace {

// Reflection of p across the line through o with unit direction u.
Point2 Reflect(Point2 p, Point2 o, Point2 u) {
  const Point2 d = Sub(p, o);
  const double along = d.x * u.x + d.y * u.y;
  return Sub(Scale(Add(o, Scale(u, along)), 2), p);
}

// Samples `v` as a pen would: corners rounded by quadratic arcs, then points every step_px.
std::vector<Point2> DrawPolyline(std::vector<Point2> v, const SimulatorParams& sp, Rng& rng) {
  // Overshoot: both ends run on past their joint along the end segment.
  const double total = [&] {
    double t = 0;
    for (std::size_t i = 1; i < v.size(); ++i) t += Len(Sub(v[i], v[i - 1]));
    return t;
  }();
  // Every draw is made whatever the strengths, so that turning one distortion off leaves the
  // others' random values unchanged (the ablation compares like with like).
  const double o0 = rng.Uniform(0, sp.overshoot), o1 = rng.Uniform(0, sp.overshoot);
  Rng tremor(rng.Next());
  const bool reverse = rng.Chance(sp.reverse_probability);
  if (total > 0) {
    const Point2 d0 = Sub(v[0], v[1]), d1 = Sub(v.back(), v[v.size() - 2]);
    if (Len(d0) > 0) v[0] = Add(v[0], Scale(d0, o0 * total / Len(d0)));
    if (Len(d1) > 0) v.back() = Add(v.back(), Scale(d1, o1 * total / Len(d1)));
  }
  // Dense path with rounded corners.
  const double c = std::clamp(sp.corner_rounding, 0.0, 0.5);
  std::vector<Point2> dense{v[0]};
  for (std::size_t i = 1; i + 1 < v.size(); ++i) {
    const Point2 a = Sub(v[i - 1], v[i]), b = Sub(v[i + 1], v[i]);
    const double r = c * std::min(Len(a), Len(b));
    if (r <= 0) {
      dense.push_back(v[i]);
      continue;
    }
    const Point2 p0 = Add(v[i], Scale(a, r / Len(a))), p2 = Add(v[i], Scale(b, r / Len(b)));
    constexpr int kArc = 12;
    for (int k = 0; k <= kArc; ++k) {
      const double t = static_cast<double>(k) / kArc;
      const double w0 = (1 - t) * (1 - t), w1 = 2 * t * (1 - t), w2 = t * t;
      dense.push_back({w0 * p0.x + w1 * v[i].x + w2 * p2.x, w0 * p0.y + w1 * v[i].y + w2 * p2.y});
    }
  }
  dense.push_back(v.back());
  // Uniform pen samples along the dense path, ends kept.
  std::vector<Point2> out{dense[0]};
  const double step = std::max(sp.step_px, 0.25);
  double carry = 0;  // arc length since the last sample
  for (std::size_t i = 1; i < dense.size(); ++i) {
    const Point2 d = Sub(dense[i], dense[i - 1]);
    const double seg = Len(d);
    double at = step - carry;
    for (; at < seg; at += step) out.push_back(Add(dense[i - 1], Scale(d, at / seg)));
    carry = seg - (at - step);
  }
  if (Len(Sub(out.back(), dense.back())) > 1e-9) out.push_back(dense.back());
  // Tremor: smooth noise, the same at neighbouring samples as a shaking hand is.
  if (sp.tremor_px > 0) {
    const double a = std::clamp(sp.tremor_smoothness, 0.0, 0.99);
    const double k = std::sqrt(1 - a * a) * sp.tremor_px;
    Point2 n{tremor.Normal() * sp.tremor_px, tremor.Normal() * sp.tremor_px};
    for (Point2& p : out) {
      p = Add(p, n);
      n = {a * n.x + k * tremor.Normal(), a * n.y + k * tremor.Normal()};
    }
  }
  if (reverse) std::reverse(out.begin(), out.end());
  return out;
}

}  // namespace

Rng::Rng(std::uint64_t seed) {
  for (std::uint64_t& s : s_) s = SplitMix(&seed);
}

std::uint64_t Rng::Next() {
  const std::uint64_t result = Rotl(s_[1] * 5, 7) * 9, t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = Rotl(s_[3], 45);
  return result;
}

double Rng::Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }
double Rng::Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
int Rng::Below(int n) { return static_cast<int>(Uniform() * n); }
double Rng::Normal() {
  const double u1 = 1.0 - Uniform(), u2 = Uniform();  // u1 in (0, 1]
  return std::sqrt(-2 * std::log(u1)) * std::cos(2 * kPi * u2);
}

SimulatorParams SimulatorParams::Exact() {
  SimulatorParams p;
  p.elevation_max_deg = p.bone_scale = p.rotation_deg = p.joint_jitter = p.lr_confusion = 0;
  p.corner_rounding = p.overshoot = p.attach_gap = p.tremor_px = p.reverse_probability = 0;
  p.shuffle_limbs = false;
  return p;
}

SimulatedSketch SimulateSketch(const Pose3D& pose, double azimuth, double elevation,
                               const SimulatorParams& sp, Rng& rng) {
  SimulatedSketch out;
  out.projected = ProjectPose(pose, azimuth, elevation);
  const double height = std::max(ChainHeight(pose), 1e-6);
  Posture2D q = out.projected;
  // Limb lengths: every bone its own factor; parents precede children in joint order.
  for (int j = 1; j < kJointCount; ++j) {
    const int parent = kParent[j];
    const double f = rng.Uniform(1 - sp.bone_scale, 1 + sp.bone_scale);
    q[j] = Add(q[parent], Scale(Sub(out.projected[j], out.projected[parent]), f));
  }
  // Left/right confusion: one pair of limbs drawn on the wrong side of the body.
  const bool confuse = rng.Chance(sp.lr_confusion), arms = rng.Chance(0.5);
  if (confuse) {
    const Point2 axis = Sub(q[kNeck], q[kPelvis]);
    const double l = Len(axis);
    const Point2 u = l > 0 ? Scale(axis, 1 / l) : Point2{0, 1};
    const Point2 o = arms ? q[kNeck] : q[kPelvis];
    for (int j : arms ? std::array<int, 4>{kLElbow, kLHand, kRElbow, kRHand}
                      : std::array<int, 4>{kLKnee, kLFoot, kRKnee, kRFoot})
      q[j] = Reflect(q[j], o, u);
    (arms ? out.mirrored_arms : out.mirrored_legs) = true;
  }
  // A small turn of the whole figure about the pelvis.
  {
    const double t = std::clamp(rng.Normal(), -3.0, 3.0) * sp.rotation_deg * kPi / 180;
    const double c = std::cos(t), s = std::sin(t);
    for (Point2& p : q) {
      const Point2 d = Sub(p, q[kPelvis]);
      p = {q[kPelvis].x + c * d.x - s * d.y, q[kPelvis].y + s * d.x + c * d.y};
    }
  }
  for (Point2& p : q) p = Add(p, Scale({rng.Normal(), rng.Normal()}, sp.joint_jitter * height));
  // Onto the canvas: a random drawn size, the figure's box centred.
  const double px = rng.Uniform(sp.height_px_min, std::max(sp.height_px_min, sp.height_px_max));
  const double s = px / height;
  double lo_x = q[0].x, hi_x = q[0].x, lo_y = q[0].y, hi_y = q[0].y;
  for (const Point2& p : q) {
    lo_x = std::min(lo_x, p.x), hi_x = std::max(hi_x, p.x);
    lo_y = std::min(lo_y, p.y), hi_y = std::max(hi_y, p.y);
  }
  std::array<Point2, kJointCount> screen;
  for (int j = 0; j < kJointCount; ++j) {
    screen[j] = {sp.canvas_width_px / 2 + s * (q[j].x - (lo_x + hi_x) / 2),
                 sp.canvas_height_px / 2 - s * (q[j].y - (lo_y + hi_y) / 2)};
    out.drawn[j] = {screen[j].x, -screen[j].y};
  }
  auto root = [&](int anchor) {  // where a limb's stroke starts: near, not on, its anchor
    const double r = rng.Uniform(0, sp.attach_gap) * px, a = rng.Uniform(0, 2 * kPi);
    return Add(screen[anchor], {r * std::cos(a), r * std::sin(a)});
  };
  out.strokes.push_back(
      DrawPolyline({screen[kPelvis], screen[kSpine], screen[kNeck], screen[kHead]}, sp, rng));
  std::array<std::array<int, 3>, 4> limbs = {{{kNeck, kLElbow, kLHand},
                                              {kNeck, kRElbow, kRHand},
                                              {kPelvis, kLKnee, kLFoot},
                                              {kPelvis, kRKnee, kRFoot}}};
  for (int i = 3; i > 0; --i) {
    const int k = rng.Below(i + 1);
    if (sp.shuffle_limbs) std::swap(limbs[i], limbs[k]);
  }
  for (const auto& l : limbs)
    out.strokes.push_back(DrawPolyline({root(l[0]), screen[l[1]], screen[l[2]]}, sp, rng));
  return out;
}

}  // namespace sketchmo::eval
