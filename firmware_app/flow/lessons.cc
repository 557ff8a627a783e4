// SPDX-License-Identifier: MIT
#include "firmware_app/flow/lessons.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>

namespace sketchmo::kiosk {
namespace {

// A round head as one loop: a circle of radius r about (cx, cy), from its lowest point (where
// it meets the body) round and back.
constexpr LessonStroke HeadLoop(double cx, double cy, double r) {
  LessonStroke s;
  s.count = 17;
  // cos/sin of k * 22.5 degrees, k = 0..16 (constexpr: no libm).
  constexpr double c[17] = {1,        0.92388,  0.70711, 0.38268,  0,        -0.38268,
                            -0.70711, -0.92388, -1,      -0.92388, -0.70711, -0.38268,
                            0,        0.38268,  0.70711, 0.92388,  1};
  for (int k = 0; k < 17; ++k) {
    const double sn = c[(k + 12) % 16];  // sin(a) = cos(a - 90 degrees)
    s.vertices[static_cast<std::size_t>(k)] = {cx + r * sn, cy + r * c[k]};
  }
  return s;
}

constexpr LessonStroke Line(std::initializer_list<Point2> v) {
  LessonStroke s;
  for (const Point2& p : v) s.vertices[static_cast<std::size_t>(s.count++)] = p;
  return s;
}

// The figure of core/sketch/habits/: head (100, 40), neck (100, 72), hips (100, 150).
constexpr LessonStroke kBody = Line({{100, 40}, {100, 150}});
constexpr LessonStroke kBodyUp = Line({{100, 150}, {100, 40}});
constexpr LessonStroke kBodyBelowHead = Line({{100, 60}, {100, 150}});
constexpr LessonStroke kArmA = Line({{100, 72}, {140, 95}, {150, 130}});
constexpr LessonStroke kArmB = Line({{100, 72}, {60, 100}, {45, 70}});
constexpr LessonStroke kArmAIn = Line({{150, 130}, {140, 95}, {100, 72}});
constexpr LessonStroke kLegA = Line({{100, 150}, {125, 190}, {130, 230}});
constexpr LessonStroke kLegB = Line({{100, 150}, {75, 190}, {65, 230}});
constexpr LessonStroke kLegAIn = Line({{130, 230}, {125, 190}, {100, 150}});
constexpr LessonStroke kArms = Line({{150, 130}, {140, 95}, {100, 72}, {60, 100}, {45, 70}});
constexpr LessonStroke kLegs = Line({{130, 230}, {125, 190}, {100, 150}, {75, 190}, {65, 230}});

constexpr Lesson Make(const char* habit, const char* caption,
                      std::initializer_list<LessonStroke> s) {
  Lesson l{habit, caption};
  for (const LessonStroke& k : s) l.strokes[static_cast<std::size_t>(l.stroke_count++)] = k;
  return l;
}

constexpr Lesson kLessons[] = {
    Make("paper", "The body from the head to the hips, then two arms and two legs",
         {kBody, kArmA, kArmB, kLegA, kLegB}),
    Make("head-loop", "A round head, the body, then the arms and legs",
         {HeadLoop(100, 40, 20), kBodyBelowHead, kArmA, kArmB, kLegA, kLegB}),
    Make("arms-one-stroke", "Both arms can be one line through the shoulders",
         {kBody, kArms, kLegA, kLegB}),
    Make("legs-one-stroke", "Both legs can be one upside-down V", {kBody, kArmA, kArmB, kLegs}),
    Make("three-strokes", "Three lines are enough: the body, the arms, the legs",
         {kBody, kArms, kLegs}),
    Make("body-anywhere", "Any order, any direction: here the body comes last",
         {kArmAIn, kArmB, kLegAIn, kLegB, kBodyUp}),
};

double Length(const LessonStroke& s) {
  double n = 0;
  for (int i = 1; i < s.count; ++i) {
    const Point2 a = s.vertices[static_cast<std::size_t>(i - 1)],
                 b = s.vertices[static_cast<std::size_t>(i)];
    n += std::hypot(b.x - a.x, b.y - a.y);
  }
  return n;
}

// The point `d` units along the stroke.
Point2 Along(const LessonStroke& s, double d) {
  for (int i = 1; i < s.count; ++i) {
    const Point2 a = s.vertices[static_cast<std::size_t>(i - 1)],
                 b = s.vertices[static_cast<std::size_t>(i)];
    const double seg = std::hypot(b.x - a.x, b.y - a.y);
    if (d <= seg && seg > 0) return {a.x + (b.x - a.x) * d / seg, a.y + (b.y - a.y) * d / seg};
    d -= seg;
  }
  return s.vertices[static_cast<std::size_t>(std::max(0, s.count - 1))];
}

}  // namespace

std::span<const Lesson> Lessons() { return kLessons; }

double LessonDuration(const Lesson& lesson) {
  double t = 0;
  for (int i = 0; i < lesson.stroke_count; ++i)
    t += Length(lesson.strokes[static_cast<std::size_t>(i)]) / kLessonPenSpeed + kLessonPauseS;
  return t + kLessonHoldS;
}

LessonMoment LessonAt(const Lesson& lesson, double t) {
  LessonMoment m;
  t = std::max(0.0, t);
  for (int i = 0; i < lesson.stroke_count; ++i) {
    const LessonStroke& s = lesson.strokes[static_cast<std::size_t>(i)];
    const double draw = Length(s) / kLessonPenSpeed;
    m.done = i;
    if (t < draw) {
      m.fraction = draw > 0 ? t / draw : 1;
      m.pen = Along(s, t * kLessonPenSpeed);
      m.pen_down = true;
      return m;
    }
    t -= draw;
    const Point2 end = s.vertices[static_cast<std::size_t>(s.count - 1)];
    if (t < kLessonPauseS && i + 1 < lesson.stroke_count) {
      // Travelling to the next stroke's start.
      const Point2 next = lesson.strokes[static_cast<std::size_t>(i + 1)].vertices[0];
      const double u = t / kLessonPauseS;
      m.done = i + 1;
      m.fraction = 0;
      m.pen = {end.x + (next.x - end.x) * u, end.y + (next.y - end.y) * u};
      return m;
    }
    t -= kLessonPauseS;
    m.pen = end;
  }
  m.done = lesson.stroke_count;
  m.fraction = 0;
  return m;
}

int LessonStrokePoints(const LessonStroke& stroke, double fraction, double step,
                       std::span<Point2> out) {
  if (stroke.count < 1 || out.empty() || !(step > 0)) return 0;
  const double upto = std::clamp(fraction, 0.0, 1.0) * Length(stroke);
  int n = 0;
  out[static_cast<std::size_t>(n++)] = stroke.vertices[0];
  double walked = 0;
  for (int i = 1; i < stroke.count && walked < upto; ++i) {
    const Point2 a = stroke.vertices[static_cast<std::size_t>(i - 1)],
                 b = stroke.vertices[static_cast<std::size_t>(i)];
    const double seg = std::hypot(b.x - a.x, b.y - a.y);
    const double use = std::min(seg, upto - walked);
    const int pieces = std::max(1, static_cast<int>(std::ceil(use / step)));
    for (int k = 1; k <= pieces && n < static_cast<int>(out.size()); ++k) {
      const double d = use * k / pieces / (seg > 0 ? seg : 1);
      out[static_cast<std::size_t>(n++)] = {a.x + (b.x - a.x) * d, a.y + (b.y - a.y) * d};
    }
    walked += seg;
  }
  return n;
}

}  // namespace sketchmo::kiosk
