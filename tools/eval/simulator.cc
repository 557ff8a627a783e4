// SPDX-License-Identifier: MIT
#include "tools/eval/simulator.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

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

// The kinds of stroke a habit sketch is made of, in drawing order.
enum class Part : std::uint8_t { kBody, kHead, kLArm, kRArm, kLLeg, kRLeg, kArms, kLegs };

// A closed path's pen samples: no overshoot and no corner rounding (the vertices are already
// dense), the same tremor and reversal as any stroke.
std::vector<Point2> DrawDense(const std::vector<Point2>& v, const SimulatorParams& sp, Rng& rng) {
  SimulatorParams plain = sp;
  plain.overshoot = 0;
  plain.corner_rounding = 0;
  return DrawPolyline(v, plain, rng);
}

template <typename Root>
void DrawWithHabits(const std::array<Point2, kJointCount>& screen, double px,
                    const SimulatorParams& sp, std::uint64_t habit_seed, Root& root, Rng& rng,
                    SimulatedSketch* out) {
  const DrawingHabits& h = sp.habits;
  Rng hr(habit_seed);
  // Each habit is taken only when its chance is above 0, so a habit off draws nothing.
  auto take = [&](double p) { return p > 0 && hr.Chance(p); };
  out->head = take(h.head_loop)  ? HeadStyle::kLoop
              : take(h.head_dot) ? HeadStyle::kDot
                                 : HeadStyle::kLine;
  const bool arms = take(h.arms_one_stroke), legs = take(h.legs_one_stroke);
  const bool body_later = take(h.body_not_first);

  // The limb strokes, shuffled as the paper style's are.
  std::vector<Part> order;
  if (arms) {
    order.push_back(Part::kArms);
  } else {
    order.insert(order.end(), {Part::kLArm, Part::kRArm});
  }
  if (legs) {
    order.push_back(Part::kLegs);
  } else {
    order.insert(order.end(), {Part::kLLeg, Part::kRLeg});
  }
  if (sp.shuffle_limbs)
    for (int i = static_cast<int>(order.size()) - 1; i > 0; --i)
      std::swap(order[static_cast<std::size_t>(i)],
                order[static_cast<std::size_t>(hr.Below(i + 1))]);
  // The body first, or after 1..all of the limbs; a head loop or dot just before the body.
  const int slot = body_later ? 1 + hr.Below(static_cast<int>(order.size())) : 0;
  order.insert(order.begin() + slot, Part::kBody);
  if (out->head != HeadStyle::kLine) order.insert(order.begin() + slot, Part::kHead);

  // The head's shape: centred on the Head joint; the body then ends at its edge, on the side
  // of the neck. The radius is capped below the head-neck distance so that the edge stays
  // above the neck.
  const Point2 head = screen[kHead];
  const Point2 to_neck = Sub(screen[kNeck], head);
  const double neck_dist = Len(to_neck);
  const Point2 down = neck_dist > 0 ? Scale(to_neck, 1 / neck_dist) : Point2{0, 1};
  const Point2 across{-down.y, down.x};
  double r = 0, along = 1, gap = 0, start = 0;
  if (out->head == HeadStyle::kLoop) {
    r = hr.Uniform(h.loop_radius_min, h.loop_radius_max) * px;
    along = 1 + hr.Uniform(0, h.loop_ovalness);
    gap = hr.Uniform(0, h.loop_gap_deg_max);
    start = hr.Uniform(0, 2 * kPi);
  } else if (out->head == HeadStyle::kDot) {
    r = hr.Uniform(h.dot_radius_min, h.dot_radius_max) * px;
    along = 1;
    start = hr.Uniform(0, 2 * kPi);
  }
  r = std::min(r, 0.8 * neck_dist / along);
  out->head_radius_px = r;
  out->loop_gap_deg = gap;
  const Point2 body_end = out->head == HeadStyle::kLine ? head : Add(head, Scale(down, r * along));
  auto on_head = [&](double angle, double radius) {
    return Add(head, Add(Scale(across, radius * std::cos(angle)),
                         Scale(down, radius * along * std::sin(angle))));
  };

  for (const Part part : order) {
    std::vector<Point2> v;
    switch (part) {
      case Part::kBody:
        out->body_stroke = static_cast<int>(out->strokes.size());
        v = {screen[kPelvis], screen[kSpine], screen[kNeck], body_end};
        break;
      case Part::kHead: {
        out->head_stroke = static_cast<int>(out->strokes.size());
        if (out->head == HeadStyle::kLoop) {
          // 360 - gap degrees, one vertex every 5 degrees and both ends.
          const double sweep = (360 - gap) * kPi / 180;
          const int n = std::max(2, static_cast<int>(std::ceil(sweep / (5 * kPi / 180))));
          for (int k = 0; k <= n; ++k) v.push_back(on_head(start + sweep * k / n, r));
        } else {
          // A filled dot: a spiral of 2.5 turns from the centre out to the radius.
          constexpr int kSteps = 60;
          for (int k = 0; k <= kSteps; ++k) {
            const double t = static_cast<double>(k) / kSteps;
            v.push_back(on_head(start + 2.5 * 2 * kPi * t, r * t));
          }
        }
        out->strokes.push_back(DrawDense(v, sp, rng));
        continue;
      }
      case Part::kLArm:
        v = {root(kNeck), screen[kLElbow], screen[kLHand]};
        break;
      case Part::kRArm:
        v = {root(kNeck), screen[kRElbow], screen[kRHand]};
        break;
      case Part::kLLeg:
        v = {root(kPelvis), screen[kLKnee], screen[kLFoot]};
        break;
      case Part::kRLeg:
        v = {root(kPelvis), screen[kRKnee], screen[kRFoot]};
        break;
      case Part::kArms: {
        out->arms_stroke = static_cast<int>(out->strokes.size());
        const Point2 neck = root(kNeck);
        v = {screen[kLHand], screen[kLElbow], neck, screen[kRElbow], screen[kRHand]};
        break;
      }
      case Part::kLegs: {
        out->legs_stroke = static_cast<int>(out->strokes.size());
        const Point2 pelvis = root(kPelvis);
        v = {screen[kLFoot], screen[kLKnee], pelvis, screen[kRKnee], screen[kRFoot]};
        break;
      }
    }
    out->strokes.push_back(DrawPolyline(std::move(v), sp, rng));
  }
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

const char* HabitName(HabitRow row) {
  switch (row) {
    case HabitRow::kPaper:
      return "paper";
    case HabitRow::kHeadLoop:
      return "head-loop";
    case HabitRow::kHeadDot:
      return "head-dot";
    case HabitRow::kBodyNotFirst:
      return "body-not-first";
    case HabitRow::kArmsOneStroke:
      return "arms-one-stroke";
    case HabitRow::kLegsOneStroke:
      return "legs-one-stroke";
    case HabitRow::kArmsAndLegsOneStroke:
      return "arms-and-legs-one-stroke";
    case HabitRow::kNatural:
      return "natural";
  }
  return "?";
}

bool HabitFromName(const std::string& name, HabitRow* row) {
  for (const HabitRow r : kHabitRows)
    if (name == HabitName(r)) {
      *row = r;
      return true;
    }
  return false;
}

DrawingHabits HabitsOf(HabitRow row) {
  DrawingHabits h;
  switch (row) {
    case HabitRow::kPaper:
      break;
    case HabitRow::kHeadLoop:
      h.head_loop = 1;
      break;
    case HabitRow::kHeadDot:
      h.head_dot = 1;
      break;
    case HabitRow::kBodyNotFirst:
      h.body_not_first = 1;
      break;
    case HabitRow::kArmsOneStroke:
      h.arms_one_stroke = 1;
      break;
    case HabitRow::kLegsOneStroke:
      h.legs_one_stroke = 1;
      break;
    case HabitRow::kArmsAndLegsOneStroke:
      h.arms_one_stroke = h.legs_one_stroke = 1;
      break;
    case HabitRow::kNatural:
      // Plausible shares, not measured ones (SIMULATOR.md): the kiosk's attract figure has a
      // round head, so most visitors draw one.
      h.head_loop = 0.55;
      h.head_dot = 0.2;  // of the rest: 9 % of all sketches
      h.body_not_first = 0.3;
      h.arms_one_stroke = 0.3;
      h.legs_one_stroke = 0.35;
      break;
  }
  return h;
}

SimulatorParams SimulatorParams::Exact() {
  SimulatorParams p;
  p.elevation_min_deg = 0;
  p.elevation_max_deg = p.bone_scale = p.rotation_deg = p.joint_jitter = p.lr_confusion = 0;
  p.corner_rounding = p.overshoot = p.attach_gap = p.tremor_px = p.reverse_probability = 0;
  p.shuffle_limbs = false;
  return p;
}

SimulatedSketch SimulateSketch(const Pose3D& pose, double azimuth, double elevation,
                               const SimulatorParams& sp, Rng& rng) {
  SimulatedSketch out;
  // The habits' own generator, seeded from a copy of `rng` so that the paper style's draws
  // (every one below) are the same with and without habits: the habit rows of the report then
  // differ from the paper row in the strokes only, not in proportions, view or size.
  std::uint64_t habit_seed = 0;
  if (sp.habits.Any()) {
    Rng copy = rng;
    habit_seed = copy.Next() ^ 0x68616269747321ull;
  }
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
  out.height_px = px;
  if (sp.habits.Any()) {
    DrawWithHabits(screen, px, sp, habit_seed, root, rng, &out);
    return out;
  }
  // The paper style (simulator version 1, unchanged: its figures must reproduce).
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
