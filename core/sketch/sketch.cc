// SPDX-License-Identifier: MIT
#include "core/sketch/sketch.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace sketchmo {
namespace {

using Buffer = std::array<Point2, kMaxResampledPoints>;

Point2 Sub(Point2 a, Point2 b) { return {a.x - b.x, a.y - b.y}; }
Point2 Lerp(Point2 a, Point2 b, double t) { return {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)}; }
double Dist(Point2 a, Point2 b) { return std::hypot(a.x - b.x, a.y - b.y); }
// Squared distance, for finding the nearest point: std::hypot is exact but slow, and the
// searches over every point of every stroke for every reading dominate the running time.
double Dist2(Point2 a, Point2 b) {
  const double dx = a.x - b.x, dy = a.y - b.y;
  return dx * dx + dy * dy;
}

// Distance of p from the segment [a, b]; from the point a when the segment has no length.
double DistToSegment(Point2 p, Point2 a, Point2 b) {
  const Point2 ab = Sub(b, a), ap = Sub(p, a);
  const double len2 = ab.x * ab.x + ab.y * ab.y;
  if (len2 <= 0.0) return std::hypot(ap.x, ap.y);
  const double t = std::clamp((ap.x * ab.x + ap.y * ab.y) / len2, 0.0, 1.0);
  return Dist(p, Lerp(a, b, t));
}

bool PointIsUsable(Point2 p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::abs(p.x) <= kMaxCoordinatePx &&
         std::abs(p.y) <= kMaxCoordinatePx;
}

double PolylineLength(const Point2* p, int n) {
  double length = 0.0;
  for (int i = 1; i < n; ++i) length += Dist(p[i - 1], p[i]);
  return length;
}

// `n` points at uniform arc-length spacing along the stroke, ends kept exactly. A stroke
// without length (one point, or all points equal) becomes n copies of its first point.
void Resample(const StrokeView& stroke, int n, Point2* out) {
  const Point2* in = stroke.points;
  const double total = PolylineLength(in, stroke.count);
  if (!(total > 0.0)) {
    std::fill(out, out + n, in[0]);
    return;
  }
  const double step = total / (n - 1);
  out[0] = in[0];
  int k = 1;
  double walked = 0.0;  // arc length at the start of segment [i-1, i]
  for (int i = 1; i < stroke.count && k < n - 1; ++i) {
    const double seg = Dist(in[i - 1], in[i]);
    if (seg <= 0.0) continue;
    while (k < n - 1 && k * step <= walked + seg) {
      out[k] = Lerp(in[i - 1], in[i], (k * step - walked) / seg);
      ++k;
    }
    walked += seg;
  }
  for (; k < n - 1; ++k) out[k] = in[stroke.count - 1];  // rounding left the last few out
  out[n - 1] = in[stroke.count - 1];
}

// [1 2 1]/4 passes in place; the ends stay where the pen put them.
void Smooth(Point2* p, int n, int passes) {
  for (int pass = 0; pass < passes; ++pass) {
    Point2 prev = p[0];
    for (int i = 1; i < n - 1; ++i) {
      const Point2 cur = p[i];
      p[i] = {(prev.x + 2.0 * cur.x + p[i + 1].x) * 0.25,
              (prev.y + 2.0 * cur.y + p[i + 1].y) * 0.25};
      prev = cur;
    }
  }
}

// The point at arc length s from p[0], s clamped to the polyline.
Point2 PointAtArc(const Point2* p, int n, double s) {
  if (s <= 0.0) return p[0];
  double walked = 0.0;
  for (int i = 1; i < n; ++i) {
    const double seg = Dist(p[i - 1], p[i]);
    if (seg > 0.0 && walked + seg >= s) return Lerp(p[i - 1], p[i], (s - walked) / seg);
    walked += seg;
  }
  return p[n - 1];
}

// Resample + smooth into `buf`; returns the smoothed arc length (0 for an empty stroke).
double Prepare(const StrokeView& stroke, const SketchParams& params, Point2* buf) {
  if (stroke.points == nullptr || stroke.count <= 0) return 0.0;
  const int n = params.resample_points;
  Resample(stroke, n, buf);
  Smooth(buf, n, params.smoothing_passes);
  return PolylineLength(buf, n);
}

struct LimbShape {
  Point2 first, last, bend;  // screen pixels
  double length = 0.0;
  bool straight = false;
};

// The bend is searched among points [lo, hi) (interior points only).
LimbShape ShapeOf(const Point2* p, int n, double length, double straight_fraction, int lo, int hi) {
  LimbShape s{p[0], p[n - 1], p[0], length, false};
  double farthest = -1.0;
  for (int i = std::max(lo, 1); i < std::min(hi, n - 1); ++i) {
    const double d = DistToSegment(p[i], s.first, s.last);
    if (d > farthest) {
      farthest = d;
      s.bend = p[i];
    }
  }
  if (farthest < straight_fraction * length) {
    s.straight = true;
    s.bend = PointAtArc(p, n, 0.5 * length);
  }
  return s;
}

LimbShape ShapeOf(const Point2* p, int n, double length, double straight_fraction) {
  return ShapeOf(p, n, length, straight_fraction, 1, n - 1);
}

// Half of a stroke holding two limbs, split at `root_at_start` or at its end: the last sixth
// towards the split is not searched for the bend, because the turn into the other limb leaves
// a short hook there, farther from the chord than the real elbow of a nearly straight limb.
LimbShape HalfShape(const Point2* p, int n, double length, double straight_fraction,
                    bool root_at_start) {
  const int skip = n / 6;
  return root_at_start ? ShapeOf(p, n, length, straight_fraction, 1 + skip, n - 1)
                       : ShapeOf(p, n, length, straight_fraction, 1, n - 1 - skip);
}

// Side of v relative to the body axis `up` (both y up): positive to the right of the axis,
// which is screen-right when the head is up.
double Side(Point2 up, Point2 v) { return up.y * v.x - up.x * v.y; }

Point2 YUp(Point2 screen) { return {screen.x, -screen.y}; }

// ---- strokes sorted by shape ----------------------------------------------------------------

enum class Kind : std::uint8_t { kEmpty, kDot, kHeadShape, kLine };

struct StrokeShape {
  Kind kind = Kind::kEmpty;
  HeadShape head_shape = HeadShape::kBodyEnd;
  double length = 0.0;
  Point2 centre{};        // bounding-box centre, screen pixels
  double radius = 0.0;    // half the mean side of the bounding box
  double diagonal = 0.0;  // of the bounding box
  LimbShape whole{};      // the stroke read as one limb (lines, loops and scribbles)
};

struct Box {
  double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;
  bool empty = true;
  void Add(Point2 p) {
    if (empty) {
      x0 = x1 = p.x, y0 = y1 = p.y, empty = false;
      return;
    }
    x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  }
  double Diagonal() const { return empty ? 0.0 : std::hypot(x1 - x0, y1 - y0); }
};

// Every stroke resampled, smoothed and sorted by shape: about 45 KB, on the caller's stack.
struct Drawing {
  int count = 0;
  int n = 0;            // points per stroke
  double extent = 0.0;  // bounding-box diagonal of the whole drawing
  std::array<Buffer, kMaxSketchStrokes> points;
  std::array<std::array<double, kMaxResampledPoints>, kMaxSketchStrokes> arc;  // from point 0
  std::array<StrokeShape, kMaxSketchStrokes> shape;
};

// How much of the ellipse inscribed in its bounding box the stroke, closed by its chord,
// covers: about 1 for a circle or an oval however shaky the hand (unlike the perimeter, the
// area does not grow with tremor), 0.64 for a triangle, near 0 for a stroke that doubles back.
double EllipseFill(const Point2* p, int n, const Box& box) {
  double twice_area = 0.0;
  for (int i = 0; i < n; ++i) {
    const Point2 a = p[i], b = p[(i + 1) % n];
    twice_area += a.x * b.y - b.x * a.y;
  }
  const double ellipse = std::numbers::pi * 0.25 * (box.x1 - box.x0) * (box.y1 - box.y0);
  return ellipse > 0.0 ? 0.5 * std::abs(twice_area) / ellipse : 0.0;
}

void Classify(const Point2* p, int n, double extent, const SketchParams& params, StrokeShape* s) {
  Box box;
  for (int i = 0; i < n; ++i) box.Add(p[i]);
  s->diagonal = box.Diagonal();
  s->centre = {(box.x0 + box.x1) * 0.5, (box.y0 + box.y1) * 0.5};
  s->radius = ((box.x1 - box.x0) + (box.y1 - box.y0)) * 0.25;
  if (s->diagonal <= params.dot_fraction * extent) {
    s->kind = Kind::kDot;
    s->head_shape = HeadShape::kDot;
    return;
  }
  // Loops and scribbles may still be limbs (two arms drawn as one stroke with the hands
  // together are a closed loop too): TryBody() decides by their size against the body.
  s->whole = ShapeOf(p, n, s->length, params.straight_fraction);
  const bool closed = Dist(p[0], p[n - 1]) <= params.loop_gap_fraction * s->length;
  if (s->length >= params.scribble_density * s->diagonal) {
    s->kind = Kind::kHeadShape;
    s->head_shape = HeadShape::kScribble;
  } else if (closed && EllipseFill(p, n, box) >= params.loop_fill) {
    s->kind = Kind::kHeadShape;
    s->head_shape = HeadShape::kLoop;
  } else {
    s->kind = Kind::kLine;
  }
}

// Resamples and sorts the strokes; the caller has checked their count and points.
void PrepareDrawing(std::span<const StrokeView> strokes, const SketchParams& params, Drawing* d) {
  d->count = static_cast<int>(strokes.size());
  d->n = params.resample_points;
  Box all;
  for (int s = 0; s < d->count; ++s) {
    StrokeShape& shape = d->shape[s];
    shape = StrokeShape{};
    if (strokes[s].points == nullptr || strokes[s].count <= 0) continue;  // stays kEmpty
    shape.length = Prepare(strokes[s], params, d->points[s].data());
    shape.kind = Kind::kDot;
    d->arc[s][0] = 0.0;
    for (int i = 1; i < d->n; ++i)
      d->arc[s][i] = d->arc[s][i - 1] + Dist(d->points[s][i - 1], d->points[s][i]);
    for (int i = 0; i < d->n; ++i) all.Add(d->points[s][i]);
  }
  d->extent = all.Diagonal();
  for (int s = 0; s < d->count; ++s)
    if (d->shape[s].kind != Kind::kEmpty)
      Classify(d->points[s].data(), d->n, d->extent, params, &d->shape[s]);
}

// ---- the body and its head --------------------------------------------------------------------

// One reading of a body line: where its joints are, screen pixels.
struct Frame {
  Point2 pelvis{}, spine{}, neck{}, head{};
  Point2 head_end{};    // the body line's end at the head
  double length = 0.0;  // from the pelvis to the head, along the body (and on to a head shape)
  bool head_first = false;
  int head_stroke = -1;
  HeadShape head_shape = HeadShape::kBodyEnd;
  double head_gap = 0.0;  // from the body line to the edge of the head shape
};

// The paper's reading: Pelvis and Head are the line's ends (labelling version 1, unchanged).
Frame BodyFrame(const Point2* p, int n, double length, bool head_first) {
  Frame f;
  f.head_first = head_first;
  f.length = length;
  f.pelvis = head_first ? p[n - 1] : p[0];
  f.head = f.head_end = head_first ? p[0] : p[n - 1];
  const auto from_pelvis = [&](double t) {
    return PointAtArc(p, n, (head_first ? 1.0 - t : t) * length);
  };
  f.spine = from_pelvis(kSpineFraction);
  f.neck = from_pelvis(kNeckFraction);
  return f;
}

// Where the body line meets a head shape centred at `centre`: its head end, or, when the line
// runs on into the shape, its point there nearest the centre. `gap` is the distance from that
// point to the shape's edge (0 inside). A dot lying on the body line is not entered: the walk
// inwards only goes on inside the shape.
int HeadEntry(const Point2* p, int n, bool head_first, Point2 centre, double radius, double* gap) {
  const int step = head_first ? 1 : -1, stop = n / 2;
  int k = head_first ? 0 : n - 1;
  while (k != stop) {
    const double next2 = Dist2(p[k + step], centre);
    if (!(next2 < Dist2(p[k], centre) && next2 < radius * radius)) break;
    k += step;
  }
  *gap = std::max(0.0, Dist(p[k], centre) - radius);
  return k;
}

// Moves the Head to a head shape's centre: the body runs from the pelvis to its point nearest
// that centre, then straight on to it, and Spine and Neck keep their fractions of that length.
void AttachHead(const Point2* p, int n, const StrokeShape& head, int head_stroke, Frame* f) {
  std::array<Point2, kMaxResampledPoints + 1> chain;
  const int k = HeadEntry(p, n, f->head_first, head.centre, head.radius, &f->head_gap);
  int m = 0;
  if (f->head_first) {
    for (int i = n - 1; i >= k; --i) chain[m++] = p[i];
  } else {
    for (int i = 0; i <= k; ++i) chain[m++] = p[i];
  }
  chain[m++] = head.centre;
  f->length = PolylineLength(chain.data(), m);
  f->spine = PointAtArc(chain.data(), m, kSpineFraction * f->length);
  f->neck = PointAtArc(chain.data(), m, kNeckFraction * f->length);
  f->head = head.centre;
  f->head_stroke = head_stroke;
  f->head_shape = head.head_shape;
}

// ---- limbs ------------------------------------------------------------------------------------

// What a limb line may be: one arm, one leg, both arms, both legs.
enum Role : std::uint8_t { kArmRole = 0, kLegRole, kArmsRole, kLegsRole };
constexpr int kRoleCount = 4;
constexpr std::array<int, kRoleCount> kArmsOf = {1, 0, 2, 0};
constexpr std::array<int, kRoleCount> kLegsOf = {0, 1, 0, 2};
bool IsPair(Role r) { return r >= kArmsRole; }

// How well one line fits each role against the anchors of a reading. A single limb's cost is
// the distance of its nearer end (its root) from the anchor; a pair's, the distance of its
// interior point nearest the anchor, where it is split, when both halves are long enough.
struct RoleFit {
  std::array<double, kRoleCount> cost{};
  std::array<bool, kRoleCount> possible{};
  bool arm_root_first = false, leg_root_first = false;
  std::array<int, 2> split{};  // for kArmsRole, kLegsRole
};

// The cosine of the turn of a path a -> b -> c at b: 1 straight on, -1 straight back.
double TurnCosine(Point2 a, Point2 b, Point2 c) {
  const Point2 u = Sub(b, a), v = Sub(c, b);
  const double norms = std::hypot(u.x, u.y) * std::hypot(v.x, v.y);
  return norms > 0.0 ? (u.x * v.x + u.y * v.y) / norms : 1.0;
}

// A turn sharper than about 30 degrees (cosine below this) near a pair's anchor is its apex.
constexpr double kApexTurnCosine = 0.8776;

// `arc[i]`: arc length from p[0] to p[i]. A stroke holds two limbs only when it passes within
// far_px of their anchor (a single limb beyond far_px is refused later, and says which), and
// each half is at least pair_min_limb long.
RoleFit FitRoles(const Point2* p, const double* arc, int n, const LimbShape& whole, Point2 neck,
                 Point2 pelvis, double pair_min_limb, double far_px) {
  RoleFit fit;
  const double a0 = Dist(whole.first, neck), a1 = Dist(whole.last, neck);
  const double p0 = Dist(whole.first, pelvis), p1 = Dist(whole.last, pelvis);
  fit.cost[kArmRole] = std::min(a0, a1);
  fit.cost[kLegRole] = std::min(p0, p1);
  fit.arm_root_first = a0 <= a1;
  fit.leg_root_first = p0 <= p1;
  fit.possible[kArmRole] = fit.possible[kLegRole] = true;
  const std::array<Point2, 2> anchors = {neck, pelvis};
  for (int a = 0; a < 2; ++a) {
    int k = 1;
    double nearest2 = Dist2(p[1], anchors[a]);
    for (int i = 2; i < n - 1; ++i) {
      const double d2 = Dist2(p[i], anchors[a]);
      if (d2 < nearest2) nearest2 = d2, k = i;
    }
    const Role role = a == 0 ? kArmsRole : kLegsRole;
    fit.cost[role] = Dist(p[k], anchors[a]);
    // Split at the stroke's apex near that point, when it has one: the pen turns there, a few
    // pixels from the anchor, and a split past the turn leaves a hook that reads as an elbow.
    if (fit.cost[role] <= far_px) {
      const int window = std::max(1, n / 10), reach = std::max(1, n / 32);
      double sharpest = kApexTurnCosine;
      const int nearest = k;
      for (int i = std::max(reach, nearest - window);
           i <= std::min(n - 1 - reach, nearest + window); ++i) {
        const double turn = TurnCosine(p[i - reach], p[i], p[i + reach]);
        if (turn < sharpest) sharpest = turn, k = i;
      }
    }
    fit.split[a] = k;
    fit.possible[role] =
        fit.cost[role] <= far_px && arc[k] >= pair_min_limb && arc[n - 1] - arc[k] >= pair_min_limb;
  }
  return fit;
}

// A role for each limb line, and what that adds up to.
struct Split {
  bool found = false;
  double cost = 0.0;
  std::array<Role, kLimbCount> role{};
  int arms = 0, legs = 0, pairs = 0;
};

// The cheapest and the runner-up role assignment of `m` lines with exactly two arms and two
// legs (`complete`), or at most two of each. Assignments are visited with line 0 as the slowest
// digit and roles in Role order: for four single limbs that is the 6 arm pairs in the order of
// labelling version 1 (0+1, 0+2, 0+3, 1+2, 1+3, 2+3), so exact ties fall as they did.
void BestSplits(const std::array<RoleFit, kLimbCount>& fits, int m, bool complete, Split* best,
                Split* second) {
  *best = Split{}, *second = Split{};
  int combinations = 1;
  for (int i = 0; i < m; ++i) combinations *= kRoleCount;
  for (int code = 0; code < combinations; ++code) {
    Split s;
    s.found = true;
    for (int i = m - 1, rest = code; i >= 0; --i, rest /= kRoleCount) {
      const Role r = static_cast<Role>(rest % kRoleCount);
      if (!fits[i].possible[r]) s.found = false;
      s.role[i] = r;
      s.arms += kArmsOf[r], s.legs += kLegsOf[r], s.pairs += IsPair(r) ? 1 : 0;
      s.cost += fits[i].cost[r];
    }
    if (!s.found || s.arms > 2 || s.legs > 2) continue;
    if (complete && (s.arms != 2 || s.legs != 2)) continue;
    if (!complete) {
      // A partial drawing: the most limbs placed, then the cheapest.
      const int units = s.arms + s.legs, best_units = best->arms + best->legs;
      if (!best->found || units > best_units || (units == best_units && s.cost < best->cost))
        *best = s;
      continue;
    }
    if (!best->found || s.cost < best->cost) {
      *second = *best;
      *best = s;
    } else if (!second->found || s.cost < second->cost) {
      *second = s;
    }
  }
}

// One reading of one body line with roles for the other lines.
struct Reading {
  SketchStatus status = SketchStatus::kOk;
  int bad = -1;
  Frame frame;
  double cost = 0.0;  // limb roots plus the head gap, pixels
  Split split;
  std::array<RoleFit, kLimbCount> fits{};
};

// The roles of the limb lines `limbs[0..m)` for one frame. Invalid (kLimbsAmbiguous) when a
// line must take a role on its farther anchor beyond far_px (3 arms or 3 legs), or when a
// runner-up within ambiguity_px relabels a line that fits both of its roles equally; missing
// limbs are kArmMissing / kLegMissing when `complete` (a partial drawing just counts them).
Reading Evaluate(const std::array<int, kLimbCount>& limbs, int m, const Frame& f,
                 const std::array<RoleFit, kLimbCount>& fits, double ambiguity_px, double far_px,
                 bool complete) {
  Reading r;
  r.frame = f;
  r.fits = fits;
  Split best, second;
  BestSplits(r.fits, m, complete, &best, &second);
  if (!best.found && complete) {
    Split partial, unused;
    BestSplits(r.fits, m, false, &partial, &unused);
    r.status = partial.arms < 2 ? SketchStatus::kArmMissing : SketchStatus::kLegMissing;
    r.cost = partial.cost + f.head_gap;
    return r;
  }
  r.split = best;
  r.cost = best.cost + f.head_gap;
  for (int i = 0; i < m; ++i) {
    const RoleFit& fit = r.fits[i];
    const Role role = best.role[i];
    // Its nearer anchor, among the roles of its kind (single or pair) that it can take.
    double nearer = std::min(fit.cost[kArmRole], fit.cost[kLegRole]);
    if (IsPair(role)) {
      nearer = fit.cost[role];
      for (const Role other : {kArmsRole, kLegsRole})
        if (fit.possible[other]) nearer = std::min(nearer, fit.cost[other]);
    }
    if (fit.cost[role] > nearer && fit.cost[role] > far_px)
      r.status = SketchStatus::kLimbsAmbiguous;
  }
  // A close runner-up matters only when a line it relabels cannot tell its two roles apart.
  if (complete && second.found && second.cost - best.cost < ambiguity_px) {
    for (int i = 0; i < m && r.bad < 0; ++i) {
      const Role a = best.role[i], b = second.role[i];
      if (a != b && std::abs(r.fits[i].cost[a] - r.fits[i].cost[b]) < ambiguity_px) {
        r.status = SketchStatus::kLimbsAmbiguous;
        r.bad = limbs[i];
      }
    }
  }
  return r;
}

// ---- whole hypotheses: one line as the body ------------------------------------------------

struct Hypothesis {
  SketchStatus status = SketchStatus::kOk;
  int bad = -1;
  int body = -1;
  int head = -1;       // the loop or scribble taken as the head, or -1
  int attached = 0;    // lines and head shapes within reach of this body: how plausible it is
  double score = 0.0;  // cost over the body length, with the pair penalty (kOk only)
  // For a body refused as ambiguous (kLimbsAmbiguous, kHeadAmbiguous): the score it would have
  // had. Another body that only fits worse must not win over it.
  double ambiguous_score = std::numeric_limits<double>::infinity();
  Reading reading;
  std::array<int, kLimbCount> limbs{-1, -1, -1, -1};
  int limb_count = 0;
};

// A loop or scribble small enough to be the head of this body line. The body is measured on to
// the head's centre, as AttachHead() does: a body line that starts at the loop's edge is
// shorter than the body by about the loop's radius, and a short torso (a figure bent towards
// the viewer) would otherwise lose its own head.
bool IsHeadCandidate(const StrokeShape& shape, const StrokeShape& body,
                     const SketchParams& params) {
  return shape.kind == Kind::kHeadShape &&
         shape.diagonal <= params.head_size_fraction * (body.length + shape.radius);
}

// Puts the head on the frame: stroke `head` (a loop or scribble) when it is not -1, refused as
// kHeadFarFromBody beyond far_px of the body; otherwise the dot nearest the head end, if one is
// within dot_reach_px; otherwise the head stays the body line's end.
SketchStatus PlaceHead(const Drawing& d, int body, int head, double far_px, double dot_reach_px,
                       Frame* f) {
  const Point2* p = d.points[body].data();
  if (head >= 0) {
    const StrokeShape& h = d.shape[head];
    double gap = 0.0;
    HeadEntry(p, d.n, f->head_first, h.centre, h.radius, &gap);
    if (gap > far_px) return SketchStatus::kHeadFarFromBody;
    AttachHead(p, d.n, h, head, f);
    return SketchStatus::kOk;
  }
  int dot = -1;
  double dot_gap = 0.0;
  for (int s = 0; s < d.count; ++s) {
    if (s == body || d.shape[s].kind != Kind::kDot) continue;
    double gap = 0.0;
    HeadEntry(p, d.n, f->head_first, d.shape[s].centre, d.shape[s].radius, &gap);
    if (dot < 0 || gap < dot_gap) dot = s, dot_gap = gap;
  }
  if (dot >= 0 && dot_gap <= dot_reach_px) AttachHead(p, d.n, d.shape[dot], dot, f);
  return SketchStatus::kOk;
}

// Line `body` as the body and loop or scribble `head` (or -1) as the head; every other line,
// loop and scribble is a limb (two arms drawn as one stroke with the hands together make a loop
// too), dots are ignored or a head.
Hypothesis TryBody(const Drawing& d, int body, int head, const SketchParams& params,
                   bool complete) {
  Hypothesis h;
  h.body = body;
  h.head = head;
  for (int s = 0; s < d.count; ++s) {
    const Kind kind = d.shape[s].kind;
    if (s == body || s == head || (kind != Kind::kLine && kind != Kind::kHeadShape)) continue;
    if (h.limb_count == kLimbCount) {
      // One too many: when a head-sized loop or scribble is among them, it is a second head.
      h.status = SketchStatus::kTooManyLines;
      for (int t = 0; t < d.count; ++t) {
        if (t != body && t != head && IsHeadCandidate(d.shape[t], d.shape[body], params)) {
          h.status = SketchStatus::kExtraHead;
          h.bad = t;
        }
      }
      return h;
    }
    h.limbs[h.limb_count++] = s;
  }
  const int n = d.n;
  const Point2* p = d.points[body].data();
  const double body_len = d.shape[body].length;
  const double head_far_px = params.attach_far_fraction * body_len;

  // Reading 0: the head is where the body line starts; reading 1: where it ends.
  std::array<Frame, 2> frames = {BodyFrame(p, n, body_len, true), BodyFrame(p, n, body_len, false)};
  std::array<SketchStatus, 2> head_status{};
  std::array<int, 2> head_bad = {head, head};
  for (int r = 0; r < 2; ++r)
    head_status[r] = PlaceHead(d, body, head, head_far_px,
                               params.head_dot_reach_fraction * body_len, &frames[r]);
  if (head >= 0 && (head_status[0] == SketchStatus::kOk || head_status[1] == SketchStatus::kOk))
    ++h.attached;

  // The lengths that scale with the body, per reading, of the body as read: from the pelvis on
  // to the head's centre (Frame::length). Without a head shape that is the body line's length
  // (labelling version 1); a body line that starts at a head loop's edge is shorter than the
  // figure's body by about the loop's radius, and its arms would be held to a tighter reach.
  std::array<double, 2> min_limb{}, pair_min_limb{}, far_px{}, ambiguity_px{};
  for (int r = 0; r < 2; ++r) {
    const double len = frames[r].length;
    min_limb[r] = std::max(params.min_limb_length_px, params.min_limb_fraction * len);
    pair_min_limb[r] = std::max(params.min_limb_length_px, params.pair_min_limb_fraction * len);
    far_px[r] = params.attach_far_fraction * len;
    ambiguity_px[r] = params.ambiguity_fraction * len;
  }

  // Lines near no anchor of either reading fit nowhere.
  std::array<std::array<RoleFit, kLimbCount>, 2> fits{};
  int far_line = -1;
  for (int i = 0; i < h.limb_count; ++i) {
    const int s = h.limbs[i];
    bool near = false;
    for (int r = 0; r < 2; ++r) {
      const RoleFit& fit = fits[r][i] =
          FitRoles(d.points[s].data(), d.arc[s].data(), n, d.shape[s].whole, frames[r].neck,
                   frames[r].pelvis, pair_min_limb[r], far_px[r]);
      for (int role = 0; role < kRoleCount; ++role)
        if (fit.possible[role] && fit.cost[role] <= far_px[r]) near = true;
    }
    if (near) {
      ++h.attached;
    } else if (far_line < 0) {
      far_line = s;
    }
  }
  const auto fail = [&](SketchStatus status, int bad) {
    h.status = status;
    h.bad = bad;
    return h;
  };
  if (head_status[0] != SketchStatus::kOk && head_status[1] != SketchStatus::kOk)
    return fail(SketchStatus::kHeadFarFromBody, head);
  const double shortest_limb = std::min(min_limb[0], min_limb[1]);
  for (int i = 0; i < h.limb_count; ++i)
    if (!(d.shape[h.limbs[i]].length >= shortest_limb))
      return fail(SketchStatus::kStrokeTooShort, h.limbs[i]);
  if (far_line >= 0) return fail(SketchStatus::kStrokeFarFromBody, far_line);

  // Costs in pixels over the size of the whole drawing, the same for every body. Priors: a
  // body line is nearly straight (two arms hanging to the hips, drawn as one stroke, are not),
  // and a figure is more often upright than upside down.
  const double bend = 1.0 - Dist(p[0], p[n - 1]) / body_len;
  const auto score_of = [&](const Reading& r) {
    const Point2 axis = Sub(r.frame.head, r.frame.pelvis);
    const double axis_len = std::hypot(axis.x, axis.y);
    const double downward = axis_len > 0.0 ? 0.5 * (1.0 + axis.y / axis_len) : 0.5;  // y down
    return (r.cost + r.split.pairs * params.pair_penalty_fraction * r.frame.length) /
               std::max(d.extent, 1e-9) +
           params.body_bend_penalty * bend + params.upside_down_penalty * downward;
  };
  std::array<Reading, 2> readings;
  for (int r = 0; r < 2; ++r) {
    if (head_status[r] != SketchStatus::kOk) {
      readings[r].status = head_status[r];
      readings[r].bad = head_bad[r];
      readings[r].cost = std::numeric_limits<double>::infinity();
      continue;
    }
    readings[r] =
        Evaluate(h.limbs, h.limb_count, frames[r], fits[r], ambiguity_px[r], far_px[r], complete);
  }
  const bool valid0 = readings[0].status == SketchStatus::kOk;
  const bool valid1 = readings[1].status == SketchStatus::kOk;
  int chosen = -1;
  if (valid0 && valid1) {
    const double margin_px = params.head_margin_fraction * body_len;
    const double gap = readings[1].cost - readings[0].cost;
    const Point2 start = p[0], end = p[n - 1];
    if (std::abs(gap) >= margin_px) {
      chosen = gap > 0.0 ? 0 : 1;
    } else if (std::abs(start.y - end.y) >= margin_px) {
      chosen = start.y < end.y ? 0 : 1;  // screen y grows downwards: the upper end is the head
    } else if (complete) {
      h.ambiguous_score = std::min(score_of(readings[0]), score_of(readings[1]));
      return fail(SketchStatus::kHeadAmbiguous, -1);
    } else {
      chosen = 0;  // a provisional answer; the limbs still to come will decide
    }
  } else if (valid0 || valid1) {
    chosen = valid0 ? 0 : 1;
  } else {
    const Reading& better = readings[0].cost <= readings[1].cost ? readings[0] : readings[1];
    if (better.status == SketchStatus::kLimbsAmbiguous) h.ambiguous_score = score_of(better);
    return fail(better.status, better.bad);
  }
  h.reading = readings[chosen];
  const Split& split = h.reading.split;
  for (int i = 0; i < h.limb_count; ++i)
    if (h.reading.fits[i].cost[split.role[i]] > far_px[chosen])
      return fail(SketchStatus::kStrokeFarFromBody, h.limbs[i]);
  h.score = score_of(h.reading);
  return h;
}

// The best body: the accepted hypothesis with the least score or, when none is accepted, the
// most plausible refusal (the most strokes within reach, then the line drawn first). A body
// refused as ambiguous that fits better than every accepted one is the answer: the figure is
// ambiguous, and a worse reading of it would be a wrong posture.
Hypothesis Understand(const Drawing& d, const SketchParams& params, bool complete) {
  Hypothesis best, refused, ambiguous;
  bool have_best = false, have_refused = false;
  int longest_line = -1;
  for (int s = 0; s < d.count; ++s) {
    if (d.shape[s].kind != Kind::kLine) continue;
    if (longest_line < 0 || d.shape[s].length > d.shape[longest_line].length) longest_line = s;
    // The body is measured on to a head shape's centre: a line that starts at a head loop's
    // edge may be the body of a figure whose torso is short (seen from above, bent over).
    const bool long_enough = d.shape[s].length >= params.min_body_length_px;
    for (int head = -1; head < d.count; ++head) {
      if (head < 0 ? !long_enough
                   : !IsHeadCandidate(d.shape[head], d.shape[s], params) ||
                         !(d.shape[s].length + d.shape[head].radius >= params.min_body_length_px))
        continue;
      Hypothesis h = TryBody(d, s, head, params, complete);
      if (h.status == SketchStatus::kOk) {
        if (!have_best || h.score < best.score) best = h, have_best = true;
        continue;
      }
      // A head-sized loop or scribble that fits no limb role is a head in the wrong place.
      if (h.bad >= 0 && h.bad != h.body && IsHeadCandidate(d.shape[h.bad], d.shape[s], params) &&
          (h.status == SketchStatus::kStrokeFarFromBody ||
           h.status == SketchStatus::kTooManyLines)) {
        h.status = SketchStatus::kExtraHead;
      }
      // Refusals rank by strokes within reach, then a head before none (a round head is
      // blamed as a head, never as an arm), then the line drawn first.
      const bool better = !have_refused || h.attached > refused.attached ||
                          (h.attached == refused.attached && refused.head < 0 && h.head >= 0);
      if (better) refused = h, have_refused = true;
      if (h.ambiguous_score < ambiguous.ambiguous_score) ambiguous = h;
    }
  }
  if (have_best && ambiguous.ambiguous_score + params.ambiguity_fraction < best.score)
    return ambiguous;
  if (have_best) return best;
  if (have_refused) return refused;
  Hypothesis none;
  none.status = longest_line >= 0 ? SketchStatus::kStrokeTooShort : SketchStatus::kNoBody;
  none.bad = longest_line;
  return none;
}

// One limb as drawn: a whole line or half of a line holding two.
struct LimbUnit {
  int stroke = -1;
  LimbShape shape{};
  bool root_first = false;
};

// Joints of an accepted hypothesis into `out` (y up); `known` gets a bit per placed joint.
void Fill(const Drawing& d, const Hypothesis& h, double straight_fraction, LabelledSketch* out,
          std::uint16_t* known) {
  const Frame& f = h.reading.frame;
  const Split& split = h.reading.split;
  Posture2D screen{};
  screen[kPelvis] = f.pelvis;
  screen[kSpine] = f.spine;
  screen[kNeck] = f.neck;
  screen[kHead] = f.head;
  std::uint16_t placed = 1u << kPelvis | 1u << kSpine | 1u << kNeck | 1u << kHead;

  // Arms and legs in drawing order (the two halves of a pair in stroke order).
  std::array<LimbUnit, 2> arms{}, legs{};
  int arm_count = 0, leg_count = 0;
  for (int i = 0; i < h.limb_count; ++i) {
    const int s = h.limbs[i];
    const Role role = split.role[i];
    const RoleFit& fit = h.reading.fits[i];
    if (!IsPair(role)) {
      const LimbUnit u{s, d.shape[s].whole,
                       role == kArmRole ? fit.arm_root_first : fit.leg_root_first};
      (role == kArmRole ? arms[arm_count++] : legs[leg_count++]) = u;
      continue;
    }
    const Point2* p = d.points[s].data();
    const int k = fit.split[role == kArmsRole ? 0 : 1];
    const double first_len = PolylineLength(p, k + 1), second_len = PolylineLength(p + k, d.n - k);
    std::array<LimbUnit, 2>& pair = role == kArmsRole ? arms : legs;
    pair[0] = {s, HalfShape(p, k + 1, first_len, straight_fraction, false), false};
    pair[1] = {s, HalfShape(p + k, d.n - k, second_len, straight_fraction, true), true};
    (role == kArmsRole ? arm_count : leg_count) = 2;
    (role == kArmsRole ? out->arms_stroke : out->legs_stroke) = s;
  }
  const Point2 up = Sub(YUp(f.neck), YUp(f.pelvis));
  const auto far_end = [](const LimbUnit& u) {
    return u.root_first ? u.shape.last : u.shape.first;
  };
  // True when unit a, drawn before unit b, belongs on the left (screen-right for a head-up
  // figure) of b; full ties go to a.
  const auto left_of = [&](const LimbUnit& a, const LimbUnit& b) {
    const double ea = Side(up, YUp(far_end(a))), eb = Side(up, YUp(far_end(b)));
    if (ea != eb) return ea > eb;
    const double ka = Side(up, YUp(a.shape.bend)), kb = Side(up, YUp(b.shape.bend));
    if (ka != kb) return ka > kb;
    return true;
  };
  constexpr std::array<Joint, kLimbCount> kBend = {kLElbow, kRElbow, kLKnee, kRKnee};
  constexpr std::array<Joint, kLimbCount> kTip = {kLHand, kRHand, kLFoot, kRFoot};
  const auto place = [&](int slot, const LimbUnit& u) {
    screen[kBend[slot]] = u.shape.bend;
    screen[kTip[slot]] = far_end(u);
    placed |= static_cast<std::uint16_t>(1u << kBend[slot] | 1u << kTip[slot]);
    out->stroke_for_limb[slot] = u.stroke;
    out->root_first[slot] = u.root_first;
    out->straight[slot] = u.shape.straight;
  };
  const auto place_pair = [&](std::array<LimbUnit, 2>& units, int count, int left_slot) {
    if (count == 2) {
      const bool swap = !left_of(units[0], units[1]);
      place(left_slot, units[swap ? 1 : 0]);
      place(left_slot + 1, units[swap ? 0 : 1]);
    } else if (count == 1) {
      const Point2 anchor = left_slot == kLArm ? f.neck : f.pelvis;
      const double side = Side(up, Sub(YUp(far_end(units[0])), YUp(anchor)));
      place(side >= 0.0 ? left_slot : left_slot + 1, units[0]);
    }
  };
  place_pair(arms, arm_count, kLArm);
  place_pair(legs, leg_count, kLLeg);

  for (int j = 0; j < kJointCount; ++j)
    out->joints[j] = (placed >> j & 1u) ? YUp(screen[j]) : Point2{};
  out->body_stroke = h.body;
  out->head_first = f.head_first;
  out->body_length_px = d.shape[h.body].length;
  out->head_stroke = f.head_stroke;
  out->head_shape = f.head_shape;
  std::uint32_t used = 1u << h.body;
  if (f.head_stroke >= 0) used |= 1u << f.head_stroke;
  for (int i = 0; i < h.limb_count; ++i) used |= 1u << h.limbs[i];
  out->ignored_strokes = ((1u << d.count) - 1u) & ~used;
  *known = placed;
}

// The checks on the points themselves, before any shape is looked at.
SketchStatus CheckPoints(std::span<const StrokeView> strokes, int* bad) {
  for (std::size_t s = 0; s < strokes.size(); ++s) {
    if (strokes[s].count > kMaxStrokeInputPoints) {
      *bad = static_cast<int>(s);
      return SketchStatus::kTooManyPoints;
    }
  }
  for (std::size_t s = 0; s < strokes.size(); ++s) {
    if (strokes[s].points == nullptr) continue;  // an empty stroke, ignored
    for (int i = 0; i < strokes[s].count; ++i) {
      if (!PointIsUsable(strokes[s].points[i])) {
        *bad = static_cast<int>(s);
        return SketchStatus::kNonFinite;
      }
    }
  }
  return SketchStatus::kOk;
}

}  // namespace

bool SketchParams::Validate() const {
  const auto fraction = [](double f) { return std::isfinite(f) && f > 0.0 && f <= 1.0; };
  const auto length = [](double v) { return std::isfinite(v) && v >= 0.0; };
  return resample_points >= 8 && resample_points <= kMaxResampledPoints && smoothing_passes >= 0 &&
         smoothing_passes <= 16 && length(min_body_length_px) && length(min_limb_length_px) &&
         fraction(min_limb_fraction) && fraction(pair_min_limb_fraction) &&
         fraction(straight_fraction) &&
         fraction(attach_far_fraction) && fraction(ambiguity_fraction) &&
         fraction(head_margin_fraction) && fraction(dot_fraction) && fraction(loop_gap_fraction) &&
         fraction(loop_fill) && std::isfinite(scribble_density) && scribble_density >= 1.0 &&
         fraction(head_size_fraction) && fraction(head_dot_reach_fraction) &&
         length(pair_penalty_fraction) && pair_penalty_fraction <= 1.0 &&
         length(body_bend_penalty) && body_bend_penalty <= 10.0 && length(upside_down_penalty) &&
         upside_down_penalty <= 10.0;
}

const char* SketchStatusMessage(SketchStatus status) {
  switch (status) {
    case SketchStatus::kOk:
      return "Your drawing was understood.";
    case SketchStatus::kWrongStrokeCount:
      return "Please draw the figure in 3 to 7 lines: a body from head to hips, two arms and two "
             "legs, and a round head if you like.";
    case SketchStatus::kTooManyPoints:
      return "One of the lines took too long to draw. Please draw the figure again.";
    case SketchStatus::kNonFinite:
      return "The pen sent a point we could not read. Please draw the figure again.";
    case SketchStatus::kStrokeTooShort:
      return "One of the lines is too short. Please draw the body, arms and legs a little longer.";
    case SketchStatus::kStrokeFarFromBody:
      return "An arm or a leg does not touch the body. Start arms at the shoulders and legs at "
             "the hips.";
    case SketchStatus::kLimbsAmbiguous:
      return "We could not tell the arms from the legs. Start both arms at the shoulders and "
             "both legs at the hips.";
    case SketchStatus::kHeadAmbiguous:
      return "We could not tell which end of the body is the head. Draw a round head, or start "
             "the arms a little below the head.";
    case SketchStatus::kBadParams:
      return "The drawing settings of this kiosk are wrong. Please ask a member of staff.";
    case SketchStatus::kNoBody:
      return "We could not find the body. Draw it as one line from the head down to the hips.";
    case SketchStatus::kHeadFarFromBody:
      return "The head does not touch the body. Start the body line at the head.";
    case SketchStatus::kArmMissing:
      return "An arm is missing. Draw two arms from the shoulders, or one line through both.";
    case SketchStatus::kLegMissing:
      return "A leg is missing. Draw two legs from the hips, or one upside-down V for both.";
    case SketchStatus::kTooManyLines:
      return "There are more lines than a body, two arms and two legs. Undo the extra line.";
    case SketchStatus::kExtraHead:
      return "There is a second head away from the body. Undo it, or draw it on the body.";
  }
  return "Something went wrong with the drawing. Please try again.";
}

SketchStatus LabelSketch(std::span<const StrokeView> strokes, const SketchParams& params,
                         LabelledSketch* out) {
  if (out == nullptr) return SketchStatus::kBadParams;
  *out = LabelledSketch{};
  if (!params.Validate()) return SketchStatus::kBadParams;
  if (strokes.size() < static_cast<std::size_t>(kMinSketchStrokes) ||
      strokes.size() > static_cast<std::size_t>(kMaxSketchStrokes))
    return SketchStatus::kWrongStrokeCount;
  const SketchStatus input = CheckPoints(strokes, &out->bad_stroke);
  if (input != SketchStatus::kOk) return input;
  Drawing d;
  PrepareDrawing(strokes, params, &d);
  const Hypothesis h = Understand(d, params, true);
  if (h.status != SketchStatus::kOk) {
    out->bad_stroke = h.bad;
    return h.status;
  }
  std::uint16_t known = 0;
  Fill(d, h, params.straight_fraction, out, &known);
  return SketchStatus::kOk;
}

SketchStatus ReadSketchProgress(std::span<const StrokeView> strokes, const SketchParams& params,
                                SketchProgress* out) {
  if (out == nullptr) return SketchStatus::kBadParams;
  *out = SketchProgress{};
  const auto done = [&](SketchStatus status) { return out->status = status; };
  if (!params.Validate()) return done(SketchStatus::kBadParams);
  if (strokes.size() > static_cast<std::size_t>(kMaxSketchStrokes))
    return done(SketchStatus::kWrongStrokeCount);
  const SketchStatus input = CheckPoints(strokes, &out->labelling.bad_stroke);
  if (input != SketchStatus::kOk) return done(input);
  Drawing d;
  PrepareDrawing(strokes, params, &d);
  // Complete exactly when LabelSketch() would accept these strokes: the same search first.
  if (strokes.size() >= static_cast<std::size_t>(kMinSketchStrokes)) {
    const Hypothesis whole = Understand(d, params, true);
    if (whole.status == SketchStatus::kOk) {
      Fill(d, whole, params.straight_fraction, &out->labelling, &out->known_joints);
      out->has_body = true;
      out->has_head = whole.reading.frame.head_stroke >= 0;
      out->arms = out->legs = 2;
      out->complete = true;
      return done(SketchStatus::kOk);
    }
  }
  const Hypothesis partial = Understand(d, params, false);
  if (partial.status != SketchStatus::kOk) {
    for (int s = 0; s < d.count; ++s) out->has_head |= d.shape[s].kind == Kind::kHeadShape;
    // Without a line long enough for a body nothing is wrong yet: the body is still to come.
    if (partial.body < 0) return done(SketchStatus::kOk);
    out->labelling.bad_stroke = partial.bad;
    return done(partial.status);
  }
  Fill(d, partial, params.straight_fraction, &out->labelling, &out->known_joints);
  out->has_body = true;
  out->has_head = partial.reading.frame.head_stroke >= 0;
  out->arms = partial.reading.split.arms;
  out->legs = partial.reading.split.legs;
  if (out->arms < 2 || out->legs < 2) return done(SketchStatus::kOk);
  // All four limbs are there, but LabelSketch() refuses the figure: say why.
  const Hypothesis whole = Understand(d, params, true);
  out->labelling.bad_stroke = whole.bad;
  return done(whole.status);
}

const char* SketchProgressPrompt(const SketchProgress& progress) {
  if (progress.status != SketchStatus::kOk) return SketchStatusMessage(progress.status);
  if (progress.complete) return "Your figure is complete.";
  if (!progress.has_body) {
    return progress.has_head ? "Now draw the body: one line from the head down to the hips."
                             : "Draw the body: one line from the head down to the hips.";
  }
  if (progress.arms == 0 && progress.legs == 0) return "Now draw the arms and the legs.";
  if (progress.arms < 2 && progress.legs < 2)
    return progress.arms == 0   ? "Now draw the arms and the other leg."
           : progress.legs == 0 ? "Now draw the other arm and the legs."
                                : "Now draw the other arm and the other leg.";
  if (progress.arms < 2)
    return progress.arms == 0 ? "Now draw the arms from the shoulders." : "Now draw the other arm.";
  return progress.legs == 0 ? "Now draw the legs from the hips." : "Now draw the other leg.";
}

std::array<Posture2D, 4> LeftRightLabellings(const Posture2D& posture) {
  std::array<Posture2D, 4> out;
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < kJointCount; ++j) out[k][j] = posture[kLabellingJoint[k][j]];
  return out;
}

}  // namespace sketchmo
