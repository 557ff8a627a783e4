// SPDX-License-Identifier: MIT
// The sketch simulator of sketchmo-eval (SIMULATOR.md beside this file): a 3D pose, seen from
// an azimuth and an elevation, distorted the way people draw stick figures and drawn as the pen
// strokes the kiosk receives (screen pixels, y down): the paper's 5 strokes, or 3 to 6 strokes
// in the natural habits of DrawingHabits. Deterministic for a given generator state; allocates
// (tools only, never on the kiosk's query path).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/skeleton/pose.h"

namespace sketchmo::eval {

// A small, fully specified generator (splitmix64 seeding + xoshiro256**), so that a seed
// gives the same sketches with any standard library.
class Rng {
 public:
  explicit Rng(std::uint64_t seed);
  std::uint64_t Next();
  double Uniform();                      // [0, 1)
  double Uniform(double lo, double hi);  // [lo, hi)
  int Below(int n);                      // [0, n), n >= 1
  double Normal();                       // mean 0, s.d. 1 (Box-Muller)
  bool Chance(double p) { return Uniform() < p; }

 private:
  std::uint64_t s_[4];
};

// How the figure is drawn, beyond the paper's 5 strokes (SIMULATOR.md §Habits). Each chance is
// taken per sketch from its own generator; a chance of 0 draws no random number at all, so
// with every chance 0 (the default) the strokes are the paper style's, bit for bit.
struct DrawingHabits {
  double head_loop = 0;        // the head a closed or nearly closed loop round the Head joint
  double head_dot = 0;         // (when not a loop) the head a filled dot: a small scribble
  double body_not_first = 0;   // the body drawn after one or more limb strokes
  double arms_one_stroke = 0;  // both arms one stroke hand -> neck -> hand
  double legs_one_stroke = 0;  // both legs one stroke foot -> pelvis -> foot (inverted V)
  // Shapes, in body heights of the drawn figure.
  double loop_radius_min = 0.05, loop_radius_max = 0.08;  // capped at 0.8 x |neck - head|
  double loop_gap_deg_max = 20;                           // the loop's opening, U[0, this]
  double loop_ovalness = 0.2;  // the axis along the body r x (1 + U[0, this]), across r
  double dot_radius_min = 0.015, dot_radius_max = 0.03;

  bool Any() const {
    return head_loop > 0 || head_dot > 0 || body_not_first > 0 || arms_one_stroke > 0 ||
           legs_one_stroke > 0;
  }
};

// The habit rows of the report: each habit alone (chance 1, the rest paper style), and the
// natural mix (every habit at its own plausible chance, SIMULATOR.md).
enum class HabitRow : std::uint8_t {
  kPaper,
  kHeadLoop,
  kHeadDot,
  kBodyNotFirst,
  kArmsOneStroke,
  kLegsOneStroke,
  kArmsAndLegsOneStroke,
  kNatural,
};
inline constexpr HabitRow kHabitRows[] = {HabitRow::kPaper,
                                          HabitRow::kHeadLoop,
                                          HabitRow::kHeadDot,
                                          HabitRow::kBodyNotFirst,
                                          HabitRow::kArmsOneStroke,
                                          HabitRow::kLegsOneStroke,
                                          HabitRow::kArmsAndLegsOneStroke,
                                          HabitRow::kNatural};
const char* HabitName(HabitRow row);  // "paper", "head-loop", ... (results.csv groups)
// False when `name` is none of HabitName's.
bool HabitFromName(const std::string& name, HabitRow* row);
DrawingHabits HabitsOf(HabitRow row);

// Strength of each distortion; 0 turns it off. Defaults and their reasons: SIMULATOR.md.
struct SimulatorParams {
  // The view's elevation, uniform in [min, max] degrees (the caller draws it: sketchmo-eval).
  // Version 2 of the protocol: -15 to 25 (a camera a little below to well above); version 1
  // was 0 to 15 (--sim-elevation-min 0 --sim-elevation 15, or --elevation-v1).
  double elevation_min_deg = -15;
  double elevation_max_deg = 25;
  double bone_scale = 0.2;           // each bone's 2D length x U[1 - s, 1 + s]
  double rotation_deg = 5;           // the whole figure turned by N(0, s.d.), clipped at 3 s.d.
  double joint_jitter = 0.02;        // each joint moved by N(0, s.d.) per axis, in body heights
  double lr_confusion = 0.1;         // chance of mirroring the arms or the legs (half each)
  double corner_rounding = 0.25;     // elbows/knees/body bends rounded over this x shorter side
  double overshoot = 0.06;           // each stroke end extended by U[0, this] x its length
  double attach_gap = 0.03;          // a limb's root moved by up to this x body height
  double tremor_px = 1.0;            // s.d. of the hand tremor, pixels (smooth AR(1) noise)
  double tremor_smoothness = 0.8;    // AR(1) coefficient of the tremor, in [0, 1)
  double reverse_probability = 0.5;  // chance that each stroke is drawn end to start
  bool shuffle_limbs = true;         // the 4 limb strokes in a random order (body stays first)
  double height_px_min = 250;        // drawn body height, uniform in [min, max] pixels
  double height_px_max = 500;
  double canvas_width_px = 1920, canvas_height_px = 1080;  // the kiosk's default canvas
  double step_px = 3;                                      // pen sample spacing along a stroke
  DrawingHabits habits;                                    // default: the paper style

  // All strengths 0 (and no shuffle or reversal): the projection drawn as straight strokes.
  static SimulatorParams Exact();
};

enum class HeadStyle : std::uint8_t { kLine, kLoop, kDot };

struct SimulatedSketch {
  std::vector<std::vector<Point2>> strokes;  // 3..6 polylines, pixels, y down (paper: 5)
  Posture2D drawn{};                         // the distorted joints before drawing, pixels, y up
  Posture2D projected{};                     // the undistorted projection, metres, y up
  bool mirrored_arms = false, mirrored_legs = false;
  // What was drawn (the habits taken): the tests check the strokes against it.
  double height_px = 0;  // drawn body height
  int body_stroke = 0;   // index of the body stroke (paper: 0)
  int head_stroke = -1;  // index of the head loop or dot; -1 when the head is the body's end
  int arms_stroke = -1, legs_stroke = -1;  // the joined arms / legs stroke, -1 when separate
  HeadStyle head = HeadStyle::kLine;
  double head_radius_px = 0;  // the loop's radius across the body (or the dot's radius)
  double loop_gap_deg = 0;    // the loop's opening
};

// Pose-independent body height of a 3D pose: Head-Neck-Spine-Pelvis plus the mean leg length
// (Pelvis-Knee-Foot), in the pose's units. The unit of the simulator's and the evaluation's
// distances ("body heights").
double ChainHeight(const Pose3D& pose);

// Draws `pose` seen from (azimuth, elevation), radians, with the distortions of `params`.
SimulatedSketch SimulateSketch(const Pose3D& pose, double azimuth, double elevation,
                               const SimulatorParams& params, Rng& rng);

}  // namespace sketchmo::eval
