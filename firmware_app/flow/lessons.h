// SPDX-License-Identifier: MIT
// The attract loop's lessons: a stick figure drawn stroke by stroke in one of the habits the
// sketch reader accepts (core/sketch/SKETCH.md, the pictures in core/sketch/habits/), which the
// attract screen shows being drawn by a hand between the motions of the bundle. Each lesson is
// a few polylines in a 200 x 260 box (y down, as those pictures), drawn at a steady pen speed
// with a pause between strokes and a hold at the end. Pure data and arithmetic: nothing here
// allocates or reads a clock.
#pragma once

#include <array>
#include <span>

#include "core/skeleton/pose.h"

namespace sketchmo::kiosk {

inline constexpr int kLessonMaxStrokes = 7;
inline constexpr int kLessonMaxVertices = 18;
inline constexpr double kLessonBoxWidth = 200, kLessonBoxHeight = 260;

struct LessonStroke {
  int count = 0;  // vertices
  std::array<Point2, kLessonMaxVertices> vertices{};
};

struct Lesson {
  const char* habit;    // the picture's name in core/sketch/habits/ ("paper", "head-loop")
  const char* caption;  // what the visitor reads while it is drawn
  int stroke_count = 0;
  std::array<LessonStroke, kLessonMaxStrokes> strokes{};
};

std::span<const Lesson> Lessons();

// Pen speed (box units per second), the pause between strokes and the hold at the end.
inline constexpr double kLessonPenSpeed = 130;
inline constexpr double kLessonPauseS = 0.35;
inline constexpr double kLessonHoldS = 2.0;

// How long the lesson takes, from the first stroke to the end of the hold.
double LessonDuration(const Lesson& lesson);

// The lesson at `t` seconds: strokes [0, done) are drawn whole; stroke `done` (when
// done < stroke_count) is drawn up to `fraction` of its length; the pen is at `pen`, on the
// paper when `pen_down` (else travelling to the next stroke, or resting after the last).
struct LessonMoment {
  int done = 0;
  double fraction = 0;
  Point2 pen{};
  bool pen_down = false;
};
LessonMoment LessonAt(const Lesson& lesson, double t);

// The points of `stroke` up to `fraction` (in [0, 1]) of its length, spaced at most `step`
// box units apart (as a pen would sample them), into `out`; returns how many. At most
// out.size(); kLessonPointsMax is always enough at step >= 2.
inline constexpr int kLessonPointsMax = 512;
int LessonStrokePoints(const LessonStroke& stroke, double fraction, double step,
                       std::span<Point2> out);

}  // namespace sketchmo::kiosk
