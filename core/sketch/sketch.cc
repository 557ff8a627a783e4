// SPDX-License-Identifier: MIT
#include "core/sketch/sketch.h"

#include <algorithm>
#include <cmath>

namespace sketchmo {
namespace {

using Buffer = std::array<Point2, kMaxResampledPoints>;

Point2 Sub(Point2 a, Point2 b) { return {a.x - b.x, a.y - b.y}; }
Point2 Lerp(Point2 a, Point2 b, double t) { return {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)}; }
double Dist(Point2 a, Point2 b) { return std::hypot(a.x - b.x, a.y - b.y); }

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

LimbShape ShapeOf(const Point2* p, int n, double length, double straight_fraction) {
  LimbShape s{p[0], p[n - 1], p[0], length, false};
  double farthest = -1.0;
  for (int i = 1; i < n - 1; ++i) {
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

// One reading of the body: where the arms and the legs attach.
struct Reading {
  bool valid = false;
  int first_ambiguous = -1;  // first limb (0..3) that fits both anchors and a close split moves
  double cost = 0.0;         // summed root-to-anchor distances of the best 2 + 2 split
  std::array<bool, kLimbCount> is_arm{};
  std::array<bool, kLimbCount> root_first{};
  std::array<double, kLimbCount> root_dist{};
};

// Of the 6 ways to make 2 of the 4 limbs arms, the one with the least summed root-to-anchor
// distance wins: the nearest-anchor rule alone gives 3 + 1 whenever an arm hangs to the hips or
// a limb starts a little away from the body. A limb is taken against its nearer anchor only when
// its root then stays within far_px; otherwise the drawing really has 3 + 1 and the reading is
// invalid. Also invalid: a runner-up split within ambiguity_px of the best that relabels a limb
// fitting both anchors equally (then nothing tells that limb's role).
Reading Evaluate(Point2 neck, Point2 pelvis, const std::array<LimbShape, kLimbCount>& limbs,
                 double ambiguity_px, double far_px) {
  std::array<double, kLimbCount> d_arm{}, d_leg{};
  std::array<bool, kLimbCount> arm_root_first{}, leg_root_first{};
  Reading r;
  for (int i = 0; i < kLimbCount; ++i) {
    const LimbShape& l = limbs[i];
    const double a0 = Dist(l.first, neck), a1 = Dist(l.last, neck);
    const double p0 = Dist(l.first, pelvis), p1 = Dist(l.last, pelvis);
    d_arm[i] = std::min(a0, a1);
    d_leg[i] = std::min(p0, p1);
    arm_root_first[i] = a0 <= a1;
    leg_root_first[i] = p0 <= p1;
  }
  // The 6 arm pairs as bit masks over the limbs.
  constexpr std::array<unsigned, 6> kArmPairs = {0x3, 0x5, 0x9, 0x6, 0xA, 0xC};
  double best = 0.0, second = 0.0;
  unsigned best_mask = 0, second_mask = 0;
  for (const unsigned mask : kArmPairs) {
    double cost = 0.0;
    for (int i = 0; i < kLimbCount; ++i) cost += (mask >> i & 1u) ? d_arm[i] : d_leg[i];
    if (best_mask == 0 || cost < best) {
      second = best, second_mask = best_mask;
      best = cost, best_mask = mask;
    } else if (second_mask == 0 || cost < second) {
      second = cost, second_mask = mask;
    }
  }
  bool forced_far = false;
  for (int i = 0; i < kLimbCount; ++i) {
    r.is_arm[i] = (best_mask >> i & 1u) != 0;
    r.root_first[i] = r.is_arm[i] ? arm_root_first[i] : leg_root_first[i];
    r.root_dist[i] = r.is_arm[i] ? d_arm[i] : d_leg[i];
    const bool on_nearer = r.root_dist[i] <= std::min(d_arm[i], d_leg[i]);
    if (!on_nearer && r.root_dist[i] > far_px) forced_far = true;
  }
  r.cost = best;
  // A close runner-up matters only when a limb it relabels cannot tell the anchors apart.
  if (second - best < ambiguity_px) {
    const unsigned differ = best_mask ^ second_mask;
    for (int i = 0; i < kLimbCount && r.first_ambiguous < 0; ++i)
      if ((differ >> i & 1u) && std::abs(d_arm[i] - d_leg[i]) < ambiguity_px) r.first_ambiguous = i;
  }
  r.valid = !forced_far && r.first_ambiguous < 0;
  return r;
}

// Side of v relative to the body axis `up` (both y up): positive to the right of the axis,
// which is screen-right when the head is up.
double Side(Point2 up, Point2 v) { return up.y * v.x - up.x * v.y; }

Point2 YUp(Point2 screen) { return {screen.x, -screen.y}; }

}  // namespace

bool SketchParams::Validate() const {
  const auto fraction = [](double f) { return std::isfinite(f) && f > 0.0 && f <= 1.0; };
  const auto length = [](double v) { return std::isfinite(v) && v >= 0.0; };
  return resample_points >= 8 && resample_points <= kMaxResampledPoints && smoothing_passes >= 0 &&
         smoothing_passes <= 16 && length(min_body_length_px) && length(min_limb_length_px) &&
         fraction(min_limb_fraction) && fraction(straight_fraction) &&
         fraction(attach_far_fraction) && fraction(ambiguity_fraction) &&
         fraction(head_margin_fraction);
}

const char* SketchStatusMessage(SketchStatus status) {
  switch (status) {
    case SketchStatus::kOk:
      return "Your drawing was understood.";
    case SketchStatus::kWrongStrokeCount:
      return "Please draw exactly five lines: the body first, then two arms and two legs.";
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
      return "We could not tell which end of the body is the head. Start the arms a little below "
             "the head.";
    case SketchStatus::kBadParams:
      return "The drawing settings of this kiosk are wrong. Please ask a member of staff.";
  }
  return "Something went wrong with the drawing. Please try again.";
}

SketchStatus LabelSketch(std::span<const StrokeView> strokes, const SketchParams& params,
                         LabelledSketch* out) {
  if (out == nullptr) return SketchStatus::kBadParams;
  *out = LabelledSketch{};
  if (!params.Validate()) return SketchStatus::kBadParams;
  if (strokes.size() != kSketchStrokeCount) return SketchStatus::kWrongStrokeCount;
  for (int s = 0; s < kSketchStrokeCount; ++s) {
    if (strokes[s].count > kMaxStrokeInputPoints) {
      out->bad_stroke = s;
      return SketchStatus::kTooManyPoints;
    }
  }
  for (int s = 0; s < kSketchStrokeCount; ++s) {
    if (strokes[s].points == nullptr) continue;  // refused as empty below
    for (int i = 0; i < strokes[s].count; ++i) {
      if (!PointIsUsable(strokes[s].points[i])) {
        out->bad_stroke = s;
        return SketchStatus::kNonFinite;
      }
    }
  }

  const int n = params.resample_points;
  Buffer body;
  const double body_len = Prepare(strokes[0], params, body.data());
  if (!(body_len >= params.min_body_length_px) || body_len <= 0.0) {
    out->bad_stroke = 0;
    return SketchStatus::kStrokeTooShort;
  }
  const double min_limb = std::max(params.min_limb_length_px, params.min_limb_fraction * body_len);
  std::array<LimbShape, kLimbCount> limbs;
  Buffer scratch;
  for (int i = 0; i < kLimbCount; ++i) {
    const double len = Prepare(strokes[i + 1], params, scratch.data());
    if (!(len >= min_limb) || len <= 0.0) {
      out->bad_stroke = i + 1;
      return SketchStatus::kStrokeTooShort;
    }
    limbs[i] = ShapeOf(scratch.data(), n, len, params.straight_fraction);
  }

  // Reading 0: the head is where the body stroke starts; reading 1: where it ends.
  const Point2 start = body[0], end = body[n - 1];
  const Point2 neck0 = PointAtArc(body.data(), n, (1.0 - kNeckFraction) * body_len);
  const Point2 neck1 = PointAtArc(body.data(), n, kNeckFraction * body_len);
  const double far_px = params.attach_far_fraction * body_len;
  for (int i = 0; i < kLimbCount; ++i) {
    const LimbShape& l = limbs[i];
    double nearest = far_px * 2.0 + 1.0;
    for (const Point2 anchor : {neck0, neck1, start, end})
      nearest = std::min({nearest, Dist(l.first, anchor), Dist(l.last, anchor)});
    if (nearest > far_px) {
      out->bad_stroke = i + 1;
      return SketchStatus::kStrokeFarFromBody;
    }
  }
  const double ambiguity_px = params.ambiguity_fraction * body_len;
  const std::array<Reading, 2> readings = {Evaluate(neck0, end, limbs, ambiguity_px, far_px),
                                           Evaluate(neck1, start, limbs, ambiguity_px, far_px)};
  int chosen = -1;
  if (readings[0].valid && readings[1].valid) {
    const double margin_px = params.head_margin_fraction * body_len;
    const double gap = readings[1].cost - readings[0].cost;
    if (std::abs(gap) >= margin_px) {
      chosen = gap > 0.0 ? 0 : 1;
    } else if (std::abs(start.y - end.y) >= margin_px) {
      chosen = start.y < end.y ? 0 : 1;  // screen y grows downwards: the upper end is the head
    } else {
      return SketchStatus::kHeadAmbiguous;
    }
  } else if (readings[0].valid || readings[1].valid) {
    chosen = readings[0].valid ? 0 : 1;
  } else {
    // Blame a limb only when the better reading has one that fits both anchors.
    const Reading& better = readings[0].cost <= readings[1].cost ? readings[0] : readings[1];
    out->bad_stroke = better.first_ambiguous < 0 ? -1 : better.first_ambiguous + 1;
    return SketchStatus::kLimbsAmbiguous;
  }
  const Reading& r = readings[chosen];
  for (int i = 0; i < kLimbCount; ++i) {
    if (r.root_dist[i] > far_px) {
      out->bad_stroke = i + 1;
      return SketchStatus::kStrokeFarFromBody;
    }
  }

  // Body joints (screen coordinates until the end).
  const bool head_first = chosen == 0;
  const auto from_pelvis = [&](double f) {
    return PointAtArc(body.data(), n, (head_first ? 1.0 - f : f) * body_len);
  };
  Posture2D screen{};
  screen[kPelvis] = head_first ? end : start;
  screen[kHead] = head_first ? start : end;
  screen[kSpine] = from_pelvis(kSpineFraction);
  screen[kNeck] = from_pelvis(kNeckFraction);

  // Limbs: collect arms and legs in drawing order, then order each pair left, right.
  std::array<int, 2> arm_of{-1, -1}, leg_of{-1, -1};
  for (int i = 0, a = 0, g = 0; i < kLimbCount; ++i) (r.is_arm[i] ? arm_of[a++] : leg_of[g++]) = i;
  const Point2 up = Sub(YUp(screen[kNeck]), YUp(screen[kPelvis]));
  const auto far_end = [&](int i) { return r.root_first[i] ? limbs[i].last : limbs[i].first; };
  // True when limb a belongs on the left (screen-right for a head-up figure) of limb b.
  const auto left_of = [&](int a, int b) {
    const double ea = Side(up, YUp(far_end(a))), eb = Side(up, YUp(far_end(b)));
    if (ea != eb) return ea > eb;
    const double ka = Side(up, YUp(limbs[a].bend)), kb = Side(up, YUp(limbs[b].bend));
    if (ka != kb) return ka > kb;
    return a < b;
  };
  if (!left_of(arm_of[0], arm_of[1])) std::swap(arm_of[0], arm_of[1]);
  if (!left_of(leg_of[0], leg_of[1])) std::swap(leg_of[0], leg_of[1]);
  const std::array<int, kLimbCount> limb_stroke = {arm_of[0], arm_of[1], leg_of[0], leg_of[1]};
  constexpr std::array<Joint, kLimbCount> kBend = {kLElbow, kRElbow, kLKnee, kRKnee};
  constexpr std::array<Joint, kLimbCount> kTip = {kLHand, kRHand, kLFoot, kRFoot};
  for (int k = 0; k < kLimbCount; ++k) {
    const int i = limb_stroke[k];
    screen[kBend[k]] = limbs[i].bend;
    screen[kTip[k]] = far_end(i);
    out->stroke_for_limb[k] = i + 1;
    out->root_first[k] = r.root_first[i];
    out->straight[k] = limbs[i].straight;
  }
  for (int j = 0; j < kJointCount; ++j) out->joints[j] = YUp(screen[j]);
  out->body_stroke = 0;
  out->head_first = head_first;
  out->body_length_px = body_len;
  return SketchStatus::kOk;
}

std::array<Posture2D, 4> LeftRightLabellings(const Posture2D& posture) {
  std::array<Posture2D, 4> out;
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < kJointCount; ++j) out[k][j] = posture[kLabellingJoint[k][j]];
  return out;
}

}  // namespace sketchmo
