// SPDX-License-Identifier: MIT
// The sketch simulator of sketchmo-eval (SIMULATOR.md beside this file): a 3D pose, seen from
// an azimuth and a small elevation, distorted the way people draw stick figures and drawn as
// the 5 pen strokes the kiosk receives (screen pixels, y down). Deterministic for a given
// generator state; allocates (tools only, never on the kiosk's query path).
#pragma once

#include <cstdint>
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

// Strength of each distortion; 0 turns it off. Defaults and their reasons: SIMULATOR.md.
struct SimulatorParams {
  double elevation_max_deg = 15;     // elevation uniform in [0, this]: the camera a little above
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

  // All strengths 0 (and no shuffle or reversal): the projection drawn as straight strokes.
  static SimulatorParams Exact();
};

struct SimulatedSketch {
  std::vector<std::vector<Point2>> strokes;  // 5 polylines, pixels, y down; stroke 0 = body
  Posture2D drawn{};                         // the distorted joints before drawing, pixels, y up
  Posture2D projected{};                     // the undistorted projection, metres, y up
  bool mirrored_arms = false, mirrored_legs = false;
};

// Pose-independent body height of a 3D pose: Head-Neck-Spine-Pelvis plus the mean leg length
// (Pelvis-Knee-Foot), in the pose's units. The unit of the simulator's and the evaluation's
// distances ("body heights").
double ChainHeight(const Pose3D& pose);

// Draws `pose` seen from (azimuth, elevation), radians, with the distortions of `params`.
SimulatedSketch SimulateSketch(const Pose3D& pose, double azimuth, double elevation,
                               const SimulatorParams& params, Rng& rng);

}  // namespace sketchmo::eval
